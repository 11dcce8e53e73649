//! The finishing steps of the FDM toolpaths after the travel order (issue 29): the paths
//! at the machine's resolution ([`super::simplify_toolpaths`]), where the outer loops
//! start ([`super::place_seams`]), skirt and brim on the first layer
//! ([`super::add_adhesion`]); and their options, [`QualityOptions`].
//!
//! [`finish_toolpaths`] runs them in that order, sequentially over the layers (the seams
//! follow the layer below), so the result is the same for any number of threads.

use mls_core::Real;

use super::adhesion::add_adhesion;
use super::limits::{FdmOptions, ProcessKind};
use super::seam::{Seam, place_seams};
use super::simplify::{DEFAULT_RESOLUTION, simplify_toolpaths};
use super::toolpath::{Toolpath, Toolpaths};

/// The options of the finishing steps and of the print estimate, in mm, mm/s² and g/cm³.
/// Nothing here is validated (the settings will be, once they carry these): a negative
/// or NaN resolution, brim width, skirt distance or overlap acts as 0, and a
/// non-positive acceleration as none (every move at its feed rate).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct QualityOptions {
    /// Paths are simplified within this distance, mm (0: not simplified). Default:
    /// [`QualityOptions::DEFAULT_RESOLUTION`], 0.0125 mm (PrusaSlicer's
    /// `gcode_resolution`).
    pub resolution: Real,
    /// Where the outer loops start. Default: [`Seam::Aligned`] (PrusaSlicer's).
    pub seam: Seam,
    /// Skirt loops around the first layer (0: none). Default: 1.
    pub skirt_loops: usize,
    /// Gap between the part (or its brim) and the skirt, mm. Default: 3.
    pub skirt_distance: Real,
    /// Width of the brim around the first layer's outline, mm (0: none). Default: 0.
    pub brim_width: Real,
    /// Acceleration of the print estimate, mm/s². Default: 1000.
    pub acceleration: Real,
    /// Junction deviation of the print estimate's planner, mm (Marlin's). Default:
    /// 0.013.
    pub junction_deviation: Real,
    /// Filament density for the estimate's weight, g/cm³. Default: 1.24 (PLA).
    pub filament_density: Real,
    /// Sparse infill lines reach this fraction of the line width into the innermost
    /// wall, so they bond to it ([`super::fdm_layer_with`]). Default: 0.15.
    pub infill_overlap: Real,
}

impl QualityOptions {
    /// Default [`QualityOptions::resolution`], mm.
    pub const DEFAULT_RESOLUTION: Real = DEFAULT_RESOLUTION;
    /// Default [`QualityOptions::skirt_loops`].
    pub const DEFAULT_SKIRT_LOOPS: usize = 1;
    /// Default [`QualityOptions::skirt_distance`], mm.
    pub const DEFAULT_SKIRT_DISTANCE: Real = 3.0;
    /// Default [`QualityOptions::brim_width`], mm.
    pub const DEFAULT_BRIM_WIDTH: Real = 0.0;
    /// Default [`QualityOptions::acceleration`], mm/s².
    pub const DEFAULT_ACCELERATION: Real = 1000.0;
    /// Default [`QualityOptions::junction_deviation`], mm (Marlin's).
    pub const DEFAULT_JUNCTION_DEVIATION: Real = 0.013;
    /// Default [`QualityOptions::filament_density`], g/cm³ (PLA).
    pub const DEFAULT_FILAMENT_DENSITY: Real = 1.24;
    /// Default [`QualityOptions::infill_overlap`], a fraction of the line width.
    pub const DEFAULT_INFILL_OVERLAP: Real = 0.15;

    /// The defaults.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            resolution: Self::DEFAULT_RESOLUTION,
            seam: Seam::Aligned,
            skirt_loops: Self::DEFAULT_SKIRT_LOOPS,
            skirt_distance: Self::DEFAULT_SKIRT_DISTANCE,
            brim_width: Self::DEFAULT_BRIM_WIDTH,
            acceleration: Self::DEFAULT_ACCELERATION,
            junction_deviation: Self::DEFAULT_JUNCTION_DEVIATION,
            filament_density: Self::DEFAULT_FILAMENT_DENSITY,
            infill_overlap: Self::DEFAULT_INFILL_OVERLAP,
        }
    }

    /// With this [`QualityOptions::resolution`].
    #[must_use]
    pub const fn with_resolution(mut self, resolution: Real) -> Self {
        self.resolution = resolution;
        self
    }

    /// With this [`QualityOptions::seam`].
    #[must_use]
    pub const fn with_seam(mut self, seam: Seam) -> Self {
        self.seam = seam;
        self
    }

    /// With this many skirt loops, `distance` mm from the part.
    #[must_use]
    pub const fn with_skirt(mut self, loops: usize, distance: Real) -> Self {
        self.skirt_loops = loops;
        self.skirt_distance = distance;
        self
    }

    /// With this [`QualityOptions::brim_width`].
    #[must_use]
    pub const fn with_brim_width(mut self, width: Real) -> Self {
        self.brim_width = width;
        self
    }

    /// With this [`QualityOptions::acceleration`].
    #[must_use]
    pub const fn with_acceleration(mut self, acceleration: Real) -> Self {
        self.acceleration = acceleration;
        self
    }

    /// With this [`QualityOptions::infill_overlap`].
    #[must_use]
    pub const fn with_infill_overlap(mut self, overlap: Real) -> Self {
        self.infill_overlap = overlap;
        self
    }
}

impl Default for QualityOptions {
    fn default() -> Self {
        Self::new()
    }
}

/// The finishing steps on FDM toolpaths made by [`crate::toolpaths`], in order: the
/// paths simplified within [`QualityOptions::resolution`], the seams placed
/// ([`QualityOptions::seam`]), the skirt and brim added to the first layer; the stats'
/// path length updated. Sequential over the layers: the same result for any number of
/// threads. Toolpaths of another process are left as they are.
///
/// Call it once, after [`crate::toolpaths`] and before a writer.
///
/// # Errors
/// A polygon operation's refusal (non-finite data) in the skirt or brim.
pub fn finish_toolpaths(
    t: &mut Toolpaths,
    q: &QualityOptions,
    fdm: &FdmOptions,
) -> Result<(), crate::polygon::PolygonError> {
    if t.process != ProcessKind::Fdm {
        return Ok(());
    }
    simplify_toolpaths(t, q.resolution);
    place_seams(t, q.seam);
    add_adhesion(t, q, fdm)?;
    t.stats.path_length = t
        .layers
        .iter()
        .flat_map(|l| &l.paths)
        .map(Toolpath::length)
        .sum();
    Ok(())
}

#[cfg(test)]
#[path = "quality_tests.rs"]
mod quality_tests;

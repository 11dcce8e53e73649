//! One horizontal section of an MLS surface, traced as the pipeline traces a layer.

use mls_core::{MlsSurface, Real, Vec3};
use mls_slicer::{ContourOptions, LayerFrame, Seed, SliceContours, seeds_near, trace_slice};

/// Seeds from a surface's input points, sorted by height along `axis` (as the pipeline
/// makes them).
#[must_use]
pub fn cloud_seeds(surface: &MlsSurface, axis: Vec3) -> Vec<Seed> {
    mls_slicer::surface_seeds(surface, axis)
}

/// All contours of the horizontal plane `z = height`, traced with chord bound `chord`.
#[must_use]
pub fn slice_z(surface: &MlsSurface, height: Real, chord: Real) -> SliceContours {
    slice_z_with(surface, height, &ContourOptions::new(chord))
}

/// [`slice_z`] with the contour options `copts`.
#[must_use]
pub fn slice_z_with(surface: &MlsSurface, height: Real, copts: &ContourOptions) -> SliceContours {
    let frame = LayerFrame::from_axis(Vec3::Z);
    let seeds = cloud_seeds(surface, Vec3::Z);
    let near = seeds_near(&seeds, height, copts.seed_band_for(surface));
    trace_slice(surface, frame, height, &near, copts)
}

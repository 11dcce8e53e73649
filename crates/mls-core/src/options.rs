//! Plain-data options with documented defaults.

use crate::math::Real;

/// How the Gaussian scale `h` is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// `h = factor × spacing`, with the spacing from local density
    /// ([`crate::density_spacing`]).
    Auto {
        /// The multiple of the spacing. Default: [`SurfaceOptions::DEFAULT_AUTO_FACTOR`].
        factor: Real,
    },
    /// A fixed `h`, in input units.
    Fixed(Real),
}

impl Default for Scale {
    fn default() -> Self {
        Scale::Auto {
            factor: SurfaceOptions::DEFAULT_AUTO_FACTOR,
        }
    }
}

/// Options of the MLS surface. Validated once, by [`crate::MlsSurface::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SurfaceOptions {
    /// The Gaussian scale `h` of eq. 3. Default: `Scale::Auto { factor: 3 }`.
    pub scale: Scale,
    /// The Gaussian is cut off at `cutoff × h` (weight `e^{-cutoff²}` there).
    /// Default: [`Self::DEFAULT_CUTOFF`] (3, weight 1.2e-4).
    pub cutoff: Real,
    /// A root of g is accepted only where the weight sum is at least this fraction of the
    /// cloud's typical weight sum (the median at the input points). Below it the field is
    /// far-field noise. Default: [`Self::DEFAULT_MIN_WEIGHT_RATIO`].
    pub min_weight_ratio: Real,
    /// The projection stops when a step is shorter than `projection_tolerance × h`.
    /// Default: [`Self::DEFAULT_PROJECTION_TOLERANCE`].
    pub projection_tolerance: Real,
    /// Iteration limit of the projection. Default: [`Self::DEFAULT_MAX_PROJECTION_ITERS`].
    pub max_projection_iters: usize,
    /// Recompute normals even when the input has them. Default: `false`.
    pub recompute_normals: bool,
    /// Neighbours per point for normal estimation and orientation.
    /// Default: [`Self::DEFAULT_NORMAL_NEIGHBORS`].
    pub normal_neighbors: usize,
    /// Passes of sign-invariant smoothing of computed normals (see
    /// [`crate::compute_normals_with`]): 2 suits noisy scans, 0 clean scans with sheets
    /// thinner than h; `None` chooses from the data's measured noise. Default: `None`.
    pub normal_smoothing: Option<usize>,
}

impl SurfaceOptions {
    /// Default multiple of the point spacing for an automatic `h`.
    pub const DEFAULT_AUTO_FACTOR: Real = 3.0;
    /// Default cutoff, in units of `h`.
    pub const DEFAULT_CUTOFF: Real = 3.0;
    /// Default minimum weight-sum ratio for a valid root.
    pub const DEFAULT_MIN_WEIGHT_RATIO: Real = 0.02;
    /// Default projection tolerance, in units of `h`.
    pub const DEFAULT_PROJECTION_TOLERANCE: Real = 1e-10;
    /// Default projection iteration limit.
    pub const DEFAULT_MAX_PROJECTION_ITERS: usize = 200;
    /// Default neighbour count for normals.
    pub const DEFAULT_NORMAL_NEIGHBORS: usize = 16;

    /// The defaults.
    pub const DEFAULT: Self = Self {
        scale: Scale::Auto {
            factor: Self::DEFAULT_AUTO_FACTOR,
        },
        cutoff: Self::DEFAULT_CUTOFF,
        min_weight_ratio: Self::DEFAULT_MIN_WEIGHT_RATIO,
        projection_tolerance: Self::DEFAULT_PROJECTION_TOLERANCE,
        max_projection_iters: Self::DEFAULT_MAX_PROJECTION_ITERS,
        recompute_normals: false,
        normal_neighbors: Self::DEFAULT_NORMAL_NEIGHBORS,
        normal_smoothing: None,
    };

    /// Sets a fixed `h`.
    #[must_use]
    pub const fn with_h(mut self, h: Real) -> Self {
        self.scale = Scale::Fixed(h);
        self
    }

    /// Sets the scale rule.
    #[must_use]
    pub const fn with_scale(mut self, scale: Scale) -> Self {
        self.scale = scale;
        self
    }

    /// Sets the cutoff (in units of `h`).
    #[must_use]
    pub const fn with_cutoff(mut self, cutoff: Real) -> Self {
        self.cutoff = cutoff;
        self
    }

    /// Forces normal recomputation.
    #[must_use]
    pub const fn with_recompute_normals(mut self, recompute: bool) -> Self {
        self.recompute_normals = recompute;
        self
    }
}

impl Default for SurfaceOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

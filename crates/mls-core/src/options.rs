//! Plain-data options with documented defaults.

use crate::limits::Limits;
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
    /// A per-point scale: point i weighs `θᵢ(x) = exp(−|x − qᵢ|²/hᵢ²)` with
    /// `hᵢ = factor × sᵢ`, where `sᵢ` is the local density spacing at qᵢ
    /// (`sqrt(π r₁₆² / 16)`, averaged over the point's 16 nearest neighbours) clamped to
    /// [½, 2] × its median. Since hᵢ belongs to the point, not to the query x, g stays a
    /// smooth function of x and its gradient and Hessian stay exact (the kernel carries one
    /// αᵢ = 1/hᵢ² per neighbour); each point's Gaussian is cut off at `cutoff × hᵢ`.
    /// [`crate::MlsSurface::h`] reports the median hᵢ.
    Adaptive {
        /// The multiple of the local spacing (as for [`Scale::Auto`]).
        factor: Real,
    },
    /// A per-point h read from the data: its noise and the size of its features. The noise
    /// σ̂ is the leave-one-out error at 2 × spacing ([`crate::MlsSurface::leave_one_out`]);
    /// then, at input points spread over the cloud, the surface's offset from the point is
    /// evaluated on a ladder of scales from `min_factor` to `max_factor` × spacing
    /// ([`crate::MlsSurface::offsets_at_scales`]) and the largest scale is kept whose offset
    /// agrees with those of every smaller scale within `confidence` × its noise (the
    /// intersection of confidence intervals of Goldenshluger & Nemirovski 1997, Katkovnik
    /// 1999: the noise of the estimate falls as h grows, until the bias of a feature moves it
    /// out of the band). Each input point takes the mean scale of the 16 nearest of those
    /// points. Large h on noisy, flat or spherical parts, small h at features and on clean
    /// data; the surface is then evaluated as for [`Scale::Adaptive`] (exact derivatives).
    /// See [`SurfaceOptions::DEFAULT_FROM_DATA`] and `docs/accuracy.md` for the measured
    /// rule and its limits.
    FromData {
        /// Smallest h, in spacings.
        min_factor: Real,
        /// Largest h, in spacings.
        max_factor: Real,
        /// Half-width of the confidence interval of an offset, in units of its noise.
        confidence: Real,
    },
    /// One h for the cloud, read from its noise: h = clamp(2.5 (σ̂ / (`reference` × s))^⅓,
    /// `min_factor`, `max_factor`) × s, with s the spacing and σ̂ the leave-one-out error
    /// at 2 s ([`crate::MlsSurface::leave_one_out`]). The exponent balances the noise the
    /// surface keeps (∝ σ̂ s / h) against what smoothing a feature costs (∝ h² for a fixed
    /// feature): h ∝ (σ̂ s)^⅓. A clean scan (σ̂ below `reference` spacings) keeps the
    /// classic 2.5 s; noisier clouds get a larger h, up to `max_factor`. See
    /// [`SurfaceOptions::DEFAULT_SCALE`] and `docs/accuracy.md` for the measured rule and
    /// its limits.
    FromNoise {
        /// The noise, in spacings, at which h is 2.5 spacings.
        reference: Real,
        /// Smallest h, in spacings.
        min_factor: Real,
        /// Largest h, in spacings.
        max_factor: Real,
    },
    /// A per-point h read from the data region by region: the local cross-validation
    /// error over a ladder of scales, proportional to the local spacing.
    ///
    /// At input points spread over the cloud (at most 20 000), point j is left out and its
    /// distance dⱼ(f) from the surface of the others at the scale f × sⱼ is measured for
    /// each f of a ladder from `min_factor` to `max_factor` (steps of ¼ up to 2, then of ½),
    /// with sⱼ the local density spacing of [`Scale::Adaptive`] (a point where the others
    /// do not define the surface counts as f × sⱼ). The local error R(f) is the root mean
    /// square of dⱼ(f) over the 32 nearest of those points: the local noise plus the
    /// surface's own error at that scale (Stone 1974). Where the data is noisy R is flat in f
    /// (the noise dominates) and where it is clean and detailed it grows with f (the
    /// smoothing of features dominates). The scale kept is the largest f whose R is within
    /// (1 + `tolerance`) × the smallest R of the ladder (Breiman's "one standard error" rule
    /// of cross-validation: the smoothest fit as good as the best), so h is wide on noisy
    /// or flat parts and small on clean detail. Each input point takes the mean scale of the
    /// 16 nearest of those points: h varies smoothly over the cloud, and, being a multiple
    /// of the local spacing, sees as many neighbours in sparse parts as in dense ones.
    ///
    /// The scale belongs to the point, not to the query x, so g and its gradient and
    /// Hessian stay exact (no ∂h term; the kernel carries one αᵢ = 1/hᵢ² per neighbour), as
    /// for [`Scale::Adaptive`]. [`crate::MlsSurface::h`] reports the median hᵢ. See
    /// [`SurfaceOptions::DEFAULT_LOCAL`] and `docs/accuracy.md` (e) for the measured rule.
    Local {
        /// Smallest h, in local spacings.
        min_factor: Real,
        /// Largest h, in local spacings.
        max_factor: Real,
        /// How much larger than the smallest local error the error of the scale kept may
        /// be, as a fraction of it.
        tolerance: Real,
    },
}

impl Default for Scale {
    /// [`SurfaceOptions::DEFAULT_SCALE`].
    fn default() -> Self {
        SurfaceOptions::DEFAULT_SCALE
    }
}

/// Which moving-least-squares surface the points define (see `docs/accuracy.md` for the
/// measured comparison).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum SurfaceKind {
    /// Amenta–Kil (the seed's surface): the zero set of g(x) = Σ 2θᵢ dᵢ(1 − dᵢ²/h²) along
    /// the averaged normal n(x). A weighted plane fit at heart: it rounds every bend by
    /// about h²κ/2 (a convex part shrinks).
    AmentaKil,
    /// Algebraic point set surfaces (Guennebaud & Gross 2007): at each x a sphere is
    /// fitted to the neighbours' positions and normals with the same weights, and the
    /// surface is where x lies on its own sphere. Exact on spheres and planes whatever h
    /// and the sampling, second order elsewhere: the bend is not rounded off. The
    /// default.
    #[default]
    Apss,
}

impl SurfaceKind {
    /// A short name for tables and logs (`ak`, `apss`, as the command line spells them).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::AmentaKil => "ak",
            Self::Apss => "apss",
        }
    }
}

/// How curvature is estimated by [`crate::MlsSurface::curvature_at`] (see
/// `docs/curvature.md` for the measured comparison).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[non_exhaustive]
pub enum CurvatureEstimator {
    /// The closed formula on the exact Hessian of g at the point (the seed's eq. 8): exact
    /// for the MLS surface, but the MLS surface itself ripples at the scale of h on
    /// irregular samples, so its curvature is noisy there.
    ClosedForm,
    /// The closed-form shape operator averaged over a Gaussian disc of the surface: the
    /// point and `6·k` stencil points on each ring k = 1..=`rings` of radius
    /// `k/rings × radius × h` in the tangent plane, each moved onto the surface by one
    /// Newton step, weighted by `exp(−ρ²/(radius·h)²)`.
    Smoothed {
        /// Radius of the outer ring, in units of h.
        radius: Real,
        /// Number of rings (1 to 4).
        rings: usize,
    },
    /// A quadric height field `w = a u² + b uv + c v² + d u + e v + f` fitted in the tangent
    /// frame of the MLS surface to the input points and their normals (as APSS fits
    /// spheres to both; Guennebaud & Gross 2007), Gaussian-weighted with width
    /// `scale × h` over the points within `2.5 × scale × h`. The second fundamental form of
    /// the fitted quadric gives the normal curvature in every direction and, by Meusnier,
    /// the section curvature of every plane.
    Quadric {
        /// Width of the fit's Gaussian weight, in units of h.
        scale: Real,
        /// Weight of each normal's two slope equations against its position equation
        /// (both made dimensionless with the fit width); 0 fits positions only.
        normal_weight: Real,
    },
    /// The default: the quadric fit, using the normals where they came with the input
    /// ([`CurvatureEstimator::DEFAULT`]) and the positions only where the surface estimated
    /// them itself ([`CurvatureEstimator::DEFAULT_POSITIONS_ONLY`]). Normals estimated by
    /// PCA are a smoothed function of the same positions: they add no information to the
    /// fit, only their own bias and noise (on the random sphere they take the fit from 0.3%
    /// to 6% error; `docs/curvature.md`). See [`CurvatureEstimator::resolve`].
    #[default]
    Auto,
}

impl CurvatureEstimator {
    /// The most accurate estimator: [`CurvatureEstimator::Quadric`] with
    /// [`Self::DEFAULT_QUADRIC_SCALE`] and [`Self::DEFAULT_NORMAL_WEIGHT`] (the winner of
    /// `docs/curvature.md`).
    pub const DEFAULT: Self = Self::Quadric {
        scale: Self::DEFAULT_QUADRIC_SCALE,
        normal_weight: Self::DEFAULT_NORMAL_WEIGHT,
    };
    /// Default width of the quadric fit, in units of h.
    pub const DEFAULT_QUADRIC_SCALE: Real = 1.5;
    /// Default weight of the normal equations of the quadric fit.
    pub const DEFAULT_NORMAL_WEIGHT: Real = 1.0;
    /// The quadric fit to the positions alone, for clouds whose normals were estimated from
    /// the positions: width 2 h (a little wider than with normals, which constrain the fit
    /// twice more per point).
    pub const DEFAULT_POSITIONS_ONLY: Self = Self::Quadric {
        scale: 2.0,
        normal_weight: 0.0,
    };
    /// The default smoothed estimator: two rings (18 stencil points) out to 1.5 h.
    pub const DEFAULT_SMOOTHED: Self = Self::Smoothed {
        radius: 1.5,
        rings: 2,
    };

    /// A short name for tables and logs.
    #[must_use]
    pub fn name(&self) -> String {
        match self {
            Self::ClosedForm => "closed form".to_string(),
            Self::Smoothed { radius, rings } => format!("smoothed r={radius}h×{rings}"),
            Self::Quadric {
                scale,
                normal_weight,
            } => format!("quadric {scale}h nw={normal_weight}"),
            Self::Auto => "auto".to_string(),
        }
    }

    /// The concrete estimator [`CurvatureEstimator::Auto`] stands for on a surface whose
    /// normals were (`true`) or were not (`false`) estimated from the points; every other
    /// estimator is itself.
    #[must_use]
    pub const fn resolve(self, normals_computed: bool) -> Self {
        match self {
            Self::Auto if normals_computed => Self::DEFAULT_POSITIONS_ONLY,
            Self::Auto => Self::DEFAULT,
            other => other,
        }
    }
}

/// Options of the MLS surface. Validated once, by [`crate::MlsSurface::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct SurfaceOptions {
    /// Which MLS surface: [`SurfaceKind::Apss`] (fitted spheres) or
    /// [`SurfaceKind::AmentaKil`] (the seed's). Every query (g and its derivatives, the
    /// projection, curvature) follows it. Default: [`SurfaceKind::Apss`], the winner of
    /// `docs/accuracy.md` (d).
    pub kind: SurfaceKind,
    /// The Gaussian scale `h` of eq. 3. Default: [`SurfaceOptions::DEFAULT_SCALE`], read
    /// from the cloud's noise ([`Scale::FromNoise`]).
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
    /// The curvature estimator of [`crate::MlsSurface::curvature`] and of the slicer's
    /// layer thickness and contour steps. Default: [`CurvatureEstimator::Auto`], the quadric
    /// fit (the winner of `docs/curvature.md`), with or without the normals depending on
    /// where they came from. [`CurvatureEstimator::ClosedForm`] is the seed's formula.
    pub curvature: CurvatureEstimator,
    /// Budgets checked before the surface allocates what an option asks for (the k-NN
    /// graph of [`SurfaceOptions::normal_neighbors`]). `None`: [`Limits::default`], from
    /// the machine's memory. Default: `None`.
    pub limits: Option<Limits>,
    /// Whether given normals are checked for consistency (neighbours' normals pointing
    /// opposite ways) and re-oriented when they disagree; see
    /// [`crate::MlsSurface::normals_reoriented`]. Default: `true`.
    pub check_normals: bool,
}

impl SurfaceOptions {
    /// Default multiple of the point spacing for an automatic `h`.
    pub const DEFAULT_AUTO_FACTOR: Real = 2.5;
    /// The noise-driven scale: 2.5 spacings up to a noise of 0.1 spacing, at most 4.
    pub const DEFAULT_SCALE: Scale = Scale::FromNoise {
        reference: 0.1,
        min_factor: 2.5,
        max_factor: 4.0,
    };
    /// The per-point data-driven scale: 2 to 6 spacings, intervals of ± 1 noise width
    /// (the best of ±0.5 to ±3 on the noisy cans; `docs/accuracy.md` (d)).
    pub const DEFAULT_FROM_DATA: Scale = Scale::FromData {
        min_factor: 2.0,
        max_factor: 6.0,
        confidence: 1.0,
    };
    /// The local cross-validated scale ([`Scale::Local`], `--h local`): from 1.25 to 4
    /// local spacings, the largest whose local error is within 10% of the smallest.
    pub const DEFAULT_LOCAL: Scale = Scale::Local {
        min_factor: 1.25,
        max_factor: 4.0,
        tolerance: 0.1,
    };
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
        kind: SurfaceKind::Apss,
        scale: Self::DEFAULT_SCALE,
        cutoff: Self::DEFAULT_CUTOFF,
        min_weight_ratio: Self::DEFAULT_MIN_WEIGHT_RATIO,
        projection_tolerance: Self::DEFAULT_PROJECTION_TOLERANCE,
        max_projection_iters: Self::DEFAULT_MAX_PROJECTION_ITERS,
        recompute_normals: false,
        normal_neighbors: Self::DEFAULT_NORMAL_NEIGHBORS,
        normal_smoothing: None,
        curvature: CurvatureEstimator::Auto,
        limits: None,
        check_normals: true,
    };

    /// Sets a fixed `h`.
    #[must_use]
    pub const fn with_h(mut self, h: Real) -> Self {
        self.scale = Scale::Fixed(h);
        self
    }

    /// Sets the MLS surface definition.
    #[must_use]
    pub const fn with_kind(mut self, kind: SurfaceKind) -> Self {
        self.kind = kind;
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

    /// Sets the curvature estimator.
    #[must_use]
    pub const fn with_curvature(mut self, curvature: CurvatureEstimator) -> Self {
        self.curvature = curvature;
        self
    }

    /// Sets the budgets (see [`SurfaceOptions::limits`]).
    #[must_use]
    pub const fn with_limits(mut self, limits: Limits) -> Self {
        self.limits = Some(limits);
        self
    }

    /// Sets whether given normals are checked for consistency
    /// ([`SurfaceOptions::check_normals`]).
    #[must_use]
    pub const fn with_check_normals(mut self, check: bool) -> Self {
        self.check_normals = check;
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

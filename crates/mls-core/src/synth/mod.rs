//! Synthetic test shapes with exact normals and known geometry.
//!
//! The oracles of the test suite: a sphere, a torus and surfaces of revolution
//! ([`RevolvedShape`]: the seed's can, a thin-walled wine glass, a pipe reducer), sampled quasi-uniformly (low
//! discrepancy lattices, area-weighted) or i.i.d. at random, with optional Gaussian noise
//! along the normal. Every generator is deterministic for a given seed.

use rand::{Rng as _, SeedableRng as _};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution as _, Normal};

use crate::cloud::PointCloud;
use crate::error::{LimitKind, MlsError, Result};
use crate::limits::Limits;
use crate::math::{Real, Vec3};

use std::f64::consts::{PI, TAU};

mod revolved;

pub use revolved::{ProfileFrame, ProfilePoint, ProfileSegment, RevolvedShape};

/// The names [`named`] and [`from_spec`] know, in the order they are listed to a user.
pub const SHAPES: [&str; 5] = ["sphere", "torus", "can", "wine-glass", "reducer"];

/// Points [`from_spec`] generates when the spec gives no count.
pub const DEFAULT_COUNT: usize = 20_000;

/// A shape by name, `count` points with exact normals: `sphere` (unit radius), `torus`
/// (radii 1 and 0.35), `can`, `wine-glass` (also `wineglass`, `glass`), `reducer` (the
/// seed paper's revolved shapes, [`RevolvedShape`]).
///
/// # Errors
/// [`MlsError::UnknownShape`] for any other name; [`MlsError::OverLimit`] for more than
/// [`MAX_COUNT`] points.
pub fn named(name: &str, count: usize, sampling: Sampling) -> Result<PointCloud> {
    if count > MAX_COUNT {
        return Err(MlsError::OverLimit {
            subject: format!("synthetic {name}"),
            what: "asks for".to_string(),
            kind: LimitKind::Points,
            asked: u64::try_from(count).unwrap_or(u64::MAX),
            allowed: MAX_COUNT as u64,
        });
    }
    Ok(match name {
        "sphere" => sphere(count, 1.0, sampling),
        "torus" => Torus {
            big_r: 1.0,
            small_r: 0.35,
        }
        .sample(count, sampling),
        "can" => RevolvedShape::can().sample(count, sampling),
        "wine-glass" | "wineglass" | "glass" => RevolvedShape::wine_glass().sample(count, sampling),
        "reducer" => RevolvedShape::reducer().sample(count, sampling),
        other => {
            return Err(MlsError::UnknownShape {
                name: other.to_owned(),
                known: SHAPES.join(", "),
            });
        }
    })
}

/// Most points a synthetic shape may have (as the `synth` command allows): 10⁸.
pub const MAX_COUNT: usize = 100_000_000;

/// The quasi-uniform cloud a spec `SHAPE` or `SHAPE:N` names (what follows `synth:` on
/// the command line): [`named`] with `N` points, [`DEFAULT_COUNT`] without; with the
/// default [`Limits`] (see [`from_spec_with`]).
///
/// # Errors
/// As [`from_spec_with`].
pub fn from_spec(spec: &str) -> Result<PointCloud> {
    from_spec_with(spec, &Limits::default())
}

/// [`from_spec`] under `limits`: `N` must be at least [`crate::MIN_POINTS`] and at most
/// [`MAX_COUNT`] and [`Limits::max_points`], and its points must fit
/// [`Limits::max_memory`] at [`Limits::BYTES_PER_POINT`] each; checked before anything is
/// allocated.
///
/// # Errors
/// [`MlsError::InvalidParameter`] (name `point count`) for a count that is not a whole
/// number of at least [`crate::MIN_POINTS`]; [`MlsError::OverLimit`] naming the spec for
/// one above the limits; [`MlsError::UnknownShape`] for an unknown name.
pub fn from_spec_with(spec: &str, limits: &Limits) -> Result<PointCloud> {
    let (name, count) = match spec.split_once(':') {
        Some((name, n)) => {
            let not_a_count = || {
                MlsError::invalid(
                    "point count",
                    format!("{:?}", n.chars().take(40).collect::<String>()),
                    format!(
                        "must be a whole number from {} to {MAX_COUNT}",
                        crate::MIN_POINTS
                    ),
                )
            };
            if n.is_empty() || !n.bytes().all(|b| b.is_ascii_digit()) {
                return Err(not_a_count());
            }
            // All digits: a count too large for u64 is still a count, over every limit.
            let count = n.parse::<u64>().unwrap_or(u64::MAX);
            if count < crate::MIN_POINTS as u64 {
                return Err(not_a_count());
            }
            (name, count)
        }
        None => (spec, DEFAULT_COUNT as u64),
    };
    let cap = limits.max_points.min(MAX_COUNT as u64);
    Limits::new(cap, limits.max_memory).check_points(
        &format!("synth:{spec}"),
        "the spec asks for",
        count,
        Limits::BYTES_PER_POINT,
    )?;
    let count =
        usize::try_from(count).map_err(|_| MlsError::Internal("count over MAX_COUNT".into()))?;
    named(name, count, Sampling::QuasiUniform)
}

/// How points are spread over a shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// A low-discrepancy lattice (Fibonacci on the sphere, R2 sequence elsewhere),
    /// area-weighted: nearly even spacing.
    QuasiUniform,
    /// Independent uniform random points (by area), from the given seed.
    Random(u64),
}

/// The golden ratio, for Fibonacci lattices.
const GOLDEN: Real = 1.618_033_988_749_895;

/// The R2 low-discrepancy sequence in the unit square (Roberts 2018).
#[allow(dead_code)] // kept for area-weighted lattices of other shapes
fn r2(i: usize) -> (Real, Real) {
    // Plastic number g: g³ = g + 1.
    const G: Real = 1.324_717_957_244_746;
    let i = i as Real;
    ((0.5 + i / G).fract(), (0.5 + i / (G * G)).fract())
}

/// `n` points on the sphere of radius `r` centred at the origin, with exact outward normals.
#[must_use]
pub fn sphere(n: usize, r: Real, sampling: Sampling) -> PointCloud {
    let normals: Vec<Vec3> = match sampling {
        Sampling::QuasiUniform => (0..n)
            .map(|i| {
                // Fibonacci lattice: z evenly spaced, longitude by the golden angle.
                let z = 1.0 - (2.0 * i as Real + 1.0) / n as Real;
                let rho = (1.0 - z * z).max(0.0).sqrt();
                let phi = TAU * (i as Real / GOLDEN).fract();
                Vec3::new(rho * phi.cos(), rho * phi.sin(), z)
            })
            .collect(),
        Sampling::Random(seed) => {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..n)
                .map(|_| {
                    let z: Real = rng.random_range(-1.0..1.0);
                    let phi: Real = rng.random_range(0.0..TAU);
                    let rho = (1.0 - z * z).max(0.0).sqrt();
                    Vec3::new(rho * phi.cos(), rho * phi.sin(), z)
                })
                .collect()
        }
    };
    let positions = normals.iter().map(|n| *n * r).collect();
    PointCloud {
        positions,
        normals: Some(normals),
    }
}

/// A torus around the z axis: major radius `big_r`, tube radius `small_r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torus {
    /// Distance from the axis to the tube's centre line.
    pub big_r: Real,
    /// Radius of the tube.
    pub small_r: Real,
}

impl Torus {
    /// Point and outward normal at angles `u` (around the axis) and `v` (around the tube).
    #[must_use]
    pub fn point_normal(&self, u: Real, v: Real) -> (Vec3, Vec3) {
        let normal = Vec3::new(v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
        let centre = Vec3::new(self.big_r * u.cos(), self.big_r * u.sin(), 0.0);
        (centre + self.small_r * normal, normal)
    }

    /// About `n` points with exact outward normals (exactly `n` for random sampling; the
    /// quasi-uniform ring lattice rounds to whole rings).
    #[must_use]
    pub fn sample(&self, n: usize, sampling: Sampling) -> PointCloud {
        let (big_r, small_r) = (self.big_r, self.small_r);
        let (positions, normals) = match sampling {
            Sampling::QuasiUniform => {
                // Rings around the tube, evenly spaced in v; on each ring points evenly
                // spaced in u at the same arc length, each ring shifted by the golden
                // ratio. Nearly hexagonal, so nearly even spacing everywhere.
                let spacing = (self.area() / n.max(1) as Real).sqrt();
                let rings = ((TAU * small_r / spacing).round() as usize).max(3);
                let mut pts: Vec<(Vec3, Vec3)> = Vec::with_capacity(n + rings);
                for j in 0..rings {
                    let v = TAU * (j as Real + 0.5) / rings as Real;
                    let count =
                        ((TAU * (big_r + small_r * v.cos()) / spacing).round() as usize).max(3);
                    let shift = (j as Real / GOLDEN).fract();
                    for k in 0..count {
                        let u = TAU * (k as Real + shift) / count as Real;
                        pts.push(self.point_normal(u, v));
                    }
                }
                pts.into_iter().unzip()
            }
            Sampling::Random(seed) => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                (0..n)
                    .map(|_| {
                        let u = rng.random_range(0.0..TAU);
                        let v = loop {
                            let v: Real = rng.random_range(0.0..TAU);
                            let accept: Real = rng.random_range(0.0..1.0);
                            if accept * (big_r + small_r) <= big_r + small_r * v.cos() {
                                break v;
                            }
                        };
                        self.point_normal(u, v)
                    })
                    .unzip()
            }
        };
        PointCloud {
            positions,
            normals: Some(normals),
        }
    }

    /// Surface area, `4π² R r`.
    #[must_use]
    pub fn area(&self) -> Real {
        4.0 * PI * PI * self.big_r * self.small_r
    }
}

/// The cloud without the points where `cut` is true: a shape with holes at known places
/// (the exact edge is where `cut` changes).
#[must_use]
pub fn cut_out(cloud: &PointCloud, cut: impl Fn(Vec3) -> bool) -> PointCloud {
    let keep: Vec<usize> = (0..cloud.positions.len())
        .filter(|&i| !cut(cloud.positions[i]))
        .collect();
    PointCloud {
        positions: keep.iter().map(|&i| cloud.positions[i]).collect(),
        normals: cloud
            .normals
            .as_ref()
            .map(|n| keep.iter().map(|&i| n[i]).collect()),
    }
}

/// Moves each point along its normal by Gaussian noise of standard deviation `sigma`.
/// The normals are kept (they are the nominal surface's). No-op without normals.
pub fn add_normal_noise(cloud: &mut PointCloud, sigma: Real, seed: u64) {
    if sigma <= 0.0 {
        return;
    }
    let Some(normals) = &cloud.normals else {
        return;
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // sigma > 0 and finite was checked above, so Normal::new cannot fail; fall back to no
    // noise rather than panic if it ever did.
    let Ok(dist) = Normal::new(0.0, sigma) else {
        return;
    };
    for (p, n) in cloud.positions.iter_mut().zip(normals) {
        *p += *n * dist.sample(&mut rng);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_points_lie_on_it() {
        for sampling in [Sampling::QuasiUniform, Sampling::Random(7)] {
            let c = sphere(1000, 2.0, sampling);
            assert_eq!(c.len(), 1000);
            for (p, n) in c.positions.iter().zip(c.normals.as_ref().unwrap()) {
                assert!((p.length() - 2.0).abs() < 1e-12);
                assert!((*p / 2.0 - *n).length() < 1e-12);
            }
        }
    }

    #[test]
    fn torus_sampling_is_area_uniform() {
        let t = Torus {
            big_r: 1.0,
            small_r: 0.35,
        };
        for sampling in [Sampling::QuasiUniform, Sampling::Random(3)] {
            let c = t.sample(20_000, sampling);
            // Share of points on the outer half (cos v > 0) is (π R + 2 r)/(2π R) by area.
            let outer = c
                .normals
                .as_ref()
                .unwrap()
                .iter()
                .filter(|n| n.x * n.x + n.y * n.y > 0.0 && (n.x * n.x + n.y * n.y).sqrt() > 0.0)
                .zip(&c.positions)
                .filter(|(_, p)| (p.x * p.x + p.y * p.y).sqrt() > 1.0)
                .count() as Real
                / 20_000.0;
            let want = (PI + 2.0 * 0.35) / (2.0 * PI);
            assert!((outer - want).abs() < 0.01, "{outer} vs {want}");
        }
    }

    #[test]
    fn noise_moves_along_normals() {
        let mut c = sphere(5000, 1.0, Sampling::QuasiUniform);
        add_normal_noise(&mut c, 0.01, 1);
        let rms = (c
            .positions
            .iter()
            .map(|p| (p.length() - 1.0).powi(2))
            .sum::<Real>()
            / 5000.0)
            .sqrt();
        assert!((rms - 0.01).abs() < 0.001, "rms {rms}");
    }

    #[test]
    fn spec_counts_are_capped_before_allocating() {
        let m = |spec: &str| from_spec(spec).unwrap_err().to_string();
        // u64::MAX used to abort with "capacity overflow".
        let e = m("sphere:18446744073709551615");
        assert!(
            e.starts_with("synth:sphere:18446744073709551615: the spec asks for"),
            "{e}"
        );
        assert!(
            e.contains("limit of 100000000 points") && e.contains("--max-points"),
            "{e}"
        );
        let e = m("sphere:99999999999999999999999999");
        assert!(e.contains("limit of 100000000 points"), "{e}");
        let e = m("torus:100000001");
        assert!(e.contains("100000001 points"), "{e}");
        // The caller's limits: fewer points, or less memory.
        let limits = Limits::UNLIMITED.with_max_points(1000);
        let e = from_spec_with("sphere:1001", &limits)
            .unwrap_err()
            .to_string();
        assert!(e.contains("limit of 1000 points"), "{e}");
        assert_eq!(from_spec_with("sphere:1000", &limits).unwrap().len(), 1000);
        // The default count too.
        let e = from_spec_with("sphere", &limits).unwrap_err().to_string();
        assert!(
            e.contains("synth:sphere: the spec asks for 20000 points"),
            "{e}"
        );
        let limits = Limits::UNLIMITED.with_max_memory(1 << 20);
        let e = from_spec_with("sphere:20000", &limits)
            .unwrap_err()
            .to_string();
        assert!(e.contains("--max-memory"), "{e}");
        // Not counts.
        for bad in [
            "sphere:3",
            "sphere:-5",
            "sphere:1e6",
            "sphere:",
            "sphere: 12",
        ] {
            assert!(
                matches!(from_spec(bad), Err(MlsError::InvalidParameter { .. })),
                "{bad}"
            );
        }
        assert!(matches!(
            named("sphere", MAX_COUNT + 1, Sampling::QuasiUniform),
            Err(MlsError::OverLimit { .. })
        ));
    }
}

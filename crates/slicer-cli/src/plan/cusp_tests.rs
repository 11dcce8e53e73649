//! Brute-force checks of every cusp case: the circle is built explicitly (centre, radius,
//! point, normal), the wall is discretised, and the deviation is measured numerically.

use super::*;

type P2 = [f64; 2];

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn norm(a: P2) -> f64 {
    dot(a, a).sqrt()
}

/// The vertical section through a surface point at the origin: (r, z), r along the
/// horizontal part of the normal.
#[derive(Debug, Clone, Copy)]
struct Section {
    normal: P2,
    kappa: f64,
}

impl Section {
    fn new(normal_z: f64, kappa: f64) -> Self {
        let nz = normal_z.clamp(-1.0, 1.0);
        Self {
            normal: [(1.0 - nz * nz).max(0.0).sqrt(), nz],
            kappa,
        }
    }
    fn centre(&self) -> P2 {
        [self.normal[0] / self.kappa, self.normal[1] / self.kappa]
    }
    fn rho(&self) -> f64 {
        1.0 / self.kappa.abs()
    }

    /// Signed outward distance of `w` from the circle (or line), computed from the explicit
    /// centre: positive outside the part.
    fn offset(&self, w: P2) -> f64 {
        if self.kappa == 0.0 {
            return dot(w, self.normal);
        }
        let c = self.centre();
        let l = norm(sub(w, c));
        // |w − c| − ρ without cancellation: (|w − c|² − ρ²) / (|w − c| + ρ), where
        // ρ² = |c|² (the circle passes through the origin), so |w − c|² − ρ² = w·w − 2 w·c.
        let dist = (dot(w, w) - 2.0 * dot(w, c)) / (l + self.rho());
        if self.kappa < 0.0 { dist } else { -dist }
    }

    /// Brute-force deviation of the vertical wall `r = r0`, `z ∈ [z0, z1]`, sampled at
    /// `steps + 1` points.
    /// The best sample of each side is then refined by resampling its neighbourhood.
    fn wall(&self, r0: f64, z0: f64, z1: f64, steps: usize) -> WallDeviation {
        let mut dev = WallDeviation::default();
        let (mut arg_excess, mut arg_deficit) = (z0, z0);
        let scan =
            |za: f64, zb: f64, n: usize, dev: &mut WallDeviation, ae: &mut f64, ad: &mut f64| {
                for i in 0..=n {
                    let z = za + (zb - za) * i as f64 / n as f64;
                    let f = self.offset([r0, z]);
                    if f > dev.excess {
                        dev.excess = f;
                        *ae = z;
                    } else if -f > dev.deficit {
                        dev.deficit = -f;
                        *ad = z;
                    }
                }
            };
        scan(z0, z1, steps, &mut dev, &mut arg_excess, &mut arg_deficit);
        let h = 2.0 * (z1 - z0) / steps as f64;
        for _ in 0..3 {
            let (ae, ad) = (arg_excess, arg_deficit);
            for centre in [ae, ad] {
                let (za, zb) = ((centre - h).max(z0), (centre + h).min(z1));
                scan(za, zb, 2000, &mut dev, &mut arg_excess, &mut arg_deficit);
            }
        }
        dev
    }

    /// The same with the circle itself discretised into a polyline over the heights the
    /// wall can reach (its nearest point is within `|w − p|` of each wall point).
    fn wall_against_arc(
        &self,
        r0: f64,
        z0: f64,
        z1: f64,
        steps: usize,
        arc: usize,
    ) -> WallDeviation {
        let reach = (z1 - z0).abs() + r0.abs() + 1e-9;
        let (lo, hi) = (z0.min(z1) - reach, z0.max(z1) + reach);
        let pts: Vec<P2> = if self.kappa == 0.0 {
            let t = [-self.normal[1], self.normal[0]];
            let span = 4.0 * reach / self.normal[0].max(1e-3);
            (0..=arc)
                .map(|i| {
                    let u = -span + 2.0 * span * i as f64 / arc as f64;
                    [t[0] * u, t[1] * u]
                })
                .collect()
        } else {
            let c = self.centre();
            let rho = self.rho();
            let s_lo = ((lo - c[1]) / rho).clamp(-1.0, 1.0).asin();
            let s_hi = ((hi - c[1]) / rho).clamp(-1.0, 1.0).asin();
            (0..=arc)
                .map(|i| {
                    let phi = s_lo + (s_hi - s_lo) * i as f64 / arc as f64;
                    // Convex: the half with the outward normal's r > 0; concave: the other.
                    let r = if self.kappa < 0.0 {
                        phi.cos()
                    } else {
                        -phi.cos()
                    };
                    [c[0] + rho * r, c[1] + rho * phi.sin()]
                })
                .collect()
        };
        let mut dev = WallDeviation::default();
        for i in 0..=steps {
            let w = [r0, z0 + (z1 - z0) * i as f64 / steps as f64];
            let mut best = f64::INFINITY;
            let mut foot = w;
            for seg in pts.windows(2) {
                let (a, b) = (seg[0], seg[1]);
                let ab = sub(b, a);
                let t = (dot(sub(w, a), ab) / dot(ab, ab)).clamp(0.0, 1.0);
                let q = [a[0] + ab[0] * t, a[1] + ab[1] * t];
                let dq = norm(sub(w, q));
                if dq < best {
                    best = dq;
                    foot = q;
                }
            }
            let outward = if self.kappa == 0.0 {
                self.normal
            } else {
                let c = self.centre();
                let v = sub(foot, c);
                if self.kappa < 0.0 { v } else { [-v[0], -v[1]] }
            };
            if dot(sub(w, foot), outward) > 0.0 {
                dev.excess = dev.excess.max(best);
            } else {
                dev.deficit = dev.deficit.max(best);
            }
        }
        dev
    }

    /// Brute-force deviation of a layer of thickness `d` cut `cut` at the origin.
    fn at_cut(&self, d: f64, cut: CutAt, steps: usize) -> WallDeviation {
        let (z0, z1) = match cut {
            CutAt::Bottom => (0.0, d),
            CutAt::Top => (-d, 0.0),
            CutAt::Middle => (-0.5 * d, 0.5 * d),
        };
        self.wall(0.0, z0, z1, steps)
    }
}

const STEPS: usize = 20_000;

fn thetas() -> Vec<f64> {
    let degrees = [
        0.0, 0.5, 1.0, 10.0, 30.0, 45.0, 60.0, 80.0, 89.0, 89.9, 90.0,
    ];
    degrees
        .iter()
        .flat_map(|&d: &f64| [d, -d])
        .map(|d: f64| d.to_radians().sin())
        .collect()
}

fn kappas() -> Vec<f64> {
    let mut out = vec![0.0];
    for rho in [1e-3, 0.05, 1.0, 10.0, 1e4] {
        out.push(-1.0 / rho); // convex
        out.push(1.0 / rho); // concave
    }
    out
}

const CUTS: [CutAt; 3] = [CutAt::Bottom, CutAt::Top, CutAt::Middle];
const CONTAINMENTS: [Containment; 3] = [
    Containment::Excess,
    Containment::Deficient,
    Containment::Mid,
];

#[test]
fn analytic_deviation_matches_brute_force() {
    for nz in thetas() {
        for kappa in kappas() {
            let section = Section::new(nz, kappa);
            for cut in CUTS {
                for d in [1e-4, 0.01, 0.3, 3.0] {
                    let exact = wall_deviation(d, nz, kappa, cut);
                    let brute = section.at_cut(d, cut, STEPS);
                    let scale = d * 1e-6 + 1e-12;
                    for (e, b) in [(exact.excess, brute.excess), (exact.deficit, brute.deficit)] {
                        // The brute force samples the wall, so it may only miss a little at an
                        // interior maximum.
                        assert!(
                            b <= e + scale && e <= b + scale + 1e-7 * e,
                            "nz {nz} kappa {kappa} {cut:?} d {d}: exact {exact:?} brute {brute:?}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn circle_distance_matches_discretised_arc() {
    for nz in [0.0, 0.3, -0.7, 0.99, 1.0] {
        for kappa in [0.0, -1.0, 1.0, -20.0, 20.0, -0.01, 0.01] {
            let section = Section::new(nz, kappa);
            for cut in CUTS {
                let d = 0.05;
                let (z0, z1) = match cut {
                    CutAt::Bottom => (0.0, d),
                    CutAt::Top => (-d, 0.0),
                    CutAt::Middle => (-0.5 * d, 0.5 * d),
                };
                let arc = section.wall_against_arc(0.0, z0, z1, 200, 8000);
                let exact = wall_deviation(d, nz, kappa, cut);
                for (e, b) in [(exact.excess, arc.excess), (exact.deficit, arc.deficit)] {
                    assert!(
                        (e - b).abs() <= 2e-3 * d,
                        "nz {nz} kappa {kappa} {cut:?}: exact {exact:?} arc {arc:?}"
                    );
                }
            }
        }
    }
}

/// `max_thickness` is safe (brute cusp ≤ δ, containment kept), tight (1.001·d breaks the
/// cusp or the containment), and `cusp_height` inverts it.
#[test]
fn max_thickness_is_safe_tight_and_inverted_by_cusp_height() {
    let mut cases = 0;
    let mut crossings = 0;
    for nz in thetas() {
        for kappa in kappas() {
            let section = Section::new(nz, kappa);
            for cut in CUTS {
                for containment in CONTAINMENTS {
                    for delta in [0.01, 0.3] {
                        cases += 1;
                        let ctx =
                            format!("nz {nz} kappa {kappa} {cut:?} {containment:?} delta {delta}");
                        let d = max_thickness(nz, kappa, delta, containment, cut);
                        assert!(!d.is_nan() && d >= 0.0, "{ctx}: d {d}");
                        if d.is_infinite() {
                            // Only a vertical flat wall is unbounded.
                            assert!(kappa == 0.0 && nz == 0.0, "{ctx}");
                            assert!(section.at_cut(1e6, cut, 100).cusp() <= 1e-9, "{ctx}");
                            continue;
                        }
                        if d == 0.0 {
                            // The wall starts on the forbidden side.
                            let tiny = section.at_cut(1e-3 * delta, cut, 100);
                            assert!(tiny.wrong_side(containment) > 0.0, "{ctx}: {tiny:?}");
                            continue;
                        }
                        let brute = section.at_cut(d, cut, STEPS);
                        assert!(
                            brute.cusp() <= delta * (1.0 + 1e-6),
                            "{ctx}: d {d} brute {brute:?}"
                        );
                        assert!(
                            brute.wrong_side(containment) <= delta * 1e-8,
                            "{ctx}: d {d} brute {brute:?}"
                        );
                        let over = section.at_cut(d * (1.0 + 1e-3), cut, STEPS);
                        let cusp_tight = over.cusp() > delta;
                        let side_tight = over.wrong_side(containment) > 0.0;
                        assert!(cusp_tight || side_tight, "{ctx}: d {d} not tight: {over:?}");
                        let c = cusp_height(d, nz, kappa, cut);
                        if (c - delta).abs() > 1e-9 * delta {
                            // Bounded by the re-crossing of the circle, not by the cusp.
                            assert!(
                                c < delta && side_tight && containment != Containment::Mid,
                                "{ctx}: c {c}"
                            );
                            crossings += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(
        crossings > 0 && cases > 1000,
        "{crossings} crossings of {cases}"
    );
}

#[test]
fn flat_sloped_wall_cusp_is_thickness_times_normal_z() {
    for nz in [0.1, 0.5, -0.5, 0.9, 1.0] {
        let d = 0.2;
        assert!((cusp_height(d, nz, 0.0, CutAt::Bottom) - d * nz.abs()).abs() < 1e-15);
        assert!((cusp_height(d, nz, 0.0, CutAt::Middle) - 0.5 * d * nz.abs()).abs() < 1e-15);
        let bound = max_thickness(nz, 0.0, 0.01, Containment::Mid, CutAt::Bottom);
        assert!((bound - 0.01 / nz.abs()).abs() < 1e-12);
    }
    // Side: a bottom cut gives excess on up-facing, deficit on down-facing.
    assert!(wall_deviation(0.2, 0.5, 0.0, CutAt::Bottom).deficit == 0.0);
    assert!(wall_deviation(0.2, -0.5, 0.0, CutAt::Bottom).excess == 0.0);
}

#[test]
fn paper_formulas_a_and_d_agree_b_and_c_do_not() {
    let (rho, delta) = (2.0, 0.01);
    for theta_deg in [10.0_f64, 30.0, 60.0] {
        let s = theta_deg.to_radians().sin();
        let a = -rho * s + (rho * rho * s * s + 2.0 * rho * delta + delta * delta).sqrt();
        let b = -rho * s + (rho * rho * s * s + 2.0 * rho * delta - delta * delta).sqrt();
        let c = rho * s - (rho * rho * s * s - 2.0 * rho * delta - delta * delta).sqrt();
        let d = rho * s - (rho * rho * s * s - 2.0 * rho * delta + delta * delta).sqrt();
        // (a) convex up-facing, cut at the bottom; (c) convex down-facing, cut at the top.
        let convex_up = max_thickness(s, -1.0 / rho, delta, Containment::Excess, CutAt::Bottom);
        let convex_down = max_thickness(-s, -1.0 / rho, delta, Containment::Excess, CutAt::Top);
        // (d) concave up-facing, cut at the bottom; (b) concave down-facing, cut at the top.
        let concave_up = max_thickness(s, 1.0 / rho, delta, Containment::Excess, CutAt::Bottom);
        let concave_down = max_thickness(-s, 1.0 / rho, delta, Containment::Excess, CutAt::Top);
        assert!((a - convex_up).abs() < 1e-12 && (a - convex_down).abs() < 1e-12);
        assert!((d - concave_up).abs() < 1e-12 && (d - concave_down).abs() < 1e-12);
        assert!((b - concave_down).abs() > 1e-6 && (c - convex_down).abs() > 1e-6);
        // (b) and (c) give a cusp that is not δ.
        let cusp_b = cusp_height(b, -s, 1.0 / rho, CutAt::Top);
        assert!((cusp_b - delta).abs() > 1e-6, "{cusp_b}");
    }
}

#[test]
fn special_surfaces() {
    let delta = 0.01;
    // Vertical convex wall: sqrt(2ρδ + δ²); vertical flat: unbounded.
    let v = max_thickness(0.0, -1.0, delta, Containment::Excess, CutAt::Bottom);
    assert!((v - (2.0 * delta + delta * delta).sqrt()).abs() < 1e-12);
    assert_eq!(
        max_thickness(0.0, 0.0, delta, Containment::Mid, CutAt::Middle),
        f64::INFINITY
    );
    // Dome top and flat top: the layer rises straight above, so d = δ.
    for kappa in [0.0, -1.0, -1e-6] {
        let d = max_thickness(1.0, kappa, delta, Containment::Excess, CutAt::Bottom);
        assert!((d - delta).abs() < 1e-12, "{kappa}: {d}");
    }
    // A sphere's equator cannot be deficient: the wall leaves the part at once.
    assert_eq!(
        max_thickness(0.0, -1.0, delta, Containment::Deficient, CutAt::Top),
        0.0
    );
    // Negative discriminant: concave, δ above ρ(1 − cos θ): bounded by the re-crossing 2ρ sin θ.
    let s = 0.05_f64;
    let d = max_thickness(s, 1.0, delta, Containment::Excess, CutAt::Bottom);
    assert!((d - 2.0 * s).abs() < 1e-12, "{d}");
    // Non-finite input never gives NaN.
    assert_eq!(
        max_thickness(f64::NAN, 1.0, delta, Containment::Mid, CutAt::Middle),
        0.0
    );
    assert!(cusp_height(0.1, f64::NAN, 1.0, CutAt::Bottom).is_infinite());
}

/// The position-aware deviation: the sample's circle, cut at another height.
#[test]
fn layer_deviation_matches_brute_force() {
    let mut crossing = 0;
    let mut missing = 0;
    for nz in [0.0, 0.2, -0.4, 0.8, -0.95, 1.0, -1.0] {
        for kappa in [0.0, -2.0, 2.0, -0.3, 0.3, -20.0, 20.0] {
            let section = Section::new(nz, kappa);
            for (b, t) in [(-0.1, 0.05), (0.0, 0.2), (-0.2, 0.0), (-0.03, 0.02)] {
                for cut in CUTS {
                    let h = cut.height(b, t);
                    let got = layer_deviation(nz, kappa, b, t, h);
                    // At the sample's own height it is the at-cut formula.
                    if h == 0.0 {
                        let d = t - b;
                        let at = wall_deviation(d, nz, kappa, cut);
                        assert!(
                            (at.excess - got.excess).abs() < 1e-12
                                && (at.deficit - got.deficit).abs() < 1e-12
                        );
                    }
                    // Where does the section reach height h on the sample's side?
                    let r0 = if kappa == 0.0 {
                        if section.normal[0] == 0.0 {
                            if h == 0.0 { Some(0.0) } else { None }
                        } else {
                            Some(-h * section.normal[1] / section.normal[0])
                        }
                    } else {
                        let c = section.centre();
                        let q = section.rho().powi(2) - (h - c[1]).powi(2);
                        (q >= 0.0).then(|| {
                            if kappa < 0.0 {
                                c[0] + q.sqrt()
                            } else {
                                c[0] - q.sqrt()
                            }
                        })
                    };
                    let ctx = format!("nz {nz} kappa {kappa} [{b}, {t}] {cut:?}: {got:?}");
                    match r0 {
                        Some(r0) => {
                            crossing += 1;
                            let brute = section.wall(r0, b, t, STEPS);
                            assert!(
                                (brute.excess - got.excess).abs() < 1e-7,
                                "{ctx} brute {brute:?}"
                            );
                            assert!(
                                (brute.deficit - got.deficit).abs() < 1e-7,
                                "{ctx} brute {brute:?}"
                            );
                        }
                        None => {
                            missing += 1;
                            // Convex (or a face seen from its open side) is empty: deficit.
                            assert!(got.cusp() <= t - b + 1e-15, "{ctx}");
                            assert!(got.excess == 0.0 || got.deficit == 0.0, "{ctx}");
                            if kappa < 0.0 {
                                assert!(got.excess == 0.0, "{ctx}");
                            } else if kappa > 0.0 {
                                assert!(got.deficit == 0.0, "{ctx}");
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(
        crossing > 100 && missing > 5,
        "{crossing} crossing, {missing} missing"
    );
}

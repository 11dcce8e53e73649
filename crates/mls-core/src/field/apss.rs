//! Algebraic point set surfaces (APSS; Guennebaud & Gross, *Algebraic point set surfaces*,
//! SIGGRAPH 2007): the MLS surface of fitted spheres, with exact derivatives.
//!
//! At a query x, an algebraic sphere s(y) = u_c + u_l·(y − o) + u_q |y − o|² is fitted
//! to the neighbours' positions qᵢ and normals vᵢ with the Gaussian weights θᵢ(x) of the
//! Amenta–Kil field, in the closed form of the paper (eq. 7–9, the limit that fits ∇s to the
//! normals and s to the positions), with pᵢ = qᵢ − o and the weighted sums
//! W = Σθ, P = Σθ p, N = Σθ v, A = Σθ p·v, B = Σθ |p|²:
//!
//! - u_q = ½ (A − P·N/W) / (B − P·P/W)
//! - u_l = (N − 2 u_q P) / W
//! - u_c = −(u_l·P + u_q B) / W
//!
//! The implicit function is the fitted sphere at x evaluated at x: g(x) = s_{u(x)}(x).
//! With the origin o held fixed at the evaluation point, g(x) = u_c(x) + u_l(x)·(x − o) +
//! u_q(x)|x − o|², so at x = o
//!
//! - g = u_c, ∇g = ∇u_c + u_l, H g = H u_c + J + Jᵀ + 2 u_q I (J the Jacobian of u_l),
//!
//! and the derivatives of u come exactly from those of the sums: each is Σ θᵢ aᵢ with a
//! constant aᵢ (o is fixed), ∇θ = 2αθ p and Hθ = θ(4α² p pᵀ − 2α I) at x = o. The algebra
//! from the sums to g runs on second-order forward-mode jets ([`Jet`]), so every derivative
//! is exact to rounding, for a per-point scale αᵢ too.
//!
//! The fit is exact on spheres and planes: points and normals of a sphere of radius R give
//! that sphere for any weights (u_q = 1/2R with outward normals), so g(x) = (|x − c|² − R²)/2R
//! everywhere and the zero set is the sphere itself, at any h and any sampling. Where the
//! neighbourhood is flat, u_q → 0 and g is the signed distance to the weighted mean plane.
//! g grows outward (with outward normals) and |∇g| ≈ 1 near the surface, as for the
//! Amenta–Kil field; the normal field n(x) (the normalised Σθ v) is shared, so the
//! validity test of a root ([`super::MlsSurface::is_valid_root`]) is the same.

use super::kernel::Near;
use super::{FieldGradient, FieldValue, MlsSurface, Projection};
use crate::error::{MlsError, Result};
use crate::math::{Mat3, Real, Vec3, outer};

/// The sums are of these nine quantities: 1, p (3), v (3), p·v, |p|².
const QUANTITIES: usize = 9;

/// A scalar with its gradient and Hessian (second-order forward mode).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Jet {
    v: Real,
    g: Vec3,
    h: Mat3,
}

impl Jet {
    const fn constant(v: Real) -> Self {
        Self {
            v,
            g: Vec3::ZERO,
            h: Mat3::ZERO,
        }
    }

    fn add(self, o: Self) -> Self {
        Self {
            v: self.v + o.v,
            g: self.g + o.g,
            h: self.h + o.h,
        }
    }

    fn sub(self, o: Self) -> Self {
        Self {
            v: self.v - o.v,
            g: self.g - o.g,
            h: self.h - o.h,
        }
    }

    fn scale(self, s: Real) -> Self {
        Self {
            v: self.v * s,
            g: self.g * s,
            h: self.h * s,
        }
    }

    /// Product rule: (ab)'' = a b'' + b a'' + a' b'ᵀ + b' a'ᵀ.
    fn mul(self, o: Self) -> Self {
        Self {
            v: self.v * o.v,
            g: o.g * self.v + self.g * o.v,
            h: o.h * self.v + self.h * o.v + outer(self.g, o.g) + outer(o.g, self.g),
        }
    }

    /// 1/a: (1/a)' = −a'/a², (1/a)'' = 2a'a'ᵀ/a³ − a''/a².
    fn recip(self) -> Self {
        let inv = 1.0 / self.v;
        let inv2 = inv * inv;
        Self {
            v: inv,
            g: self.g * -inv2,
            h: outer(self.g, self.g) * (2.0 * inv2 * inv) - self.h * inv2,
        }
    }
}

/// Jets of three components.
fn dot(a: &[Jet; 3], b: &[Jet; 3]) -> Jet {
    a[0].mul(b[0]).add(a[1].mul(b[1])).add(a[2].mul(b[2]))
}

/// The nine quantities of one neighbour, relative to the origin o = x (p = −r).
#[inline]
fn quantities(n: &Near) -> (Vec3, [Real; QUANTITIES]) {
    let p = -n.r;
    let v = n.v;
    (
        p,
        [
            1.0,
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            p.dot(v),
            p.length_squared(),
        ],
    )
}

/// The weighted sums as plain values: W, P, N, A, B.
struct Sums {
    w: Real,
    p: Vec3,
    n: Vec3,
    a: Real,
    b: Real,
}

fn sums(near: &[Near]) -> Sums {
    let mut s = Sums {
        w: 0.0,
        p: Vec3::ZERO,
        n: Vec3::ZERO,
        a: 0.0,
        b: 0.0,
    };
    for n in near {
        let p = -n.r;
        let t = n.theta;
        s.w += t;
        s.p += p * t;
        s.n += n.v * t;
        s.a += t * p.dot(n.v);
        s.b += t * p.length_squared();
    }
    s
}

/// The fitted sphere (origin at the query) from plain sums, and whether it is defined.
/// Returns (u_c, u_l, u_q).
fn fit(s: &Sums) -> Option<(Real, Vec3, Real)> {
    if !(s.w > 0.0 && s.w.is_finite()) {
        return None;
    }
    let inv_w = 1.0 / s.w;
    let den = s.b - s.p.dot(s.p) * inv_w;
    // den = W × the weighted variance of the positions: zero only when every neighbour sits
    // at one place (or there is one neighbour).
    if !(den > 1e-12 * s.b.max(Real::MIN_POSITIVE)) {
        return None;
    }
    let uq = 0.5 * (s.a - s.p.dot(s.n) * inv_w) / den;
    let ul = (s.n - s.p * (2.0 * uq)) * inv_w;
    let uc = -(ul.dot(s.p) + uq * s.b) * inv_w;
    (uc.is_finite() && ul.is_finite() && uq.is_finite()).then_some((uc, ul, uq))
}

/// g(x) and the weight sum.
pub(crate) fn value(near: &[Near]) -> Option<FieldValue> {
    let s = sums(near);
    if !(s.n.length() > 0.0) {
        return None;
    }
    let (uc, _, _) = fit(&s)?;
    Some(FieldValue {
        g: uc,
        weight_sum: s.w,
    })
}

/// The fitted sphere at the query: the algebraic sphere's coefficients (origin at the
/// query), the normal field n(x) and the weight sum. For the projection.
pub(crate) struct Sphere {
    /// u_c: g at the query.
    pub uc: Real,
    /// u_l: the sphere's gradient at the query.
    pub ul: Vec3,
    /// u_q.
    pub uq: Real,
    /// n(x), unit.
    pub normal: Vec3,
    /// Σθ.
    pub weight_sum: Real,
}

/// The sphere fitted at the query point of `near`; `None` where undefined.
pub(crate) fn sphere(near: &[Near]) -> Option<Sphere> {
    let s = sums(near);
    let len = s.n.length();
    if !(len > 0.0) {
        return None;
    }
    let (uc, ul, uq) = fit(&s)?;
    Some(Sphere {
        uc,
        ul,
        uq,
        normal: s.n / len,
        weight_sum: s.w,
    })
}

impl Sphere {
    /// The signed step along u_l/|u_l| from the query onto the fitted sphere (the root of
    /// u_c + t|u_l| + u_q t² nearest 0, in its cancellation-free form; the tangent plane's
    /// step where the sphere has no real point on that line). For a sphere, the direction of
    /// its gradient at a point is the direction to its centre, so this is the orthogonal
    /// projection onto the fitted sphere.
    pub fn step(&self) -> Option<(Vec3, Real)> {
        let len = self.ul.length();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        let disc = len * len - 4.0 * self.uc * self.uq;
        let t = if disc >= 0.0 {
            -2.0 * self.uc / (len + disc.sqrt())
        } else {
            -self.uc / len
        };
        Some((self.ul / len, t))
    }
}

/// The exact jets of g (value, gradient and Hessian), the normal field and the weight sum.
pub(crate) struct ApssJet {
    pub g: Real,
    pub gradient: Vec3,
    pub hessian: Mat3,
    pub normal: Vec3,
    pub weight_sum: Real,
}

/// The jets of the nine weighted sums Σ θ aₖ (aₖ the [`quantities`] of each neighbour):
/// value and gradient, and with `HESSIAN` the Hessian too (zero otherwise).
fn sum_jets<const HESSIAN: bool>(near: &[Near]) -> [Jet; QUANTITIES] {
    let mut val = [0.0; QUANTITIES];
    let mut grad = [Vec3::ZERO; QUANTITIES];
    let mut iso = [0.0; QUANTITIES];
    // Σ 4α²θ aₖ p pᵀ, stored as the six entries xx, xy, xz, yy, yz, zz.
    let mut quad = [[0.0; 6]; QUANTITIES];
    for n in near {
        let (p, a) = quantities(n);
        let c1 = 2.0 * n.alpha * n.theta;
        let c2 = 2.0 * n.alpha * c1;
        let pp = [
            p.x * p.x,
            p.x * p.y,
            p.x * p.z,
            p.y * p.y,
            p.y * p.z,
            p.z * p.z,
        ];
        for k in 0..QUANTITIES {
            val[k] += n.theta * a[k];
            let ck = c1 * a[k];
            grad[k] += p * ck;
            if HESSIAN {
                iso[k] += ck;
                let qk = c2 * a[k];
                for (q, e) in quad[k].iter_mut().zip(pp) {
                    *q += qk * e;
                }
            }
        }
    }
    std::array::from_fn(|k| {
        let [xx, xy, xz, yy, yz, zz] = quad[k];
        let h = Mat3::from_cols(
            Vec3::new(xx, xy, xz),
            Vec3::new(xy, yy, yz),
            Vec3::new(xz, yz, zz),
        ) - Mat3::from_diagonal(Vec3::splat(iso[k]));
        Jet {
            v: val[k],
            g: grad[k],
            h,
        }
    })
}

/// The fitted sphere's coefficients as jets of the query point (origin held at it).
struct SphereJets {
    uc: Jet,
    ul: [Jet; 3],
    uq: Jet,
    /// n(x), unit.
    normal: Vec3,
    /// Σθ.
    weight_sum: Real,
}

/// The fit's closed form (module docs) on the jets of the sums. `None` where the fit is
/// undefined (the same checks as the value-only [`fit`], so that every evaluation agrees
/// on where the field is defined).
fn sphere_jets(jets: [Jet; QUANTITIES]) -> Option<SphereJets> {
    let [w, px, py, pz, nx, ny, nz, a, b] = jets;
    let n_value = Vec3::new(nx.v, ny.v, nz.v);
    let n_len = n_value.length();
    if !(n_len > 0.0) {
        return None;
    }
    fit(&Sums {
        w: w.v,
        p: Vec3::new(px.v, py.v, pz.v),
        n: n_value,
        a: a.v,
        b: b.v,
    })?;
    let p = [px, py, pz];
    let nn = [nx, ny, nz];
    let inv_w = w.recip();
    let num = a.sub(dot(&p, &nn).mul(inv_w));
    let den = b.sub(dot(&p, &p).mul(inv_w));
    let uq = num.mul(den.recip()).scale(0.5);
    let ul: [Jet; 3] = std::array::from_fn(|k| nn[k].sub(p[k].mul(uq).scale(2.0)).mul(inv_w));
    let uc = dot(&ul, &p)
        .add(uq.mul(b))
        .mul(inv_w)
        .mul(Jet::constant(-1.0));
    Some(SphereJets {
        uc,
        ul,
        uq,
        normal: n_value / n_len,
        weight_sum: w.v,
    })
}

impl SphereJets {
    /// ∇g = ∇u_c + u_l at the query.
    fn gradient(&self) -> Vec3 {
        self.uc.g + Vec3::new(self.ul[0].v, self.ul[1].v, self.ul[2].v)
    }
}

/// g, ∇g and H g, exactly (see the module docs). `None` where the fit is undefined.
pub(crate) fn jet(near: &[Near]) -> Option<ApssJet> {
    let s = sphere_jets(sum_jets::<true>(near))?;
    // J: row a is ∇u_l,a; Mat3 is column major, so build Jᵀ from columns and transpose.
    let jt = Mat3::from_cols(s.ul[0].g, s.ul[1].g, s.ul[2].g);
    let hessian = s.uc.h + jt + jt.transpose() + Mat3::from_diagonal(Vec3::splat(2.0 * s.uq.v));
    let gradient = s.gradient();
    (s.uc.v.is_finite() && gradient.is_finite() && hessian.is_finite()).then_some(ApssJet {
        g: s.uc.v,
        gradient,
        hessian,
        normal: s.normal,
        weight_sum: s.weight_sum,
    })
}

/// g and ∇g only (first derivatives of the sums; the Hessians stay zero, unread).
pub(crate) fn value_gradient(near: &[Near]) -> Option<FieldGradient> {
    let s = sphere_jets(sum_jets::<false>(near))?;
    let gradient = s.gradient();
    (s.uc.v.is_finite() && gradient.is_finite()).then_some(FieldGradient {
        g: s.uc.v,
        gradient,
        normal: s.normal,
        weight_sum: s.weight_sum,
    })
}

impl MlsSurface {
    /// [`MlsSurface::project`] for APSS: from x, move onto the sphere fitted at x along its
    /// gradient (at most h per step, a trust region against a sphere fitted to a few
    /// points); repeat until the move is below the tolerance. A fixed point lies on its own
    /// sphere: a root of g.
    pub(super) fn project_apss(&self, x: Vec3) -> Result<Projection> {
        let h = self.h;
        let tol = self.options.projection_tolerance * h;
        let mut current = x;
        let mut last_step = Real::INFINITY;
        for iteration in 1..=self.options.max_projection_iters {
            let fitted =
                self.with_neighbors(current, sphere)
                    .ok_or_else(|| MlsError::NoSurfaceNearby {
                        point: current,
                        weight_sum: self
                            .with_neighbors(current, |near| near.iter().map(|n| n.theta).sum()),
                    })?;
            let (direction, t) = fitted.step().ok_or(MlsError::NoSurfaceNearby {
                point: current,
                weight_sum: fitted.weight_sum,
            })?;
            let t = t.clamp(-h, h);
            current += direction * t;
            last_step = t.abs();
            // The sphere step converges fast; a step a hundred times the tolerance after
            // 50 iterations is settled too (as for Amenta–Kil).
            if last_step <= tol || (iteration >= 50 && last_step <= 100.0 * tol) {
                if fitted.weight_sum < self.min_weight {
                    return Err(MlsError::NoSurfaceNearby {
                        point: x,
                        weight_sum: fitted.weight_sum,
                    });
                }
                return Ok(Projection {
                    point: current,
                    normal: fitted.normal,
                    iterations: iteration,
                    weight_sum: fitted.weight_sum,
                });
            }
        }
        Err(MlsError::ProjectionDidNotConverge {
            point: x,
            iterations: self.options.max_projection_iters,
            residual: last_step,
        })
    }
}

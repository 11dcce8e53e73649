//! The MLS sums over one neighbourhood: n(x) (eq. 2), g(x) (eq. 9) and their exact
//! first and second derivatives, in closed form.
//!
//! Notation (x the query, qᵢ, vᵢ a point and its normal, αᵢ = 1/hᵢ² its scale):
//! rᵢ = x − qᵢ, θᵢ = exp(−αᵢ|rᵢ|²), m = Σ θᵢ vᵢ, n = m/|m|, dᵢ = rᵢ·n,
//! φᵢ(d) = 2d(1 − αᵢd²), g = Σ θᵢ φᵢ(dᵢ).
//!
//! αᵢ belongs to the point, not to x (a constant h is the case αᵢ = α for all i), so it is
//! a constant of each term and the derivatives below are exact for a per-point scale too
//! ([`crate::Scale::Adaptive`]); the index i is dropped from α in the formulas.
//!
//! Derivatives (indices: a the component, b, c the derivative directions):
//! - ∇θ = −2αθ r, Hθ = θ(4α² r rᵀ − 2α I)
//! - ∂m_a/∂x_b = −2 Σαθ v_a r_b,  ∂²m_a/∂x_b∂x_c = 4 Σα²θ v_a r_b r_c − 2 δ_bc Σαθ v_a
//! - with s = |m|, s_b = n·∂_b m: G_ab = ∂_b n_a = (∂_b m_a − n_a s_b)/s, and
//!   ∂_c G_ab = (∂_bc m_a − G_ac s_b − G_ab s_c − n_a s_bc)/s, s_bc = G_kc ∂_b m_k + n·∂_bc m
//! - ∇d = n + Gᵀr, H d = G + Gᵀ + Σ_k r_k ∂∂n_k
//! - ∇g = Σ θ(−2αφ r + φ' ∇d),
//!   H g = Σ θ[φ(4α² r rᵀ − 2αI) − 2αφ'(r∇dᵀ + ∇d rᵀ) + φ'' ∇d∇dᵀ + φ' H d]
//!
//! Each neighbourhood is walked twice: once for m and its derivatives, once for g.

use crate::math::{Mat3, Real, Vec3, outer};

/// One neighbour, as the kernel needs it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Near {
    /// x − qᵢ.
    pub r: Vec3,
    /// θᵢ.
    pub theta: Real,
    /// The point's unit normal vᵢ.
    pub v: Vec3,
    /// αᵢ = 1/hᵢ², the point's Gaussian scale.
    pub alpha: Real,
}

/// A symmetric 3×3 matrix stored as its six distinct entries.
#[derive(Debug, Clone, Copy, Default)]
struct Sym {
    xx: Real,
    xy: Real,
    xz: Real,
    yy: Real,
    yz: Real,
    zz: Real,
}

impl Sym {
    #[inline]
    fn add_outer_scaled(&mut self, a: Vec3, b: Vec3, s: Real) {
        // Adds s a bᵀ, symmetric only when a == b: callers pass a == b.
        self.xx += s * a.x * b.x;
        self.xy += s * a.x * b.y;
        self.xz += s * a.x * b.z;
        self.yy += s * a.y * b.y;
        self.yz += s * a.y * b.z;
        self.zz += s * a.z * b.z;
    }

    #[inline]
    fn scale(self, s: Real) -> Sym {
        Sym {
            xx: self.xx * s,
            xy: self.xy * s,
            xz: self.xz * s,
            yy: self.yy * s,
            yz: self.yz * s,
            zz: self.zz * s,
        }
    }

    #[inline]
    fn to_mat(self) -> Mat3 {
        Mat3::from_cols(
            Vec3::new(self.xx, self.xy, self.xz),
            Vec3::new(self.xy, self.yy, self.yz),
            Vec3::new(self.xz, self.yz, self.zz),
        )
    }
}

/// n(x) and what the neighbourhood sums to, without derivatives.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NormalSum {
    /// m = Σ θ v (not normalised).
    pub m: Vec3,
    /// Σ θ.
    pub weight_sum: Real,
}

/// m = Σ θ v and Σ θ.
#[inline]
pub(crate) fn normal_sum(near: &[Near]) -> NormalSum {
    let mut m = Vec3::ZERO;
    let mut weight_sum = 0.0;
    for p in near {
        m += p.v * p.theta;
        weight_sum += p.theta;
    }
    NormalSum { m, weight_sum }
}

/// g = Σ θ φ(r·n) for a given unit n.
#[inline]
pub(crate) fn implicit_value(near: &[Near], n: Vec3) -> Real {
    near.iter()
        .map(|p| {
            let d = p.r.dot(n);
            p.theta * 2.0 * d * (1.0 - p.alpha * d * d)
        })
        .sum()
}

/// The normal field with its first and second derivatives.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NormalJet {
    /// n(x), unit.
    pub n: Vec3,
    /// G: column b is ∂n/∂x_b.
    pub jacobian: Mat3,
    /// ∂²n_k/∂x∂x for k = x, y, z.
    pub hessians: [Mat3; 3],
}

/// The full result of one evaluation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Jet {
    pub g: Real,
    pub gradient: Vec3,
    pub hessian: Mat3,
    pub normal: NormalJet,
    pub weight_sum: Real,
}

/// n(x) with exact derivatives. `None` where m vanishes (no defined normal).
pub(crate) fn normal_jet(near: &[Near]) -> Option<(NormalJet, Real)> {
    let mut m = Vec3::ZERO;
    let mut m_alpha = Vec3::ZERO;
    let mut weight_sum = 0.0;
    // S_ab = Σ αθ v_a r_b (stored as columns b), T_a = Σ α²θ v_a r rᵀ.
    let mut s_cols = [Vec3::ZERO; 3];
    let mut t = [Sym::default(); 3];
    for p in near {
        let tv = p.v * p.theta;
        m += tv;
        weight_sum += p.theta;
        let atv = tv * p.alpha;
        m_alpha += atv;
        s_cols[0] += atv * p.r.x;
        s_cols[1] += atv * p.r.y;
        s_cols[2] += atv * p.r.z;
        let aatv = atv * p.alpha;
        t[0].add_outer_scaled(p.r, p.r, aatv.x);
        t[1].add_outer_scaled(p.r, p.r, aatv.y);
        t[2].add_outer_scaled(p.r, p.r, aatv.z);
    }
    let s = m.length();
    if !(s > 0.0) || !s.is_finite() {
        return None;
    }
    let n = m / s;
    // Jm: column b = ∂m/∂x_b.
    let jm = Mat3::from_cols(s_cols[0], s_cols[1], s_cols[2]) * -2.0;
    // Second derivatives of m_a: 4 T_a − 2 (Σαθ v_a) I.
    let m_arr = m_alpha.to_array();
    let hm: [Mat3; 3] = std::array::from_fn(|a| {
        t[a].scale(4.0).to_mat() - Mat3::from_diagonal(Vec3::splat(2.0 * m_arr[a]))
    });
    // s_b = n·∂_b m.
    let s_grad = jm.transpose() * n;
    // G = (Jm − n s_gradᵀ)/s.
    let g_mat = (jm - outer(n, s_grad)) * (1.0 / s);
    // s_bc = Σ_k G_kc ∂_b m_k + n·∂_bc m = (Jmᵀ G)_bc + Σ_k n_k Hm_k.
    let s_hess = jm.transpose() * g_mat + hm[0] * n.x + hm[1] * n.y + hm[2] * n.z;
    // Rows of G: row a is ∇n_a.
    let g_rows = [g_mat.row(0), g_mat.row(1), g_mat.row(2)];
    let n_arr = n.to_array();
    let hessians: [Mat3; 3] = std::array::from_fn(|a| {
        // ∂_c G_ab = (Hm_a − G_a ⊗ s_grad − s_grad ⊗ G_a ... ) / s, written as matrices in b, c:
        // (∂_bc m_a − G_ac s_b − G_ab s_c − n_a s_bc)/s
        let ga = g_rows[a];
        (hm[a] - outer(s_grad, ga) - outer(ga, s_grad) - s_hess * n_arr[a]) * (1.0 / s)
    });
    Some((
        NormalJet {
            n,
            jacobian: g_mat,
            hessians,
        },
        weight_sum,
    ))
}

/// g, ∇g and H g, exactly.
///
/// The per-neighbour work is kept to sums that do not involve G (∇d = n + Gᵀr is linear
/// in r): with sᵢ the scalar weights below,
/// - Σ s r ∇dᵀ = (Σ s r) nᵀ + (Σ s r rᵀ) G,
/// - Σ s ∇d ∇dᵀ = (Σ s) n nᵀ + n (Gᵀ Σ s r)ᵀ + (Gᵀ Σ s r) nᵀ + Gᵀ (Σ s r rᵀ) G,
///
/// so each neighbour adds to three symmetric matrices and a few vectors, and G is applied
/// once per evaluation.
pub(crate) fn jet(near: &[Near]) -> Option<Jet> {
    let (nj, weight_sum) = normal_jet(near)?;
    let n = nj.n;
    let gm = nj.jacobian;
    let gt = gm.transpose();
    let mut g = 0.0;
    let mut grad_r = Vec3::ZERO; // Σ θ(−2αφ) r
    let mut quad = Sym::default(); // Σ 4α²θφ r rᵀ
    let mut cross_rr = Sym::default(); // Σ −2αφ'θ r rᵀ
    let mut cross_r = Vec3::ZERO; // Σ −2αφ'θ r
    let mut dd_rr = Sym::default(); // Σ θφ'' r rᵀ
    let mut dd_r = Vec3::ZERO; // Σ θφ'' r
    let mut dd_c = 0.0; // Σ θφ''
    let mut c_iso = 0.0; // Σ αθ φ  (for the −2α I term)
    let mut c_phi1 = 0.0; // Σ θ φ'
    let mut w_phi1 = Vec3::ZERO; // Σ θ φ' r
    for p in near {
        let alpha = p.alpha;
        let d = p.r.dot(n);
        let ad2 = alpha * d * d;
        let phi = 2.0 * d * (1.0 - ad2);
        let phi1 = 2.0 - 6.0 * ad2;
        let phi2 = -12.0 * alpha * d;
        let th = p.theta;
        let th_phi = th * phi;
        let th_phi1 = th * phi1;
        let th_phi2 = th * phi2;
        g += th_phi;
        grad_r += p.r * (-2.0 * alpha * th_phi);
        quad.add_outer_scaled(p.r, p.r, 4.0 * alpha * alpha * th_phi);
        let s_cross = -2.0 * alpha * th_phi1;
        cross_rr.add_outer_scaled(p.r, p.r, s_cross);
        cross_r += p.r * s_cross;
        dd_rr.add_outer_scaled(p.r, p.r, th_phi2);
        dd_r += p.r * th_phi2;
        dd_c += th_phi2;
        c_iso += alpha * th_phi;
        c_phi1 += th_phi1;
        w_phi1 += p.r * th_phi1;
    }
    // ∇g = Σ θ(−2αφ r + φ' ∇d) = Σθ(−2αφ) r + (Σθφ') n + Gᵀ Σθφ' r.
    let grad = grad_r + n * c_phi1 + gt * w_phi1;
    // Σ s (r∇dᵀ + ∇d rᵀ) with s = −2αφ'θ.
    let cross_m = outer(cross_r, n) + cross_rr.to_mat() * gm;
    let cross = cross_m + cross_m.transpose();
    // Σ θφ'' ∇d∇dᵀ.
    let gt_dd_r = gt * dd_r;
    let dd = outer(n, n) * dd_c + outer(n, gt_dd_r) + outer(gt_dd_r, n) + gt * dd_rr.to_mat() * gm;
    let gg = gm + gt;
    let hessian = quad.to_mat() + cross + dd - Mat3::from_diagonal(Vec3::splat(2.0 * c_iso))
        + gg * c_phi1
        + nj.hessians[0] * w_phi1.x
        + nj.hessians[1] * w_phi1.y
        + nj.hessians[2] * w_phi1.z;
    Some(Jet {
        g,
        gradient: grad,
        hessian,
        normal: nj,
        weight_sum,
    })
}

/// g and ∇g only (first derivatives of n), for distance estimates.
pub(crate) fn value_gradient(near: &[Near]) -> Option<super::FieldGradient> {
    let mut m = Vec3::ZERO;
    let mut weight_sum = 0.0;
    let mut s_cols = [Vec3::ZERO; 3];
    for p in near {
        let tv = p.v * p.theta;
        m += tv;
        weight_sum += p.theta;
        let atv = tv * p.alpha;
        s_cols[0] += atv * p.r.x;
        s_cols[1] += atv * p.r.y;
        s_cols[2] += atv * p.r.z;
    }
    let s = m.length();
    if !(s > 0.0) || !s.is_finite() {
        return None;
    }
    let n = m / s;
    let jm = Mat3::from_cols(s_cols[0], s_cols[1], s_cols[2]) * -2.0;
    let s_grad = jm.transpose() * n;
    let gt = ((jm - outer(n, s_grad)) * (1.0 / s)).transpose();
    // ∇g = Σθ(−2αφ) r + (Σθφ') n + Gᵀ Σθφ' r: G applied once, not per neighbour.
    let mut g = 0.0;
    let mut grad_r = Vec3::ZERO;
    let mut c_phi1 = 0.0;
    let mut w_phi1 = Vec3::ZERO;
    for p in near {
        let d = p.r.dot(n);
        let ad2 = p.alpha * d * d;
        let phi = 2.0 * d * (1.0 - ad2);
        let phi1 = 2.0 - 6.0 * ad2;
        let th_phi = p.theta * phi;
        let th_phi1 = p.theta * phi1;
        g += th_phi;
        grad_r += p.r * (-2.0 * p.alpha * th_phi);
        c_phi1 += th_phi1;
        w_phi1 += p.r * th_phi1;
    }
    let grad = grad_r + n * c_phi1 + gt * w_phi1;
    Some(super::FieldGradient {
        g,
        gradient: grad,
        normal: n,
        weight_sum,
    })
}

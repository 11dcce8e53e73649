//! The scalar and vector vocabulary of the crate.
//!
//! Everything is `f64`: curvature is a second derivative and loses half the digits of
//! the coordinates, so single precision would leave too little for the 1e-6 derivative
//! checks.

/// The scalar type used throughout.
pub type Real = f64;
/// A 3D point or vector.
pub type Vec3 = glam::DVec3;
/// A 3×3 matrix (column major, as glam stores it).
pub type Mat3 = glam::DMat3;

/// Outer product `a bᵀ`.
#[must_use]
pub fn outer(a: Vec3, b: Vec3) -> Mat3 {
    Mat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// The quadratic form `uᵀ M v`.
#[must_use]
pub fn bilinear(u: Vec3, m: &Mat3, v: Vec3) -> Real {
    u.dot(*m * v)
}

/// Any unit vector perpendicular to the unit vector `n`.
#[must_use]
pub fn any_perpendicular(n: Vec3) -> Vec3 {
    let helper = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    n.cross(helper).normalize()
}

/// Eigen-decomposition of a symmetric 3×3 matrix by cyclic Jacobi rotations.
///
/// Returns the eigenvalues in ascending order and the matching unit eigenvectors.
/// Jacobi is slower than the closed-form cubic but accurate for nearly repeated
/// eigenvalues, which flat neighbourhoods produce all the time.
#[must_use]
pub fn symmetric_eigen(m: &Mat3) -> ([Real; 3], [Vec3; 3]) {
    let mut a = [
        [m.x_axis.x, m.y_axis.x, m.z_axis.x],
        [m.x_axis.y, m.y_axis.y, m.z_axis.y],
        [m.x_axis.z, m.y_axis.z, m.z_axis.z],
    ];
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-15 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            let apq = a[p][q];
            if apq == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in &mut a {
                let akp = row[p];
                let akq = row[q];
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (row_p, row_q) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * row_p[k] - s * row_q[k];
                a[q][k] = s * row_p[k] + c * row_q[k];
            }
            for row in &mut v {
                let vkp = row[p];
                let vkq = row[q];
                row[p] = c * vkp - s * vkq;
                row[q] = s * vkp + c * vkq;
            }
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let values = order.map(|i| a[i][i]);
    let vectors = order.map(|i| Vec3::new(v[0][i], v[1][i], v[2][i]).normalize_or_zero());
    (values, vectors)
}

/// A number for a message: Rust's shortest round-trip form between 10⁻⁴ and 10¹⁵ (and for
/// 0, NaN, ±∞), scientific notation outside (`1e-300`, not 300 digits).
pub(crate) fn short(x: Real) -> String {
    let magnitude = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A vector for a message, each coordinate as [`short`]: `[1e-300, 0, 2.5]`.
pub(crate) fn short_vec(v: Vec3) -> String {
    format!("[{}, {}, {}]", short(v.x), short(v.y), short(v.z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigen_of_diagonal_and_rotated() {
        let d = Mat3::from_diagonal(Vec3::new(3.0, 1.0, 2.0));
        let (vals, vecs) = symmetric_eigen(&d);
        assert_eq!(vals, [1.0, 2.0, 3.0]);
        assert!((vecs[0].abs() - Vec3::Y).length() < 1e-12);
        let r = Mat3::from_rotation_x(0.3) * Mat3::from_rotation_z(1.1);
        let m = r * d * r.transpose();
        let (vals, vecs) = symmetric_eigen(&m);
        for (k, (val, vec)) in vals.iter().zip(vecs).enumerate() {
            assert!(((m * vec) - vec * *val).length() < 1e-12, "pair {k}");
        }
        assert!((vals[0] - 1.0).abs() < 1e-12 && (vals[2] - 3.0).abs() < 1e-12);
    }

    #[test]
    fn perpendicular_is_unit_and_orthogonal() {
        for n in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            Vec3::new(1.0, 2.0, -3.0).normalize(),
        ] {
            let p = any_perpendicular(n);
            assert!(p.dot(n).abs() < 1e-14 && (p.length() - 1.0).abs() < 1e-14);
        }
    }
}

/// e^x for the Gaussian weights, x ≤ 0: within 1 ulp of `f64::exp` over [−700, 0] (0 below
/// −745, where `exp` is subnormal or 0), and branch-free, so a loop of it vectorises.
///
/// `f64::exp` is a call into libm that no loop can vectorise; every field evaluation takes
/// one exp per neighbour, and they were the largest single cost of the slicer (docs/
/// performance.md). Range reduction x = k ln 2 + f with |f| ≤ ln 2 / 2 (Cody–Waite: ln 2 in
/// two parts so k ln 2 is exact), e^f by its Taylor series to f¹³ (truncation < 5e-18
/// relative), 2^k by building the exponent bits.
#[inline]
#[must_use]
pub fn exp_weight(x: Real) -> Real {
    let [e] = exp_weight_lanes([x]);
    e
}

/// [`exp_weight`] of every element of `xs`, in place: the same value for each, bit for bit.
///
/// The polynomial is a chain of thirteen dependent multiply-adds; a loop of
/// [`exp_weight`] vectorises two elements wide and runs one chain at a time, waiting on
/// each step's latency. Here eight elements go through the chain together (four
/// independent vector chains), each element's operations the same and in the same order.
#[inline]
pub fn exp_weights(xs: &mut [Real]) {
    let mut chunks = xs.chunks_exact_mut(LANES);
    for chunk in &mut chunks {
        let mut lanes = [0.0; LANES];
        lanes.copy_from_slice(chunk);
        chunk.copy_from_slice(&exp_weight_lanes(lanes));
    }
    for x in chunks.into_remainder() {
        *x = exp_weight(*x);
    }
}

/// Elements [`exp_weights`] takes through the polynomial together.
const LANES: usize = 8;

/// [`exp_weight`] of `N` values at once, each step for all of them before the next.
#[inline(always)]
fn exp_weight_lanes<const N: usize>(x: [Real; N]) -> [Real; N] {
    // 1.5 × 2^52: adding it rounds to an integer in the low mantissa bits.
    const SHIFTER: Real = 6_755_399_441_055_744.0;
    // ln 2 = LN2_HI + LN2_LO, the high part with 32 significant bits (fdlibm's values).
    const LN2_HI: Real = Real::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: Real = Real::from_bits(0x3dea_39ef_3579_3c76);
    const INV: [Real; 14] = [
        1.0,
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5_040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
    ];
    let below: [bool; N] = std::array::from_fn(|i| x[i] < -745.0);
    let x: [Real; N] = std::array::from_fn(|i| x[i].clamp(-708.0, 0.0));
    let shifted: [Real; N] = std::array::from_fn(|i| x[i] * std::f64::consts::LOG2_E + SHIFTER);
    let k: [Real; N] = std::array::from_fn(|i| shifted[i] - SHIFTER);
    let f: [Real; N] = std::array::from_fn(|i| (x[i] - k[i] * LN2_HI) - k[i] * LN2_LO);
    let mut p = [INV[13]; N];
    for c in INV[..13].iter().rev() {
        for (p, f) in p.iter_mut().zip(&f) {
            *p = *p * f + c;
        }
    }
    std::array::from_fn(|i| {
        // k is in [−1022, 0]: the biased exponent k + 1023 is in [1, 1023].
        let k_int = shifted[i].to_bits().wrapping_sub(SHIFTER.to_bits());
        let scale = Real::from_bits(k_int.wrapping_add(1023) << 52);
        if below[i] { 0.0 } else { p[i] * scale }
    })
}

#[cfg(test)]
mod exp_tests {
    use super::{Real, Vec3, exp_weight, short, short_vec};

    #[test]
    fn exp_weight_is_within_one_ulp_of_exp() {
        let mut worst: u64 = 0;
        for i in 0..=200_000 {
            let x = -700.0 * f64::from(i) / 200_000.0;
            let (a, b) = (exp_weight(x), x.exp());
            worst = worst.max(a.to_bits().abs_diff(b.to_bits()));
        }
        // Dense near 0, where the Gaussian weights live (−9 at the default cutoff).
        for i in 0..=200_000 {
            let x = -12.0 * f64::from(i) / 200_000.0;
            let (a, b) = (exp_weight(x), x.exp());
            worst = worst.max(a.to_bits().abs_diff(b.to_bits()));
        }
        assert!(worst <= 1, "{worst} ulp");
        // The batched form gives the same bits (whole chunks and the remainder).
        let xs: Vec<Real> = (0..=1003).map(|i| -12.0 * f64::from(i) / 1000.0).collect();
        let mut batched = xs.clone();
        super::exp_weights(&mut batched);
        for (x, e) in xs.iter().zip(&batched) {
            assert_eq!(e.to_bits(), exp_weight(*x).to_bits(), "{x}");
        }
        assert_eq!(exp_weight(0.0), 1.0);
        assert_eq!(exp_weight(-800.0), 0.0);
    }

    #[test]
    fn short_numbers_for_messages() {
        assert_eq!(short(1e-300), "1e-300");
        assert_eq!(short(-2.5e300), "-2.5e300");
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(0.0), "0");
        assert_eq!(short(Real::NAN), "NaN");
        assert_eq!(short(123_456.5), "123456.5");
        assert_eq!(short_vec(Vec3::new(1e-300, 0.0, 3.0)), "[1e-300, 0, 3]");
    }
}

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
            for k in 0..3 {
                let akp = a[k][p];
                let akq = a[k][q];
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let apk = a[p][k];
                let aqk = a[q][k];
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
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

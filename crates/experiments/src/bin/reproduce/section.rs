//! Sections of an MLS surface traced from the cloud's seeds, and the curvature along them:
//! the closed formula at each contour point against a circle fitted through its
//! neighbours (the seed's §6 item 2).

use mls_core::{MlsSurface, Real, Vec3};
use mls_slicer::{Contour, ContourOptions, LayerFrame, seeds_near, trace_slice};
use mlsslice_experiments::cloud_seeds;

/// Contour points of the plane `frame.height(x) = height`, traced from the cloud's seeds.
pub(crate) fn section(
    surface: &MlsSurface,
    axis: Vec3,
    height: Real,
    chord: Real,
) -> (LayerFrame, Vec<Contour>) {
    let frame = LayerFrame::from_axis(axis);
    let seeds = cloud_seeds(surface, axis);
    let copts = ContourOptions::new(chord);
    let near = seeds_near(&seeds, height, copts.seed_band_for(surface));
    (
        frame,
        trace_slice(surface, frame, height, &near, &copts).contours,
    )
}

/// Every contour point, in order.
pub(crate) fn all_points(contours: &[Contour]) -> Vec<Vec3> {
    contours
        .iter()
        .flat_map(|c| c.points.iter().copied())
        .collect()
}

/// Curvature of the section through contour point `i` of a closed or open contour by a
/// least-squares circle (Kåsa's algebraic fit) through the contour points within `reach`
/// of it along the contour (index window, at least one neighbour each side), signed as the
/// closed formula: negative where the circle's centre lies on the inside (against the
/// in-plane surface normal `n`). `None` where fewer than three points are available or
/// the points are collinear.
fn circle_fit_curvature(
    uv: &[[Real; 2]],
    closed: bool,
    i: usize,
    reach: Real,
    normal_uv: [Real; 2],
) -> Option<(Real, usize)> {
    let n = uv.len();
    let p = uv[i];
    let dist = |j: usize| ((uv[j][0] - p[0]).powi(2) + (uv[j][1] - p[1]).powi(2)).sqrt();
    let mut idx = vec![i];
    for dir in [1isize, -1] {
        let mut k = 1usize;
        loop {
            let j = i as isize + dir * k as isize;
            let j = if closed {
                j.rem_euclid(n as isize) as usize
            } else if j < 0 || j >= n as isize {
                break;
            } else {
                j as usize
            };
            if j == i || idx.contains(&j) {
                break;
            }
            if k > 1 && dist(j) > reach {
                break;
            }
            idx.push(j);
            k += 1;
        }
    }
    if idx.len() < 3 {
        return None;
    }
    // Minimise Σ (x² + y² + D x + E y + F)² over points relative to p.
    let mut m = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for &j in &idx {
        let (x, y) = (uv[j][0] - p[0], uv[j][1] - p[1]);
        let row = [x, y, 1.0];
        let rhs = -(x * x + y * y);
        for r in 0..3 {
            for c in 0..3 {
                m[r][c] += row[r] * row[c];
            }
            b[r] += row[r] * rhs;
        }
    }
    let sol = solve3(m, b)?;
    let (cx, cy) = (-0.5 * sol[0], -0.5 * sol[1]);
    let r2 = cx * cx + cy * cy - sol[2];
    if !(r2 > 0.0) {
        return None;
    }
    let k = 1.0 / r2.sqrt();
    let inward = cx * normal_uv[0] + cy * normal_uv[1] < 0.0;
    Some((if inward { -k } else { k }, idx.len()))
}

/// Solves `m x = b` by Gaussian elimination with partial pivoting; `None` if `m` is
/// singular or the solution is not finite.
fn solve3(mut m: [[Real; 3]; 3], mut b: [Real; 3]) -> Option<[Real; 3]> {
    for c in 0..3 {
        let piv = (c..3).max_by(|&a, &b2| m[a][c].abs().total_cmp(&m[b2][c].abs()))?;
        if m[piv][c].abs() < 1e-300 {
            return None;
        }
        m.swap(c, piv);
        b.swap(c, piv);
        let pivot = m[c];
        for r in c + 1..3 {
            let f = m[r][c] / pivot[c];
            for (v, p) in m[r].iter_mut().zip(pivot).skip(c) {
                *v -= f * p;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: Real = (r + 1..3).map(|k| m[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / m[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Per contour point of a horizontal (or any) section: in-plane angle around the axis,
/// the closed-formula section curvature, the circle-fit curvature, the step to the next
/// point.
pub(crate) struct SectionCurvature {
    /// In-plane angle of the point around the axis (radians).
    pub(crate) angle: Vec<Real>,
    /// The closed formula (`FieldSample::section_curvature`, eq. 8).
    pub(crate) formula: Vec<Real>,
    /// The circle fit through the point and its neighbours within the step Δp.
    pub(crate) fit: Vec<Real>,
    /// The same fit with twice the reach (the point and two neighbours on each side).
    pub(crate) fit5: Vec<Real>,
    /// Distance to the next contour point (NaN at the end of an open contour).
    pub(crate) step: Vec<Real>,
    /// The contour points.
    pub(crate) points: Vec<Vec3>,
}

/// [`SectionCurvature`] of the contours of one section; points where the surface cannot be
/// sampled or the plane is tangent are left out.
pub(crate) fn section_curvature(
    surface: &MlsSurface,
    frame: LayerFrame,
    contours: &[Contour],
    chord: Real,
) -> SectionCurvature {
    let mut out = SectionCurvature {
        angle: Vec::new(),
        formula: Vec::new(),
        fit: Vec::new(),
        fit5: Vec::new(),
        step: Vec::new(),
        points: Vec::new(),
    };
    for c in contours {
        let uv: Vec<[Real; 2]> = c.points.iter().map(|p| frame.to_layer(*p)).collect();
        let n = uv.len();
        for (i, p) in c.points.iter().enumerate() {
            let Ok(s) = surface.sample(*p) else { continue };
            let Some(k) = s.section_curvature(frame.axis) else {
                continue;
            };
            let g = frame.to_layer(s.gradient);
            // The seed's reach: the step length Δp of eq. 10 at this curvature (at least
            // the neighbours on each side are used).
            let r = (1.0 / k.abs()).max(chord);
            let reach = 2.0 * (2.0 * r * chord - chord * chord).max(0.0).sqrt();
            let fit = circle_fit_curvature(&uv, c.closed, i, reach * 1.01, g);
            let fit5 = circle_fit_curvature(&uv, c.closed, i, reach * 2.02, g);
            out.fit5.push(fit5.map_or(Real::NAN, |f| f.0));
            let next = if i + 1 < n {
                Some(i + 1)
            } else if c.closed {
                Some(0)
            } else {
                None
            };
            out.angle.push(uv[i][1].atan2(uv[i][0]));
            out.formula.push(k);
            out.fit.push(fit.map_or(Real::NAN, |f| f.0));
            out.step
                .push(next.map_or(Real::NAN, |j| c.points[j].distance(*p)));
            out.points.push(*p);
        }
    }
    out
}

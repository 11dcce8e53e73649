//! Triangle meshes as exact references: an ASCII PLY reader and the exact point-to-mesh
//! distance over a uniform grid.

use std::io;
use std::path::Path;

use mls_core::{Real, Vec3};

/// An ASCII PLY triangle mesh with a uniform grid over the triangles' bounding boxes.
pub struct Mesh {
    tris: Vec<[Vec3; 3]>,
    origin: Vec3,
    cell: Real,
    dims: [usize; 3],
    cells: Vec<Vec<u32>>,
}

impl Mesh {
    /// Reads an ASCII PLY mesh ([`read_ascii_triangles`]) and indexes it.
    ///
    /// # Errors
    ///
    /// As [`read_ascii_triangles`].
    pub fn read_ascii_ply(path: &Path) -> io::Result<Self> {
        Ok(Self::new(read_ascii_triangles(path)?))
    }

    /// Builds the grid: cell about twice the mean edge length.
    #[must_use]
    pub fn new(tris: Vec<[Vec3; 3]>) -> Self {
        let mut lo = Vec3::splat(Real::INFINITY);
        let mut hi = Vec3::splat(Real::NEG_INFINITY);
        let mut edge = 0.0;
        for t in &tris {
            for p in t {
                lo = lo.min(*p);
                hi = hi.max(*p);
            }
            edge += t[0].distance(t[1]) + t[1].distance(t[2]) + t[2].distance(t[0]);
        }
        let cell = 2.0 * edge / (3.0 * tris.len().max(1) as Real);
        let origin = lo - Vec3::splat(cell);
        let size = hi - origin + Vec3::splat(cell);
        let dims = [
            (size.x / cell).ceil() as usize + 1,
            (size.y / cell).ceil() as usize + 1,
            (size.z / cell).ceil() as usize + 1,
        ];
        let mut cells = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
        let mut mesh = Self {
            tris: Vec::new(),
            origin,
            cell,
            dims,
            cells: Vec::new(),
        };
        for (i, t) in tris.iter().enumerate() {
            let a = mesh.key(t[0].min(t[1]).min(t[2]));
            let b = mesh.key(t[0].max(t[1]).max(t[2]));
            for x in a[0]..=b[0] {
                for y in a[1]..=b[1] {
                    for z in a[2]..=b[2] {
                        cells[(x * dims[1] + y) * dims[2] + z].push(i as u32);
                    }
                }
            }
        }
        mesh.tris = tris;
        mesh.cells = cells;
        mesh
    }

    /// Triangle count.
    #[must_use]
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// Whether the mesh has no triangle.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    fn key(&self, p: Vec3) -> [usize; 3] {
        let q = (p - self.origin) / self.cell;
        [
            (q.x.floor().max(0.0) as usize).min(self.dims[0] - 1),
            (q.y.floor().max(0.0) as usize).min(self.dims[1] - 1),
            (q.z.floor().max(0.0) as usize).min(self.dims[2] - 1),
        ]
    }

    /// Exact distance from `p` to the nearest triangle: cubes of cells of growing radius
    /// around p's cell until the best distance is within the searched cube.
    #[must_use]
    pub fn distance(&self, p: Vec3) -> Real {
        self.distance_within(p, Real::INFINITY)
    }

    /// [`Mesh::distance`] when it is at most about `cap`; beyond, some value ≥ `cap` (the
    /// search stops there: far points would otherwise visit most of the grid).
    #[must_use]
    pub fn distance_within(&self, p: Vec3, cap: Real) -> Real {
        let c = self.key(p);
        let inside = self.origin.cmple(p).all()
            && p.cmplt(
                self.origin
                    + Vec3::new(
                        self.dims[0] as Real,
                        self.dims[1] as Real,
                        self.dims[2] as Real,
                    ) * self.cell,
            )
            .all();
        let mut max_r = self.dims[0].max(self.dims[1]).max(self.dims[2]);
        if cap.is_finite() {
            max_r = max_r.min((cap / self.cell).ceil() as usize + 1);
        }
        let mut best = Real::INFINITY;
        for r in 0..=max_r {
            let r = r as isize;
            for x in -r..=r {
                for y in -r..=r {
                    for z in -r..=r {
                        if x.abs().max(y.abs()).max(z.abs()) != r {
                            continue; // only the shell
                        }
                        let (i, j, k) = (c[0] as isize + x, c[1] as isize + y, c[2] as isize + z);
                        if i < 0
                            || j < 0
                            || k < 0
                            || i as usize >= self.dims[0]
                            || j as usize >= self.dims[1]
                            || k as usize >= self.dims[2]
                        {
                            continue;
                        }
                        let idx =
                            (i as usize * self.dims[1] + j as usize) * self.dims[2] + k as usize;
                        for &t in &self.cells[idx] {
                            let t = &self.tris[t as usize];
                            best = best.min(point_triangle_distance(p, t[0], t[1], t[2]));
                        }
                    }
                }
            }
            if inside && best <= r as Real * self.cell {
                return best;
            }
        }
        best
    }

    /// The distance to the nearest triangle (searched up to about `cap`, as
    /// [`Mesh::distance_within`]), negative where `p` lies behind that triangle's face (the
    /// side its winding's normal points away from: inside, for an outward-wound mesh). At a
    /// shared edge or vertex the sign is that of one of the triangles sharing it.
    #[must_use]
    pub fn signed_distance_within(&self, p: Vec3, cap: Real) -> Real {
        let d = self.distance_within(p, cap);
        if !d.is_finite() {
            return d;
        }
        // The triangle that gave d, among those of the cells within d of p.
        let lo = self.key(p - Vec3::splat(d + self.cell));
        let hi = self.key(p + Vec3::splat(d + self.cell));
        let mut best = (Real::INFINITY, 1.0);
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    for &t in &self.cells[(x * self.dims[1] + y) * self.dims[2] + z] {
                        let [a, b, c] = self.tris[t as usize];
                        let q = closest_point_on_triangle(p, a, b, c);
                        let dist = p.distance(q);
                        if dist < best.0 {
                            let side = (p - q).dot((b - a).cross(c - a));
                            best = (dist, if side < 0.0 { -1.0 } else { 1.0 });
                        }
                    }
                }
            }
        }
        d * best.1
    }
}

/// Exact distance from `p` to the triangle `abc` (Ericson, Real-Time Collision Detection
/// §5.1.5: the closest point by Voronoi regions).
#[must_use]
pub fn point_triangle_distance(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Real {
    p.distance(closest_point_on_triangle(p, a, b, c))
}

/// The point of the triangle `abc` closest to `p` ([`point_triangle_distance`]).
#[must_use]
pub fn closest_point_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    a + ab * v + ac * w
}

/// The triangles of an ASCII PLY mesh: `element vertex N` (x y z first), `element face M`
/// (`3 i j k` lines; faces of other sizes are skipped).
///
/// # Errors
///
/// The file's read error, or [`io::ErrorKind::InvalidData`] for a count, coordinate or
/// index that does not parse, a vertex line with fewer than three coordinates, or a face
/// that names a vertex beyond the vertex list.
pub fn read_ascii_triangles(path: &Path) -> io::Result<Vec<[Vec3; 3]>> {
    let bad = |what: &str| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("{}: {what}", path.display()),
        )
    };
    let text = std::fs::read_to_string(path)?;
    let mut lines = text.lines();
    let (mut nv, mut nf) = (0usize, 0usize);
    for line in lines.by_ref() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            ["element", "vertex", n] => nv = n.parse().map_err(|_| bad("bad vertex count"))?,
            ["element", "face", n] => nf = n.parse().map_err(|_| bad("bad face count"))?,
            ["end_header"] => break,
            _ => {}
        }
    }
    let mut verts = Vec::with_capacity(nv);
    for l in lines.by_ref().take(nv) {
        let v = l
            .split_whitespace()
            .take(3)
            .map(str::parse)
            .collect::<Result<Vec<Real>, _>>()
            .map_err(|_| bad("bad vertex coordinate"))?;
        let &[x, y, z] = v.as_slice() else {
            return Err(bad("a vertex with fewer than three coordinates"));
        };
        verts.push(Vec3::new(x, y, z));
    }
    let mut tris = Vec::with_capacity(nf);
    for l in lines.take(nf) {
        let v = l
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<Vec<usize>, _>>()
            .map_err(|_| bad("bad face index"))?;
        if v.first() != Some(&3) {
            continue;
        }
        let vertex = |k: usize| {
            v.get(k)
                .and_then(|&i| verts.get(i))
                .copied()
                .ok_or_else(|| bad("a face index beyond the vertices"))
        };
        tris.push([vertex(1)?, vertex(2)?, vertex(3)?]);
    }
    Ok(tris)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_to_a_triangle_by_region() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        // Above the face, beyond a vertex, beside an edge.
        assert_eq!(
            point_triangle_distance(Vec3::new(0.2, 0.2, 0.5), a, b, c),
            0.5
        );
        assert_eq!(
            point_triangle_distance(Vec3::new(-1.0, 0.0, 0.0), a, b, c),
            1.0
        );
        assert_eq!(
            point_triangle_distance(Vec3::new(0.5, -2.0, 0.0), a, b, c),
            2.0
        );
    }

    #[test]
    fn reads_a_small_ply_and_measures_against_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("square.ply");
        std::fs::write(
            &path,
            "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
             property float z\nelement face 2\nproperty list uchar int vertex_indices\n\
             end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n",
        )
        .unwrap();
        let mesh = Mesh::read_ascii_ply(&path).unwrap();
        assert_eq!(mesh.len(), 2);
        assert!((mesh.distance(Vec3::new(0.5, 0.5, 0.25)) - 0.25).abs() < 1e-12);
        std::fs::write(
            &path,
            "ply\nelement vertex 1\nelement face 1\nend_header\n0 0 0\n3 0 1 2\n",
        )
        .unwrap();
        assert!(read_ascii_triangles(&path).is_err());
    }
}

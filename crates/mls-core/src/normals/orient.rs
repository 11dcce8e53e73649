//! Consistent orientation of normals along a minimum spanning tree (Hoppe et al. 1992).
//!
//! The graph is the symmetrised k-NN graph. An edge (i, j) costs
//! `1 − |nᵢ·nⱼ|` (Hoppe's cost: propagate first between nearly parallel normals) plus
//! `TANGENT_WEIGHT` times how far the edge leaves the two tangent planes,
//! `(|d̂·nᵢ| + |d̂·nⱼ|)/2` with d̂ the unit edge direction. The second term is what keeps
//! the propagation on one sheet of a thin wall: an edge across the wall runs along the
//! normals (term ≈ 1) while edges within a sheet are tangent (term ≈ 0), although both
//! join nearly parallel normals. The minimum spanning forest (Kruskal, parallel sort plus
//! union-find) is then walked from one seed per connected component: the component's point
//! of largest x, whose normal is turned away from the component's centroid; each child's
//! normal is flipped when it disagrees with its parent's.

use rayon::prelude::*;

use crate::error::{MlsError, Result};
use crate::math::{Real, Vec3};

use super::estimate::KnnGraph;

/// Weight of the tangent-plane term of the edge cost (see the module docs).
pub const TANGENT_WEIGHT: Real = 1.0;

/// What the orientation did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Orientation {
    /// Connected components of the k-NN graph, each oriented from its own seed.
    pub components: usize,
    /// The seed point of each component.
    pub seeds: Vec<usize>,
    /// Normals whose sign was flipped.
    pub flipped: usize,
    /// Points without a PCA normal (degenerate neighbourhood) that took their tree
    /// parent's normal.
    pub filled: usize,
}

/// Union-find over `0..n` with path halving and union by size (the MST orientation's
/// Kruskal, the slicer's infill chains).
#[derive(Debug, Clone)]
pub struct DisjointSets {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl DisjointSets {
    /// `n` sets of one element each.
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            parent: (0..n)
                .map(|i| u32::try_from(i).unwrap_or(u32::MAX))
                .collect(),
            size: vec![1; n],
        }
    }

    /// The representative of `i`'s set.
    pub fn find(&mut self, mut i: usize) -> usize {
        while self.parent[i] as usize != i {
            let grand = self.parent[self.parent[i] as usize];
            self.parent[i] = grand;
            i = grand as usize;
        }
        i
    }

    /// Joins the sets of `a` and `b`; false if they were one already.
    pub fn union(&mut self, a: usize, b: usize) -> bool {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return false;
        }
        if self.size[a] < self.size[b] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b] = self.parent[a];
        self.size[a] += self.size[b];
        true
    }
}

/// An edge of the graph: cost, endpoints.
#[derive(Debug, Clone, Copy)]
struct Edge {
    cost: f32,
    a: u32,
    b: u32,
}

fn edge_cost(pa: Vec3, pb: Vec3, na: Vec3, nb: Vec3) -> f32 {
    let d = (pb - pa).normalize_or_zero();
    let parallel = 1.0 - na.dot(nb).abs();
    let off_plane = 0.5 * (d.dot(na).abs() + d.dot(nb).abs());
    // A degenerate normal (zero) makes the edge maximally expensive: 1 + weight.
    let cost = if na == Vec3::ZERO || nb == Vec3::ZERO {
        1.0 + TANGENT_WEIGHT
    } else {
        parallel + TANGENT_WEIGHT * off_plane
    };
    cost as f32
}

/// Orients `normals` in place over `graph`; see the module docs.
pub(super) fn orient_with_graph(
    positions: &[Vec3],
    normals: &mut [Vec3],
    graph: &KnnGraph,
) -> Result<Orientation> {
    let n = positions.len();
    if normals.len() != n {
        return Err(MlsError::invalid(
            "normals",
            normals.len(),
            format!("one normal per point is needed ({n})"),
        ));
    }
    // Symmetrised edge list: i→j is kept if i < j, or if j does not list i (then it is
    // only generated here).
    let normals_ro: &[Vec3] = normals;
    let mut edges: Vec<Edge> = (0..n)
        .into_par_iter()
        .flat_map_iter(|i| {
            graph
                .of(i)
                .filter(move |&j| i < j || !graph.of(j).any(|back| back == i))
                .map(move |j| Edge {
                    cost: edge_cost(positions[i], positions[j], normals_ro[i], normals_ro[j]),
                    a: i as u32,
                    b: j as u32,
                })
        })
        .collect();
    edges.par_sort_unstable_by(|x, y| x.cost.total_cmp(&y.cost));

    // Kruskal: the minimum spanning forest, as an adjacency list (CSR).
    let mut sets = DisjointSets::new(n);
    let mut tree: Vec<(u32, u32)> = Vec::with_capacity(n);
    for e in &edges {
        if sets.union(e.a as usize, e.b as usize) {
            tree.push((e.a, e.b));
            if tree.len() + 1 == n {
                break;
            }
        }
    }
    drop(edges);
    let mut start = vec![0u32; n + 1];
    for &(a, b) in &tree {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut adjacent = vec![0u32; 2 * tree.len()];
    for &(a, b) in &tree {
        adjacent[fill[a as usize] as usize] = b;
        fill[a as usize] += 1;
        adjacent[fill[b as usize] as usize] = a;
        fill[b as usize] += 1;
    }
    drop(tree);

    // Components: centroid and the seed (largest x, preferring points with a normal).
    let mut component_of_root = vec![u32::MAX; n];
    struct Component {
        sum: Vec3,
        count: usize,
        seed: usize,
    }
    let mut components: Vec<Component> = Vec::new();
    for i in 0..n {
        let root = sets.find(i);
        if component_of_root[root] == u32::MAX {
            component_of_root[root] = components.len() as u32;
            components.push(Component {
                sum: Vec3::ZERO,
                count: 0,
                seed: i,
            });
        }
        let c = component_of_root[root];
        let comp = &mut components[c as usize];
        comp.sum += positions[i];
        comp.count += 1;
        let key = |j: usize| (normals[j] != Vec3::ZERO, positions[j].x);
        let (has, x) = key(i);
        let (best_has, best_x) = key(comp.seed);
        if (has && !best_has) || (has == best_has && x > best_x) {
            comp.seed = i;
        }
    }

    // Walk each tree from its seed.
    // Flips per component (a component flipped as a whole turns f flips into count − f).
    let mut flips = vec![0usize; components.len()];
    let mut filled = 0;
    let mut visited = vec![false; n];
    let mut stack: Vec<u32> = Vec::new();
    let mut seeds = Vec::with_capacity(components.len());
    for (c, comp) in components.iter().enumerate() {
        let mut flipped = 0;
        let seed = comp.seed;
        seeds.push(seed);
        let centroid = comp.sum / comp.count as Real;
        let outward = positions[seed] - centroid;
        if normals[seed] == Vec3::ZERO {
            // A component without any PCA normal: nothing to orient; point away from the
            // centroid (or along +x for a single point).
            normals[seed] = outward.try_normalize().unwrap_or(Vec3::X);
            filled += 1;
        } else if normals[seed].dot(outward) < 0.0 {
            normals[seed] = -normals[seed];
            flipped += 1;
        }
        visited[seed] = true;
        stack.push(seed as u32);
        while let Some(parent) = stack.pop() {
            let parent = parent as usize;
            let parent_normal = normals[parent];
            let range = start[parent] as usize..start[parent + 1] as usize;
            for &child in &adjacent[range] {
                let child = child as usize;
                if visited[child] {
                    continue;
                }
                visited[child] = true;
                let nc = normals[child];
                if nc == Vec3::ZERO {
                    normals[child] = parent_normal;
                    filled += 1;
                } else if nc.dot(parent_normal) < 0.0 {
                    normals[child] = -nc;
                    flipped += 1;
                }
                stack.push(child as u32);
            }
        }
        flips[c] = flipped;
    }
    // The final sign of each component: by the divergence theorem Σ nᵢ·(pᵢ − c) over an
    // even sampling of a closed outward-oriented surface is 3V/A·n > 0. This sum over the
    // whole component outvotes a seed whose own normal is noisy (a wrong seed flips every
    // normal of its component).
    let mut volume = vec![0.0; components.len()];
    let mut comp_of = vec![0u32; n];
    for i in 0..n {
        let c = component_of_root[sets.find(i)];
        comp_of[i] = c;
        let comp = &components[c as usize];
        volume[c as usize] += normals[i].dot(positions[i] - comp.sum / comp.count as Real);
    }
    for i in 0..n {
        if volume[comp_of[i] as usize] < 0.0 {
            normals[i] = -normals[i];
        }
    }
    let flipped = flips
        .iter()
        .zip(&volume)
        .zip(&components)
        .map(|((&f, &v), comp)| {
            if v < 0.0 {
                comp.count.saturating_sub(f)
            } else {
                f
            }
        })
        .sum();
    if visited.iter().any(|v| !v) {
        return Err(MlsError::Internal(
            "a point was not reached by the spanning-forest walk".into(),
        ));
    }
    Ok(Orientation {
        components: components.len(),
        seeds,
        flipped,
        filled,
    })
}

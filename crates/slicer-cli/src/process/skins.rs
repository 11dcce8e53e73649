//! FDM skins: where a layer must be solid because the part's surface is near above or
//! below it.
//!
//! A point of layer i is inside the part throughout the `top` millimetres above the layer
//! when every layer starting within them (`bottom_j < top_i + top`) holds it, and the part
//! goes on above them; likewise below. Where that fails the layer is solid there (a top or
//! a bottom skin). Counted in millimetres, not in layers, so variable layer heights give
//! the same skin thickness: with 0.2 mm layers a 0.8 mm top skin is 4 layers, with
//! 0.1 mm layers 8.

use mls_core::Real;

use crate::polygon::Region;

/// What the layers around a layer cover.
#[derive(Debug, Clone, PartialEq)]
pub enum Cover {
    /// The whole plane: no constraint (a skin thickness of 0).
    Everything,
    /// Nothing: the window reaches past the part's top or bottom; the layer is all skin.
    Nothing,
    /// This region.
    Region(Region),
}

impl Cover {
    /// The intersection of two covers.
    #[must_use]
    pub fn and(self, other: Cover) -> Cover {
        match (self, other) {
            (Cover::Nothing, _) | (_, Cover::Nothing) => Cover::Nothing,
            (Cover::Everything, c) | (c, Cover::Everything) => c,
            (Cover::Region(a), Cover::Region(b)) => Cover::Region(a.intersection(&b)),
        }
    }

    /// The part of `region` that is covered (sparse infill) and the part that is not
    /// (skin): `(covered, skin)`.
    #[must_use]
    pub fn split(&self, region: &Region) -> (Region, Region) {
        match self {
            Cover::Everything => (region.clone(), Region::empty()),
            Cover::Nothing => (Region::empty(), region.clone()),
            Cover::Region(c) => {
                // Most layers have no skin: then the covered part is all of it, and the
                // intersection is not needed.
                let skin = region.difference(c);
                if skin.is_empty() {
                    (region.clone(), skin)
                } else {
                    (region.intersection(c), skin)
                }
            }
        }
    }
}

/// Heights of a layer, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slab {
    /// Bottom.
    pub bottom: Real,
    /// Top.
    pub top: Real,
}

/// Tolerance of the window comparisons, mm.
const EPS: Real = 1e-6;

/// What the layers within `top` mm above and `bottom` mm below layer `i` cover together
/// (`regions[j]` the section of layer `j`, `slabs[j]` its heights; bottom-up).
#[must_use]
pub fn cover(regions: &[Region], slabs: &[Slab], i: usize, top: Real, bottom: Real) -> Cover {
    let (Some(slab), Some(first), Some(last)) = (slabs.get(i), slabs.first(), slabs.last()) else {
        return Cover::Nothing;
    };
    let above = if top > 0.0 {
        if last.top < slab.top + top - EPS {
            Cover::Nothing
        } else {
            let window =
                (i + 1..slabs.len()).take_while(|&j| slabs[j].bottom < slab.top + top - EPS);
            intersect(regions, window)
        }
    } else {
        Cover::Everything
    };
    if above == Cover::Nothing {
        return Cover::Nothing;
    }
    let below = if bottom > 0.0 {
        if first.bottom > slab.bottom - bottom + EPS {
            Cover::Nothing
        } else {
            let window = (0..i)
                .rev()
                .take_while(|&j| slabs[j].top > slab.bottom - bottom + EPS);
            intersect(regions, window)
        }
    } else {
        Cover::Everything
    };
    above.and(below)
}

fn intersect(regions: &[Region], window: impl Iterator<Item = usize>) -> Cover {
    let mut acc: Option<Region> = None;
    for j in window {
        let Some(r) = regions.get(j) else {
            return Cover::Nothing;
        };
        acc = Some(match acc {
            None => r.clone(),
            Some(a) => a.intersection(r),
        });
        if acc.as_ref().is_some_and(Region::is_empty) {
            return Cover::Nothing;
        }
    }
    acc.map_or(Cover::Everything, Cover::Region)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::FillRule;

    fn square(side: Real) -> Region {
        Region::from_rings(
            &[vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]]],
            FillRule::EvenOdd,
        )
        .unwrap()
    }

    fn slabs(heights: &[Real]) -> Vec<Slab> {
        let mut z = 0.0;
        heights
            .iter()
            .map(|&h| {
                let s = Slab {
                    bottom: z,
                    top: z + h,
                };
                z += h;
                s
            })
            .collect()
    }

    fn skin_layers(heights: &[Real], top: Real, bottom: Real) -> Vec<bool> {
        let regions = vec![square(10.0); heights.len()];
        let slabs = slabs(heights);
        (0..heights.len())
            .map(|i| cover(&regions, &slabs, i, top, bottom) == Cover::Nothing)
            .collect()
    }

    #[test]
    fn skins_are_counted_in_millimetres() {
        // 0.2 mm layers: 0.8 mm top = 4 layers, 0.6 mm bottom = 3 layers.
        let s = skin_layers(&[0.2; 12], 0.8, 0.6);
        assert_eq!(s.iter().filter(|&&b| b).count(), 7, "{s:?}");
        assert!(s[..3].iter().all(|&b| b) && !s[3] && s[8..].iter().all(|&b| b) && !s[7]);
        // 0.1 mm layers: twice as many.
        let s = skin_layers(&[0.1; 24], 0.8, 0.6);
        assert_eq!(s.iter().filter(|&&b| b).count(), 14, "{s:?}");
        // Mixed heights: the skin is the layers within 0.8 mm of the top, whatever they are.
        let h = [
            0.2, 0.2, 0.2, 0.2, 0.3, 0.3, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1,
        ];
        let s = skin_layers(&h, 0.8, 0.6);
        let top: Real = h
            .iter()
            .zip(&s)
            .skip(5)
            .filter(|(_, b)| **b)
            .map(|(h, _)| *h)
            .sum();
        assert!((top - 0.8).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn a_step_makes_a_skin_where_the_layer_above_ends() {
        // A 10 mm square under a 4 mm square: the layer below the step is skin outside it.
        let mut regions = vec![square(10.0); 6];
        regions.extend(vec![square(4.0); 6]);
        let slabs = slabs(&[0.2; 12]);
        let c = cover(&regions, &slabs, 5, 0.8, 0.6);
        let (covered, skin) = c.split(&square(10.0));
        assert!((covered.area() - 16.0).abs() < 1e-9);
        assert!((skin.area() - 84.0).abs() < 1e-9);
    }
}

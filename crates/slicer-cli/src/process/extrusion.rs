//! The extruded line's cross-section, as PrusaSlicer's `Flow` models it: a rectangle with
//! semicircular ends, `width` wide and `height` high.

use std::f64::consts::PI;

use mls_core::Real;

/// Area of the cross-section of a line `width` wide and `height` high, mm²:
/// `(width − height)·height + π·height²/4` (PrusaSlicer's `Flow::mm3_per_mm`).
#[must_use]
pub fn cross_section(width: Real, height: Real) -> Real {
    (width - height) * height + PI * height * height / 4.0
}

/// The distance between neighbouring parallel lines that makes them fill the plane with
/// no gap and no excess: the cross-section over the height, `width − height (1 − π/4)`
/// (PrusaSlicer's `Flow::spacing`).
#[must_use]
pub fn spacing(width: Real, height: Real) -> Real {
    cross_section(width, height) / height
}

/// Area of a bridge thread `width` wide, mm²: a round thread, `π·width²/4` (PrusaSlicer's
/// bridge flow, whatever the layer's height).
#[must_use]
pub fn bridge_cross_section(width: Real) -> Real {
    PI * width * width / 4.0
}

/// Area of the cross-section of a path of `role`, `width` wide in a layer `height` high:
/// [`bridge_cross_section`] for a bridge, [`cross_section`] for every other path.
#[must_use]
pub fn path_cross_section(role: super::PathRole, width: Real, height: Real) -> Real {
    if role == super::PathRole::Bridge {
        bridge_cross_section(width)
    } else {
        cross_section(width, height)
    }
}

/// Filament length (mm) pushed per mm of a line, for a filament of `diameter` mm.
#[must_use]
pub fn filament_per_mm(width: Real, height: Real, diameter: Real) -> Real {
    cross_section(width, height) / (PI * diameter * diameter / 4.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cross_section_is_a_stadium() {
        // A line as wide as high is a circle.
        assert!((cross_section(0.2, 0.2) - PI * 0.01).abs() < 1e-15);
        // 0.45 × 0.2: 0.25 · 0.2 + π 0.01.
        assert!((cross_section(0.45, 0.2) - (0.05 + PI * 0.01)).abs() < 1e-15);
        assert!((spacing(0.45, 0.2) * 0.2 - cross_section(0.45, 0.2)).abs() < 1e-15);
        assert!(spacing(0.45, 0.2) < 0.45 && spacing(0.45, 0.2) > 0.4);
        // 1 mm of a 1.75 filament per mm of line when the areas match.
        let a = PI * 1.75 * 1.75 / 4.0;
        assert!((filament_per_mm(0.45, 0.2, 1.75) * a - cross_section(0.45, 0.2)).abs() < 1e-15);
    }
}

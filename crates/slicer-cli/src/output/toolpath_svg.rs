//! SVG pictures of process toolpaths: perimeters, skins, infill, contours and hatches of
//! one layer or of every layer.

use std::io::{self, Write};

use mls_core::Real;

use super::fdm_gcode::check_toolpaths;
use super::svg::{SvgLayout, SvgOptions};
use super::{Fixed, invalid_input};
use crate::process::{LayerToolpaths, PathRole, Toolpaths};

/// The colour of a role.
#[must_use]
pub const fn role_colour(role: PathRole) -> &'static str {
    match role {
        PathRole::WallOuter => "#d62728",
        PathRole::WallInner => "#ff7f0e",
        PathRole::Skin => "#9467bd",
        PathRole::Fill => "#2ca02c",
        PathRole::OpenLine => "#8c564b",
        PathRole::Contour => "#1f77b4",
        PathRole::Hatch => "#17becf",
        PathRole::Skirt => "#7f7f7f",
        PathRole::Support => "#bcbd22",
        PathRole::SupportInterface => "#e377c2",
        PathRole::Bridge => "#1f3fbf",
    }
}

/// Writes an SVG picture of toolpaths.
///
/// The layout follows [`SvgOptions::layout`] (every layer as small multiples, or one
/// layer by its position in [`Toolpaths::layers`]). Each layer is a
/// `<g id="layer-N" class="layer">` with a label and one geometry group in data
/// coordinates (mm, +v up); each path a `<polyline>` (or `<polygon>` for a loop) of
/// `class` = its role (`wall-outer`, `wall-inner`, `skin`, `fill`, `open-line`,
/// `contour`, `hatch`, `skirt`, `support`, `support-interface`, `bridge`), FDM paths drawn as wide as their line (translucent, so overlaps
/// show), contours and hatches with the stroke width of [`SvgOptions::stroke_px`]. A
/// legend names the colours.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] for non-finite toolpaths, [`io::ErrorKind::InvalidInput`]
/// for bad options or a layer index beyond the layers; otherwise the error of `w`.
pub fn write_toolpaths_svg<W: Write>(mut w: W, t: &Toolpaths, o: &SvgOptions) -> io::Result<()> {
    check_toolpaths(t)?;
    o.check()?;
    let layers: Vec<&LayerToolpaths> = match o.layout {
        SvgLayout::AllLayers => t.layers.iter().collect(),
        SvgLayout::OneLayer(i) => vec![t.layers.get(i).ok_or_else(|| {
            invalid_input(format!(
                "SVG layer {i} requested, but there are {} layers",
                t.layers.len()
            ))
        })?],
    };
    let [lo, hi] = t.bounds().unwrap_or([[0.0; 2], [1.0; 2]]);
    let pad = 1.0;
    let (lo, hi) = ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad]);
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let s = o.cell_px / extent;
    let (draw_w, draw_h) = ((hi[0] - lo[0]) * s, (hi[1] - lo[1]) * s);
    let pitch_x = draw_w + 2.0 * o.margin_px;
    let pitch_y = draw_h + 2.0 * o.margin_px + o.label_px;
    let n = layers.len();
    let cols = o
        .columns
        .unwrap_or_else(|| (1..).find(|k| k * k >= n).unwrap_or(1))
        .clamp(1, n.max(1));
    let rows = n.div_ceil(cols).max(1);
    let legend_px = 22.0;
    #[expect(clippy::cast_precision_loss, reason = "grid sizes are small")]
    let (width, height) = (
        (cols as Real * pitch_x).max(560.0),
        rows as Real * pitch_y + legend_px,
    );
    let px = |x: Real| Fixed(x, 3);
    let d = o.decimals;
    super::svg::write_prologue(
        &mut w,
        width,
        height,
        &format!(
            "mlsslice toolpaths ({}): {n} of {} layers",
            t.process,
            t.layers.len()
        ),
        None,
    )?;
    // Legend.
    let mut x = o.margin_px;
    for role in PathRole::ALL {
        if !layers
            .iter()
            .any(|l| l.paths.iter().any(|p| p.role == role))
        {
            continue;
        }
        writeln!(
            w,
            r#"<rect x="{}" y="6" width="12" height="12" fill="{}"/><text x="{}" y="16" font-family="sans-serif" font-size="12">{}</text>"#,
            px(x),
            role_colour(role),
            px(x + 16.0),
            role.cura_name().to_ascii_lowercase()
        )?;
        x += 100.0;
    }
    let thin = Fixed(o.stroke_px / s, d.max(6));
    for (k, layer) in layers.iter().enumerate() {
        #[expect(clippy::cast_precision_loss, reason = "grid sizes are small")]
        let (x0, y0) = (
            (k % cols) as Real * pitch_x,
            (k / cols) as Real * pitch_y + legend_px,
        );
        writeln!(w, r#"<g id="layer-{}" class="layer">"#, layer.index)?;
        writeln!(
            w,
            r#"<text x="{}" y="{}" font-family="sans-serif" font-size="{}">layer {}: z {} mm, {} mm high, {} paths</text>"#,
            px(x0 + o.margin_px),
            px(y0 + o.margin_px + 0.75 * o.label_px),
            px(0.75 * o.label_px),
            layer.index,
            Fixed(layer.top, 3),
            Fixed(layer.height, 3),
            layer.paths.len()
        )?;
        let e = x0 + o.margin_px - s * lo[0];
        let f = y0 + o.margin_px + o.label_px + s * hi[1];
        writeln!(
            w,
            r#"<g transform="matrix({} 0 0 {} {} {})" fill="none" stroke-linejoin="round" stroke-linecap="round">"#,
            Fixed(s, 6),
            Fixed(-s, 6),
            Fixed(e, 6),
            Fixed(f, 6)
        )?;
        for path in &layer.paths {
            let class = match path.role {
                PathRole::WallOuter => "wall-outer",
                PathRole::WallInner => "wall-inner",
                PathRole::Skin => "skin",
                PathRole::Fill => "fill",
                PathRole::OpenLine => "open-line",
                PathRole::Contour => "contour",
                PathRole::Hatch => "hatch",
                PathRole::Skirt => "skirt",
                PathRole::Support => "support",
                PathRole::SupportInterface => "support-interface",
                PathRole::Bridge => "bridge",
            };
            let tag = if path.closed { "polygon" } else { "polyline" };
            let wide = matches!(
                path.role,
                PathRole::WallOuter
                    | PathRole::WallInner
                    | PathRole::Skin
                    | PathRole::Fill
                    | PathRole::Skirt
                    | PathRole::Support
                    | PathRole::SupportInterface
                    | PathRole::Bridge
            );
            let stroke = if wide {
                Fixed(path.width, d.max(3)).to_string()
            } else {
                thin.to_string()
            };
            write!(
                w,
                r#"<{tag} class="{class}" stroke="{}" stroke-width="{stroke}"{} points=""#,
                role_colour(path.role),
                if wide { r#" stroke-opacity="0.6""# } else { "" }
            )?;
            for (i, p) in path.points.iter().enumerate() {
                let sep = if i == 0 { "" } else { " " };
                write!(w, "{sep}{},{}", Fixed(p[0], d), Fixed(p[1], d))?;
            }
            writeln!(w, r#""/>"#)?;
        }
        writeln!(w, "</g>")?;
        writeln!(w, "</g>")?;
    }
    writeln!(w, "</svg>")?;
    w.flush()
}

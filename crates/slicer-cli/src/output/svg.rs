//! SVG 1.1 pictures of the layers.

use std::io::{self, Write};

use mls_core::Real;

use super::{Fixed, check_option, contour_uv, invalid_input, uv_bounds};
use crate::model::{Layer, LayerFrame, SliceResult};

/// What an SVG file shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SvgLayout {
    /// Every layer, as a grid of small multiples at one scale.
    #[default]
    AllLayers,
    /// Only the layer at this position of [`SliceResult::layers`] (0-based, bottom-up).
    OneLayer(usize),
}

/// Options of the SVG writer.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct SvgOptions {
    /// What to draw. Default: [`SvgLayout::AllLayers`].
    pub layout: SvgLayout,
    /// Size in pixels of the longer side of the data's (u, v) bounding box in one layer's
    /// picture. Default: 240.
    pub cell_px: Real,
    /// Columns of the grid; `None` picks ⌈√layers⌉. Default: `None`.
    pub columns: Option<usize>,
    /// Blank space around each layer's drawing, in pixels. Default: 12.
    pub margin_px: Real,
    /// Height of the label line above each drawing, in pixels. Default: 16.
    pub label_px: Real,
    /// Stroke width of the contours, in pixels. Default: 1.5.
    pub stroke_px: Real,
    /// Decimals of the data coordinates. Default: 4.
    pub decimals: usize,
}

impl SvgOptions {
    /// Default of [`SvgOptions::cell_px`].
    pub const DEFAULT_CELL_PX: Real = 240.0;
    /// The defaults.
    pub const DEFAULT: Self = Self {
        layout: SvgLayout::AllLayers,
        cell_px: Self::DEFAULT_CELL_PX,
        columns: None,
        margin_px: 12.0,
        label_px: 16.0,
        stroke_px: 1.5,
        decimals: 4,
    };

    /// With this layout.
    #[must_use]
    pub const fn with_layout(mut self, layout: SvgLayout) -> Self {
        self.layout = layout;
        self
    }

    /// With this size of one layer's drawing.
    #[must_use]
    pub const fn with_cell_px(mut self, cell_px: Real) -> Self {
        self.cell_px = cell_px;
        self
    }

    /// With this many grid columns (`None`: automatic).
    #[must_use]
    pub const fn with_columns(mut self, columns: Option<usize>) -> Self {
        self.columns = columns;
        self
    }

    /// With this stroke width in pixels.
    #[must_use]
    pub const fn with_stroke_px(mut self, stroke_px: Real) -> Self {
        self.stroke_px = stroke_px;
        self
    }

    /// With this many decimals of the data coordinates.
    #[must_use]
    pub const fn with_decimals(mut self, decimals: usize) -> Self {
        self.decimals = decimals;
        self
    }

    /// Checks the options (what every SVG writer does first).
    pub(crate) fn check(&self) -> io::Result<()> {
        self.validate()
    }

    fn validate(&self) -> io::Result<()> {
        check_option("cell_px", self.cell_px, false)?;
        check_option("margin_px", self.margin_px, true)?;
        check_option("label_px", self.label_px, true)?;
        check_option("stroke_px", self.stroke_px, false)?;
        if self.columns == Some(0) {
            return Err(invalid_input("SVG columns must be at least 1".to_owned()));
        }
        if self.decimals > 17 {
            return Err(invalid_input("SVG decimals must be at most 17".to_owned()));
        }
        Ok(())
    }
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

const OUTER_COLOUR: &str = "#1f77b4";
const HOLE_COLOUR: &str = "#d62728";
const OPEN_COLOUR: &str = "#ff7f0e";
/// Pixel decimals of the layout (positions, sizes, the matrix).
const PX: usize = 3;

/// Writes an SVG picture of `r`.
///
/// One file shows either every layer as a grid of small multiples (row by row, layer 0 at
/// the top left, all at the same scale) or a single layer. Each layer is a
/// `<g id="layer-N" class="layer">` holding a frame `<rect>`, a `<text>` label with the
/// layer index and heights, and one geometry `<g transform="matrix(s 0 0 -s e f)">` whose
/// children carry the contours in **data coordinates**: the layer frame's (u, v) in input
/// units, with the matrix mapping them to pixels (the `-s` flips v so +v is up):
/// - outer loops: `<polygon class="outer">`, solid blue;
/// - holes: `<polygon class="hole">`, solid red;
/// - open contours: `<polyline class="open">`, dashed orange.
///
/// Strokes are `fill="none"` with widths given in data units so that they draw
/// [`SvgOptions::stroke_px`] pixels wide. The root's `viewBox` is `0 0 width height` in
/// pixels and fits every cell.
///
/// # Errors
/// [`io::ErrorKind::InvalidData`] for a non-finite number or zero axis in `r`;
/// [`io::ErrorKind::InvalidInput`] for bad options or a [`SvgLayout::OneLayer`] index
/// beyond the layers; otherwise the error of `w`.
pub fn write_svg<W: Write>(mut w: W, r: &SliceResult, o: &SvgOptions) -> io::Result<()> {
    super::check_result(r)?;
    o.validate()?;
    let frame = LayerFrame::from_axis(r.axis);
    let layers: Vec<&Layer> = match o.layout {
        SvgLayout::AllLayers => r.layers.iter().collect(),
        SvgLayout::OneLayer(i) => vec![r.layers.get(i).ok_or_else(|| {
            invalid_input(format!(
                "SVG layer {i} requested, but there are {} layers",
                r.layers.len()
            ))
        })?],
    };

    // One scale for all cells, from the (u, v) box of every layer's points.
    let [lo, hi] = uv_bounds(&frame, r).unwrap_or([[0.0; 2], [1.0; 2]]);
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let extent = if extent > 0.0 { extent } else { 1.0 };
    let s = o.cell_px / extent;
    let (draw_w, draw_h) = ((hi[0] - lo[0]) * s, (hi[1] - lo[1]) * s);
    let pitch_x = draw_w + 2.0 * o.margin_px;
    let pitch_y = draw_h + 2.0 * o.margin_px + o.label_px;
    let n = layers.len();
    let cols = o.columns.unwrap_or_else(|| ceil_sqrt(n)).clamp(1, n.max(1));
    let rows = n.div_ceil(cols).max(1);
    #[expect(clippy::cast_precision_loss, reason = "grid sizes are small")]
    let (width, height) = (cols as Real * pitch_x, rows as Real * pitch_y);
    let px = |x: Real| Fixed(x, PX);
    let d = o.decimals;

    writeln!(
        w,
        r#"<?xml version="1.0" encoding="UTF-8" standalone="no"?>"#
    )?;
    writeln!(
        w,
        r#"<svg xmlns="http://www.w3.org/2000/svg" version="1.1" width="{}" height="{}" viewBox="0 0 {} {}">"#,
        px(width),
        px(height),
        px(width),
        px(height)
    )?;
    writeln!(
        w,
        "<title>mlsslice: {n} of {} layers</title>",
        r.layers.len()
    )?;
    writeln!(
        w,
        "<desc>Contours in layer (u, v) coordinates, +v up. Blue: outer loops; red: holes; dashed orange: open contours.</desc>"
    )?;
    writeln!(
        w,
        r#"<rect x="0" y="0" width="{}" height="{}" fill="white"/>"#,
        px(width),
        px(height)
    )?;
    let stroke = Fixed(o.stroke_px / s, d.max(6));
    let dash = (
        Fixed(4.0 * o.stroke_px / s, d.max(6)),
        Fixed(3.0 * o.stroke_px / s, d.max(6)),
    );
    for (k, layer) in layers.iter().enumerate() {
        #[expect(clippy::cast_precision_loss, reason = "grid sizes are small")]
        let (x0, y0) = ((k % cols) as Real * pitch_x, (k / cols) as Real * pitch_y);
        writeln!(w, r#"<g id="layer-{}" class="layer">"#, layer.index)?;
        writeln!(
            w,
            r##"<rect x="{}" y="{}" width="{}" height="{}" fill="#fafafa" stroke="#cccccc" stroke-width="0.5"/>"##,
            px(x0 + 0.5 * o.margin_px),
            px(y0 + 0.5 * o.margin_px),
            px(pitch_x - o.margin_px),
            px(pitch_y - o.margin_px)
        )?;
        writeln!(
            w,
            r#"<text x="{}" y="{}" font-family="sans-serif" font-size="{}">layer {}: z {} to {}</text>"#,
            px(x0 + o.margin_px),
            px(y0 + o.margin_px + 0.75 * o.label_px),
            px(0.75 * o.label_px),
            layer.index,
            Fixed(layer.bottom, d),
            Fixed(layer.top, d)
        )?;
        // u ↦ s·u + e, v ↦ −s·v + f.
        let e = x0 + o.margin_px - s * lo[0];
        let f = y0 + o.margin_px + o.label_px + s * hi[1];
        writeln!(
            w,
            r#"<g transform="matrix({} 0 0 {} {} {})" fill="none" stroke-width="{stroke}" stroke-linejoin="round" stroke-linecap="round">"#,
            Fixed(s, 6),
            Fixed(-s, 6),
            Fixed(e, 6),
            Fixed(f, 6)
        )?;
        for c in &layer.contours {
            let (tag, class, colour) = match (c.closed, c.hole) {
                (true, false) => ("polygon", "outer", OUTER_COLOUR),
                (true, true) => ("polygon", "hole", HOLE_COLOUR),
                (false, _) => ("polyline", "open", OPEN_COLOUR),
            };
            write!(w, r#"<{tag} class="{class}" stroke="{colour}""#)?;
            if !c.closed {
                write!(w, r#" stroke-dasharray="{},{}""#, dash.0, dash.1)?;
            }
            write!(w, r#" points=""#)?;
            for (i, p) in contour_uv(&frame, c).iter().enumerate() {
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

fn ceil_sqrt(n: usize) -> usize {
    let mut k = 1;
    while k * k < n {
        k += 1;
    }
    k
}

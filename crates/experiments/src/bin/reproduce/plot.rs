//! Drawing helpers shared by the pictures: the canvas with its footer, equal-scale ranges,
//! bounding boxes, colours, and a named line series.

use mls_core::Real;
use plotters::coord::Shift;
use plotters::prelude::*;

/// A drawing area of an SVG picture.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// The font of every caption and footer.
pub(crate) const FONT: &str = "sans-serif";
/// Input points.
pub(crate) const GREEN: RGBColor = RGBColor(30, 150, 60);
/// Reference geometry (the mesh's section).
pub(crate) const GREY: RGBColor = RGBColor(150, 150, 150);
/// A second data series.
pub(crate) const ORANGE: RGBColor = RGBColor(230, 120, 0);
/// A second comparison series.
pub(crate) const PURPLE: RGBColor = RGBColor(130, 50, 160);
/// The MLS / closed-formula series.
pub(crate) const DARK_RED: RGBColor = RGBColor(200, 20, 20);
/// The comparison series (projection, circle fit).
pub(crate) const DARK_BLUE: RGBColor = RGBColor(20, 60, 200);

/// A named line series of a plot: its colour, whether it is drawn dashed (or hollow), and
/// its points.
pub(crate) struct Series {
    /// The legend's label.
    pub(crate) name: String,
    /// The line's and markers' colour.
    pub(crate) color: RGBColor,
    /// Dashed line (Fig. 8(c)) or hollow markers (Fig. 11).
    pub(crate) dashed: bool,
    /// (x, y) points.
    pub(crate) points: Vec<(Real, Real)>,
}

/// A picture of `size` with a white background and a footer of small text lines (the
/// command and parameters); returns the drawing area above the footer.
pub(crate) fn canvas<'a>(root: &Area<'a>, footer: &str) -> anyhow::Result<Area<'a>> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let lines = wrap(footer, (w as usize / 7).max(40));
    let footer_h = 16 * lines.len() as u32 + 8;
    let (main, foot) = root.split_vertically(h - footer_h);
    for (i, l) in lines.iter().enumerate() {
        foot.draw(&Text::new(
            l.clone(),
            (8, 4 + 16 * i as i32),
            (FONT, 12).into_font().color(&RGBColor(60, 60, 60)),
        ))?;
    }
    Ok(main)
}

/// Splits `text` at spaces into lines of at most `width` characters (longer words stand
/// alone).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Ranges around `bbox` ((x0, x1), (y0, y1)) with equal scale on a plot of `w × h` pixels.
pub(crate) fn equal_ranges(
    (x0, x1): (Real, Real),
    (y0, y1): (Real, Real),
    w: u32,
    h: u32,
    margin: Real,
) -> ((Real, Real), (Real, Real)) {
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (mut sx, mut sy) = ((x1 - x0) * (1.0 + margin), (y1 - y0) * (1.0 + margin));
    let aspect = Real::from(w) / Real::from(h);
    if sx / sy > aspect {
        sy = sx / aspect;
    } else {
        sx = sy * aspect;
    }
    (
        (cx - 0.5 * sx, cx + 0.5 * sx),
        (cy - 0.5 * sy, cy + 0.5 * sy),
    )
}

/// The bounding box ((x0, x1), (y0, y1)) of 2D points.
pub(crate) fn bbox2(pts: impl Iterator<Item = (Real, Real)>) -> ((Real, Real), (Real, Real)) {
    pts.fold(
        (
            (Real::INFINITY, Real::NEG_INFINITY),
            (Real::INFINITY, Real::NEG_INFINITY),
        ),
        |((a, b), (c, d)), (x, y)| ((a.min(x), b.max(x)), (c.min(y), d.max(y))),
    )
}

/// A diverging colour: blue (−1) – white (0) – red (+1).
pub(crate) fn diverging(t: Real) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let lerp = |a: u8, b: u8, s: Real| (Real::from(a) + (Real::from(b) - Real::from(a)) * s) as u8;
    if t < 0.0 {
        let s = -t;
        RGBColor(lerp(255, 30, s), lerp(255, 70, s), lerp(255, 200, s))
    } else {
        RGBColor(lerp(255, 200, t), lerp(255, 30, t), lerp(255, 30, t))
    }
}

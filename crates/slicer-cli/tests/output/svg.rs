use mls_slicer::{SvgLayout, SvgOptions, write_svg};
use roxmltree::{Document, Node};

use crate::fixture::{golden, sample, sample_contours, sample_with_nan};

const SVG_NS: &str = "http://www.w3.org/2000/svg";

fn nums(s: &str) -> Vec<f64> {
    s.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .map(|t| t.parse::<f64>().unwrap_or_else(|e| panic!("{t:?}: {e}")))
        .collect()
}

fn attr<'a>(n: Node<'a, '_>, name: &str) -> &'a str {
    n.attribute(name)
        .unwrap_or_else(|| panic!("<{}> lacks {name}", n.tag_name().name()))
}

/// `matrix(a b c d e f)` → the six numbers.
fn matrix(s: &str) -> [f64; 6] {
    let inner = s
        .strip_prefix("matrix(")
        .and_then(|t| t.strip_suffix(')'))
        .unwrap_or_else(|| panic!("not a matrix: {s}"));
    nums(inner).try_into().unwrap()
}

fn elements<'a, 'i>(n: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children().filter(Node::is_element)
}

/// Checks every layer group of an SVG against the sample's layers `which`.
fn check_svg(text: &str, which: &[usize]) {
    let doc = Document::parse(text).expect("strict XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.tag_name().namespace(), Some(SVG_NS));
    assert_eq!(attr(root, "version"), "1.1");
    let vb = nums(attr(root, "viewBox"));
    assert_eq!(vb[..2], [0.0, 0.0]);
    let (width, height) = (vb[2], vb[3]);
    assert_eq!(nums(attr(root, "width"))[0], width);
    assert_eq!(nums(attr(root, "height"))[0], height);

    let all = sample_contours();
    let groups: Vec<Node> = elements(root)
        .filter(|n| n.attribute("class") == Some("layer"))
        .collect();
    assert_eq!(groups.len(), which.len());
    let mut cells: Vec<[f64; 4]> = Vec::new();
    for (g, &li) in groups.iter().zip(which) {
        assert_eq!(attr(*g, "id"), format!("layer-{li}"));
        let kids: Vec<Node> = elements(*g).collect();
        assert_eq!(kids.len(), 3, "frame, label, geometry");
        let frame = kids[0];
        assert_eq!(frame.tag_name().name(), "rect");
        let cell = ["x", "y", "width", "height"].map(|a| nums(attr(frame, a))[0]);
        let label = kids[1];
        assert_eq!(label.tag_name().name(), "text");
        assert!(label.text().unwrap().starts_with(&format!("layer {li}:")));
        let geom = kids[2];
        let [a, b, c, d, e, f] = matrix(attr(geom, "transform"));
        assert!(a > 0.0 && b == 0.0 && c == 0.0, "no rotation");
        assert_eq!(d, -a, "uniform scale with v flipped so +v is up");

        let shapes: Vec<Node> = elements(geom).collect();
        let expected = &all[li];
        assert_eq!(shapes.len(), expected.len());
        for (s, (closed, hole, pts)) in shapes.iter().zip(expected) {
            let (tag, class) = match (closed, hole) {
                (true, false) => ("polygon", "outer"),
                (true, true) => ("polygon", "hole"),
                (false, _) => ("polyline", "open"),
            };
            assert_eq!(s.tag_name().name(), tag);
            assert_eq!(attr(*s, "class"), class);
            assert_eq!(s.has_attribute("stroke-dasharray"), !closed);
            let colour = attr(*s, "stroke");
            let fill = s
                .ancestors()
                .find_map(|n| n.attribute("fill"))
                .unwrap_or("black");
            assert_eq!(fill, "none");
            match class {
                "outer" => assert_eq!(colour, "#1f77b4"),
                "hole" => assert_eq!(colour, "#d62728"),
                _ => assert_eq!(colour, "#ff7f0e"),
            }
            let got = nums(attr(*s, "points"));
            assert_eq!(got.len(), 2 * pts.len());
            for (q, p) in got.chunks(2).zip(pts) {
                assert!((q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9);
                // The drawn point is inside the cell's frame and the viewBox.
                let (x, y) = (a * q[0] + e, d * q[1] + f);
                assert!(
                    x >= cell[0] && x <= cell[0] + cell[2],
                    "x {x} outside {cell:?}"
                );
                assert!(
                    y >= cell[1] && y <= cell[1] + cell[3],
                    "y {y} outside {cell:?}"
                );
                assert!((0.0..=width).contains(&x) && (0.0..=height).contains(&y));
            }
        }
        cells.push(cell);
    }
    // Cells do not overlap.
    for (i, p) in cells.iter().enumerate() {
        for q in &cells[i + 1..] {
            let apart = p[0] + p[2] <= q[0]
                || q[0] + q[2] <= p[0]
                || p[1] + p[3] <= q[1]
                || q[1] + q[3] <= p[1];
            assert!(apart, "{p:?} overlaps {q:?}");
        }
    }
}

#[test]
fn svg_of_all_layers_is_strict_xml_with_every_contour() {
    let mut buf = Vec::new();
    write_svg(&mut buf, &sample(), &SvgOptions::DEFAULT).unwrap();
    let text = String::from_utf8(buf).unwrap();
    check_svg(&text, &[0, 1, 2]);
    golden("sample.svg", &text);
}

#[test]
fn svg_of_one_layer_and_other_grids() {
    let mut buf = Vec::new();
    let o = SvgOptions::DEFAULT.with_layout(SvgLayout::OneLayer(1));
    write_svg(&mut buf, &sample(), &o).unwrap();
    check_svg(std::str::from_utf8(&buf).unwrap(), &[1]);

    for cols in [1, 2, 3, 7] {
        buf.clear();
        let o = SvgOptions::DEFAULT
            .with_columns(Some(cols))
            .with_cell_px(50.0);
        write_svg(&mut buf, &sample(), &o).unwrap();
        check_svg(std::str::from_utf8(&buf).unwrap(), &[0, 1, 2]);
    }
}

#[test]
fn svg_rejects_bad_requests() {
    let mut buf = Vec::new();
    let o = SvgOptions::DEFAULT.with_layout(SvgLayout::OneLayer(3));
    assert!(write_svg(&mut buf, &sample(), &o).is_err());
    assert!(write_svg(&mut buf, &sample_with_nan(), &SvgOptions::DEFAULT).is_err());
    let o = SvgOptions::DEFAULT.with_columns(Some(0));
    assert!(write_svg(&mut buf, &sample(), &o).is_err());
    assert!(buf.is_empty());
}

#[test]
fn svg_of_an_empty_result_is_valid() {
    let mut r = sample();
    r.layers.clear();
    let mut buf = Vec::new();
    write_svg(&mut buf, &r, &SvgOptions::DEFAULT).unwrap();
    check_svg(std::str::from_utf8(&buf).unwrap(), &[]);
}

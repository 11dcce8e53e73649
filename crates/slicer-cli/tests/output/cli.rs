//! A strict reader of CLI v2.0 files, written from the specification, and the tests that
//! use it on the writers' output.

use mls_core::Vec3;
use mls_slicer::{CliOptions, LayerFrame, SliceResult, write_cli_ascii, write_cli_binary};

use crate::fixture::{golden, sample, sample_on, sample_with_nan};

#[derive(Debug, Default)]
struct Header {
    binary: bool,
    units: f64,
    version: u32,
    label: (i64, String),
    date: Option<String>,
    dimension: [f64; 6],
    layers: usize,
}

#[derive(Debug, PartialEq)]
struct Polyline {
    id: i64,
    dir: i64,
    pts: Vec<[f64; 2]>,
}

#[derive(Debug)]
struct CliLayer {
    z: f64,
    polylines: Vec<Polyline>,
    /// Per `$$HATCHES` command: its id and segments `[x1, y1, x2, y2]`.
    hatches: Vec<(i64, Vec<[f64; 4]>)>,
}

#[derive(Debug)]
struct CliFile {
    header: Header,
    layers: Vec<CliLayer>,
}

fn reals(args: &str) -> Result<Vec<f64>, String> {
    args.split(',')
        .map(|s| s.trim().parse::<f64>().map_err(|e| format!("{s:?}: {e}")))
        .collect()
}

/// Parses the header lines between `$$HEADERSTART` and `$$HEADEREND` (exclusive).
fn parse_header(lines: &[&str]) -> Result<Header, String> {
    let mut h = Header::default();
    let (mut seen_mode, mut seen_units, mut seen_version, mut seen_layers) =
        (false, false, false, false);
    for line in lines {
        let line = line.trim_end_matches('\r');
        let rest = line
            .strip_prefix("$$")
            .ok_or_else(|| format!("header line without $$: {line:?}"))?;
        let (cmd, args) = rest.split_once('/').unwrap_or((rest, ""));
        match cmd {
            "ASCII" | "BINARY" if args.is_empty() && !seen_mode => {
                h.binary = cmd == "BINARY";
                seen_mode = true;
            }
            "UNITS" => {
                h.units = args.parse().map_err(|e| format!("UNITS {args:?}: {e}"))?;
                if h.units.is_nan() || h.units <= 0.0 {
                    return Err("UNITS must be positive".into());
                }
                seen_units = true;
            }
            "VERSION" => {
                h.version = args.parse().map_err(|e| format!("VERSION: {e}"))?;
                seen_version = true;
            }
            "LABEL" => {
                let (id, name) = args.split_once(',').ok_or("LABEL/id,text")?;
                h.label = (
                    id.parse().map_err(|e| format!("LABEL id: {e}"))?,
                    name.into(),
                );
            }
            "DATE" => {
                if args.len() != 6 || !args.bytes().all(|b| b.is_ascii_digit()) {
                    return Err(format!("DATE must be ddmmyy: {args:?}"));
                }
                h.date = Some(args.into());
            }
            "DIMENSION" => {
                let v = reals(args)?;
                h.dimension = v.try_into().map_err(|_| "DIMENSION needs 6 reals")?;
            }
            "LAYERS" => {
                h.layers = args.parse().map_err(|e| format!("LAYERS: {e}"))?;
                seen_layers = true;
            }
            _ => return Err(format!("unknown or repeated header command {line:?}")),
        }
    }
    if !(seen_mode && seen_units && seen_version && seen_layers) {
        return Err("header lacks ASCII/BINARY, UNITS, VERSION or LAYERS".into());
    }
    Ok(h)
}

/// Splits off the header: returns its lines and the bytes after `$$HEADEREND`.
fn split_header(bytes: &[u8]) -> Result<(Vec<String>, &[u8]), String> {
    const START: &[u8] = b"$$HEADERSTART";
    const END: &[u8] = b"$$HEADEREND";
    if !bytes.starts_with(START) {
        return Err("file must start with $$HEADERSTART".into());
    }
    let end = bytes
        .windows(END.len())
        .position(|w| w == END)
        .ok_or("no $$HEADEREND")?;
    let text = std::str::from_utf8(&bytes[START.len()..end]).map_err(|e| e.to_string())?;
    if !text.is_ascii() {
        return Err("header is not ASCII".into());
    }
    let lines = text
        .split('\n')
        .map(|l| l.trim_end_matches('\r'))
        .filter(|l| !l.is_empty())
        .map(str::to_owned)
        .collect();
    Ok((lines, &bytes[end + END.len()..]))
}

fn parse_ascii(text: &str) -> Result<CliFile, String> {
    let (header_lines, rest) = split_header(text.as_bytes())?;
    let refs: Vec<&str> = header_lines.iter().map(String::as_str).collect();
    let header = parse_header(&refs)?;
    if header.binary {
        return Err("expected $$ASCII".into());
    }
    let rest = std::str::from_utf8(rest).map_err(|e| e.to_string())?;
    let mut lines = rest.split('\n').map(|l| l.trim_end_matches('\r'));
    if lines.next() != Some("") {
        return Err("$$HEADEREND must end its line".into());
    }
    let mut lines = lines.skip_while(|l| l.is_empty());
    if lines.next() != Some("$$GEOMETRYSTART") {
        return Err("geometry must start with $$GEOMETRYSTART".into());
    }
    let mut layers: Vec<CliLayer> = Vec::new();
    let mut ended = false;
    for line in lines {
        if ended {
            if line.is_empty() {
                continue;
            }
            return Err(format!("text after $$GEOMETRYEND: {line:?}"));
        }
        if line == "$$GEOMETRYEND" {
            ended = true;
        } else if let Some(z) = line.strip_prefix("$$LAYER/") {
            let z = z.parse().map_err(|e| format!("LAYER {z:?}: {e}"))?;
            layers.push(CliLayer {
                z,
                polylines: Vec::new(),
                hatches: Vec::new(),
            });
        } else if let Some(args) = line.strip_prefix("$$HATCHES/") {
            let v = reals(args)?;
            let (Some(&id), Some(&n)) = (v.first(), v.get(1)) else {
                return Err(format!("HATCHES needs id,n: {line:?}"));
            };
            if id.fract() != 0.0 || n.fract() != 0.0 || n < 0.0 {
                return Err(format!("HATCHES id/n must be integers: {line:?}"));
            }
            let n = n as usize;
            if v.len() != 2 + 4 * n {
                return Err(format!(
                    "HATCHES says {n} segments, has {} numbers",
                    v.len() - 2
                ));
            }
            let segs = v[2..].chunks(4).map(|c| [c[0], c[1], c[2], c[3]]).collect();
            layers
                .last_mut()
                .ok_or("HATCHES before any LAYER")?
                .hatches
                .push((id as i64, segs));
        } else if let Some(args) = line.strip_prefix("$$POLYLINE/") {
            let v = reals(args)?;
            let [id, dir, n] = [v.first(), v.get(1), v.get(2)].map(Option::<&f64>::copied);
            let (Some(id), Some(dir), Some(n)) = (id, dir, n) else {
                return Err(format!("POLYLINE needs id,dir,n: {line:?}"));
            };
            for x in [id, dir, n] {
                if x.fract() != 0.0 || x < 0.0 {
                    return Err(format!("POLYLINE id/dir/n must be integers: {line:?}"));
                }
            }
            let n = n as usize;
            if v.len() != 3 + 2 * n {
                return Err(format!(
                    "POLYLINE says {n} points, has {} numbers",
                    v.len() - 3
                ));
            }
            let pts = v[3..].chunks(2).map(|c| [c[0], c[1]]).collect();
            layers
                .last_mut()
                .ok_or("POLYLINE before any LAYER")?
                .polylines
                .push(Polyline {
                    id: id as i64,
                    dir: dir as i64,
                    pts,
                });
        } else {
            return Err(format!("unknown geometry line {line:?}"));
        }
    }
    if !ended {
        return Err("no $$GEOMETRYEND".into());
    }
    Ok(CliFile { header, layers })
}

/// A cursor over little-endian binary data.
struct Le<'a>(&'a [u8]);

impl Le<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        if self.0.len() < N {
            return Err(format!(
                "truncated: needed {N} bytes, {} left",
                self.0.len()
            ));
        }
        let (head, tail) = self.0.split_at(N);
        self.0 = tail;
        Ok(head.try_into().unwrap())
    }
    fn u16(&mut self) -> Result<u16, String> {
        self.take().map(u16::from_le_bytes)
    }
    fn i32(&mut self) -> Result<i32, String> {
        self.take().map(i32::from_le_bytes)
    }
    fn f32(&mut self) -> Result<f32, String> {
        self.take().map(f32::from_le_bytes)
    }
}

fn parse_binary(bytes: &[u8]) -> Result<CliFile, String> {
    let (header_lines, rest) = split_header(bytes)?;
    let refs: Vec<&str> = header_lines.iter().map(String::as_str).collect();
    let header = parse_header(&refs)?;
    if !header.binary {
        return Err("expected $$BINARY".into());
    }
    let mut r = Le(rest);
    let mut layers: Vec<CliLayer> = Vec::new();
    while !r.0.is_empty() {
        match r.u16()? {
            127 => layers.push(CliLayer {
                z: f64::from(r.f32()?),
                polylines: Vec::new(),
                hatches: Vec::new(),
            }),
            132 => {
                let (id, n) = (r.i32()?, r.i32()?);
                let n = usize::try_from(n).map_err(|_| "negative hatch count")?;
                let mut segs = Vec::with_capacity(n);
                for _ in 0..n {
                    segs.push([
                        f64::from(r.f32()?),
                        f64::from(r.f32()?),
                        f64::from(r.f32()?),
                        f64::from(r.f32()?),
                    ]);
                }
                layers
                    .last_mut()
                    .ok_or("hatches before any layer")?
                    .hatches
                    .push((id.into(), segs));
            }
            130 => {
                let (id, dir, n) = (r.i32()?, r.i32()?, r.i32()?);
                let n = usize::try_from(n).map_err(|_| "negative point count")?;
                let mut pts = Vec::with_capacity(n);
                for _ in 0..n {
                    pts.push([f64::from(r.f32()?), f64::from(r.f32()?)]);
                }
                layers
                    .last_mut()
                    .ok_or("polyline before any layer")?
                    .polylines
                    .push(Polyline {
                        id: id.into(),
                        dir: dir.into(),
                        pts,
                    });
            }
            other => return Err(format!("unknown binary command {other}")),
        }
    }
    Ok(CliFile { header, layers })
}

/// Checks a parsed file against the result it was written from.
fn check_against(f: &CliFile, r: &SliceResult, units: f64, tol: f64) {
    let frame = LayerFrame::from_axis(r.axis);
    let h = &f.header;
    assert_eq!(h.version, 200);
    assert_eq!(h.units, units);
    assert_eq!(h.label, (1, "part1".to_owned()));
    assert_eq!(h.layers, r.layers.len());
    assert_eq!(f.layers.len(), r.layers.len());

    // $$DIMENSION: the box in mm.
    let uv: Vec<[f64; 2]> = r
        .layers
        .iter()
        .flat_map(|l| &l.contours)
        .flat_map(|c| &c.points)
        .map(|&p| frame.to_layer(p))
        .collect();
    let min = |k: usize| uv.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
    let max = |k: usize| uv.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max);
    let want = [
        min(0),
        min(1),
        r.layers[0].bottom,
        max(0),
        max(1),
        r.layers.last().unwrap().top,
    ];
    for (got, want) in h.dimension.iter().zip(want) {
        assert!(
            (got - want * units).abs() < 1e-6,
            "dimension {got} vs {want}×{units}"
        );
    }

    for (fl, l) in f.layers.iter().zip(&r.layers) {
        assert!(
            (fl.z - l.top).abs() <= tol * l.top.abs().max(1.0),
            "layer z"
        );
        assert_eq!(fl.polylines.len(), l.contours.len());
        for (pl, c) in fl.polylines.iter().zip(&l.contours) {
            assert_eq!(pl.id, 1);
            let expected_dir = match (c.closed, c.hole) {
                (false, _) => 2,
                (true, false) => 1, // counter-clockwise
                (true, true) => 0,  // clockwise
            };
            assert_eq!(pl.dir, expected_dir, "direction of {c:?}");
            let mut want: Vec<[f64; 2]> = c.points.iter().map(|&p| frame.to_layer(p)).collect();
            if c.closed {
                assert_eq!(
                    pl.pts.first(),
                    pl.pts.last(),
                    "closed polylines repeat the start"
                );
                want.push(want[0]);
            }
            assert_eq!(pl.pts.len(), want.len());
            for (a, b) in pl.pts.iter().zip(&want) {
                for k in 0..2 {
                    assert!(
                        (a[k] - b[k]).abs() <= tol * b[k].abs().max(1.0),
                        "{a:?} vs {b:?}"
                    );
                }
            }
        }
    }
}

fn hex_dump(bytes: &[u8]) -> String {
    let mut s = String::new();
    for chunk in bytes.chunks(16) {
        let hex: Vec<String> = chunk.iter().map(|b| format!("{b:02x}")).collect();
        s.push_str(&hex.join(" "));
        s.push('\n');
    }
    s
}

#[test]
fn ascii_cli_reads_back_strictly() {
    let r = sample();
    let mut buf = Vec::new();
    write_cli_ascii(&mut buf, &r, &CliOptions::DEFAULT).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let f = parse_ascii(&text).unwrap();
    check_against(&f, &r, 1.0, 5e-7);
    assert_eq!(f.header.date, None);
    golden("sample.cli", &text);
}

#[test]
fn binary_cli_reads_back_strictly() {
    let r = sample();
    let mut buf = Vec::new();
    write_cli_binary(&mut buf, &r, &CliOptions::DEFAULT).unwrap();
    let f = parse_binary(&buf).unwrap();
    check_against(&f, &r, 1.0, 1e-7);
    // The header is the ASCII one but for the mode line.
    let mut ascii = Vec::new();
    write_cli_ascii(&mut ascii, &r, &CliOptions::DEFAULT).unwrap();
    let ascii = String::from_utf8(ascii).unwrap();
    let header_len = buf.windows(11).position(|w| w == b"$$HEADEREND").unwrap() + 11;
    let bin_header = std::str::from_utf8(&buf[..header_len]).unwrap();
    let ascii_header = &ascii[..ascii.find("$$HEADEREND\n").unwrap() + 12];
    assert_eq!(
        format!("{}\n", bin_header.replace("$$BINARY", "$$ASCII")),
        ascii_header
    );
    golden("sample.clib.hex", &hex_dump(&buf));
}

#[test]
fn cli_uses_layer_frame_coordinates_units_and_date() {
    // Axis x: layer coordinates are (y, z), heights are x; input in 0.01 mm units.
    let r = sample_on(Vec3::X, 2.0);
    let o = CliOptions::DEFAULT
        .with_units_mm(0.01)
        .with_date(Some((4, 5, 2013)));
    let mut buf = Vec::new();
    write_cli_ascii(&mut buf, &r, &o).unwrap();
    let f = parse_ascii(std::str::from_utf8(&buf).unwrap()).unwrap();
    check_against(&f, &r, 0.01, 5e-7);
    assert_eq!(f.header.date.as_deref(), Some("040513"));
    assert_eq!(f.layers[0].z, 2.25);
    assert_eq!(f.layers[0].polylines[0].pts[1], [10.0, 0.0]);
    let mut bin = Vec::new();
    write_cli_binary(&mut bin, &r, &o).unwrap();
    check_against(&parse_binary(&bin).unwrap(), &r, 0.01, 1e-7);
}

#[test]
fn cli_direction_follows_the_geometry() {
    // A "hole" drawn counter-clockwise is written as counter-clockwise.
    let mut r = sample();
    r.layers[0].contours[1].points.reverse();
    let mut buf = Vec::new();
    write_cli_ascii(&mut buf, &r, &CliOptions::DEFAULT).unwrap();
    let f = parse_ascii(std::str::from_utf8(&buf).unwrap()).unwrap();
    assert_eq!(f.layers[0].polylines[1].dir, 1);
}

#[test]
fn cli_rejects_bad_data_and_options() {
    let mut buf = Vec::new();
    assert!(write_cli_ascii(&mut buf, &sample_with_nan(), &CliOptions::DEFAULT).is_err());
    assert!(write_cli_binary(&mut buf, &sample_with_nan(), &CliOptions::DEFAULT).is_err());
    assert!(buf.is_empty());
    let bad_units = CliOptions::DEFAULT.with_units_mm(0.0);
    assert!(write_cli_ascii(&mut buf, &sample(), &bad_units).is_err());
    let bad_label = CliOptions::DEFAULT.with_label_name("a,b");
    assert!(write_cli_ascii(&mut buf, &sample(), &bad_label).is_err());
    let mut huge = sample();
    huge.layers[0].contours[0].points[0].x = 1e300;
    assert!(write_cli_binary(&mut Vec::new(), &huge, &CliOptions::DEFAULT).is_err());
}

#[test]
fn the_strict_reader_rejects_broken_files() {
    let mut buf = Vec::new();
    write_cli_ascii(&mut buf, &sample(), &CliOptions::DEFAULT).unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert!(parse_ascii(&text.replace("$$POLYLINE/1,1,5,", "$$POLYLINE/1,1,6,")).is_err());
    assert!(parse_ascii(&text.replace("$$GEOMETRYEND\n", "")).is_err());
    assert!(parse_ascii(&text.replace("$$VERSION/200\n", "")).is_err());
    let mut bin = Vec::new();
    write_cli_binary(&mut bin, &sample(), &CliOptions::DEFAULT).unwrap();
    assert!(parse_binary(&bin[..bin.len() - 2]).is_err());
}

/// SLM toolpaths of the sample (mm): compensated contours and hatches.
fn slm_toolpaths() -> mls_slicer::Toolpaths {
    let settings = mls_slicer::SliceSettings::default().with_process(mls_slicer::ProcessKind::Slm);
    let mut opts = settings.resolve_for(0.75, 0.1).unwrap();
    if let mls_slicer::ProcessOptions::Slm(o) = &mut opts.process {
        o.hatch_spacing = 0.5;
    }
    mls_slicer::toolpaths(&sample(), &opts.process, 1.0).unwrap()
}

/// Checks a parsed file against toolpaths: one polyline per contour or open line, one
/// hatch command per run of hatches, every number within `tol`.
fn check_toolpaths_file(f: &CliFile, t: &mls_slicer::Toolpaths, tol: f64) {
    use mls_slicer::PathRole;
    assert_eq!(f.header.units, 1.0, "toolpaths are in mm");
    assert_eq!(f.layers.len(), t.layers.len());
    for (fl, l) in f.layers.iter().zip(&t.layers) {
        assert!((fl.z - l.top).abs() <= tol, "z {} vs {}", fl.z, l.top);
        let lines: Vec<_> = l
            .paths
            .iter()
            .filter(|p| p.role != PathRole::Hatch)
            .collect();
        assert_eq!(fl.polylines.len(), lines.len());
        for (pl, p) in fl.polylines.iter().zip(&lines) {
            let mut want = p.points.clone();
            if p.closed {
                want.push(want[0]);
                let area: f64 = want
                    .windows(2)
                    .map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1])
                    .sum();
                assert_eq!(pl.dir, i64::from(area > 0.0));
            } else {
                assert_eq!(pl.dir, 2);
            }
            assert_eq!(pl.pts.len(), want.len());
            for (a, b) in pl.pts.iter().zip(&want) {
                assert!((a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol);
            }
        }
        let hatches: Vec<_> = l
            .paths
            .iter()
            .filter(|p| p.role == PathRole::Hatch)
            .collect();
        let read: Vec<[f64; 4]> = fl
            .hatches
            .iter()
            .flat_map(|(_, s)| s.iter().copied())
            .collect();
        assert_eq!(read.len(), hatches.len());
        for (a, h) in read.iter().zip(&hatches) {
            let want = [
                h.points[0][0],
                h.points[0][1],
                h.points[1][0],
                h.points[1][1],
            ];
            for k in 0..4 {
                assert!((a[k] - want[k]).abs() <= tol, "{a:?} vs {want:?}");
            }
        }
    }
}

#[test]
fn slm_contours_and_hatches_read_back_in_both_forms() {
    let t = slm_toolpaths();
    assert!(t.stats.hatches > 50, "{:?}", t.stats);
    let mut ascii = Vec::new();
    mls_slicer::write_toolpaths_cli_ascii(&mut ascii, &t, &CliOptions::default()).unwrap();
    let text = String::from_utf8(ascii).unwrap();
    assert!(text.contains("$$HATCHES/1,"));
    let f = parse_ascii(&text).unwrap();
    check_toolpaths_file(&f, &t, 1e-6);
    let mut binary = Vec::new();
    mls_slicer::write_toolpaths_cli_binary(&mut binary, &t, &CliOptions::default()).unwrap();
    let f = parse_binary(&binary).unwrap();
    check_toolpaths_file(&f, &t, 1e-5);
    // The hatches turn by the rotation from layer to layer.
    let dir = |l: &mls_slicer::process::LayerToolpaths| {
        let h = l
            .paths
            .iter()
            .find(|p| p.role == mls_slicer::PathRole::Hatch)
            .unwrap();
        let (a, b) = (h.points[0], h.points[1]);
        (b[1] - a[1])
            .atan2(b[0] - a[0])
            .to_degrees()
            .rem_euclid(180.0)
    };
    let turn = (dir(&t.layers[1]) - dir(&t.layers[0])).rem_euclid(180.0);
    assert!((turn - 67.0).abs() < 1e-6, "{turn}");
}

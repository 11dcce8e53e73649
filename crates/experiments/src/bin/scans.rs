//! The Stanford bunny's raw range scans, merged by `bun.conf` and sliced, against the
//! reconstruction mesh `bun_zipper.ply`.
//!
//! Run: `cargo run --release -p mlsslice-experiments --bin scans` (about a minute on 2
//! cores).
//! Prints Markdown: (a) how far each aligned scan lies from the mesh, with the reader's
//! quaternion convention and with the other one; (b) slicing the merged scans (with the
//! defaults, `--outliers`, and choices of h) next to slicing the mesh's vertices, each
//! through the `mlsslice` command line, with contour points measured against the mesh.
//! Skips with a message when `../shared/data/real/stanford_bunny` is absent.

use std::path::Path;

use anyhow::Context as _;
use mls_core::{Real, Vec3};
use mlsslice_experiments::{
    BUNNY_DATA as DATA, BUNNY_HOLE_BANDS, CliRun, Mesh, quantile, slice_as_cli,
    write_conjugated_conf,
};
use serde_json::Value;

fn main() -> anyhow::Result<()> {
    let data = Path::new(DATA);
    if !data.is_dir() {
        println!("_Skipped: {DATA} is absent._");
        return Ok(());
    }
    let mesh = Mesh::read_ascii_ply(&data.join("reconstruction/bun_zipper.ply"))?;
    alignment_table(data, &mesh)?;
    slicing_table(data, &mesh)
}

/// (scan name, point count) in the order of `bun.conf`.
fn scans(conf: &Path) -> anyhow::Result<Vec<(String, usize)>> {
    let dir = conf.parent().context("bun.conf has no directory")?;
    let mut out = Vec::new();
    for l in std::fs::read_to_string(conf)?.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if let ["bmesh", name, ..] = w.as_slice() {
            let n = mls_core::read_cloud(&dir.join(name))?.len();
            out.push(((*name).to_string(), n));
        }
    }
    Ok(out)
}

/// Distances are searched up to this (10 mm); farther ones are reported as "≥ 10".
const CAP: Real = 0.01;

fn sorted_distances(mesh: &Mesh, pts: &[Vec3]) -> Vec<Real> {
    let mut d: Vec<Real> = pts.iter().map(|p| mesh.distance_within(*p, CAP)).collect();
    d.sort_by(Real::total_cmp);
    d
}

fn mm(x: Real) -> String {
    if x >= CAP {
        "≥ 10".to_string()
    } else {
        format!("{:.3}", x * 1000.0)
    }
}

/// The largest of the ascending distances `d`, or NaN if there are none.
fn last(d: &[Real]) -> Real {
    d.last().copied().unwrap_or(Real::NAN)
}

fn alignment_table(data: &Path, mesh: &Mesh) -> anyhow::Result<()> {
    let conf = data.join("range_scans/bun.conf");
    let tmp = tempfile::tempdir()?;
    let wrong = tmp.path().join("conjugated.conf");
    write_conjugated_conf(&conf, &wrong)?;
    let merged = mls_core::read_cloud(&conf)?;
    let other = mls_core::read_cloud(&wrong)?;
    println!("## (a) Aligning the range scans\n");
    println!(
        "`mls_core::read_cloud(\"…/range_scans/bun.conf\")` reads the ten scans and moves each \
         by its `bmesh` transform, p' = R(q)ᵀ·p + t ({} points in all). Distance: exact \
         point-to-triangle distance from every point to `bun_zipper.ply` ({} triangles, in \
         bun000's frame), in mm. The other column reads the same file with every quaternion \
         conjugated, i.e. p' = R(q)·p + t.\n",
        merged.len(),
        mesh.len()
    );
    println!(
        "| scan | points | median | 95th pct | max | median, R(q)·p + t | 95th pct, R(q)·p + t |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mut start = 0;
    let mut all = Vec::new();
    for (name, n) in scans(&conf)? {
        let range = start..start + n;
        let (Some(these), Some(those)) = (
            merged.positions.get(range.clone()),
            other.positions.get(range),
        ) else {
            anyhow::bail!("{name}: the merged cloud has fewer points than the scans");
        };
        let d = sorted_distances(mesh, these);
        let w = sorted_distances(mesh, those);
        println!(
            "| {name} | {n} | {} | {} | {} | {} | {} |",
            mm(quantile(&d, 0.5)),
            mm(quantile(&d, 0.95)),
            mm(last(&d)),
            mm(quantile(&w, 0.5)),
            mm(quantile(&w, 0.95)),
        );
        all.extend(d);
        start += n;
    }
    all.sort_by(Real::total_cmp);
    let w = sorted_distances(mesh, &other.positions);
    println!(
        "| **all** | {} | {} | {} | {} | {} | {} |\n",
        all.len(),
        mm(quantile(&all, 0.5)),
        mm(quantile(&all, 0.95)),
        mm(last(&all)),
        mm(quantile(&w, 0.5)),
        mm(quantile(&w, 0.95)),
    );
    let far = all.iter().filter(|&&d| d > 0.002).count();
    println!(
        "Points farther than 2 mm from the mesh: {far} ({:.2}%): parts of the scans the \
         reconstruction left out (the support under the base, stray returns).\n",
        100.0 * far as Real / all.len() as Real
    );
    Ok(())
}

/// One slicing run through the command line, measured.
struct Run {
    name: String,
    command: String,
    json: Value,
}

fn run_cli(name: &str, input: &Path, extra: &[&str]) -> anyhow::Result<Run> {
    let flag = |name: &str| extra.iter().position(|e| *e == name);
    let value = |name: &str| -> anyhow::Result<Option<Real>> {
        flag(name)
            .map(|i| {
                let text = extra
                    .get(i + 1)
                    .with_context(|| format!("{name} needs a value"))?;
                text.parse::<Real>()
                    .with_context(|| format!("{name} {text:?} is not a number"))
            })
            .transpose()
    };
    let run = CliRun {
        outliers: flag("--outliers").is_some(),
        h: value("--h")?,
        close_gaps: value("--close-gaps")?,
        surface: None,
        settings: None,
    };
    let json = serde_json::to_value(slice_as_cli(input, Vec3::Y, &run)?)?;
    let short = input
        .strip_prefix(DATA)
        .unwrap_or(input)
        .display()
        .to_string();
    let mut command = format!("mlsslice slice {short} --axis 0,1,0");
    for e in extra {
        command.push(' ');
        command.push_str(e);
    }
    Ok(Run {
        name: name.to_string(),
        command,
        json,
    })
}

/// A number in the run's JSON.
fn number(v: &Value) -> anyhow::Result<Real> {
    v.as_f64().with_context(|| format!("not a number: {v}"))
}

/// An array in the run's JSON.
fn array(v: &Value) -> anyhow::Result<&Vec<Value>> {
    v.as_array().with_context(|| format!("not an array: {v}"))
}

fn slicing_table(data: &Path, mesh: &Mesh) -> anyhow::Result<()> {
    let conf = data.join("range_scans/bun.conf");
    let zipper = data.join("reconstruction/bun_zipper.ply");
    let runs = [
        run_cli("mesh vertices", &zipper, &[])?,
        run_cli("merged scans", &conf, &[])?,
        run_cli("merged, --outliers", &conf, &["--outliers"])?,
        run_cli(
            "merged, --close-gaps 2e-3",
            &conf,
            &["--close-gaps", "0.002"],
        )?,
        run_cli(
            "merged, --outliers, h 4e-3",
            &conf,
            &["--outliers", "--h", "0.004"],
        )?,
    ];
    println!("## (b) Slicing the merged scans\n");
    println!(
        "Each row is one `mlsslice slice … --axis 0,1,0 -o out.json` (command below the \
         table); default cusp (0.5% of the height), chord δ/2, automatic h unless given. \
         Distances from every contour point to `bun_zipper.ply` in mm and in units of the \
         run's h. Open contours are classed by their layer's height y: in the base's hole \
         bands (y ∈ [0.033, 0.0396] and [0.0558, 0.0592], the mesh's boundary loops), within h \
         of them, or elsewhere. Seconds: the run's own total (read + surface + samples + plan \
         + contours + write) on 2 shared cores.\n"
    );
    println!(
        "| input | points | h (mm) | layers | contours | closed | open | open in/near holes | open elsewhere | median (mm) | 95th pct | max | median/h | 95th/h | max/h | seconds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut notes = Vec::new();
    for r in &runs {
        let j = &r.json;
        let h = number(&j["params"]["h"])?;
        let mut pts = Vec::new();
        let (mut contours, mut open, mut near, mut elsewhere) = (0, 0, 0, 0);
        let mut open_heights = Vec::new();
        for l in array(&j["layers"])? {
            let y = number(&l["slice_height"])?;
            for c in array(&l["contours"])? {
                contours += 1;
                for p in array(&c["points"])? {
                    let v = array(p)?
                        .iter()
                        .map(number)
                        .collect::<anyhow::Result<Vec<Real>>>()?;
                    let &[px, py, pz] = v.as_slice() else {
                        anyhow::bail!("a contour point without three coordinates: {p}");
                    };
                    pts.push(Vec3::new(px, py, pz));
                }
                let closed = c["closed"].as_bool().context("`closed` is not a boolean")?;
                if !closed {
                    open += 1;
                    open_heights.push(y);
                    if BUNNY_HOLE_BANDS
                        .iter()
                        .any(|&(a, b)| y >= a - h && y <= b + h)
                    {
                        near += 1;
                    } else {
                        elsewhere += 1;
                    }
                }
            }
        }
        let d = sorted_distances(mesh, &pts);
        let (med, p95, max) = (quantile(&d, 0.5), quantile(&d, 0.95), last(&d));
        println!(
            "| {} | {} | {:.3} | {} | {contours} | {} | {open} | {near} | {elsewhere} | {} | {} | {} | {:.3} | {:.3} | {:.2} | {:.2} |",
            r.name,
            j["stats"]["points_in"],
            h * 1000.0,
            array(&j["layers"])?.len(),
            contours - open,
            mm(med),
            mm(p95),
            mm(max),
            med / h,
            p95 / h,
            max / h,
            number(&j["stats"]["seconds"]["total"])?,
        );
        let hs: Vec<String> = open_heights.iter().map(|y| format!("{y:.4}")).collect();
        notes.push(format!(
            "- {}: `{}`; open contours at y = {}",
            r.name,
            r.command,
            if hs.is_empty() {
                "none".to_string()
            } else {
                hs.join(", ")
            }
        ));
    }
    println!();
    for n in notes {
        println!("{n}");
    }
    println!();
    Ok(())
}

//! The Stanford bunny's raw range scans, merged by `bun.conf` and sliced, against the
//! reconstruction mesh `bun_zipper.ply`.
//!
//! Run: `cargo run --release -p slicer-cli --example scans` (about a minute on 2 cores).
//! Prints Markdown: (a) how far each aligned scan lies from the mesh, with the reader's
//! quaternion convention and with the other one; (b) slicing the merged scans (with the
//! defaults, `--outliers`, and choices of h) next to slicing the mesh's vertices, each
//! through the `mlsslice` command line, with contour points measured against the mesh.
//! Skips with a message when `../shared/data/real/stanford_bunny` is absent.
#![allow(clippy::unwrap_used, clippy::print_stdout)]

#[allow(dead_code)]
#[path = "../tests/accuracy/measure.rs"]
mod measure;

use std::path::Path;

use measure::{BUNNY_HOLE_BANDS, Mesh, quantile};
use mls_core::{Real, Vec3};

const DATA: &str = "/work/shared/data/real/stanford_bunny";

fn main() {
    let data = Path::new(DATA);
    if !data.is_dir() {
        println!("_Skipped: {DATA} is absent._");
        return;
    }
    let mesh = Mesh::read_ascii_ply(&data.join("reconstruction/bun_zipper.ply"));
    alignment_table(data, &mesh);
    slicing_table(data, &mesh);
}

/// (scan name, point count) in the order of `bun.conf`.
fn scans(conf: &Path) -> Vec<(String, usize)> {
    let dir = conf.parent().unwrap();
    std::fs::read_to_string(conf)
        .unwrap()
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.first() == Some(&"bmesh")).then(|| {
                let n = mls_core::read_cloud(&dir.join(w[1])).unwrap().len();
                (w[1].to_string(), n)
            })
        })
        .collect()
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

fn alignment_table(data: &Path, mesh: &Mesh) {
    let conf = data.join("range_scans/bun.conf");
    let tmp = tempfile::tempdir().unwrap();
    let wrong = tmp.path().join("conjugated.conf");
    measure::write_conjugated_conf(&conf, &wrong);
    let merged = mls_core::read_cloud(&conf).unwrap();
    let other = mls_core::read_cloud(&wrong).unwrap();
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
    for (name, n) in scans(&conf) {
        let d = sorted_distances(mesh, &merged.positions[start..start + n]);
        let w = sorted_distances(mesh, &other.positions[start..start + n]);
        println!(
            "| {name} | {n} | {} | {} | {} | {} | {} |",
            mm(quantile(&d, 0.5)),
            mm(quantile(&d, 0.95)),
            mm(*d.last().unwrap()),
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
        mm(*all.last().unwrap()),
        mm(quantile(&w, 0.5)),
        mm(quantile(&w, 0.95)),
    );
    let far = all.iter().filter(|&&d| d > 0.002).count();
    println!(
        "Points farther than 2 mm from the mesh: {far} ({:.2}%): parts of the scans the \
         reconstruction left out (the support under the base, stray returns).\n",
        100.0 * far as Real / all.len() as Real
    );
}

/// One slicing run through the command line, measured.
struct Run {
    name: String,
    command: String,
    json: serde_json::Value,
}

/// What `mlsslice slice INPUT --axis 0,1,0 EXTRA -o out.json` does, through the library:
/// read (dropping outliers for `--outliers`), build the surface (h from `--h`, else
/// automatic), slice with the defaults for the part (`--close-gaps` bridged), and the JSON
/// document with every stage's time.
fn slice_like_cli(input: &Path, extra: &[&str]) -> serde_json::Value {
    let flag = |name: &str| extra.iter().position(|e| *e == name);
    let value = |name: &str| flag(name).and_then(|i| extra.get(i + 1)?.parse::<f64>().ok());
    let started = std::time::Instant::now();
    let mut cloud = mls_core::read_cloud(input).unwrap();
    if flag("--outliers").is_some() {
        cloud = mls_core::remove_outliers(&cloud, &mls_core::OutlierFilter::default())
            .unwrap()
            .0;
    }
    let read = started.elapsed().as_secs_f64();
    let points_in = cloud.len();
    let t = std::time::Instant::now();
    let mut surface_opts = mls_core::SurfaceOptions::default();
    if let Some(h) = value("--h") {
        surface_opts = surface_opts.with_h(h);
    }
    let surface = mls_core::MlsSurface::new(cloud, &surface_opts).unwrap();
    let surface_seconds = t.elapsed().as_secs_f64();
    let mut settings = slicer_cli::SliceSettings::default().with_axis(Vec3::Y);
    if let Some(gap) = value("--close-gaps") {
        settings.close_gaps = gap;
    }
    let opts = settings.resolve(&surface).unwrap();
    let (mut result, _) = slicer_cli::slice(&surface, &opts, &slicer_cli::Silent).unwrap();
    result.stats.points_in = points_in;
    result.stats.seconds.read = Some(read);
    result.stats.seconds.surface = Some(surface_seconds);
    let t = std::time::Instant::now();
    let mut text = Vec::new();
    slicer_cli::write_json(&mut text, &result).unwrap();
    result.stats.seconds.write = Some(t.elapsed().as_secs_f64());
    result.stats.seconds.total = Some(started.elapsed().as_secs_f64());
    serde_json::to_value(&result).unwrap()
}

fn run_cli(name: &str, input: &Path, extra: &[&str]) -> Run {
    let json = slice_like_cli(input, extra);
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
    Run {
        name: name.to_string(),
        command,
        json,
    }
}

fn slicing_table(data: &Path, mesh: &Mesh) {
    let conf = data.join("range_scans/bun.conf");
    let zipper = data.join("reconstruction/bun_zipper.ply");
    let runs = [
        run_cli("mesh vertices", &zipper, &[]),
        run_cli("merged scans", &conf, &[]),
        run_cli("merged, --outliers", &conf, &["--outliers"]),
        run_cli(
            "merged, --close-gaps 2e-3",
            &conf,
            &["--close-gaps", "0.002"],
        ),
        run_cli(
            "merged, --outliers, h 4e-3",
            &conf,
            &["--outliers", "--h", "0.004"],
        ),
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
        let h = j["params"]["h"].as_f64().unwrap();
        let mut pts = Vec::new();
        let (mut contours, mut open, mut near, mut elsewhere) = (0, 0, 0, 0);
        let mut open_heights = Vec::new();
        for l in j["layers"].as_array().unwrap() {
            let y = l["slice_height"].as_f64().unwrap();
            for c in l["contours"].as_array().unwrap() {
                contours += 1;
                for p in c["points"].as_array().unwrap() {
                    let v: Vec<Real> = p
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect();
                    pts.push(Vec3::new(v[0], v[1], v[2]));
                }
                if !c["closed"].as_bool().unwrap() {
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
        let (med, p95, max) = (quantile(&d, 0.5), quantile(&d, 0.95), *d.last().unwrap());
        println!(
            "| {} | {} | {:.3} | {} | {contours} | {} | {open} | {near} | {elsewhere} | {} | {} | {} | {:.3} | {:.3} | {:.2} | {:.2} |",
            r.name,
            j["stats"]["points_in"],
            h * 1000.0,
            j["layers"].as_array().unwrap().len(),
            contours - open,
            mm(med),
            mm(p95),
            mm(max),
            med / h,
            p95 / h,
            max / h,
            j["stats"]["seconds"]["total"].as_f64().unwrap(),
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
}

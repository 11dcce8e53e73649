//! Merges the Stanford bunny's range scans into one cloud, by the transforms of `bun.conf`
//! (a stand-in until mls-core reads `.conf` files itself), for the viewer's frame-time
//! measurement on 360 000 points:
//!
//! ```sh
//! cargo run -p mlsslice-viewer --example merge_scans -- \
//!     ../shared/data/real/stanford_bunny/range_scans/bun.conf /tmp/bunny-merged.ply
//! ```
//! Each `bmesh FILE tx ty tz qx qy qz qw` line places FILE's points at `q⁻¹·p + t` (the
//! inverse rotation: with it the merged scans match `bun_zipper.ply`'s bounding box; with
//! `q·p + t` they spread over twice its size).

use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result, bail};
use mls_core::glam::DQuat;
use mls_core::{PlyEncoding, PointCloud, Vec3};

/// Reads a `.conf` and merges its scans (positions only).
fn merge(conf: &Path) -> Result<PointCloud> {
    let text =
        std::fs::read_to_string(conf).with_context(|| format!("reading {}", conf.display()))?;
    let dir = conf.parent().unwrap_or(Path::new("."));
    let mut positions = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((&"bmesh", rest)) = words.split_first() else {
            continue;
        };
        let [file, numbers @ ..] = rest else {
            bail!("{}:{}: bmesh without a file", conf.display(), n + 1);
        };
        let v: Vec<f64> = numbers
            .iter()
            .map(|w| w.parse::<f64>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("{}:{}: bad number", conf.display(), n + 1))?;
        let [tx, ty, tz, qx, qy, qz, qw] = v[..] else {
            bail!("{}:{}: expected 7 numbers", conf.display(), n + 1);
        };
        let q = DQuat::from_xyzw(qx, qy, qz, qw).normalize().conjugate();
        let t = Vec3::new(tx, ty, tz);
        let path: PathBuf = dir.join(file);
        let scan =
            mls_core::read_cloud(&path).with_context(|| format!("reading {}", path.display()))?;
        positions.extend(scan.positions.iter().map(|p| q * *p + t));
    }
    Ok(PointCloud::new(positions))
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [conf, out] = &args[..] else {
        bail!("usage: merge_scans BUN.CONF OUT.ply");
    };
    let cloud = merge(Path::new(conf))?;
    mls_core::write_ply_file(Path::new(out), &cloud, PlyEncoding::BinaryLittleEndian)?;
    let bbox = cloud.bbox().context("no points")?;
    #[allow(clippy::print_stdout)] // an example's report
    {
        println!(
            "{} points → {out}; bbox {:?} … {:?}",
            cloud.len(),
            bbox.min.to_array(),
            bbox.max.to_array()
        );
    }
    Ok(())
}

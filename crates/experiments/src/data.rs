//! The real data the experiments read, outside the repository: the Stanford bunny under
//! `../shared/data` (absolute: [`BUNNY_DATA`]). Every experiment and test that needs it
//! skips, with a message, when it is absent.

use std::io;
use std::path::{Path, PathBuf};

use mls_core::Real;

/// The Stanford bunny's directory: `reconstruction/bun_zipper.ply` (the zippered mesh) and
/// `range_scans/bun.conf` (the ten raw scans and their alignment).
pub const BUNNY_DATA: &str = "/work/shared/data/real/stanford_bunny";

/// Heights (along y) of the bunny mesh's boundary loops: the scan's holes.
pub const BUNNY_HOLE_BANDS: [(Real, Real); 2] = [(0.033, 0.0396), (0.0558, 0.0592)];

/// The bunny reconstruction `bun_zipper.ply`, if present.
#[must_use]
pub fn bunny_path() -> Option<PathBuf> {
    let p = Path::new(BUNNY_DATA).join("reconstruction/bun_zipper.ply");
    p.exists().then_some(p)
}

/// The bunny's range scans `bun.conf`, if present.
#[must_use]
pub fn bunny_conf_path() -> Option<PathBuf> {
    let p = Path::new(BUNNY_DATA).join("range_scans/bun.conf");
    p.exists().then_some(p)
}

/// Writes `conf` (a `.conf` scan list such as `bun.conf`) to `out` with every quaternion
/// conjugated and the scan paths made absolute: what the reader would give with the other
/// convention, R(q)·p + t.
///
/// # Errors
///
/// A read or write error, or [`io::ErrorKind::InvalidData`] for a `bmesh` line with fewer
/// than eight fields after the keyword or a quaternion component that does not parse.
pub fn write_conjugated_conf(conf: &Path, out: &Path) -> io::Result<()> {
    let bad = |what: &str| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("{}: {what}", conf.display()),
        )
    };
    let dir = conf.parent().ok_or_else(|| bad("no parent directory"))?;
    let mut text = String::new();
    for l in std::fs::read_to_string(conf)?.lines() {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.first() != Some(&"bmesh") {
            text.push_str(l);
            text.push('\n');
            continue;
        }
        let Some(&[_, name, tx, ty, tz, qx, qy, qz, qw]) = w.get(..9) else {
            return Err(bad("a bmesh line with fewer than 8 fields"));
        };
        let neg = |s: &str| {
            s.parse::<Real>()
                .map(|v| -v)
                .map_err(|_| bad("a quaternion component that does not parse"))
        };
        text.push_str(&format!(
            "bmesh {} {tx} {ty} {tz} {} {} {} {qw}\n",
            dir.join(name).display(),
            neg(qx)?,
            neg(qy)?,
            neg(qz)?,
        ));
    }
    std::fs::write(out, text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conjugates_the_vector_part_only() {
        let dir = tempfile::tempdir().unwrap();
        let conf = dir.path().join("a.conf");
        std::fs::write(
            &conf,
            "camera 0 0 0 0 0 0 1\nbmesh s.ply 1 2 3 0.5 -0.5 0 0.7\n",
        )
        .unwrap();
        let out = dir.path().join("b.conf");
        write_conjugated_conf(&conf, &out).unwrap();
        let text = std::fs::read_to_string(&out).unwrap();
        let want = format!(
            "camera 0 0 0 0 0 0 1\nbmesh {} 1 2 3 -0.5 0.5 -0 0.7\n",
            dir.path().join("s.ply").display()
        );
        assert_eq!(text, want);
    }
}

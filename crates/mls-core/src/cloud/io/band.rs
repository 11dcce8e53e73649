//! Reading only the points of a band of heights: [`read_cloud_in_band`], the streaming
//! pass behind slab-wise slicing.
//!
//! PLY (ascii and binary) and XYZ/TXT/CSV are filtered as they stream: memory is the
//! points kept plus one line or record, whatever the file's size. PCD, OBJ and `.conf`
//! inputs are read whole, then filtered (their peak memory is the whole cloud's).

use std::path::Path;

use crate::cloud::PointCloud;
use crate::error::Result;
use crate::limits::Limits;
use crate::math::{Real, Vec3};

use super::{InputFormat, Opened, name_file, open_input};

/// The heights `lo ≤ p·axis ≤ hi` of the points to keep. An empty band (`lo > hi`, such as
/// [`Band::none`]) keeps nothing: a pass that only measures the heights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// The direction heights are measured along (any length: heights are `p·axis`).
    pub axis: Vec3,
    /// The lowest height kept.
    pub lo: Real,
    /// The highest height kept.
    pub hi: Real,
}

impl Band {
    /// The points with `lo ≤ p·axis ≤ hi`.
    #[must_use]
    pub const fn new(axis: Vec3, lo: Real, hi: Real) -> Self {
        Self { axis, lo, hi }
    }

    /// No point at all: the pass measures the heights ([`BandRead::lowest`],
    /// [`BandRead::highest`]) and counts the points.
    #[must_use]
    pub const fn none(axis: Vec3) -> Self {
        Self {
            axis,
            lo: Real::INFINITY,
            hi: Real::NEG_INFINITY,
        }
    }

    /// Every point.
    #[must_use]
    pub const fn all(axis: Vec3) -> Self {
        Self {
            axis,
            lo: Real::NEG_INFINITY,
            hi: Real::INFINITY,
        }
    }

    /// Whether a height is in the band.
    #[must_use]
    pub fn contains(&self, height: Real) -> bool {
        self.lo <= height && height <= self.hi
    }
}

/// What [`read_cloud_in_band`] read: the points kept, and figures of every point read.
#[derive(Debug, Clone, PartialEq)]
pub struct BandRead {
    /// The points (and normals) in the band, in file order.
    pub cloud: PointCloud,
    /// Points read, kept or not.
    pub points: u64,
    /// The lowest height of every point read (+∞ when none).
    pub lowest: Real,
    /// The highest height of every point read (−∞ when none).
    pub highest: Real,
    /// The smallest coordinates of every point read (+∞ when none): with
    /// [`BandRead::max`], the cloud's bounding box.
    pub min: Vec3,
    /// The largest coordinates of every point read (−∞ when none).
    pub max: Vec3,
}

/// The readers' filter: the band, and what it has seen.
#[derive(Debug, Clone, Copy)]
pub(super) struct Filter {
    band: Option<Band>,
    pub(super) seen: u64,
    pub(super) lowest: Real,
    pub(super) highest: Real,
    pub(super) min: Vec3,
    pub(super) max: Vec3,
}

impl Filter {
    /// Keeps every point (a whole read).
    pub(super) const fn all() -> Self {
        Self {
            band: None,
            seen: 0,
            lowest: Real::INFINITY,
            highest: Real::NEG_INFINITY,
            min: Vec3::INFINITY,
            max: Vec3::NEG_INFINITY,
        }
    }

    pub(super) const fn of(band: Band) -> Self {
        Self {
            band: Some(band),
            ..Self::all()
        }
    }

    /// Whether the reader streams through a band (then header counts are not what is kept).
    pub(super) const fn is_band(&self) -> bool {
        self.band.is_some()
    }

    /// Counts `p` and tells whether to keep it.
    #[inline]
    pub(super) fn keep(&mut self, p: Vec3) -> bool {
        let Some(band) = &self.band else {
            return true;
        };
        self.seen += 1;
        let h = p.dot(band.axis);
        self.lowest = self.lowest.min(h);
        self.highest = self.highest.max(h);
        self.min = self.min.min(p);
        self.max = self.max.max(p);
        band.contains(h)
    }
}

/// Reads the points of `path` whose heights are in `band`, streaming PLY and XYZ/CSV (only
/// the points kept are held), reading other formats whole and then filtering; `limits`
/// bound the points kept (and, for formats read whole, the points read).
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use mls_core::{Band, Vec3, read_cloud_in_band};
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("c.xyz");
/// std::fs::write(&path, "0 0 0\n0 0 1\n0 0 2\n0 0 3\n")?;
/// let r = read_cloud_in_band(&path, &Default::default(), &Band::new(Vec3::Z, 0.5, 2.0))?;
/// assert_eq!(r.cloud.len(), 2);
/// assert_eq!((r.points, r.lowest, r.highest), (4, 0.0, 3.0));
/// # Ok(()) }
/// ```
///
/// # Errors
/// As [`super::read_cloud_with`].
pub fn read_cloud_in_band(path: &Path, limits: &Limits, band: &Band) -> Result<BandRead> {
    let Opened {
        reader,
        format,
        len,
        shown,
    } = open_input(path)?;
    let mut filter = Filter::of(*band);
    let streamed = match format {
        InputFormat::Ply => Some(super::ply::read_filtered(reader, len, limits, &mut filter)),
        InputFormat::Xyz => Some(super::text::read_filtered(reader, limits, &mut filter)),
        InputFormat::Pcd | InputFormat::Obj | InputFormat::Conf => None,
    };
    let cloud = match streamed {
        Some(read) => read.map_err(|e| name_file(e, &shown))?,
        None => {
            let whole = super::read_cloud_with(path, limits)?;
            return Ok(filter_whole(&whole, band));
        }
    };
    Ok(BandRead {
        cloud,
        points: filter.seen,
        lowest: filter.lowest,
        highest: filter.highest,
        min: filter.min,
        max: filter.max,
    })
}

/// [`read_cloud_in_band`] of a cloud in memory.
#[must_use]
pub fn filter_whole(cloud: &PointCloud, band: &Band) -> BandRead {
    let mut filter = Filter::of(*band);
    let mut positions = Vec::new();
    let mut normals = cloud.normals.as_ref().map(|_| Vec::new());
    for (i, p) in cloud.positions.iter().enumerate() {
        if filter.keep(*p) {
            positions.push(*p);
            if let (Some(out), Some(n)) = (&mut normals, cloud.normals.as_ref()) {
                out.push(n.get(i).copied().unwrap_or(Vec3::ZERO));
            }
        }
    }
    BandRead {
        cloud: PointCloud { positions, normals },
        points: filter.seen,
        lowest: filter.lowest,
        highest: filter.highest,
        min: filter.min,
        max: filter.max,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, bytes: &[u8]) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        (dir, path)
    }

    #[test]
    fn every_format_keeps_the_same_points_as_a_whole_read_filtered() {
        let cloud = PointCloud::with_normals(
            (0..50)
                .map(|i| Vec3::new(f64::from(i).sin(), 0.1 * f64::from(i), f64::from(i) * 0.3))
                .collect(),
            (0..50).map(|_| Vec3::Z).collect(),
        )
        .unwrap();
        let band = Band::new(Vec3::new(0.0, 1.0, 1.0), 2.0, 7.5);
        let expected = filter_whole(&cloud, &band);
        assert!(expected.cloud.len() > 5 && expected.cloud.len() < 45);
        let dir = tempfile::tempdir().unwrap();
        let ply_b = dir.path().join("b.ply");
        super::super::write_ply_file(
            &ply_b,
            &cloud,
            super::super::PlyEncoding::BinaryLittleEndian,
        )
        .unwrap();
        let ply_a = dir.path().join("a.ply");
        super::super::write_ply_file(&ply_a, &cloud, super::super::PlyEncoding::Ascii).unwrap();
        let xyz = dir.path().join("c.xyz");
        let text: String = cloud
            .positions
            .iter()
            .map(|p| format!("{} {} {} 0 0 1\n", p.x, p.y, p.z))
            .collect();
        std::fs::write(&xyz, text).unwrap();
        for path in [ply_b, ply_a, xyz] {
            let got = read_cloud_in_band(&path, &Limits::default(), &band).unwrap();
            assert_eq!(got, expected, "{}", path.display());
        }
    }

    #[test]
    fn an_empty_band_measures_without_keeping() {
        let (_dir, path) = write("h.csv", b"x,y,z\n1,2,3\n4,5,-6\n");
        let r = read_cloud_in_band(&path, &Limits::default(), &Band::none(Vec3::Z)).unwrap();
        assert!(r.cloud.is_empty());
        assert_eq!((r.points, r.lowest, r.highest), (2, -6.0, 3.0));
    }

    #[test]
    fn a_bad_file_is_named() {
        let (_dir, path) = write("bad.xyz", b"1 2 3\n4 5\n");
        let msg = read_cloud_in_band(&path, &Limits::default(), &Band::all(Vec3::Z))
            .unwrap_err()
            .to_string();
        assert!(msg.contains("bad.xyz") && msg.contains("line 2"), "{msg}");
    }
}

//! XYZ/TXT/CSV reader tests: separators, comments, headers, the column rules, and errors.

use super::{InputFormat, read_cloud_from};
use crate::cloud::PointCloud;
use crate::error::Result;
use crate::math::Vec3;

fn read(text: &str) -> Result<PointCloud> {
    read_bytes(text.as_bytes())
}

fn read_bytes(bytes: &[u8]) -> Result<PointCloud> {
    read_cloud_from(bytes, InputFormat::Xyz, Some(bytes.len() as u64))
}

fn error(text: &str) -> String {
    match read(text) {
        Ok(cloud) => panic!("expected an error, read {} points", cloud.len()),
        Err(err) => err.to_string(),
    }
}

fn assert_contains(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "{message:?} lacks {part:?}");
    }
}

#[test]
fn separators_comments_and_blank_lines() {
    let text = "# scan \n// exported\n\n1 2 3\n4\t5   6\r\n  7,8,9  \n10; 11 ;12\n13, 14, 15,\n";
    let cloud = read(text).unwrap();
    assert_eq!(cloud.len(), 5);
    assert_eq!(cloud.positions[4], Vec3::new(13.0, 14.0, 15.0));
    assert!(cloud.normals.is_none());
}

#[test]
fn csv_with_header_picks_columns_by_name() {
    let text = "\u{feff}\"id\",\"Z\",\"Y\",\"X\",\"nz\",\"ny\",\"nx\"\n# comment\n1,3,2,1,1,0,0\n2,6,5,4,0,1,0\n";
    let cloud = read(text).unwrap();
    assert_eq!(
        cloud.positions,
        vec![Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0)]
    );
    assert_eq!(cloud.normals, Some(vec![Vec3::Z, Vec3::Y]));
}

#[test]
fn header_without_names_is_skipped_positionally() {
    let cloud = read("a b c\n1 2 3\n4 5 6\n").unwrap();
    assert_eq!(cloud.len(), 2);
    // Unused columns may be words when the header names x y z.
    let cloud = read("label x y z\nleft 1 2 3\nright 4 5 6\n").unwrap();
    assert_eq!(cloud.positions[1], Vec3::new(4.0, 5.0, 6.0));
}

#[test]
fn comment_header_names_columns() {
    // CloudCompare writes its header as a `//` comment.
    let cloud = read("//X,Y,Z,Nx,Ny,Nz\n1,2,3,0,0,1\n").unwrap();
    assert_eq!(cloud.normals, Some(vec![Vec3::Z]));
    let cloud = read("# nx ny nz x y z\n0 0 1 1 2 3\n").unwrap();
    assert_eq!(cloud.positions, vec![Vec3::new(1.0, 2.0, 3.0)]);
    assert_eq!(cloud.normals, Some(vec![Vec3::Z]));
}

#[test]
fn column_count_rules() {
    // 3–5 columns: positions only.
    let cloud = read("1 2 3 0.5 7\n4 5 6 0.5 7\n").unwrap();
    assert!(cloud.normals.is_none());
    // 6 columns with a unit vector in 4–6: normals.
    let cloud = read("1 2 3 0 0 1\n4 5 6 0.6 0.8 0\n").unwrap();
    assert_eq!(cloud.normals, Some(vec![Vec3::Z, Vec3::new(0.6, 0.8, 0.0)]));
    // Columns beyond 6 are ignored.
    let cloud = read("1 2 3 0 1 0 9 9 9\n").unwrap();
    assert_eq!(cloud.normals, Some(vec![Vec3::Y]));
    // Colours in 4–6 (not unit length): positions only.
    let cloud = read("1 2 3 255 128 0\n4 5 6 0 0 1\n").unwrap();
    assert!(cloud.normals.is_none());
    assert_eq!(cloud.len(), 2);
    // A `.pts` point count line first.
    let cloud = read("2\n1 2 3 -100 10 20 30\n4 5 6 -100 10 20 30\n").unwrap();
    assert_eq!(cloud.len(), 2);
    assert!(cloud.normals.is_none());
}

#[test]
fn errors_name_the_line() {
    assert_contains(
        &error("1 2 3\n\n# c\n4 5\n"),
        &[
            "XYZ line 4",
            "expected 3 columns like the first data row (line 1), found 2",
        ],
    );
    assert_contains(
        &error("1 2 3\n4 5 6 7\n"),
        &["XYZ line 2", "expected 3 columns", "found 4"],
    );
    assert_contains(
        &error("1 2\n3 4\n"),
        &["XYZ line 1", "expected at least 3 columns (x y z), found 2"],
    );
    assert_contains(
        &error("x y z\n1 2 3\n1 b 3\n"),
        &[
            "XYZ line 3",
            "expected a number in column 2 (x y z), found 'b'",
        ],
    );
    assert_contains(
        &error("1 2 3\n1 nan 3\n"),
        &["XYZ line 2", "non-finite value 'nan' in column 2"],
    );
    assert_contains(
        &error("1,2,3\n1,,3\n"),
        &["XYZ line 2", "column 2 is empty"],
    );
    assert_contains(
        &error("x y z nx ny nz\n1 2 3\n"),
        &["XYZ line 2", "names column 4 'nx'", "only 3 columns"],
    );
    assert_contains(&error(""), &["XYZ line 1", "empty file"]);
    let msg = read_bytes(b"1 2 3\n4 5 \xff\n").unwrap_err().to_string();
    assert_contains(&msg, &["XYZ line 2", "UTF-8"]);
    // Comments may be in any encoding.
    assert_eq!(read_bytes(b"# caf\xe9\n1 2 3\n").unwrap().len(), 1);
    // Only a header: a valid read of zero points.
    assert!(read("x y z\n").unwrap().is_empty());
}

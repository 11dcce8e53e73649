//! The Markdown page the run writes (`docs/RESULTS.md`), printed as it grows.

use std::path::PathBuf;

use mls_core::Real;

/// The page: its Markdown so far, and the directory its pictures go to.
pub(crate) struct Page {
    /// The Markdown written so far.
    pub(crate) md: String,
    dir: PathBuf,
}

impl Page {
    /// An empty page whose pictures go to `dir` (`docs/results/`).
    pub(crate) fn new(dir: PathBuf) -> Self {
        Self {
            md: String::new(),
            dir,
        }
    }

    /// Appends a paragraph (and prints it).
    pub(crate) fn p(&mut self, s: impl AsRef<str>) {
        let s = s.as_ref();
        println!("{s}\n");
        self.md.push_str(s);
        self.md.push_str("\n\n");
    }

    /// The path of a picture, and its Markdown reference.
    pub(crate) fn fig(&self, name: &str) -> (PathBuf, String) {
        (self.dir.join(name), format!("results/{name}"))
    }

    /// Appends a picture's paragraph.
    pub(crate) fn image(&mut self, alt: &str, rel: &str) {
        self.p(format!("![{alt}]({rel})"));
    }
}

/// A number for the page: `0`, a non-finite value as Rust prints it, or 4 significant
/// digits in scientific notation.
pub(crate) fn fmt(x: Real) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:.3e}")
    }
}

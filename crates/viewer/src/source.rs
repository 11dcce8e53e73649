//! What the viewer opens: a point cloud file, a generated shape, or a saved result.

use std::path::PathBuf;

/// What to load.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A point cloud file (PLY, XYZ/CSV/TXT, PCD, OBJ).
    Cloud(PathBuf),
    /// A generated shape, `synth:SHAPE[:N]` as on the CLI.
    Synth(String),
    /// A saved JSON slice result.
    Result(PathBuf),
}

impl Source {
    /// What a command-line argument or a typed path means: `synth:…`, a `.json` result, or
    /// a point cloud.
    #[must_use]
    pub fn parse(text: &str) -> Self {
        if text.starts_with("synth:") {
            return Source::Synth(text.to_owned());
        }
        let path = PathBuf::from(text);
        if path
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            Source::Result(path)
        } else {
            Source::Cloud(path)
        }
    }

    /// A short name for titles and messages.
    #[must_use]
    pub fn name(&self) -> String {
        match self {
            Source::Cloud(p) | Source::Result(p) => p
                .file_name()
                .map_or_else(|| p.display().to_string(), |n| n.to_string_lossy().into()),
            Source::Synth(s) => s.clone(),
        }
    }
}

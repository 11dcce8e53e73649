//! The `mlsslice` binary.
fn main() {}

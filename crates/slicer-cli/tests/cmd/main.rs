//! End-to-end tests of the `mlsslice` binary: real processes, real files.

mod errors;
mod inspect;
mod slicing;
mod util;

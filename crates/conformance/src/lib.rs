//! Conformance of mlsslice's outputs with independent readers; the tests are in `tests/`.
//! This library is empty: the package exists so that those tests build without debug
//! assertions (the colain reader aborts under them on its unaligned reads).
#![forbid(unsafe_code)]

//! Fuzzes the Obj reader through `mls_core::read_cloud_from`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mls_core::InputFormat;

fuzz_target!(|data: &[u8]| {
    mlsslice_fuzz::read_both(data, InputFormat::Obj);
});

//! Fuzzes the Stanford `.conf` reader (`mls_core::read_conf_in_memory`): the statements
//! from the input, the scans they name resolved to a few fixed in-memory files (others
//! fail cleanly), under small limits.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    mlsslice_fuzz::conf(data);
});

//! Fuzzes the G-code template parser (`mls_slicer::GcodeTemplate::parse`) and its
//! rendering: any text gives a template or a typed error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    mlsslice_fuzz::template(data);
});

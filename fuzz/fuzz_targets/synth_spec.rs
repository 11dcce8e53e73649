//! Fuzzes the `synth:SHAPE:N` spec parser (`mls_core::synth::from_spec_with`): any text
//! must give a cloud or a typed error, never a panic ("capacity overflow") or an
//! allocation beyond the limits.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    mlsslice_fuzz::synth_spec(data);
});

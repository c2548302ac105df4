//! `cargo +nightly fuzz run ensemble_spec`: see [`aeroprop_fuzz::ensemble_spec`] for the input and what is asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| aeroprop_fuzz::ensemble_spec(data));

//! `cargo +nightly fuzz run ensemble_merge`: see [`aeroprop_fuzz::ensemble_merge`] for the input and what is asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| aeroprop_fuzz::ensemble_merge(data));

//! `cargo +nightly fuzz run scenario`: see [`aeroprop_fuzz::scenario`] for the input and what is asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| aeroprop_fuzz::scenario(data));

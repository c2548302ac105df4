//! `cargo +nightly fuzz run engine`: see [`aeroprop_fuzz::engine`] for the input and what is asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| aeroprop_fuzz::engine(data));

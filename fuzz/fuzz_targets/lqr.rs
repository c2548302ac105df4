//! `cargo +nightly fuzz run lqr`: see [`aeroprop_fuzz::lqr`] for the input and what is asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| aeroprop_fuzz::lqr(data));

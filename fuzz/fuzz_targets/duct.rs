//! `cargo +nightly fuzz run duct`: see [`aeroprop_fuzz::duct`] for the input and what is asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| aeroprop_fuzz::duct(data));

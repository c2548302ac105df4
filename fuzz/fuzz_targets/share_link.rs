//! `cargo +nightly fuzz run share_link`: see [`aeroprop_fuzz::share_link`] for the input and what is asserted.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| aeroprop_fuzz::share_link(data));

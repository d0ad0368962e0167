#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| gggv_fuzz::share_decode(data));

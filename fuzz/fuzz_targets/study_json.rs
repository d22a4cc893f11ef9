//! Study files: decoding and expansion (every point validated) must never panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(study) = slidelab::study::sweep::from_json(text) {
        let _ = slidelab::study::sweep::expand(&study);
    }
});

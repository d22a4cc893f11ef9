//! Case JSON from outside (a file, a share link's payload): decoding and validation must
//! never panic, whatever the bytes; a case that validates must build its grid.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(case) = slidelab::case::from_json(text) {
        let problems = slidelab::case::validate(&case);
        for p in &problems {
            assert!(!p.message.is_empty());
        }
        if problems.is_empty() {
            // Valid: set the run up (grid, statics, stability limit) and take a few steps.
            let mut sim = slidelab::dynamics::Simulation::new(&case);
            sim.advance(3);
        }
    }
});

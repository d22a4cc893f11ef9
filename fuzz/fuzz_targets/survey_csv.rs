//! Survey CSV: any text gives stations or messages, never a panic; stations are finite.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    match slidelab::case::parse_survey_csv(&text) {
        Ok(stations) => {
            for s in stations {
                assert!(
                    s.md_m.is_finite()
                        && s.inclination_deg.is_finite()
                        && s.azimuth_deg.is_finite()
                );
            }
        }
        Err(errors) => assert!(!errors.is_empty()),
    }
});

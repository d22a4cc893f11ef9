//! `slidelab bench --digests`: a digest of each check case's whole output (series, snapshots,
//! space-time map, summary figures) on every vector path this CPU has. A change to the kernel
//! that should keep the bits keeps every line; run it before and after. The cases cover what
//! the sweep cuts differently: presets, a deep well, the exponential law, a survey that turns
//! (walk, sections, runs of every length), the helix, and tools at the ends and on one node.

use slidelab::case::{paper_case, preset, turning_survey_case, Case, FrictionTransition};
use slidelab::dynamics::{Simulation, VectorPath};

/// FNV-1a over the bytes: stable across toolchains, so digests compare between builds.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn cases() -> Vec<(&'static str, Case)> {
    let preset_of = |name: &str| preset(name).expect("a preset");
    let mut deep = super::bench::deep_well_case();
    deep.numerics.duration_s = 10.0;
    let mut exponential = paper_case();
    exponential.numerics.duration_s = 8.0;
    exponential.friction.transition = FrictionTransition::Exponential {
        critical_velocity_m_s: 0.01,
    };
    let mut helix = turning_survey_case();
    helix.friction.buckling_contact = true;
    let mut lateral_helix = preset_of("long_lateral");
    lateral_helix.friction.buckling_contact = true;
    lateral_helix.numerics.duration_s = 8.0;
    let mut tools = turning_survey_case();
    let td = tools.well.td_md_m;
    let tool = tools.oscillators[0].clone();
    for (md_m, frequency_factor) in [(1.0, 1.0), (td - 1.0, 1.0), (1430.0, 1.3), (td, 1.0)] {
        let mut t = tool.clone();
        t.md_m = md_m;
        t.frequency_hz *= frequency_factor;
        tools.oscillators.push(t);
    }
    vec![
        ("paper", preset_of("paper")),
        ("no_oscillators", preset_of("no_oscillators")),
        ("one_tool_near_bit", preset_of("one_tool_near_bit")),
        ("long_lateral", preset_of("long_lateral")),
        ("6000 m, 10 s", deep),
        ("exponential law, 8 s", exponential),
        ("turning survey, 3 s", turning_survey_case()),
        ("turning survey, helix", helix),
        ("long lateral, helix, 8 s", lateral_helix),
        ("tools at the ends", tools),
    ]
}

/// The digest of a run of `case` on `path` advanced `chunk` steps at a time, or why none.
fn digest(case: &Case, path: VectorPath, chunk: u64) -> String {
    let mut sim = Simulation::new(case);
    sim.use_vector_path(path);
    while !sim.advance(chunk) {}
    match sim.finish() {
        Ok(out) => format!(
            "{:016x}",
            fnv1a(serde_json::to_string(&out).expect("serialises").as_bytes())
        ),
        Err(e) => format!("({e})"),
    }
}

pub fn print() {
    let paths: Vec<VectorPath> = VectorPath::ALL
        .into_iter()
        .rev()
        .filter(|p| p.available())
        .collect();
    let names: Vec<&str> = paths.iter().map(|p| p.name()).collect();
    println!(
        "digest of each case's whole output on: {}",
        names.join(", ")
    );
    let mut all_same = true;
    for (name, case) in cases() {
        let mut digests: Vec<String> = paths.iter().map(|&p| digest(&case, p, u64::MAX)).collect();
        // The same run advanced a few steps at a time, as the page's worker does.
        digests.push(digest(&case, paths[0], 7));
        let same = digests.iter().all(|d| *d == digests[0]);
        all_same &= same;
        println!(
            "{name:<26} {}{}",
            digests[0],
            if same {
                ""
            } else {
                "  DIFFERS between paths or chunks:"
            }
        );
        if !same {
            println!("{:<26} {}", "", digests.join(" "));
        }
    }
    println!(
        "{}",
        if all_same {
            "every path and chunking gives the same bits"
        } else {
            "some path or chunking gives other bits"
        }
    );
}

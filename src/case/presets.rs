//! Presets. The paper case lives here and only here (see docs/paper-case.md for each value's source).

use super::*;

const STEEL_E_PA: f64 = 206e9;
const STEEL_DENSITY_KG_M3: f64 = 7850.0;
/// 5-1/2" drill pipe, 28.03 kg/m; ID from the steel area 28.03 / 7850 m².
const PIPE_OD_M: f64 = 0.1397;
const PIPE_LINEAR_MASS_KG_M: f64 = 28.03;

fn pipe_id_m() -> f64 {
    let steel_area_m2 = PIPE_LINEAR_MASS_KG_M / STEEL_DENSITY_KG_M3;
    (PIPE_OD_M * PIPE_OD_M - 4.0 * steel_area_m2 / std::f64::consts::PI).sqrt()
}

fn sine_tool(name: &str, md_m: f64) -> Oscillator {
    Oscillator {
        name: name.to_string(),
        md_m,
        amplitude_n: 30e3,
        frequency_hz: 5.0,
        start_time_s: 0.0,
        waveform: Waveform::Sine,
        spec: None,
    }
}

/// The paper's case, completed with the stated assumptions of docs/paper-case.md.
pub fn paper_case() -> Case {
    Case {
        schema_version: SCHEMA_VERSION,
        name: "Paper case: 3000 m horizontal well, 4 oscillators".into(),
        notes: String::new(),
        well: Well {
            td_md_m: 3000.0,
            trajectory: Trajectory::BuildAndHold {
                kop_md_m: 500.0,
                build_rate_deg_per_m: 0.1,
                final_inclination_deg: 90.0,
                azimuth_deg: 0.0,
            },
        },
        hole: vec![HoleSection {
            name: "Open hole 8-1/2\"".into(),
            bottom_md_m: 3000.0,
            diameter_m: 0.2159,
            cased: false,
            mu_static: None,
            mu_dynamic: None,
        }],
        string: vec![StringSection {
            name: "Drill pipe 5-1/2\"".into(),
            outer_diameter_m: PIPE_OD_M,
            inner_diameter_m: pipe_id_m(),
            linear_mass_kg_per_m: PIPE_LINEAR_MASS_KG_M,
            youngs_modulus_pa: STEEL_E_PA,
            density_kg_m3: STEEL_DENSITY_KG_M3,
            length_m: 3000.0,
            plain_end_mass_kg_per_m: None,
        }],
        fluid: Fluid {
            density_kg_m3: 1200.0,
            viscosity_pa_s: 0.2,
            eccentricity_coefficient: 3.0,
            flow_rate_m3_per_s: 0.0,
        },
        friction: Friction {
            mu_static: 0.25,
            mu_dynamic: 0.20,
            transition: FrictionTransition::Parabolic {
                critical_velocity_m_s: 0.05,
            },
            slip_displacement_m: 1e-4,
            normal_force: NormalForceModel::SoftString,
            buckling_contact: false,
        },
        operation: Operation {
            hook: HookMotion::ConstantSpeed {
                speed_m_per_s: 15.0 / 3600.0,
            },
            wob: WobSchedule::Constant { force_n: 40e3 },
        },
        oscillators: vec![
            sine_tool("Oscillator 1", 800.0),
            sine_tool("Oscillator 2", 1430.0),
            sine_tool("Oscillator 3", 2070.0),
            sine_tool("Oscillator 4", 2700.0),
        ],
        numerics: Numerics {
            ds_m: 3.0,
            dt: TimeStep::Seconds(4e-4),
            dt_safety: 0.8,
            duration_s: 30.0,
            analysis_start_s: None,
            analysis_end_s: None,
            probe_md_m: vec![600.0, 1430.0, 2500.0],
            snapshot_times_s: vec![8.0, 15.0, 30.0],
            record_interval_s: 2e-3,
            settle: None,
        },
    }
}

/// A check case, not a preset: the paper case with a heavier string near the bit (HWDP and a
/// BHA), a cased top hole of other friction and a survey that turns as it builds, run for 3 s.
/// Its sweep has runs of every length, split where sections meet and where the well walks; the
/// kernel's tests and `slidelab bench --digests` use it.
pub fn turning_survey_case() -> Case {
    let mut c = paper_case();
    c.numerics.duration_s = 3.0;
    let pipe = c.string[0].clone();
    let mut hwdp = pipe.clone();
    hwdp.name = "HWDP".into();
    hwdp.linear_mass_kg_per_m = 74.0;
    hwdp.inner_diameter_m = 0.0762;
    hwdp.length_m = 301.0;
    let mut bha = pipe.clone();
    bha.name = "BHA".into();
    bha.outer_diameter_m = 0.1651;
    bha.inner_diameter_m = 0.0714;
    bha.linear_mass_kg_per_m = 136.0;
    bha.length_m = 97.0;
    let mut top = pipe;
    top.length_m = c.well.td_md_m - 301.0 - 97.0;
    c.string = vec![top, hwdp, bha];
    let mut casing = c.hole[0].clone();
    casing.name = "casing".into();
    casing.bottom_md_m = 1203.5;
    casing.cased = true;
    casing.mu_static = Some(0.18);
    casing.mu_dynamic = Some(0.15);
    c.hole.insert(0, casing);
    let st = |md_m: f64, inclination_deg: f64, azimuth_deg: f64| SurveyStation {
        md_m,
        inclination_deg,
        azimuth_deg,
    };
    let td = c.well.td_md_m;
    c.well.trajectory = Trajectory::Survey {
        stations: vec![
            st(0.0, 0.0, 0.0),
            st(500.0, 0.0, 0.0),
            st(1400.0, 60.0, 15.0),
            st(2000.0, 90.0, 40.0),
            st(td, 90.0, 40.0),
        ],
    };
    c
}

/// A generic example tool by its spec: a size class and typical figures for such a tool, stated
/// as examples for a first case. They are round numbers of the usual order for the class, not
/// any maker's data; a real tool's ΔP, pump-open area and frequency come from its data sheet.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct ExampleTool {
    /// A short key: `generic_4_75_in`, …
    pub id: String,
    /// What the page lists, saying that it is a generic example.
    pub label: String,
    /// Outer diameter of the class, m.
    pub outer_diameter_m: f64,
    /// A flow rate such a tool is typically run at, m³/s (what the page sets when a case has
    /// no flow yet).
    pub typical_flow_rate_m3_per_s: f64,
    pub spec: ToolSpec,
}

/// The generic example tools, smallest first.
pub fn example_tools() -> Vec<ExampleTool> {
    const INCH_M: f64 = 0.0254;
    // (id, size, OD in inches, ΔP in Pa, pump-open area in m², Hz per L/s, typical L/s): each
    // runs at 13.5 Hz at its typical flow rate.
    let rows = [
        ("generic_4_75_in", "4¾ in", 4.75, 3.4e6, 0.0045, 0.9, 15.0),
        ("generic_6_75_in", "6¾ in", 6.75, 3.8e6, 0.0097, 0.45, 30.0),
        ("generic_8_in", "8 in", 8.0, 4.1e6, 0.0155, 0.3, 45.0),
    ];
    rows.iter()
        .map(
            |&(id, size, od_in, dp_pa, area_m2, hz_per_l_s, flow_l_s)| ExampleTool {
                id: id.into(),
                label: format!("Generic {size} class (example figures)"),
                outer_diameter_m: od_in * INCH_M,
                typical_flow_rate_m3_per_s: flow_l_s * 1e-3,
                spec: ToolSpec {
                    pressure_pulse_pa: dp_pa,
                    pump_open_area_m2: area_m2,
                    frequency: FrequencyLaw::Linear {
                        // Hz per L/s to Hz per m³/s.
                        hz_per_m3_per_s: hz_per_l_s * 1e3,
                    },
                },
            },
        )
        .collect()
}

/// Names of the teaching presets, in the order the page lists them.
pub fn preset_names() -> &'static [(&'static str, &'static str)] {
    &[
        ("paper", "Paper case: 3000 m, 4 oscillators"),
        ("no_oscillators", "Paper well without oscillators"),
        ("one_tool_near_bit", "One oscillator near the bit"),
        ("long_lateral", "4000 m lateral: cannot slide without tools"),
        ("tools_by_spec", "Paper well, 4 generic 6¾ in tools by spec"),
    ]
}

/// A preset by name, or `None`.
pub fn preset(name: &str) -> Option<Case> {
    let mut case = paper_case();
    match name {
        "paper" => {}
        "no_oscillators" => {
            case.name = "Paper well without oscillators".into();
            case.oscillators.clear();
        }
        "one_tool_near_bit" => {
            case.name = "One oscillator 300 m above the bit".into();
            case.oscillators = vec![sine_tool("Oscillator", 2700.0)];
        }
        "long_lateral" => {
            case.name = "5400 m well, 4000 m lateral, 6 oscillators".into();
            case.well.td_md_m = 5400.0;
            case.hole[0].bottom_md_m = 5400.0;
            case.string[0].length_m = 5400.0;
            case.oscillators = (0..6)
                .map(|k| sine_tool(&format!("Oscillator {}", k + 1), 1400.0 + 650.0 * k as f64))
                .collect();
            case.numerics.probe_md_m = vec![600.0, 1430.0, 4000.0];
            // The longer string takes longer to settle from its static state.
            case.numerics.duration_s = 60.0;
            case.numerics.snapshot_times_s = vec![8.0, 30.0, 60.0];
        }
        "tools_by_spec" => {
            case.name = "Paper well, 4 generic 6¾ in tools given by ΔP and flow rate".into();
            // 30 L/s (about 475 gpm) through the string: the example tool runs at 13.5 Hz and
            // pushes 36.9 kN (3.8 MPa on 0.0097 m²).
            case.fluid.flow_rate_m3_per_s = 0.030;
            let example = example_tools()
                .into_iter()
                .find(|t| t.id == "generic_6_75_in")
                .expect("the 6¾ in example exists");
            for tool in &mut case.oscillators {
                tool.spec = Some(example.spec.clone());
            }
            case.resolve_tool_specs();
        }
        _ => return None,
    }
    // The teaching presets let a helically buckled string lock up; the paper's case keeps the
    // paper's model.
    case.friction.buckling_contact = name != "paper";
    Some(case)
}

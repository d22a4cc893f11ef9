//! Validation: every problem of a case at once, each named by its field path.

use super::*;
use serde::Serialize;

/// The range of a string section's mass per metre, kg/m.
const MIN_LINEAR_MASS_KG_PER_M: f64 = 0.1;
const MAX_LINEAR_MASS_KG_PER_M: f64 = 2000.0;

/// A problem with one input: `field` is a dotted path such as `oscillators[2].md_m`. A numeric
/// check also gives the value it saw, the limit it broke and their SI unit, so that a page can
/// restate the problem in its own units instead of rewriting the message's text.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limit: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// For a range check, both of its ends (SI), so that the range can be restated whole.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
}

impl FieldError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> FieldError {
        FieldError {
            field: field.into(),
            message: message.into(),
            value: None,
            limit: None,
            unit: None,
            range: None,
        }
    }

    /// The same problem with the value seen, the limit broken and their SI unit ("" when the
    /// quantity has none).
    pub fn with_numbers(mut self, value: f64, limit: f64, unit: &str) -> FieldError {
        self.value = value.is_finite().then_some(value);
        self.limit = limit.is_finite().then_some(limit);
        self.unit = Some(unit.to_string());
        self
    }

    pub(crate) fn from_serde<E: std::fmt::Display>(e: serde_path_to_error::Error<E>) -> FieldError {
        let path = e.path().to_string();
        let field = if path == "." { String::new() } else { path };
        // serde's messages end with " at line L column C" for JSON; keep them, they help in files.
        FieldError::new(field, e.inner().to_string())
    }
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

/// The most oscillators a case may have: each one costs every time step, and no string carries
/// more than a handful.
pub const MAX_OSCILLATORS: usize = 100;

struct Checker {
    errors: Vec<FieldError>,
}

impl Checker {
    fn err(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.errors.push(FieldError::new(field, message));
    }
    /// A finite number; returns false (and reports) otherwise.
    fn finite(&mut self, field: &str, x: f64) -> bool {
        if x.is_finite() {
            true
        } else {
            self.err(field, "must be a finite number");
            false
        }
    }
    /// A numeric problem: the value seen, the limit broken and the unit go with the message.
    fn err_numbers(&mut self, field: &str, message: String, x: f64, limit: f64, unit: &str) {
        self.errors
            .push(FieldError::new(field, message).with_numbers(x, limit, unit));
    }
    fn positive(&mut self, field: &str, x: f64, unit: &str) {
        if self.finite(field, x) && x <= 0.0 {
            let message = format!("must be greater than 0 {unit}, got {x}");
            self.err_numbers(field, message, x, 0.0, unit);
        }
    }
    fn non_negative(&mut self, field: &str, x: f64, unit: &str) {
        if self.finite(field, x) && x < 0.0 {
            let message = format!("must not be negative, got {x} {unit}");
            self.err_numbers(field, message, x, 0.0, unit);
        }
    }
    fn range(&mut self, field: &str, x: f64, lo: f64, hi: f64, unit: &str) {
        if self.finite(field, x) && !(lo..=hi).contains(&x) {
            let message = format!("must be between {lo} and {hi} {unit}, got {x}");
            let limit = if x < lo { lo } else { hi };
            self.err_numbers(field, message, x, limit, unit);
            if let Some(e) = self.errors.last_mut() {
                e.range = Some([lo, hi]);
            }
        }
    }
    /// A spec-form tool: the spec's own numbers, then the force and frequency they give
    /// against the same limits as a tool given by force and frequency, and that the tool
    /// carries those (a case changed in code without `resolve_tool_specs` would not).
    fn tool_spec(&mut self, f: &str, o: &Oscillator, spec: &ToolSpec, flow: f64) {
        let sf = format!("{f}.spec");
        // 1 GPa and 1 m² bound any downhole valve and shock sub many times over.
        self.range(
            &format!("{sf}.pressure_pulse_pa"),
            spec.pressure_pulse_pa,
            0.0,
            1e9,
            "Pa",
        );
        self.range(
            &format!("{sf}.pump_open_area_m2"),
            spec.pump_open_area_m2,
            0.0,
            1.0,
            "m²",
        );
        match &spec.frequency {
            FrequencyLaw::Linear { hz_per_m3_per_s } => self.range(
                &format!("{sf}.frequency.hz_per_m3_per_s"),
                *hz_per_m3_per_s,
                0.0,
                1e5,
                "Hz/(m³/s)",
            ),
            FrequencyLaw::Table {
                flow_rate_m3_per_s,
                frequency_hz,
            } => {
                let tf = format!("{sf}.frequency");
                self.table(
                    &tf,
                    flow_rate_m3_per_s,
                    frequency_hz,
                    "flow_rate_m3_per_s",
                    "frequency_hz",
                );
                for (k, q) in flow_rate_m3_per_s.iter().enumerate() {
                    if q.is_finite() && *q < 0.0 {
                        let message = format!("must not be negative, got {q} m³/s");
                        let field = format!("{tf}.flow_rate_m3_per_s[{k}]");
                        self.err_numbers(&field, message, *q, 0.0, "m³/s");
                    }
                }
            }
        }
        if self.errors.iter().any(|e| e.field.starts_with(&sf)) {
            return;
        }
        let amplitude = spec.amplitude_n();
        if !(0.0..=1e6).contains(&amplitude) {
            let message = format!(
                "ΔP × pump-open area gives {} N: must be between 0 and 1000000 N",
                number_text(amplitude)
            );
            let limit = if amplitude < 0.0 { 0.0 } else { 1e6 };
            self.err_numbers(&format!("{f}.amplitude_n"), message, amplitude, limit, "N");
            if let Some(e) = self.errors.last_mut() {
                e.range = Some([0.0, 1e6]);
            }
        }
        let frequency = spec.frequency_hz(flow);
        if !(0.01..=200.0).contains(&frequency) {
            let message = format!(
                "the spec gives {} Hz at the flow rate of {} m³/s: must be between 0.01 and 200 Hz",
                number_text(frequency),
                number_text(flow)
            );
            let limit = if frequency < 0.01 { 0.01 } else { 200.0 };
            self.err_numbers(
                &format!("{f}.frequency_hz"),
                message,
                frequency,
                limit,
                "Hz",
            );
            if let Some(e) = self.errors.last_mut() {
                e.range = Some([0.01, 200.0]);
            }
        }
        if o.amplitude_n.to_bits() != amplitude.to_bits()
            || o.frequency_hz.to_bits() != frequency.to_bits()
        {
            self.err(
                f,
                format!(
                    "carries {} N and {} Hz, not the {} N and {} Hz its spec gives",
                    o.amplitude_n, o.frequency_hz, amplitude, frequency
                ),
            );
        }
    }

    fn table(&mut self, field: &str, xs: &[f64], ys: &[f64], x_name: &str, y_name: &str) {
        if xs.is_empty() {
            self.err(format!("{field}.{x_name}"), "needs at least one point");
        }
        if xs.len() != ys.len() {
            self.err(
                format!("{field}.{y_name}"),
                format!("has {} values but {x_name} has {}", ys.len(), xs.len()),
            );
        }
        for (k, x) in xs.iter().enumerate() {
            let f = format!("{field}.{x_name}[{k}]");
            if self.finite(&f, *x) && k > 0 && *x <= xs[k - 1] {
                self.err(f, "must be greater than the value before it");
            }
        }
        for (k, y) in ys.iter().enumerate() {
            self.finite(&format!("{field}.{y_name}[{k}]"), *y);
        }
    }
}

/// Check a case's inputs against the schema's rules: every problem found, each named by its
/// field. The checks that need the grid (the time step's stability and the run's size) belong
/// to the solver's setup (`validate` at the crate's root), which runs these first.
pub fn validate_fields(case: &Case) -> Vec<FieldError> {
    let mut c = Checker { errors: Vec::new() };
    if case.schema_version != SCHEMA_VERSION {
        c.err(
            "schema_version",
            format!("must be {SCHEMA_VERSION}, got {}", case.schema_version),
        );
    }
    let td = case.well.td_md_m;
    c.positive("well.td_md_m", td, "m");
    if td.is_finite() && td > 20_000.0 {
        c.err(
            "well.td_md_m",
            format!("{td} m is beyond any drilled well (limit 20000 m)"),
        );
    }
    match &case.well.trajectory {
        Trajectory::BuildAndHold {
            kop_md_m,
            build_rate_deg_per_m,
            final_inclination_deg,
            azimuth_deg,
        } => {
            let f = "well.trajectory";
            c.non_negative(&format!("{f}.kop_md_m"), *kop_md_m, "m");
            if kop_md_m.is_finite() && td.is_finite() && *kop_md_m >= td {
                c.err(
                    format!("{f}.kop_md_m"),
                    format!("must be above TD ({td} m)"),
                );
            }
            c.range(
                &format!("{f}.final_inclination_deg"),
                *final_inclination_deg,
                0.0,
                120.0,
                "°",
            );
            c.finite(&format!("{f}.azimuth_deg"), *azimuth_deg);
            if *final_inclination_deg > 0.0 {
                c.range(
                    &format!("{f}.build_rate_deg_per_m"),
                    *build_rate_deg_per_m,
                    1e-4,
                    1.0,
                    "°/m",
                );
            } else {
                c.non_negative(
                    &format!("{f}.build_rate_deg_per_m"),
                    *build_rate_deg_per_m,
                    "°/m",
                );
            }
        }
        Trajectory::Survey { stations } => {
            if stations.is_empty() {
                c.err(
                    "well.trajectory.stations",
                    "needs at least one survey station",
                );
            }
            for (k, st) in stations.iter().enumerate() {
                let f = format!("well.trajectory.stations[{k}]");
                c.non_negative(&format!("{f}.md_m"), st.md_m, "m");
                if k > 0 && st.md_m.is_finite() && st.md_m <= stations[k - 1].md_m {
                    c.err(
                        format!("{f}.md_m"),
                        "must be deeper than the station before it",
                    );
                }
                c.range(
                    &format!("{f}.inclination_deg"),
                    st.inclination_deg,
                    0.0,
                    180.0,
                    "°",
                );
                c.range(
                    &format!("{f}.azimuth_deg"),
                    st.azimuth_deg,
                    -360.0,
                    360.0,
                    "°",
                );
                if k > 0 {
                    let prev = &stations[k - 1];
                    let len = st.md_m - prev.md_m;
                    let dogleg_deg = prev.dogleg_to_rad(st).to_degrees();
                    if len > 0.0 && dogleg_deg / len * 30.0 > 30.0 {
                        c.err(
                            f.clone(),
                            format!(
                                "dogleg of {:.1}°/30 m from the station before is not a drillable hole (limit 30°/30 m)",
                                dogleg_deg / len * 30.0
                            ),
                        );
                    }
                }
            }
        }
    }

    // Hole.
    if case.hole.is_empty() {
        c.err("hole", "needs at least one hole section");
    }
    for (k, h) in case.hole.iter().enumerate() {
        let f = format!("hole[{k}]");
        c.positive(&format!("{f}.diameter_m"), h.diameter_m, "m");
        if h.diameter_m.is_finite() && h.diameter_m > 2.0 {
            c.err(
                format!("{f}.diameter_m"),
                format!("{} m is not a borehole (limit 2 m)", h.diameter_m),
            );
        }
        c.positive(&format!("{f}.bottom_md_m"), h.bottom_md_m, "m");
        if k > 0 && h.bottom_md_m <= case.hole[k - 1].bottom_md_m {
            c.err(
                format!("{f}.bottom_md_m"),
                "must be deeper than the section above",
            );
        }
        let mu_s = h.mu_static.unwrap_or(case.friction.mu_static);
        let mu_d = h.mu_dynamic.unwrap_or(case.friction.mu_dynamic);
        if let Some(m) = h.mu_static {
            c.range(&format!("{f}.mu_static"), m, 0.0, 1.5, "");
        }
        if let Some(m) = h.mu_dynamic {
            c.range(&format!("{f}.mu_dynamic"), m, 0.0, 1.5, "");
        }
        if (h.mu_static.is_some() || h.mu_dynamic.is_some()) && mu_d > mu_s {
            c.err(
                format!("{f}.mu_dynamic"),
                format!("dynamic friction {mu_d} must not exceed static friction {mu_s}"),
            );
        }
    }

    // String.
    if case.string.is_empty() {
        c.err("string", "needs at least one string section");
    }
    let mut below_top_m = 0.0;
    for (k, s) in case.string.iter().enumerate() {
        let f = format!("string[{k}]");
        let is_top = k + 1 == case.string.len();
        c.positive(&format!("{f}.outer_diameter_m"), s.outer_diameter_m, "m");
        c.non_negative(&format!("{f}.inner_diameter_m"), s.inner_diameter_m, "m");
        if s.inner_diameter_m >= s.outer_diameter_m {
            c.err(
                format!("{f}.inner_diameter_m"),
                format!(
                    "ID {} m must be smaller than OD {} m",
                    s.inner_diameter_m, s.outer_diameter_m
                ),
            );
        }
        // From the lightest coiled tubing to beyond the heaviest collars: a mass far outside it
        // is a typing slip, and one near zero leaves a string with no weight or stiffness.
        c.range(
            &format!("{f}.linear_mass_kg_per_m"),
            s.linear_mass_kg_per_m,
            MIN_LINEAR_MASS_KG_PER_M,
            MAX_LINEAR_MASS_KG_PER_M,
            "kg/m",
        );
        if let Some(body) = s.plain_end_mass_kg_per_m {
            let field = format!("{f}.plain_end_mass_kg_per_m");
            c.range(
                &field,
                body,
                MIN_LINEAR_MASS_KG_PER_M,
                MAX_LINEAR_MASS_KG_PER_M,
                "kg/m",
            );
            if body > s.linear_mass_kg_per_m {
                c.err(
                    field,
                    format!(
                        "the pipe body's {body} kg/m cannot exceed the nominal {} kg/m, which \
                         adds the tool joints to it",
                        s.linear_mass_kg_per_m
                    ),
                );
            }
        }
        c.range(
            &format!("{f}.youngs_modulus_pa"),
            s.youngs_modulus_pa,
            1e9,
            1e12,
            "Pa",
        );
        c.range(
            &format!("{f}.density_kg_m3"),
            s.density_kg_m3,
            500.0,
            25_000.0,
            "kg/m³",
        );
        if !is_top {
            c.positive(&format!("{f}.length_m"), s.length_m, "m");
            below_top_m += s.length_m;
        } else {
            // The top section fills to surface; its length is not used, but a negative one is
            // still a mistake worth saying.
            c.non_negative(&format!("{f}.length_m"), s.length_m, "m");
        }
        // The body's steel must fit inside the OD (joints are wider, so the nominal mass may
        // describe more steel than the body's cross-section holds).
        let steel_area =
            s.plain_end_mass_kg_per_m.unwrap_or(s.linear_mass_kg_per_m) / s.density_kg_m3;
        let od_area = std::f64::consts::PI / 4.0 * s.outer_diameter_m.powi(2);
        if steel_area.is_finite() && steel_area >= od_area && od_area > 0.0 {
            c.err(
                format!("{f}.linear_mass_kg_per_m"),
                format!(
                    "{} kg/m of steel needs {:.2e} m² of cross-section, more than the OD's {:.2e} m²",
                    s.linear_mass_kg_per_m, steel_area, od_area
                ),
            );
        }
        // The string must clear every hole section it runs through.
        for (h, hole) in case.hole.iter().enumerate() {
            if s.outer_diameter_m >= hole.diameter_m {
                c.err(
                    format!("{f}.outer_diameter_m"),
                    format!(
                        "OD {} m does not fit in hole section {} ({} m)",
                        s.outer_diameter_m,
                        h + 1,
                        hole.diameter_m
                    ),
                );
                break;
            }
        }
    }
    if td.is_finite() && below_top_m >= td && case.string.len() > 1 {
        c.err(
            "string",
            format!("the sections below the top one add up to {below_top_m} m, which leaves nothing of the top section above TD {td} m"),
        );
    }

    // Fluid.
    c.range(
        "fluid.density_kg_m3",
        case.fluid.density_kg_m3,
        0.0,
        3000.0,
        "kg/m³",
    );
    c.range(
        "fluid.viscosity_pa_s",
        case.fluid.viscosity_pa_s,
        0.0,
        10.0,
        "Pa·s",
    );
    c.range(
        "fluid.eccentricity_coefficient",
        case.fluid.eccentricity_coefficient,
        0.0,
        100.0,
        "",
    );
    c.range(
        "fluid.flow_rate_m3_per_s",
        case.fluid.flow_rate_m3_per_s,
        0.0,
        0.2,
        "m³/s",
    );

    // Friction.
    let fr = &case.friction;
    c.range("friction.mu_static", fr.mu_static, 0.0, 1.5, "");
    c.range("friction.mu_dynamic", fr.mu_dynamic, 0.0, 1.5, "");
    if fr.mu_dynamic > fr.mu_static {
        c.err(
            "friction.mu_dynamic",
            format!(
                "dynamic friction {} must not exceed static friction {}",
                fr.mu_dynamic, fr.mu_static
            ),
        );
    }
    c.range(
        "friction.transition.critical_velocity_m_s",
        fr.transition.critical_velocity_m_s(),
        1e-6,
        10.0,
        "m/s",
    );
    c.range(
        "friction.slip_displacement_m",
        fr.slip_displacement_m,
        1e-7,
        0.1,
        "m",
    );

    // Operation.
    match &case.operation.hook {
        HookMotion::ConstantSpeed { speed_m_per_s } => c.range(
            "operation.hook.speed_m_per_s",
            *speed_m_per_s,
            -1.0,
            1.0,
            "m/s",
        ),
        HookMotion::Table { time_s, position_m } => {
            c.table("operation.hook", time_s, position_m, "time_s", "position_m");
            if position_m.first().is_some_and(|p| *p != 0.0) {
                c.err(
                    "operation.hook.position_m[0]",
                    "must be 0: positions are measured from the hook's start",
                );
            }
            // Between points, the same speed limit as a constant hook speed.
            for k in 1..time_s.len().min(position_m.len()) {
                let (t0, t1) = (time_s[k - 1], time_s[k]);
                let (p0, p1) = (position_m[k - 1], position_m[k]);
                let finite = [t0, t1, p0, p1].iter().all(|x| x.is_finite());
                let speed = (p1 - p0) / (t1 - t0);
                if finite && t1 > t0 && speed.abs() > 1.0 {
                    c.err(
                        format!("operation.hook.position_m[{k}]"),
                        format!(
                            "moves the hook at {} m/s from the point before, faster than 1 m/s",
                            number_text(speed)
                        ),
                    );
                }
            }
        }
    }
    match &case.operation.wob {
        WobSchedule::Constant { force_n } => {
            c.range("operation.wob.force_n", *force_n, 0.0, 1e6, "N")
        }
        WobSchedule::Table { time_s, force_n } => {
            c.table("operation.wob", time_s, force_n, "time_s", "force_n");
            // The same range as a constant WOB (finiteness is the table's check).
            for (k, f) in force_n.iter().enumerate() {
                if f.is_finite() && !(0.0..=1e6).contains(f) {
                    c.err(
                        format!("operation.wob.force_n[{k}]"),
                        format!("must be between 0 and 1000000 N, got {f}"),
                    );
                }
            }
        }
    }

    // Oscillators.
    if case.oscillators.len() > MAX_OSCILLATORS {
        c.err(
            "oscillators",
            format!(
                "{} oscillators is more than the {MAX_OSCILLATORS} a case may have",
                case.oscillators.len()
            ),
        );
    }
    for (k, o) in case.oscillators.iter().enumerate() {
        let f = format!("oscillators[{k}]");
        if c.finite(&format!("{f}.md_m"), o.md_m) && (o.md_m <= 0.0 || o.md_m > td) {
            c.err(
                format!("{f}.md_m"),
                format!("{} m is outside the string (0 to {td} m)", o.md_m),
            );
        }
        match &o.spec {
            None => {
                c.range(&format!("{f}.amplitude_n"), o.amplitude_n, 0.0, 1e6, "N");
                c.range(
                    &format!("{f}.frequency_hz"),
                    o.frequency_hz,
                    0.01,
                    200.0,
                    "Hz",
                );
            }
            Some(spec) => c.tool_spec(&f, o, spec, case.fluid.flow_rate_m3_per_s),
        }
        c.non_negative(&format!("{f}.start_time_s"), o.start_time_s, "s");
        if o.start_time_s.is_finite() && o.start_time_s >= case.numerics.duration_s {
            c.err(
                format!("{f}.start_time_s"),
                format!(
                    "{} s is after the end of the run ({} s): the tool would never work",
                    o.start_time_s, case.numerics.duration_s
                ),
            );
        }
        match &o.waveform {
            Waveform::HalfSinePulse { duty } => {
                c.range(&format!("{f}.waveform.duty"), *duty, 0.01, 1.0, "")
            }
            Waveform::Table {
                phase,
                force_fraction,
            } => {
                c.table(
                    &format!("{f}.waveform"),
                    phase,
                    force_fraction,
                    "phase",
                    "force_fraction",
                );
                for (j, p) in phase.iter().enumerate() {
                    if !(0.0..1.0).contains(p) {
                        c.err(format!("{f}.waveform.phase[{j}]"), "must be in [0, 1)");
                    }
                }
                for (j, v) in force_fraction.iter().enumerate() {
                    if v.abs() > 10.0 {
                        c.err(
                            format!("{f}.waveform.force_fraction[{j}]"),
                            "must be within ±10",
                        );
                    }
                }
            }
            Waveform::Sine | Waveform::Square => {}
        }
    }
    // Numerics.
    let n = &case.numerics;
    c.positive("numerics.ds_m", n.ds_m, "m");
    if n.ds_m.is_finite() && td.is_finite() && td > 0.0 && n.ds_m > td / 2.0 {
        c.err(
            "numerics.ds_m",
            format!("must be at most half the string length ({} m)", td / 2.0),
        );
    }
    c.positive("numerics.duration_s", n.duration_s, "s");
    if n.duration_s > 3600.0 {
        c.err("numerics.duration_s", "must be at most 3600 s");
    }
    match &n.dt {
        TimeStep::Seconds(dt) => c.positive("numerics.dt", *dt, "s"),
        TimeStep::Keyword(w) if w == "auto" => {}
        TimeStep::Keyword(w) => c.err(
            "numerics.dt",
            format!("must be a number of seconds or \"auto\", got \"{w}\""),
        ),
    }
    c.range("numerics.dt_safety", n.dt_safety, 0.05, 1.0, "");
    c.positive("numerics.record_interval_s", n.record_interval_s, "s");
    if n.record_interval_s.is_finite()
        && n.duration_s.is_finite()
        && n.record_interval_s > n.duration_s
    {
        c.err(
            "numerics.record_interval_s",
            format!("must be shorter than the run ({} s)", n.duration_s),
        );
    }
    let (w0, w1) = case.analysis_window_s();
    if let Some(s) = n.analysis_start_s {
        c.range("numerics.analysis_start_s", s, 0.0, n.duration_s, "s");
    }
    if let Some(e) = n.analysis_end_s {
        c.range("numerics.analysis_end_s", e, 0.0, n.duration_s, "s");
    }
    if w1 <= w0 {
        c.err(
            "numerics.analysis_end_s",
            format!("the analysis window must end after it starts ({w0} s)"),
        );
    }
    for (k, p) in n.probe_md_m.iter().enumerate() {
        c.range(&format!("numerics.probe_md_m[{k}]"), *p, 0.0, td, "m");
    }
    for (k, t) in n.snapshot_times_s.iter().enumerate() {
        // Times after the end are skipped (the end state is always kept), so that shortening
        // a run does not turn its snapshot list into errors.
        c.non_negative(&format!("numerics.snapshot_times_s[{k}]"), *t, "s");
    }
    if n.probe_md_m.len() > 50 {
        c.err("numerics.probe_md_m", "at most 50 probe depths");
    }
    if n.snapshot_times_s.len() > 200 {
        c.err("numerics.snapshot_times_s", "at most 200 snapshot times");
    }

    c.errors
}

/// A number for a message: three decimals in the everyday range, scientific notation outside.
fn number_text(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.3}")
    } else {
        format!("{x:.3e}")
    }
}

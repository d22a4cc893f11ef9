//! Validation: every problem of a case at once, each named by its field path.

use super::*;
use serde::Serialize;

/// A problem with one input: `field` is a dotted path such as `oscillators[2].md_m`.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> FieldError {
        FieldError {
            field: field.into(),
            message: message.into(),
        }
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

/// The largest run accepted: node-steps (time), estimated memory and grid size. A bigger case
/// gets a message naming its size rather than a process or tab that hangs or runs out of memory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunLimits {
    pub max_node_steps: f64,
    pub max_bytes: f64,
    pub max_nodes: usize,
}

/// Native runs: 2e9 node-steps is about 5 s on one core.
pub const NATIVE_LIMITS: RunLimits = RunLimits {
    max_node_steps: 2.0e9,
    max_bytes: 512.0 * 1024.0 * 1024.0,
    max_nodes: 200_000,
};

/// Runs in the page: WebAssembly runs about 2.5 times slower than native code, and a tab has
/// less memory to spare. 6e8 node-steps (eight paper cases) takes about 5 s in a browser;
/// 128 MB of results still draws and exports.
pub const PAGE_LIMITS: RunLimits = RunLimits {
    max_node_steps: 6.0e8,
    max_bytes: 128.0 * 1024.0 * 1024.0,
    max_nodes: 50_000,
};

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
    fn positive(&mut self, field: &str, x: f64, unit: &str) {
        if self.finite(field, x) && x <= 0.0 {
            self.err(field, format!("must be greater than 0 {unit}, got {x}"));
        }
    }
    fn non_negative(&mut self, field: &str, x: f64, unit: &str) {
        if self.finite(field, x) && x < 0.0 {
            self.err(field, format!("must not be negative, got {x} {unit}"));
        }
    }
    fn range(&mut self, field: &str, x: f64, lo: f64, hi: f64, unit: &str) {
        if self.finite(field, x) && !(lo..=hi).contains(&x) {
            self.err(
                field,
                format!("must be between {lo} and {hi} {unit}, got {x}"),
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

/// Check a case for a native run. Returns every problem found; an empty list means the case
/// will run.
pub fn validate(case: &Case) -> Vec<FieldError> {
    validate_with_limits(case, &NATIVE_LIMITS)
}

/// Check a case against the given size limits.
pub fn validate_with_limits(case: &Case, limits: &RunLimits) -> Vec<FieldError> {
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
                    let dogleg_deg = crate::well::dogleg_between(prev, st).to_degrees();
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
        c.positive(
            &format!("{f}.linear_mass_kg_per_m"),
            s.linear_mass_kg_per_m,
            "kg/m",
        );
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
        let steel_area = s.linear_mass_kg_per_m / s.density_kg_m3;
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
        c.range(&format!("{f}.amplitude_n"), o.amplitude_n, 0.0, 1e6, "N");
        c.range(
            &format!("{f}.frequency_hz"),
            o.frequency_hz,
            0.01,
            200.0,
            "Hz",
        );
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

    if c.errors.is_empty() {
        check_size_and_stability(case, limits, &mut c);
    }
    c.errors
}

/// Checks that need the grid: the time step against the stability limit, and the run's size.
/// Every size is first worked out from the inputs alone in f64 (which cannot wrap around) and
/// compared with the limits; the grid is built only when it is known to fit.
fn check_size_and_stability(case: &Case, limits: &RunLimits, c: &mut Checker) {
    let (max_nodes, max_node_steps, max_bytes) =
        (limits.max_nodes, limits.max_node_steps, limits.max_bytes);
    let n = &case.numerics;
    let td = case.well.td_md_m;
    let nodes = crate::string::segment_count_f64(td, n.ds_m) + 1.0;
    if nodes > max_nodes as f64 {
        c.err(
            "numerics.ds_m",
            format!(
                "{} nodes is more than the {max_nodes} a run can hold: use a step of at least {:.3} m",
                count_text(nodes),
                td / (max_nodes - 1) as f64
            ),
        );
        return;
    }
    let model = crate::string::StringModel::new(case);
    let initial = crate::dynamics::initial_state(case, &model);
    if let Some(md) = initial.locked_up_at_md_m {
        c.err(
            "friction.buckling_contact",
            format!(
                "the string locks up: at {md:.0} m MD the helically buckled pipe's wall contact makes the compression run away, so no WOB can reach the bit from the hook (shorten the well, lower the WOB or friction, or turn off buckling contact to see the model without it)"
            ),
        );
        return;
    }
    let choice = crate::dynamics::choose_time_step(case, &model, &initial);
    if !(choice.limit_s.is_finite() && choice.limit_s > 0.0) {
        c.err(
            "numerics.dt",
            format!(
                "the stability limit of this string works out as {:e} s, which no time step can meet: check the string's mass, stiffness and the slip displacement",
                choice.limit_s
            ),
        );
        return;
    }
    if let TimeStep::Seconds(dt) = n.dt {
        if dt > choice.limit_s {
            c.err(
                "numerics.dt",
                format!(
                    "{dt:.3e} s is above the stability limit of {:.3e} s for Δs = {:.3} m (use at most that, or \"auto\")",
                    choice.limit_s, model.ds_m
                ),
            );
            return;
        }
    }
    let dt = choice.dt_s;
    if n.record_interval_s < dt * 0.999 {
        c.err(
            "numerics.record_interval_s",
            format!("must be at least the time step ({dt:.3e} s)"),
        );
    }
    // The solver's step counts are these, rounded to whole numbers; here they stay in f64.
    let steps = (n.duration_s / dt).round().max(1.0);
    let nodes = model.n_nodes() as f64;
    let node_steps = nodes * steps;
    if node_steps > max_node_steps {
        c.err(
            "numerics.duration_s",
            format!(
                "the run is {nodes} nodes × {} steps = {node_steps:.3e} node-steps, more than the {max_node_steps:.0e} allowed: shorten it or use a larger Δs",
                count_text(steps)
            ),
        );
    }
    let bytes = estimated_bytes(case, nodes, steps, dt);
    if bytes > max_bytes {
        c.err(
            "numerics.record_interval_s",
            format!(
                "the recorded results would take about {:.0} MB, more than the {:.0} MB allowed: record less often or fewer probes and snapshots",
                bytes / 1e6,
                max_bytes / 1e6
            ),
        );
    }
    // The window's averages need at least one step in it, or they would be 0/0.
    let (w0, w1) = case.analysis_window_s();
    if (w1 / dt).round() - (w0 / dt).round() < 1.0 {
        c.err(
            "numerics.analysis_end_s",
            format!(
                "the analysis window ({w0} s to {w1} s) must hold at least one time step ({dt:.3e} s)"
            ),
        );
    }
}

/// A number for a message: three decimals in the everyday range, scientific notation outside.
fn number_text(x: f64) -> String {
    if (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.3}")
    } else {
        format!("{x:.3e}")
    }
}

/// A count for a message: whole below a trillion, in scientific notation above.
fn count_text(x: f64) -> String {
    if x < 1e12 {
        format!("{x:.0}")
    } else {
        format!("{x:.3e}")
    }
}

/// Memory a run needs: the grid's arrays plus what the recorder keeps.
pub fn estimated_bytes(case: &Case, nodes: f64, steps: f64, dt_s: f64) -> f64 {
    let n = &case.numerics;
    let record_every = (n.record_interval_s / dt_s).round().max(1.0);
    let samples = steps / record_every + 1.0;
    let series = 3.0 + 4.0 * n.probe_md_m.len() as f64;
    // The time loop's arrays and window sums, and the mean-cycle bins (16 a node, two halves).
    let per_node_arrays = 40.0 + 32.0;
    let snapshot_arrays = 5.0 * (n.snapshot_times_s.len() as f64 + 1.0);
    8.0 * (samples * series + nodes * (per_node_arrays + snapshot_arrays))
}

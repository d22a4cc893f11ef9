//! The solver's setup: the static state a run starts from, the time step against its stability
//! limit, and the checks a case must pass before a run (the schema's own checks, then those
//! that need the grid: stability, lock-up and the run's size).

use crate::case::{self, Case, FieldError, TimeStep};
use crate::statics::{self, Motion, StaticState};
use crate::string::StringModel;

/// Margin on the static contact force when bounding the friction springs' stiffness for the
/// stability limit: the contact force may grow while the string vibrates.
pub const CONTACT_FORCE_MARGIN: f64 = 2.0;

/// The time step the case asks for and the stability limit it is checked against.
#[derive(Clone, Copy, Debug)]
pub struct StepChoice {
    pub dt_s: f64,
    pub limit_s: f64,
    pub n_steps: u64,
}

/// The contact force the friction springs stiffen with: the soft-string part of the static
/// contact, without a helix's wall contact (past it the springs keep their stiffness, see
/// `NodeCoefficients::spring_normal_cap_n`), so a buckled string does not force a tiny step.
pub(super) fn spring_normal_n(model: &StringModel, initial: &StaticState) -> Vec<f64> {
    (0..model.n_nodes())
        .map(|i| initial.normal_force_n[i] - model.helix_contact_n(i, initial.node_force_n[i]))
        .collect()
}

/// Friction-spring stiffness k_s = μ_s·N/x_s of each node for the stability bound.
fn friction_stiffness(model: &StringModel, normal_n: &[f64], slip_m: f64) -> Vec<f64> {
    normal_n
        .iter()
        .zip(&model.mu_static)
        .map(|(n, mu)| mu * n * CONTACT_FORCE_MARGIN / slip_m)
        .collect()
}

/// Resolve Δt ("auto" or seconds) against the stability limit.
pub fn choose_time_step(case: &Case, model: &StringModel, initial: &StaticState) -> StepChoice {
    let ks = friction_stiffness(
        model,
        &spring_normal_n(model, initial),
        case.friction.slip_displacement_m,
    );
    let limit_s = model.stable_time_step_s(&ks);
    let dt_s = match case.numerics.dt {
        TimeStep::Seconds(dt) => dt,
        TimeStep::Keyword(_) => case.numerics.dt_safety * limit_s,
    };
    let n_steps = (case.numerics.duration_s / dt_s).round().max(1.0) as u64;
    StepChoice {
        dt_s,
        limit_s,
        n_steps,
    }
}

/// Which static state a run starts from.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// At the verge of sliding down from rest, with μ_s (the paper's Eq. 8).
    #[default]
    BreakingOut,
    /// Sliding down with μ_d: the state at μ_s runs away (a helix's wall contact).
    Sliding,
    /// Without axial friction, as rotating the string leaves it: the states at μ_s and μ_d
    /// both run away, so only the dynamics (with the tools' help, or without) can say whether
    /// the string slides.
    Rotating,
    /// Sliding down with the friction coefficient a run of the same string mobilised (a limit
    /// search's runs, which start close to where they settle).
    Mobilised,
}

impl Start {
    /// The start in words, for a summary.
    pub fn words(self) -> &'static str {
        match self {
            Start::BreakingOut => "from rest at static friction (μs)",
            Start::Sliding => "sliding at dynamic friction (μd), since the state at μs locks up",
            Start::Rotating => {
                "without axial friction (as rotation leaves the string), since the states at μs and μd lock up"
            }
            Start::Mobilised => "sliding at the friction a run of this string mobilised",
        }
    }
}

/// The static state the run starts from: at the verge of sliding down with μ_s (Eq. 8). Where
/// a helix's wall contact makes that state run away (lock-up at static friction), the run
/// starts from the state sliding with μ_d instead, and where that too runs away, from the
/// state without axial friction: whether the string locks up while it slides (and vibrates)
/// is for the dynamics to say, never for a static state.
pub fn initial_state(case: &Case, model: &StringModel) -> StaticState {
    initial_state_and_start(case, model).0
}

/// [`initial_state`] and which state it is.
pub fn initial_state_and_start(case: &Case, model: &StringModel) -> (StaticState, Start) {
    initial_state_from(case, model, Start::BreakingOut)
}

/// The first of the static states from `first` on (at μ_s, sliding at μ_d, without axial
/// friction) that does not run away. A limit search starts its runs sliding: it asks whether
/// the string keeps sliding, and a string started at μ_d reaches its steady sliding in a few
/// seconds where one breaking out from rest at μ_s takes tens (the paper twin at 4100 m: 30 s).
pub fn initial_state_from(case: &Case, model: &StringModel, first: Start) -> (StaticState, Start) {
    initial_state_mobilised(case, model, first, 0.0)
}

/// [`initial_state_from`], where `Start::Mobilised` (then without axial friction) slides with
/// the friction coefficient `mobilised_mu` on every node.
pub fn initial_state_mobilised(
    case: &Case,
    model: &StringModel,
    first: Start,
    mobilised_mu: f64,
) -> (StaticState, Start) {
    let wob = case.operation.wob.force_n(0.0);
    let order: &[Start] = match first {
        Start::Mobilised => &[Start::Mobilised, Start::Rotating],
        _ => &[Start::BreakingOut, Start::Sliding, Start::Rotating],
    };
    let mobilised = vec![mobilised_mu.abs(); model.n_nodes()];
    let mut fallback = None;
    for &start in order.iter().skip_while(|s| **s != first) {
        let (mu, motion) = match start {
            Start::BreakingOut => (&model.mu_static, Motion::Down),
            Start::Sliding => (&model.mu_dynamic, Motion::Down),
            Start::Rotating => (&model.mu_dynamic, Motion::None),
            Start::Mobilised => (&mobilised, Motion::Down),
        };
        let state = statics::solve(model, wob, mu, motion);
        if state.locked_up_at_md_m.is_none() {
            return (state, start);
        }
        fallback.get_or_insert((state, start));
    }
    fallback.expect("at least one start is tried")
}

/// The hook load at the verge of sliding down from rest (μ_s, Eq. 8): what it takes to start
/// the string sliding. None where that state runs away (it cannot break out from rest).
pub fn breakout_hook_load_n(case: &Case, model: &StringModel) -> Option<f64> {
    let wob = case.operation.wob.force_n(0.0);
    let at_rest = statics::solve(model, wob, &model.mu_static, Motion::Down);
    at_rest
        .locked_up_at_md_m
        .is_none()
        .then_some(at_rest.hook_load_n)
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

/// Check a case for a native run. Returns every problem found; an empty list means the case
/// will run.
pub fn validate(case: &Case) -> Vec<FieldError> {
    validate_with_limits(case, &NATIVE_LIMITS)
}

/// Check a case against the given size limits: the schema's checks, and when those pass, the
/// checks that need the grid.
pub fn validate_with_limits(case: &Case, limits: &RunLimits) -> Vec<FieldError> {
    let errors = case::validate_fields(case);
    if !errors.is_empty() {
        return errors;
    }
    check_size_and_stability(case, limits)
}

/// Checks that need the grid: the time step against the stability limit, and the run's size.
/// Every size is first worked out from the inputs alone in f64 (which cannot wrap around) and
/// compared with the limits; the grid is built only when it is known to fit.
fn check_size_and_stability(case: &Case, limits: &RunLimits) -> Vec<FieldError> {
    let mut errors = Vec::new();
    let (max_nodes, max_node_steps, max_bytes) =
        (limits.max_nodes, limits.max_node_steps, limits.max_bytes);
    let n = &case.numerics;
    let td = case.well.td_md_m;
    let nodes = crate::string::segment_count_f64(td, n.ds_m) + 1.0;
    if nodes > max_nodes as f64 {
        errors.push(FieldError::new(
            "numerics.ds_m",
            format!(
                "{} nodes is more than the {max_nodes} a run can hold: use a step of at least {:.3} m",
                count_text(nodes),
                td / (max_nodes - 1) as f64
            ),
        ));
        return errors;
    }
    let model = crate::string::StringModel::new(case);
    let initial = initial_state(case, &model);
    if let Some(md) = initial.locked_up_at_md_m {
        errors.push(FieldError::new(
            "friction.buckling_contact",
            format!(
                "the string locks up: at {md:.0} m MD the helically buckled pipe's wall contact makes the compression run away, so no WOB can reach the bit from the hook (shorten the well, lower the WOB or friction, or turn off buckling contact to see the model without it)"
            ),
        ));
        return errors;
    }
    let choice = choose_time_step(case, &model, &initial);
    if !(choice.limit_s.is_finite() && choice.limit_s > 0.0) {
        errors.push(FieldError::new(
            "numerics.dt",
            format!(
                "the stability limit of this string works out as {:e} s, which no time step can meet: check the string's mass, stiffness and the slip displacement",
                choice.limit_s
            ),
        ));
        return errors;
    }
    if let TimeStep::Seconds(dt) = n.dt {
        if dt > choice.limit_s {
            errors.push(FieldError::new(
                "numerics.dt",
                format!(
                    "{dt:.3e} s is above the stability limit of {:.3e} s for Δs = {:.3} m (use at most that, or \"auto\")",
                    choice.limit_s, model.ds_m
                ),
            ));
            return errors;
        }
    }
    let dt = choice.dt_s;
    if n.record_interval_s < dt * 0.999 {
        errors.push(FieldError::new(
            "numerics.record_interval_s",
            format!("must be at least the time step ({dt:.3e} s)"),
        ));
    }
    // The solver's step counts are these, rounded to whole numbers; here they stay in f64.
    let steps = (n.duration_s / dt).round().max(1.0);
    let nodes = model.n_nodes() as f64;
    let node_steps = nodes * steps;
    if node_steps > max_node_steps {
        errors.push(FieldError::new(
            "numerics.duration_s",
            format!(
                "the run is {nodes} nodes × {} steps = {node_steps:.3e} node-steps, more than the {max_node_steps:.0e} allowed: shorten it or use a larger Δs",
                count_text(steps)
            ),
        ));
    }
    let bytes = estimated_bytes(case, nodes, steps, dt);
    if bytes > max_bytes {
        errors.push(FieldError::new(
            "numerics.record_interval_s",
            format!(
                "the recorded results would take about {:.0} MB, more than the {:.0} MB allowed: record less often or fewer probes and snapshots",
                bytes / 1e6,
                max_bytes / 1e6
            ),
        ));
    }
    // The window's averages need at least one step in it, or they would be 0/0.
    let (w0, w1) = case.analysis_window_s();
    if (w1 / dt).round() - (w0 / dt).round() < 1.0 {
        errors.push(FieldError::new(
            "numerics.analysis_end_s",
            format!(
                "the analysis window ({w0} s to {w1} s) must hold at least one time step ({dt:.3e} s)"
            ),
        ));
    }
    errors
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
    // The space-time map and its high-rate window (a fixed budget).
    let space_time = super::space_time::budget_bytes(nodes) / 8.0;
    8.0 * (samples * series + nodes * (per_node_arrays + snapshot_arrays) + space_time)
}

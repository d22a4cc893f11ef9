//! The sliding drilling limit: the deepest TD (extending the last hole section and the top
//! string section) at which the string still slides with the set WOB, criterion by criterion.
//!
//! Each depth tried is a settled run (`Case::settling`), judged on four criteria, each on the
//! window means or (with `basis: envelope`) on the vibration's extremes:
//! - `hook_load`: the hook load stays at or above the minimum slack-off weight;
//! - `sliding_to_bottom`: the bit advances at least `min_bit_speed_fraction` of the hook's
//!   advance over the window, so the WOB can be kept;
//! - `lockup`: compression stays below the helical buckling load in hole inclined more than
//!   `string::buckling::LOCKUP_MIN_INCLINATION_DEG` (build, lateral, drop, turn);
//! - `vertical_buckling`: the same in the near-vertical hole above; advice, not governing
//!   unless selected.
//!
//! Every run gives the margins of all four, so one search serves them all: each criterion
//! keeps its own bracket (deepest pass shallower than its shallowest failure) and the next
//! depth goes to the shallowest criterion not yet resolved. A first guess for each comes from
//! the soft-string statics with the friction the dynamic run at the case's own TD mobilised,
//! offset so that it matches that run. The string's layout is kept relative to the bit, so
//! oscillators and the BHA move down with it as the well gets deeper.

use super::limit_fit::{self, CrossingFit};
use super::parallel;
use crate::case::{Case, FieldError};
use crate::dynamics::{validate_with_limits, RunLimits, NATIVE_LIMITS};
use crate::dynamics::{RunDigest, Simulation, Start};
use crate::statics::{self, buckling, Motion};
use crate::string::StringModel;
use crate::validate;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LimitSettings {
    /// The hook load must stay at or above this (N): the minimum slack-off weight.
    pub min_hook_load_n: f64,
    /// Resolution of the search (m).
    pub tolerance_m: f64,
    /// Deepest TD searched (m).
    pub max_md_m: f64,
    /// Judge the window means (default) or the extremes of the vibration.
    pub basis: Basis,
    /// Sliding to bottom: the bit's mean speed must be at least this fraction of the hook's.
    pub min_bit_speed_fraction: f64,
    /// The criteria that decide the limit (`governing`).
    pub criteria: Vec<Criterion>,
    /// The criteria searched and reported beside them; by default all the others.
    pub also_report: Option<Vec<Criterion>>,
}

/// Which forces the criteria are applied to.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    /// Mean hook load and mean axial force over the analysis window: whether the string
    /// slides on average. Stick-slip spikes without oscillators do not make the limit jump.
    #[default]
    Mean,
    /// Lowest hook load and highest compression reached during the window.
    Envelope,
}

impl Default for LimitSettings {
    fn default() -> Self {
        LimitSettings {
            min_hook_load_n: 0.0,
            tolerance_m: 10.0,
            max_md_m: 12_000.0,
            basis: Basis::Mean,
            min_bit_speed_fraction: 0.9,
            criteria: DEFAULT_CRITERIA.to_vec(),
            also_report: None,
        }
    }
}

/// What stops the string sliding.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    HookLoad,
    SlidingToBottom,
    Lockup,
    VerticalBuckling,
}

pub const ALL_CRITERIA: [Criterion; 4] = [
    Criterion::HookLoad,
    Criterion::SlidingToBottom,
    Criterion::Lockup,
    Criterion::VerticalBuckling,
];
pub const DEFAULT_CRITERIA: [Criterion; 3] = [
    Criterion::HookLoad,
    Criterion::SlidingToBottom,
    Criterion::Lockup,
];

impl Criterion {
    fn index(self) -> usize {
        self as usize
    }
    /// The criterion in words, for messages.
    pub fn words(self) -> &'static str {
        match self {
            Criterion::HookLoad => "hook load below the minimum",
            Criterion::SlidingToBottom => "the bit no longer follows the hook",
            Criterion::Lockup => "helical buckling in inclined hole (lock-up)",
            Criterion::VerticalBuckling => "helical buckling in near-vertical hole",
        }
    }
}

/// A criterion's margin at one depth: positive while it holds. Hook load and buckling in N,
/// sliding to bottom as the bit's share of the hook's advance minus the required share.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, PartialEq, Deserialize)]
pub struct Margin {
    pub margin: f64,
    /// Where along the string it binds (0 for the hook and the bit-follow criterion).
    pub md_m: f64,
    /// Standard error of the margin from the run's batch means (0 where not estimated: the
    /// buckling margins): a window of stick-slip knows its means only so well.
    #[serde(default)]
    pub se: f64,
}

impl Margin {
    /// Fails beyond doubt: below zero by more than twice its standard error.
    pub fn clearly_fails(&self) -> bool {
        self.margin + 2.0 * self.se < 0.0
    }
    /// Holds beyond doubt.
    pub fn clearly_holds(&self) -> bool {
        self.margin - 2.0 * self.se >= 0.0
    }
}

/// How one depth fares.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, PartialEq, Deserialize)]
pub struct Evaluation {
    pub td_m: f64,
    /// Indexed like `ALL_CRITERIA`; None where a criterion does not apply (no hook motion,
    /// no hole of that inclination).
    pub margins: [Option<Margin>; 4],
    pub settled: bool,
    pub duration_s: f64,
    /// Which static state the run started from.
    #[serde(default)]
    pub start: Start,
    /// The string's average friction coefficient over the window (friction over contact).
    #[serde(default)]
    pub friction_coefficient: f64,
}

impl Evaluation {
    pub fn margin(&self, c: Criterion) -> Option<Margin> {
        self.margins[c.index()]
    }
    fn passes(&self, c: Criterion) -> bool {
        self.margin(c).is_none_or(|m| m.margin >= 0.0)
    }
}

/// The margins of every criterion from a run's digest.
pub fn margins(digest: &RunDigest, settings: &LimitSettings) -> [Option<Margin>; 4] {
    let envelope = settings.basis == Basis::Envelope;
    let hook = if envelope {
        digest.min_hook_load_n
    } else {
        digest.mean_hook_load_n
    };
    let buckle = |m: Option<crate::dynamics::BucklingMargin>| {
        m.map(|b| Margin {
            margin: b.margin_n,
            md_m: b.md_m,
            se: 0.0,
        })
    };
    let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
    let (lockup, vertical) = if envelope {
        (digest.lockup_envelope, digest.vertical_buckling_envelope)
    } else {
        (digest.lockup, digest.vertical_buckling)
    };
    let follow = (digest.hook_speed_m_s > 1e-7).then(|| Margin {
        margin: digest.bit_speed_m_s / digest.hook_speed_m_s - settings.min_bit_speed_fraction,
        md_m: 0.0,
        se: finite(digest.bit_speed_se_m_s / digest.hook_speed_m_s.abs()),
    });
    [
        Some(Margin {
            margin: hook - settings.min_hook_load_n,
            md_m: 0.0,
            se: if envelope {
                0.0
            } else {
                finite(digest.mean_hook_load_se_n)
            },
        }),
        follow,
        buckle(lockup),
        buckle(vertical),
    ]
}

/// The case at `td_m` as the search runs it: where a fixed time step of the case's own is past
/// the stability limit at that depth (a longer string presses harder on the wall, which
/// stiffens its friction springs), the step is chosen for that depth ("auto") instead. The
/// step is a numerical choice, not a property of the well.
fn at_depth_for_search(case: &Case, td_m: f64) -> Case {
    let mut c = at_depth(case, td_m);
    if let crate::case::TimeStep::Seconds(dt) = c.numerics.dt {
        let model = StringModel::new(&c);
        let (initial, _) = crate::dynamics::initial_state_from(&c, &model, Start::Sliding);
        if initial.locked_up_at_md_m.is_none() {
            let limit = crate::dynamics::choose_time_step(&c, &model, &initial).limit_s;
            if limit.is_finite() && limit > 0.0 && dt > limit {
                c.numerics.dt = crate::case::TimeStep::Keyword("auto".into());
            }
        }
    }
    c
}

/// The case drilled on (or pulled back) to `td_m`, its string layout kept from the bit.
pub fn at_depth(case: &Case, td_m: f64) -> Case {
    let mut c = case.clone();
    let delta = td_m - case.well.td_md_m;
    c.well.td_md_m = td_m;
    // Hole sections: the one that reaches TD becomes the last and ends there.
    if let Some(k) = c.hole.iter().position(|h| h.bottom_md_m >= td_m) {
        c.hole.truncate(k + 1);
    }
    if let Some(last) = c.hole.last_mut() {
        last.bottom_md_m = td_m;
    }
    if let Some(top) = c.string.last_mut() {
        top.length_m += delta;
    }
    for o in &mut c.oscillators {
        o.md_m += delta;
    }
    c.oscillators.retain(|o| o.md_m > 0.0);
    for p in &mut c.numerics.probe_md_m {
        *p = p.clamp(0.0, td_m);
    }
    c
}

/// Why a depth could not be judged.
#[derive(Clone, Debug, PartialEq)]
pub enum CheckError {
    /// The case at that depth does not validate (its fields named).
    Invalid { td_m: f64, errors: Vec<FieldError> },
    /// The run at that depth became non-finite.
    Diverged { td_m: f64, message: String },
}

impl std::fmt::Display for CheckError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CheckError::Invalid { td_m, errors } => {
                write!(f, "at TD {td_m:.1} m the case is not valid: ")?;
                let list: Vec<String> = errors.iter().map(FieldError::to_string).collect();
                write!(f, "{}", list.join("; "))
            }
            CheckError::Diverged { td_m, message } => write!(f, "at TD {td_m:.1} m {message}"),
        }
    }
}

/// Run the case at its own TD (as it is: the caller decides on settling) and measure its
/// margin to each criterion. Also returns the digest.
pub fn check(case: &Case, settings: &LimitSettings) -> Result<(Evaluation, RunDigest), CheckError> {
    check_with_limits(case, settings, &NATIVE_LIMITS)
}

/// [`check`] with the run-size limits of the caller (the page's are smaller than native ones).
pub fn check_with_limits(
    case: &Case,
    settings: &LimitSettings,
    limits: &RunLimits,
) -> Result<(Evaluation, RunDigest), CheckError> {
    check_from(case, settings, limits, None)
}

/// [`check_with_limits`], the run starting sliding at the friction coefficient `mobilised_mu`
/// (`Start::Mobilised`) where given, else sliding at μ_d.
fn check_from(
    case: &Case,
    settings: &LimitSettings,
    limits: &RunLimits,
    mobilised_mu: Option<f64>,
) -> Result<(Evaluation, RunDigest), CheckError> {
    let td_m = case.well.td_md_m;
    let errors = validate_with_limits(case, limits);
    if let [only] = &errors[..] {
        if only.field == "friction.buckling_contact" {
            // Locked up in the statics already: it fails the hook load and lock-up outright.
            return Ok((locked_up(case, td_m, settings), RunDigest::default()));
        }
    }
    if !errors.is_empty() {
        return Err(CheckError::Invalid { td_m, errors });
    }
    let start = match mobilised_mu {
        Some(mu) => Simulation::starting_mobilised(case, Start::Mobilised, mu),
        None => Simulation::starting(case, Start::Sliding),
    };
    let out = start
        .digest_only()
        .stop_when_stationary()
        .run()
        .map_err(|e| CheckError::Diverged {
            td_m,
            message: e.to_string(),
        })?;
    let d = out.digest;
    Ok((
        Evaluation {
            td_m,
            margins: margins(&d, settings),
            settled: d.settled,
            duration_s: d.duration_s,
            start: d.start,
            friction_coefficient: d.string_avg_friction_coefficient,
        },
        d,
    ))
}

/// Margin given to the hook load and lock-up where the string has no static state: it locks
/// up (a finite stand-in for "unbounded", so that results stay plain JSON).
pub const LOCKED_UP_MARGIN: f64 = -1e30;

/// The evaluation of a depth whose static state runs away (see `StaticState::locked_up_at_md_m`).
fn locked_up(case: &Case, td_m: f64, settings: &LimitSettings) -> Evaluation {
    let model = StringModel::new(case);
    let st = crate::dynamics::initial_state(case, &model);
    let md_m = st.locked_up_at_md_m.unwrap_or(0.0);
    let fail = |md_m| {
        Some(Margin {
            margin: LOCKED_UP_MARGIN,
            md_m,
            se: 0.0,
        })
    };
    // Nothing slides: the hook cannot push the bit on (the bit does not follow at all), and the
    // compression runs past every buckling load, in inclined and in vertical hole alike.
    let stuck = Some(Margin {
        margin: -settings.min_bit_speed_fraction,
        md_m: 0.0,
        se: 0.0,
    });
    Evaluation {
        td_m,
        margins: [fail(0.0), stuck, fail(md_m), fail(md_m)],
        settled: true,
        duration_s: 0.0,
        start: Start::BreakingOut,
        friction_coefficient: 0.0,
    }
}

/// One criterion's result in one search.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, PartialEq, Deserialize)]
pub struct CriterionSearch {
    /// Deepest TD found to hold (None: it fails even at the shallowest depth searched, or it
    /// holds to the deepest; `bound` says which).
    pub limit_md_m: Option<f64>,
    /// Shallowest TD found to fail, and where along the string it binds there.
    pub first_fails_md_m: Option<f64>,
    pub binds_at_md_m: Option<f64>,
    pub bound: Option<Bound>,
    /// Width of the final bracket among the runs on the case's own grid (or the coarse grid's
    /// where no fit was possible).
    pub resolution_m: Option<f64>,
    pub on_case_grid: bool,
    /// Half-width of the limit's 95 % interval, m: the fit's own (the runs' scatter about the
    /// line, stick-slip included) combined with the grid's (`grid_shift_m`).
    #[serde(default)]
    pub uncertainty_m: Option<f64>,
    /// The straight line through the margins of the runs around the crossing
    /// (`limit_fit`), whose zero is `limit_md_m`.
    #[serde(default)]
    pub fit: Option<CrossingFit>,
    /// The case-grid crossing minus the one the grid four times coarser gave, m: a
    /// first-order estimate of the grid's error is a third of it (Richardson, ratio 4).
    #[serde(default)]
    pub grid_shift_m: Option<f64>,
}

/// Which end of the search a criterion reached without being bracketed.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    /// It still holds at `max_md_m`.
    Deepest,
    /// It fails even at the shallowest TD the string's layout allows.
    Shallowest,
    /// It never applies (no hole of that inclination, or the hook does not move).
    NotApplicable,
    /// It fails only well past the governing limit, where the string no longer slides: its
    /// crossing is hypothetical and is given from the coarse grid alone.
    PastLimit,
    /// Its margin does not fall steadily with depth on the case's grid around where it failed
    /// on the coarse grid (the runs there mostly hold): no line, so no limit, from it.
    Unsteady,
}

/// One search (with or without the oscillators).
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, PartialEq, Deserialize)]
pub struct Search {
    /// Deepest TD at which every selected criterion holds; None if one fails at the
    /// shallowest depth searched.
    pub limit: Option<f64>,
    /// Half-width of the limit's 95 % interval, m (the governing criterion's).
    #[serde(default)]
    pub limit_uncertainty_m: Option<f64>,
    /// The selected criterion that binds first, and where along the string.
    pub governing: Option<Criterion>,
    pub governing_md_m: Option<f64>,
    pub criteria: BTreeMap<Criterion, CriterionSearch>,
    pub evaluations: usize,
    /// The work of those runs in runs of the case as planned (a coarse run is a sixteenth).
    #[serde(default)]
    pub run_equivalents: f64,
    /// Depths whose run reached its maximum duration without settling.
    pub unsettled_td_m: Vec<f64>,
    /// Every depth tried, in order.
    pub tried: Vec<Evaluation>,
}

/// The statics' view of a depth: margins from the soft-string state at a uniform friction
/// coefficient, for a first guess of where each criterion binds.
fn static_margins(case: &Case, mu: f64, settings: &LimitSettings) -> [Option<f64>; 4] {
    let model = StringModel::new(case);
    let mu_nodes = vec![mu; model.n_nodes()];
    let st = statics::solve(
        &model,
        case.operation.wob.force_n(0.0),
        &mu_nodes,
        Motion::Down,
    );
    let angle = buckling::LOCKUP_MIN_INCLINATION_DEG.to_radians();
    let pick = |inclined: bool| {
        (0..model.n_nodes())
            .filter(|&i| (model.inclination_rad[i] > angle) == inclined)
            .map(|i| model.helical_n[i] + st.node_force_n[i])
            .reduce(f64::min)
    };
    let hook = st.hook_load_n - settings.min_hook_load_n;
    // The bit stops following about where the hook load runs out; the statics say no more.
    let follow = Some(st.hook_load_n);
    [Some(hook), follow, pick(true), pick(false)]
}

/// Depth where a margin that is `m0` at `d0` crosses zero, by the statics offset to match:
/// bisection on the static margin between `lo` and `hi`. None if it does not cross there.
fn static_guess(
    case: &Case,
    criterion: Criterion,
    mu: f64,
    settings: &LimitSettings,
    offset: f64,
    lo: f64,
    hi: f64,
) -> Option<f64> {
    let m = |td: f64| {
        static_margins(&at_depth(case, td), mu, settings)[criterion.index()].map(|x| x + offset)
    };
    let (mut a, mut b) = (lo, hi);
    let (ma, mb) = (m(a)?, m(b)?);
    if ma < 0.0 || mb >= 0.0 {
        return None;
    }
    while b - a > 0.25 * settings.tolerance_m {
        let mid = 0.5 * (a + b);
        match m(mid) {
            Some(x) if x >= 0.0 => a = mid,
            Some(_) => b = mid,
            None => return None,
        }
    }
    Some(0.5 * (a + b))
}

/// A criterion's bracket among the depths tried: its shallowest failure, and the deepest
/// pass shallower than that (so a noisy margin cannot put the limit past a failure).
#[derive(Clone, Copy, Debug)]
struct Bracket {
    pass: Option<Tried>,
    fail: Option<Tried>,
    applies: bool,
}

/// One run's margin to one criterion.
#[derive(Clone, Copy, Debug)]
struct Tried {
    td_m: f64,
    margin: f64,
    binds_at_md_m: f64,
    fails: bool,
    holds: bool,
}

fn bracket(tried: &[Evaluation], c: Criterion) -> Bracket {
    let runs = || {
        tried.iter().filter_map(move |e| {
            e.margin(c).map(|m| Tried {
                td_m: e.td_m,
                margin: m.margin,
                binds_at_md_m: m.md_m,
                fails: m.clearly_fails(),
                holds: m.clearly_holds(),
            })
        })
    };
    let applies = runs().next().is_some();
    // A failure is one beyond the run's own scatter: a window of stick-slip can dip below
    // zero by chance where the string slides on average.
    let fail = runs()
        .filter(|t| t.fails)
        .min_by(|a, b| a.td_m.total_cmp(&b.td_m));
    // A pass likewise holds beyond its scatter; runs within their scatter of zero are the
    // fit's to weigh, not the bracket's.
    let pass = runs()
        .filter(|t| t.holds && fail.is_none_or(|f| t.td_m < f.td_m))
        .max_by(|a, b| a.td_m.total_cmp(&b.td_m));
    Bracket {
        pass,
        fail,
        applies,
    }
}

/// The most evaluations one search may make (a guard; the paper case needs about thirty).
const MAX_EVALUATIONS: usize = 120;

/// How far past the shallowest failure of a selected criterion (in coarse resolutions) the
/// other criteria are still searched.
const PAST_LIMIT_MARGIN_TOLERANCES: f64 = 2.0;

/// How much coarser the bracketing grid is than the case's, in Δs (and so in Δt).
const COARSE_FACTOR: f64 = 4.0;

/// The case on a grid `COARSE_FACTOR` times coarser, its time step chosen for that grid
/// ("auto": a fixed step of the case's own may be past the coarse grid's stability limit).
/// A sixteenth of the work; on the paper case Δs 12 m against 3 m moves the settled mean
/// hook load by about 0.1 %, well inside what the coarse phase needs to bracket.
fn coarser(case: &Case) -> Case {
    let mut c = case.clone();
    let n = &mut c.numerics;
    n.ds_m *= COARSE_FACTOR;
    n.dt = crate::case::TimeStep::Keyword("auto".into());
    n.record_interval_s *= COARSE_FACTOR;
    n.snapshot_times_s.clear();
    n.probe_md_m.clear();
    c
}

/// The depths one search may try, and how it runs each.
struct Searcher<'a> {
    case: Case,
    settings: &'a LimitSettings,
    limits: &'a RunLimits,
    min_md: f64,
    max_md: f64,
}

impl Searcher<'_> {
    fn eval(&self, td: f64, tried: &mut Vec<Evaluation>) -> Result<(), CheckError> {
        if tried.iter().any(|e| (e.td_m - td).abs() < 1e-6) {
            return Ok(());
        }
        let at_depth = at_depth_for_search(&self.case, td);
        // Start where the nearest depth tried settled: its mobilised friction (within the
        // friction coefficients' range), so that the run's transient is short.
        let model_mu = |e: &Evaluation| e.friction_coefficient.abs();
        let mobilised = tried
            .iter()
            .filter(|e| e.duration_s > 0.0 && model_mu(e) > 0.0)
            .min_by(|a, b| (a.td_m - td).abs().total_cmp(&(b.td_m - td).abs()))
            .map(model_mu);
        let (e, _) = check_from(&at_depth, self.settings, self.limits, mobilised)?;
        tried.push(e);
        Ok(())
    }

    /// Bracket each criterion in `order` to `tol` among `tried` (adding runs as needed).
    fn resolve(
        &self,
        order: &[Criterion],
        tol: f64,
        guesses: &mut [Option<f64>; 4],
        tried: &mut Vec<Evaluation>,
        budget: &mut usize,
    ) -> Result<(), CheckError> {
        let min_md = self.min_md;
        'criteria: for &c in order {
            // Past the shallowest clear failure of a selected criterion (and a margin) the
            // string no longer slides: no other criterion is searched deeper.
            let max_md = self
                .settings
                .criteria
                .iter()
                .filter_map(|&s| bracket(tried, s).fail.map(|f| f.td_m))
                .reduce(f64::min)
                .map_or(self.max_md, |f| {
                    (f + PAST_LIMIT_MARGIN_TOLERANCES * tol).min(self.max_md)
                });
            let mut step = 500.0_f64.max(4.0 * tol);
            let mut last_width = f64::INFINITY;
            let mut guess = guesses[c.index()].take();
            loop {
                if *budget == 0 {
                    return Ok(());
                }
                let b = bracket(tried, c);
                if !b.applies {
                    continue 'criteria;
                }
                let next = match (b.pass, b.fail) {
                    (Some(p), Some(f)) => {
                        let width = f.td_m - p.td_m;
                        if width <= tol || p.td_m >= max_md {
                            continue 'criteria;
                        }
                        let x = if width > 0.5 * last_width {
                            // The last step did not halve the bracket: bisect.
                            0.5 * (p.td_m + f.td_m)
                        } else if let Some(g) = guess.take().filter(|g| *g > p.td_m && *g < f.td_m)
                        {
                            g
                        } else if p.margin - f.margin > 0.0 {
                            // Regula falsi on the margin, which is nearly linear in depth.
                            p.td_m + width * p.margin / (p.margin - f.margin)
                        } else {
                            0.5 * (p.td_m + f.td_m)
                        };
                        last_width = width;
                        x.clamp(p.td_m + 0.25 * tol, f.td_m - 0.25 * tol)
                    }
                    (Some(p), None) => {
                        if p.td_m >= max_md {
                            continue 'criteria;
                        }
                        match guess.take().filter(|g| *g > p.td_m) {
                            // Aim just past the guess so that one run brackets it.
                            Some(g) => (g + 0.5 * tol).min(max_md),
                            None => {
                                let x = (p.td_m + step).min(max_md);
                                step *= 2.0;
                                x
                            }
                        }
                    }
                    (None, Some(f)) => {
                        if f.td_m <= min_md {
                            continue 'criteria;
                        }
                        match guess.take().filter(|g| *g < f.td_m) {
                            Some(g) => (g - 0.5 * tol).max(min_md),
                            None => {
                                let x = (f.td_m - step).max(min_md);
                                step *= 2.0;
                                x
                            }
                        }
                    }
                    (None, None) => continue 'criteria,
                };
                if tried.iter().any(|e| (e.td_m - next).abs() < 1e-6) {
                    continue 'criteria; // nothing new to learn there
                }
                *budget -= 1;
                self.eval(next, tried)?;
            }
        }
        Ok(())
    }
}

/// The case as the search runs it: settling (`Case::settling`), and, where the case leaves its
/// analysis window to the default, the window from a quarter of the duration. The search's runs
/// start sliding (`Start::Sliding`), which leaves a transient of a few seconds where breaking
/// out from rest leaves tens; the settling test still moves a window that starts too early.
pub(crate) fn search_case(case: &Case) -> Case {
    let mut c = case.settling();
    if c.numerics.analysis_start_s.is_none() && c.numerics.analysis_end_s.is_none() {
        c.numerics.analysis_start_s = Some(SEARCH_WINDOW_START * c.numerics.duration_s);
    }
    c
}

/// Where the analysis window of a search's run starts, as a share of its duration.
const SEARCH_WINDOW_START: f64 = 0.25;

/// Search the limit of every criterion for one case, on settled runs (`Case::settling`).
///
/// First on a grid four times as coarse, every criterion to a resolution of eight tolerances (at
/// least 50 m); then on the case's own grid, from the coarse brackets, the selected criteria
/// that may govern (those failing within one coarse resolution of the shallowest) to the
/// tolerance. The others keep the coarse resolution, which each result states.
pub fn search(case: &Case, settings: &LimitSettings) -> Result<Search, CheckError> {
    search_with_limits(case, settings, &NATIVE_LIMITS)
}

/// [`search`] with every depth checked against the caller's run-size limits.
pub fn search_with_limits(
    case: &Case,
    settings: &LimitSettings,
    limits: &RunLimits,
) -> Result<Search, CheckError> {
    // Settings out of range could hang the search (a resolution of 0): refuse them first.
    let problems = check_settings(settings);
    if !problems.is_empty() {
        return Err(CheckError::Invalid {
            td_m: case.well.td_md_m,
            errors: problems,
        });
    }
    let case = search_case(case);
    let tol = settings.tolerance_m;
    let coarse_tol = (8.0 * tol).max(50.0);
    let bottom_sections: f64 = case.string[..case.string.len() - 1]
        .iter()
        .map(|s| s.length_m)
        .sum();
    // The shallowest TD: below the bottom sections, and past a build-and-hold's kick-off point
    // (a TD above it is not that well).
    let kop_m = match &case.well.trajectory {
        crate::case::Trajectory::BuildAndHold { kop_md_m, .. } => *kop_md_m,
        crate::case::Trajectory::Survey { .. } => 0.0,
    };
    let min_md = (bottom_sections + 8.0 * case.numerics.ds_m)
        .max(20.0 * case.numerics.ds_m)
        .max(kop_m + 8.0 * case.numerics.ds_m);
    let max_md = settings.max_md_m.max(min_md);
    let base = case.well.td_md_m.clamp(min_md, max_md);
    let mut budget = MAX_EVALUATIONS;

    // Coarse: every criterion, first guesses from the statics.
    let coarse = Searcher {
        case: coarser(&case),
        settings,
        limits,
        min_md,
        max_md,
    };
    let (first, digest) =
        check_with_limits(&at_depth_for_search(&coarse.case, base), settings, limits)?;
    let mut coarse_tried = vec![first.clone()];
    let mu = digest.string_avg_friction_coefficient.abs();
    let statics_here = static_margins(&at_depth(&case, base), mu, settings);
    let mut guesses: [Option<f64>; 4] = [None; 4];
    for c in ALL_CRITERIA {
        let (Some(dynamic), Some(stat)) = (first.margin(c), statics_here[c.index()]) else {
            continue;
        };
        // The statics know nothing of the bit following the hook; they guess it with the
        // hook load's own crossing.
        let offset = if c == Criterion::SlidingToBottom {
            0.0
        } else {
            dynamic.margin - stat
        };
        let (lo, hi) = if dynamic.margin >= 0.0 {
            (base, max_md)
        } else {
            (min_md, base)
        };
        guesses[c.index()] = static_guess(&case, c, mu, settings, offset, lo, hi);
    }
    let others: Vec<Criterion> = match &settings.also_report {
        Some(list) => list.clone(),
        None => ALL_CRITERIA.to_vec(),
    };
    let order: Vec<Criterion> = settings
        .criteria
        .iter()
        .copied()
        .chain(
            others
                .into_iter()
                .filter(|c| !settings.criteria.contains(c)),
        )
        .collect();
    coarse.resolve(
        &order,
        coarse_tol,
        &mut guesses,
        &mut coarse_tried,
        &mut budget,
    )?;

    // Fine: every criterion bracketed on the coarse grid, the selected ones first, fitted on
    // the case's own grid around its crossing.
    let fine = Searcher {
        case,
        settings,
        limits,
        min_md,
        max_md,
    };
    let mut fine_tried: Vec<Evaluation> = Vec::new();
    let mut fits: [Option<FineResult>; 4] = [None; 4];
    let mut attempted = [false; 4];
    // Each bracketed criterion's coarse crossing, and the fit's spacing from its bracket.
    let coarse_crossings: Vec<(Criterion, f64, f64)> = order
        .iter()
        .filter_map(|&c| {
            let b = bracket(&coarse_tried, c);
            let (p, f) = (b.pass?, b.fail?);
            let width = f.td_m - p.td_m;
            let crossing = if p.margin - f.margin > 0.0 {
                p.td_m + width * p.margin / (p.margin - f.margin)
            } else {
                0.5 * (p.td_m + f.td_m)
            };
            let spacing = (0.25 * width)
                .min(MAX_FIT_SPACING_M)
                .max(FIT_SPACING_TOLERANCES * tol);
            Some((c, crossing, spacing))
        })
        .collect();
    // The selected criterion that crosses shallowest on the coarse grid goes first: it sets
    // the limit, and a criterion crossing well past that limit is not searched on the case's
    // grid (the string no longer slides there, so its crossing is hypothetical).
    let first = coarse_crossings
        .iter()
        .filter(|x| settings.criteria.contains(&x.0))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .copied();
    // Each criterion fitted is first fitted on the coarse grid too (five runs, a sixteenth of
    // the work each): its crossing there is where the fine fit starts, and what the grid's
    // shift is measured from.
    let mut ceiling = f64::INFINITY;
    let governing_first = first.into_iter().chain(
        coarse_crossings
            .iter()
            .copied()
            .filter(|x| Some(x.0) != first.map(|f| f.0)),
    );
    for (c, crossing, spacing) in governing_first {
        if crossing > ceiling {
            continue;
        }
        let on_coarse = coarse.fit(
            c,
            crossing,
            spacing,
            tol,
            COARSE_FIT_RUNS,
            &mut coarse_tried,
            &mut budget,
        )?;
        let crossing = on_coarse.map_or(crossing, |r| r.fit.crossing_md_m);
        let max_runs = if settings.criteria.contains(&c) {
            MAX_FIT_RUNS
        } else {
            ADVISORY_FIT_RUNS
        };
        attempted[c.index()] = true;
        let r = fine.fit(
            c,
            crossing,
            spacing,
            tol,
            max_runs,
            &mut fine_tried,
            &mut budget,
        )?;
        if Some(c) == first.map(|f| f.0) {
            if let Some(r) = r {
                ceiling = r.fit.crossing_md_m + r.fit.fit_half_width_m + coarse_tol;
            }
        }
        fits[c.index()] = r;
    }
    Ok(summarise_search(
        &coarse_tried,
        &fine_tried,
        &fits,
        &attempted,
        settings,
        ceiling,
    ))
}

/// Runs of the first fit on the case's grid: five, two spacings each side of the estimate.
const FIT_RUNS_EACH_SIDE: i32 = 2;
/// The most runs one selected criterion's fit takes before it reports the interval it has:
/// without tools the paper string's stick-slip leaves each run's hook load uncertain by about
/// 6 kN, some 80 m of TD, and 13 runs bring the crossing to about ±50 m (95 %).
const MAX_FIT_RUNS: usize = 13;
/// A criterion that does not decide the limit (reported beside it) is confirmed on the case's
/// grid by three runs around its coarse-grid crossing (and fitted there by five).
const ADVISORY_FIT_RUNS: usize = 3;
const COARSE_FIT_RUNS: usize = 5;
/// Times a fit whose zero falls outside its runs may move them there.
const MAX_RECENTRES: usize = 3;
/// The fit's runs are at least this many tolerances apart (a wider base pins the slope)...
const FIT_SPACING_TOLERANCES: f64 = 2.0;
/// ...and at most this far apart (m), so that the margin stays close to a straight line over
/// the ±100 m they span.
const MAX_FIT_SPACING_M: f64 = 50.0;

/// A criterion's fit on the case's grid and the coarse estimate it started from.
#[derive(Clone, Copy, Debug)]
struct FineResult {
    fit: CrossingFit,
    coarse_crossing_m: f64,
}

impl Searcher<'_> {
    /// The runs around `estimate` that fit criterion `c`'s crossing: first five `spacing`
    /// apart, moved where the line crosses if it crosses outside them, then one more at a time
    /// beside the crossing until its interval is within `tol` or `max_runs` are in. A fit
    /// counts only where its zero lies among its runs: it interpolates, never extrapolates.
    #[allow(clippy::too_many_arguments)]
    fn fit(
        &self,
        c: Criterion,
        estimate: f64,
        spacing: f64,
        tol: f64,
        max_runs: usize,
        tried: &mut Vec<Evaluation>,
        budget: &mut usize,
    ) -> Result<Option<FineResult>, CheckError> {
        let mut centre = estimate;
        let near = |tried: &[Evaluation], td: f64, within: f64| {
            tried.iter().any(|e| (e.td_m - td).abs() < within)
        };
        let reach = (FIT_RUNS_EACH_SIDE as f64 + 0.5) * spacing;
        let points_near = |tried: &[Evaluation], centre: f64| -> Vec<(f64, f64, f64)> {
            tried
                .iter()
                .filter(|e| (e.td_m - centre).abs() <= reach)
                .filter_map(|e| {
                    let m = e.margin(c)?;
                    Some((e.td_m, m.margin, m.se))
                })
                .collect()
        };
        let done = |fit: CrossingFit| FineResult {
            fit,
            coarse_crossing_m: estimate,
        };
        // Three runs to start with on the case's grid (a smooth margin needs no more, a noisy
        // one gets more one at a time), five on the coarse grid, where runs are cheap.
        let each_side = if max_runs == COARSE_FIT_RUNS {
            FIT_RUNS_EACH_SIDE
        } else {
            1
        };
        for _ in 0..=MAX_RECENTRES {
            for k in -each_side..=each_side {
                let td = (centre + k as f64 * spacing).clamp(self.min_md, self.max_md);
                if *budget > 0 && !near(tried, td, 0.25 * spacing) {
                    *budget -= 1;
                    self.eval(td, tried)?;
                }
            }
            let mut extra = 0;
            loop {
                let points = points_near(tried, centre);
                let Some(fit) = limit_fit::fit_crossing(&points) else {
                    // The runs near here show no falling margin (noise on a short base):
                    // widen to every run there is.
                    break;
                };
                let lowest = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
                let highest = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
                let x = fit.crossing_md_m;
                if x < lowest || x > highest {
                    // Its zero lies outside its runs: move them there (at most two spans).
                    let far = 2.0 * FIT_RUNS_EACH_SIDE as f64 * spacing;
                    centre = x.clamp(centre - far, centre + far);
                    break;
                }
                // Enough runs: within the tolerance, or within the grid's own error (the shift
                // from the coarse grid), which more runs on this grid cannot shrink.
                let grid_m = GRID_ERROR_SHARE * (x - estimate).abs();
                if fit.fit_half_width_m <= tol.max(grid_m)
                    || points.len() >= max_runs
                    || *budget == 0
                {
                    return Ok(Some(done(fit)));
                }
                // One more run beside the crossing, on alternate sides, at the first of these
                // offsets (in spacings) not already run.
                const OFFSETS: [f64; 8] = [0.25, -0.25, 0.75, -0.75, 0.5, -0.5, 1.25, -1.25];
                let next = OFFSETS
                    .iter()
                    .cycle()
                    .skip(extra % OFFSETS.len())
                    .take(OFFSETS.len())
                    .map(|o| (x + o * spacing).clamp(self.min_md, self.max_md))
                    .find(|&td| !near(tried, td, 0.1 * spacing));
                let Some(td) = next else {
                    return Ok(Some(done(fit)));
                };
                extra += 1;
                *budget -= 1;
                self.eval(td, tried)?;
            }
        }
        // Still moving after every recentre, or no falling line near the estimate: a line
        // through every run on this grid for the criterion, if its zero lies among them.
        let all: Vec<(f64, f64, f64)> = tried
            .iter()
            .filter_map(|e| {
                let m = e.margin(c)?;
                Some((e.td_m, m.margin, m.se))
            })
            .collect();
        let lowest = all.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
        let highest = all.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
        Ok(limit_fit::fit_crossing(&all)
            .filter(|f| (lowest..=highest).contains(&f.crossing_md_m))
            .map(done))
    }
}

/// Share of the coarse-to-fine shift of a crossing taken as the case grid's own error. A
/// smooth second-order solution would keep a fifteenth of it (Richardson, ratio 4), a first-order
/// one a third; friction switching between stick and slip converges neither way (on the paper
/// case with tools, halving Δs from 3 to 1.5 m moved the hook-load crossing by 21 m, more than
/// the 9 to 26 m between Δs 12 and 3 m). The whole shift is the honest scale of the grid's error.
const GRID_ERROR_SHARE: f64 = 1.0;

fn summarise_search(
    coarse: &[Evaluation],
    fine: &[Evaluation],
    fits: &[Option<FineResult>; 4],
    attempted: &[bool; 4],
    settings: &LimitSettings,
    ceiling_md_m: f64,
) -> Search {
    let mut criteria = BTreeMap::new();
    for c in ALL_CRITERIA {
        let fitted = fits[c.index()];
        let on_fine = fitted.is_some();
        let coarse_bracket = bracket(coarse, c);
        let b = if on_fine {
            bracket(fine, c)
        } else {
            coarse_bracket
        };
        let deepest_tried = coarse
            .iter()
            .chain(fine)
            .filter(|e| e.margin(c).is_some())
            .map(|e| e.td_m)
            .fold(f64::NEG_INFINITY, f64::max);
        let bound = if !coarse_bracket.applies {
            Some(Bound::NotApplicable)
        } else if coarse_bracket.fail.is_none() && deepest_tried >= settings.max_md_m - 1e-6 {
            Some(Bound::Deepest)
        } else if coarse_bracket.fail.is_none() {
            // It held as deep as the search went, which stopped past the limit.
            Some(Bound::PastLimit)
        } else if coarse_bracket.pass.is_none() {
            Some(Bound::Shallowest)
        } else if !on_fine && coarse_bracket.fail.is_some_and(|f| f.td_m > ceiling_md_m) {
            Some(Bound::PastLimit)
        } else if !on_fine && attempted[c.index()] {
            // Runs on the case's grid around its coarse failure give no falling margin to
            // fit: a failure of one run among passing ones is no limit.
            Some(Bound::Unsteady)
        } else {
            None
        };
        let (limit_md_m, uncertainty_m, grid_shift_m) = match (bound, fitted) {
            (None, Some(r)) => {
                let shift = r.fit.crossing_md_m - r.coarse_crossing_m;
                let half = libm::hypot(r.fit.fit_half_width_m, GRID_ERROR_SHARE * shift);
                (Some(r.fit.crossing_md_m), Some(half), Some(shift))
            }
            // No line to fit (the margin does not fall steadily there): the bracket's middle.
            (None, None) => match (b.pass, b.fail) {
                (Some(p), Some(f)) => (
                    Some(0.5 * (p.td_m + f.td_m)),
                    Some(0.5 * (f.td_m - p.td_m)),
                    None,
                ),
                _ => (None, None, None),
            },
            _ => (None, None, None),
        };
        // Where it binds: at the run closest to the crossing among those that fail it.
        let binds_at_md_m = limit_md_m
            .and_then(|x| {
                fine.iter()
                    .chain(coarse)
                    .filter_map(|e| {
                        e.margin(c)
                            .filter(|m| m.margin < 0.0)
                            .map(|m| (e.td_m, m.md_m))
                    })
                    .min_by(|a, b| (a.0 - x).abs().total_cmp(&(b.0 - x).abs()))
                    .map(|p| p.1)
            })
            .or(b.fail.map(|f| f.binds_at_md_m));
        criteria.insert(
            c,
            CriterionSearch {
                limit_md_m,
                first_fails_md_m: b.fail.map(|f| f.td_m),
                binds_at_md_m,
                bound,
                resolution_m: match (b.pass, b.fail) {
                    (Some(p), Some(f)) => Some(f.td_m - p.td_m),
                    _ => None,
                },
                on_case_grid: on_fine,
                uncertainty_m,
                fit: fitted.map(|r| r.fit),
                grid_shift_m,
            },
        );
    }
    // Governing: the selected criterion whose limit is shallowest (one that fails even at the
    // shallowest depth governs outright).
    let depth_of = |c: &Criterion| match criteria[c].bound {
        Some(Bound::Shallowest) => Some(f64::NEG_INFINITY),
        None => criteria[c].limit_md_m,
        _ => None,
    };
    let governing = settings
        .criteria
        .iter()
        .filter_map(|c| depth_of(c).map(|d| (*c, d)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(c, _)| c);
    let all: Vec<&Evaluation> = fine.iter().chain(coarse).collect();
    let limit = match governing {
        // Every selected criterion holds to the deepest depth searched.
        None => all
            .iter()
            .filter(|e| settings.criteria.iter().all(|&c| e.passes(c)))
            .map(|e| e.td_m)
            .reduce(f64::max),
        Some(g) => criteria[&g].limit_md_m,
    };
    let mut tried: Vec<Evaluation> = coarse.to_vec();
    tried.extend_from_slice(fine);
    Search {
        limit,
        limit_uncertainty_m: governing.and_then(|g| criteria[&g].uncertainty_m),
        governing,
        governing_md_m: governing.and_then(|g| criteria[&g].binds_at_md_m),
        criteria,
        evaluations: tried.len(),
        run_equivalents: run_equivalents(&tried, coarse.len()),
        unsettled_td_m: tried
            .iter()
            .filter(|e| !e.settled)
            .map(|e| e.td_m)
            .collect(),
        tried,
    }
}

/// The work of the runs tried, in runs of the case as planned: each run's node-steps over
/// those of one planned run at the first TD (the coarse ones a sixteenth of a fine one). The
/// benchmark prints it beside the time.
fn run_equivalents(tried: &[Evaluation], coarse_runs: usize) -> f64 {
    let Some(first) = tried.first() else {
        return 0.0;
    };
    let planned = first.td_m
        * first
            .duration_s
            .min(
                tried
                    .iter()
                    .map(|e| e.duration_s)
                    .fold(f64::INFINITY, f64::min),
            )
            .max(1e-9);
    tried
        .iter()
        .enumerate()
        .map(|(k, e)| {
            let weight = if k < coarse_runs {
                1.0 / (COARSE_FACTOR * COARSE_FACTOR)
            } else {
                1.0
            };
            weight * e.td_m * e.duration_s / planned
        })
        .sum()
}

/// One criterion with and without the oscillators.
#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct CriterionLimit {
    pub limit_md_m: Option<f64>,
    pub limit_md_no_osc_m: Option<f64>,
    pub binds_at_md_m: Option<f64>,
    pub binds_at_md_no_osc_m: Option<f64>,
    pub first_fails_md_m: Option<f64>,
    pub first_fails_md_no_osc_m: Option<f64>,
    pub bound: Option<Bound>,
    pub bound_no_osc: Option<Bound>,
    pub resolution_m: Option<f64>,
    pub resolution_no_osc_m: Option<f64>,
    /// Half-widths of the limits' 95 % intervals (`CriterionSearch::uncertainty_m`), m.
    pub uncertainty_m: Option<f64>,
    pub uncertainty_no_osc_m: Option<f64>,
    /// The lines fitted on the case's grid, and their shifts from the coarse grid's crossing.
    pub fit: Option<CrossingFit>,
    pub fit_no_osc: Option<CrossingFit>,
    pub grid_shift_m: Option<f64>,
    pub grid_shift_no_osc_m: Option<f64>,
    /// Whether it decides `governing` (the user's selection).
    pub selected: bool,
}

#[cfg_attr(
    target_arch = "wasm32",
    derive(tsify::Tsify),
    tsify(missing_as_null, hashmap_as_object)
)]
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct LimitResult {
    /// Deepest TD at which every selected criterion holds, or None if even the shallowest
    /// searched depth fails one.
    pub limit_md_m: Option<f64>,
    pub limit_md_no_osc_m: Option<f64>,
    /// Half-widths of their 95 % intervals, m.
    pub limit_uncertainty_m: Option<f64>,
    pub limit_uncertainty_no_osc_m: Option<f64>,
    /// The selected criterion that binds first ("none" when every one holds to the deepest
    /// depth searched), and where along the string.
    pub governing: Option<Criterion>,
    pub governing_md_m: Option<f64>,
    pub governing_no_osc: Option<Criterion>,
    pub governing_md_no_osc_m: Option<f64>,
    /// How much deeper the oscillators let the well be slid, and the half-width of its 95 %
    /// interval (the two limits' combined, as independent searches).
    pub extension_m: Option<f64>,
    pub extension_uncertainty_m: Option<f64>,
    pub criteria: BTreeMap<Criterion, CriterionLimit>,
    pub evaluations: usize,
    /// Their work in runs of the case as planned, with and without the tools.
    pub run_equivalents: f64,
    pub run_equivalents_no_osc: f64,
    /// Depths whose runs reached the maximum duration unsettled, with and without tools.
    pub unsettled_td_m: Vec<f64>,
    pub unsettled_td_no_osc_m: Vec<f64>,
    pub tolerance_m: f64,
    pub min_hook_load_n: f64,
    pub min_bit_speed_fraction: f64,
    pub lockup_min_inclination_deg: f64,
    pub basis: Basis,
    /// Every depth tried with and without the tools, its margins and whether it settled.
    pub tried: Vec<Evaluation>,
    pub tried_no_osc: Vec<Evaluation>,
}

/// The two searches as one result.
pub fn combine(with: &Search, without: &Search, settings: &LimitSettings) -> LimitResult {
    let criteria = ALL_CRITERIA
        .iter()
        .map(|&c| {
            let (a, b) = (&with.criteria[&c], &without.criteria[&c]);
            (
                c,
                CriterionLimit {
                    limit_md_m: a.limit_md_m,
                    limit_md_no_osc_m: b.limit_md_m,
                    binds_at_md_m: a.binds_at_md_m,
                    binds_at_md_no_osc_m: b.binds_at_md_m,
                    first_fails_md_m: a.first_fails_md_m,
                    first_fails_md_no_osc_m: b.first_fails_md_m,
                    bound: a.bound,
                    bound_no_osc: b.bound,
                    resolution_m: a.resolution_m,
                    resolution_no_osc_m: b.resolution_m,
                    uncertainty_m: a.uncertainty_m,
                    uncertainty_no_osc_m: b.uncertainty_m,
                    fit: a.fit,
                    fit_no_osc: b.fit,
                    grid_shift_m: a.grid_shift_m,
                    grid_shift_no_osc_m: b.grid_shift_m,
                    selected: settings.criteria.contains(&c),
                },
            )
        })
        .collect();
    LimitResult {
        limit_md_m: with.limit,
        limit_md_no_osc_m: without.limit,
        limit_uncertainty_m: with.limit_uncertainty_m,
        limit_uncertainty_no_osc_m: without.limit_uncertainty_m,
        governing: with.governing,
        governing_md_m: with.governing_md_m,
        governing_no_osc: without.governing,
        governing_md_no_osc_m: without.governing_md_m,
        extension_m: match (with.limit, without.limit) {
            (Some(a), Some(b)) => Some(a - b),
            _ => None,
        },
        extension_uncertainty_m: match (with.limit_uncertainty_m, without.limit_uncertainty_m) {
            (Some(a), Some(b)) if with.limit.is_some() && without.limit.is_some() => {
                Some(libm::hypot(a, b))
            }
            _ => None,
        },
        criteria,
        evaluations: with.evaluations + without.evaluations,
        run_equivalents: with.run_equivalents,
        run_equivalents_no_osc: without.run_equivalents,
        unsettled_td_m: with.unsettled_td_m.clone(),
        unsettled_td_no_osc_m: without.unsettled_td_m.clone(),
        tolerance_m: settings.tolerance_m,
        min_hook_load_n: settings.min_hook_load_n,
        min_bit_speed_fraction: settings.min_bit_speed_fraction,
        lockup_min_inclination_deg: buckling::LOCKUP_MIN_INCLINATION_DEG,
        basis: settings.basis,
        tried: with.tried.clone(),
        tried_no_osc: without.tried.clone(),
    }
}

/// Problems with the search settings, by field.
pub use super::limit_settings_check::validate_settings as check_settings;

/// The two searches of a sliding limit: the case as it is and its twin without oscillators
/// (the page runs them in two workers, the command line on two cores).
pub fn plan(case: &Case) -> [Case; 2] {
    [case.clone(), case.without_oscillators()]
}

/// The sliding limit with the case's oscillators and without them (searched in parallel).
pub fn sliding_limit(
    case: &Case,
    settings: &LimitSettings,
) -> Result<LimitResult, super::StudyError> {
    let mut errors = validate(case);
    errors.extend(check_settings(settings));
    if !errors.is_empty() {
        return Err(super::StudyError::Invalid(errors));
    }
    let variants = plan(case);
    let found = parallel::map(&variants, |c| search(c, settings));
    let mut it = found.into_iter();
    let with = it.next().expect("two").map_err(super::StudyError::Limit)?;
    let without = it.next().expect("two").map_err(super::StudyError::Limit)?;
    Ok(combine(&with, &without, settings))
}

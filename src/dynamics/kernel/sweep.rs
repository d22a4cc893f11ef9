//! The sweep: every node below the hook one step (Eq. 9 with Iwan friction, Eq. 7), written
//! once over vectors of f64 lanes (`simd::Lanes`) and specialised at compile time for the
//! friction law, the window sums, the helix and each run's walk and constants; and the two
//! helpers that read the same forces on the steps the recorder and the space-time map sample.

use super::coefficients::{NodeCoefficients, NodeRun, ShapeField, BLOCK};
use crate::dynamics::friction::TransitionLaw;
use crate::dynamics::recorder::WindowSums;
use crate::dynamics::simd::{Lanes, NodeCursor, SweepArrays, Vectorised};
use crate::string::StringModel;

/// A run's constants in every lane.
#[derive(Clone, Copy)]
struct Constants<V> {
    stiffness: V,
    keep: V,
    gain: V,
    spring_per_normal: V,
    mu_dynamic: V,
    mu_span: V,
    dt: V,
}

impl<V: Lanes> Constants<V> {
    /// The constants a run of nodes shares.
    #[inline(always)]
    fn of_run(r: &NodeRun, dt: f64) -> Constants<V> {
        Constants {
            stiffness: V::splat(r.stiffness_n_per_m),
            keep: V::splat(r.keep),
            gain: V::splat(r.gain),
            spring_per_normal: V::splat(r.spring_per_normal),
            mu_dynamic: V::splat(r.mu_dynamic),
            mu_span: V::splat(r.mu_span),
            dt: V::splat(dt),
        }
    }

    /// The own constants of the nodes at lanes `lane..lane + N` of the cursor.
    #[inline(always)]
    fn of_nodes<const WB: bool>(here: &NodeCursor<WB>, lane: usize, dt: f64) -> Constants<V> {
        Constants {
            stiffness: here.stiffness(lane),
            keep: here.keep(lane),
            gain: here.gain(lane),
            spring_per_normal: here.spring_per_normal(lane),
            mu_dynamic: here.mu_dynamic(lane),
            mu_span: here.mu_span(lane),
            dt: V::splat(dt),
        }
    }
}

/// The sweep of one step: the job `VectorPath::dispatch` compiles for each instruction set.
pub(super) struct Sweep<'a, L, const ACCUMULATE: bool> {
    pub law: L,
    pub helix: bool,
    pub nodes: SweepArrays<'a>,
    pub coefficients: &'a NodeCoefficients,
    /// The force of the segment below the hook at u^j.
    pub top_segment_n: f64,
    pub wob_n: f64,
}

impl<L: TransitionLaw, const ACCUMULATE: bool> Vectorised for Sweep<'_, L, ACCUMULATE> {
    type Output = ();
    #[inline(always)]
    fn run<V: Lanes>(mut self) {
        let (law, c, top, wob) = (self.law, self.coefficients, self.top_segment_n, self.wob_n);
        if self.helix {
            sweep::<V, L, ACCUMULATE, true>(law, &mut self.nodes, c, top, wob);
        } else {
            sweep::<V, L, ACCUMULATE, false>(law, &mut self.nodes, c, top, wob);
        }
    }
}

/// The interior runs in vectors of `V` (the nodes left at a run's end one at a time), then the
/// bit, with −WOB below it. `top_segment_n` is the force of the segment below the hook at u^j.
#[inline(always)]
fn sweep<V: Lanes, L: TransitionLaw, const ACCUMULATE: bool, const HELIX: bool>(
    law: L,
    p: &mut SweepArrays,
    c: &NodeCoefficients,
    top_segment_n: f64,
    wob: f64,
) {
    let mut above = top_segment_n;
    for run in &c.runs {
        // Runs that read their constants per node are few and short: the choice of the square
        // root per node (`contact_force`) serves them whether they walk or not.
        above = match (run.uniform, run.walks) {
            (true, true) => {
                sweep_run::<V, L, ACCUMULATE, true, HELIX, true>(law, p, run, c.dt_s, above)
            }
            (true, false) => {
                sweep_run::<V, L, ACCUMULATE, false, HELIX, true>(law, p, run, c.dt_s, above)
            }
            (false, _) => {
                sweep_run::<V, L, ACCUMULATE, true, HELIX, false>(law, p, run, c.dt_s, above)
            }
        };
    }
    let bit = p.n_nodes() - 1;
    if bit == 0 {
        return;
    }
    let k = Constants::<f64>::of_run(&c.bit, c.dt_s);
    let at_bit = p.at_bit();
    let u_here = at_bit.u::<f64>(0);
    update::<f64, L, ACCUMULATE, true, HELIX, false>(law, &at_bit, &k, 0, u_here, above, -wob);
}

/// One run's nodes; `above` is the force of the segment above its first node. Returns that of
/// the segment below its last node.
#[inline(always)]
fn sweep_run<
    V: Lanes,
    L: TransitionLaw,
    const ACCUMULATE: bool,
    const WALKS: bool,
    const HELIX: bool,
    const UNIFORM: bool,
>(
    law: L,
    p: &mut SweepArrays,
    run: &NodeRun,
    dt: f64,
    above: f64,
) -> f64 {
    // The pointers in registers, as a value of the walk's own (`SweepArrays::reborrow`).
    let mut walk = p.walk(run.start, run.end);
    let shared = Constants::<V>::of_run(run, dt);
    let mut below = V::splat(above);
    // The vector at lane `lane` of the cursor `here`: each access is then a pointer and a
    // constant the instruction carries. A macro, not a closure: a `target_feature` function
    // may call a closure instead of inlining it, and its vectors then become calls.
    macro_rules! vector {
        ($here:expr, $lane:expr) => {{
            let k = if UNIFORM {
                shared
            } else {
                Constants::<V>::of_nodes($here, $lane, dt)
            };
            below = interior::<V, L, ACCUMULATE, WALKS, HELIX, _>(law, $here, &k, $lane, below);
        }};
    }
    // A run starts at a block. Its whole blocks go block by block, each the same few vectors
    // at fixed offsets from one place (written out: a loop over them is not always unrolled,
    // and its counter takes a register); the nodes left (above the bit, in one block) vector
    // by vector, then one at a time.
    const { assert!(BLOCK == 8 && BLOCK.is_multiple_of(V::N)) };
    while let Some(here) = walk.next_block() {
        macro_rules! vectors_of_a_block {
            ($($k:literal)*) => {
                $(if $k * V::N < BLOCK {
                    vector!(&here, $k * V::N);
                })*
            };
        }
        vectors_of_a_block!(0 1 2 3 4 5 6 7);
    }
    while let Some(here) = walk.next_nodes(V::N) {
        vector!(&here, 0);
    }
    let mut below = below.last();
    let shared = Constants::<f64>::of_run(run, dt);
    while let Some(here) = walk.next_nodes(1) {
        let k = if UNIFORM {
            shared
        } else {
            Constants::<f64>::of_nodes(&here, 0, dt)
        };
        below = interior::<f64, L, ACCUMULATE, WALKS, HELIX, false>(law, &here, &k, 0, below);
    }
    below
}

/// The interior nodes at lanes `lane..lane + N` of the cursor: the segment forces from u^j
/// (tension positive) below each, and above each from the vector before (`below_before`,
/// whose last lane is the segment above the first), then the update. Returns the forces below.
#[inline(always)]
fn interior<
    V: Lanes,
    L: TransitionLaw,
    const ACCUMULATE: bool,
    const WALKS: bool,
    const HELIX: bool,
    const WB: bool,
>(
    law: L,
    here: &NodeCursor<WB>,
    k: &Constants<V>,
    lane: usize,
    below_before: V,
) -> V {
    let u_here = here.u::<V>(lane);
    // The one load across two lines: building it from the next vector's first lane was no
    // faster with AVX-512 and slower with AVX2 and SSE2.
    let below = k.stiffness.mul(here.u_below::<V>(lane).sub(u_here));
    let above = below.shift_in(below_before);
    update::<V, L, ACCUMULATE, WALKS, HELIX, WB>(law, here, k, lane, u_here, above, below);
    below
}

/// The nodes at lanes `lane..lane + N` of the cursor with the forces of the segments above and
/// below them: contact force from the axial force, μ(v), the Iwan element clipped to ±μN, the
/// leapfrog update, and (on window steps) the window sums. No floating-point contraction, so
/// every instruction set gives the same bits; no branch but the one that skips storing window
/// extremes that did not change.
///
/// The contact force is `string::normal_force` (with the helix's contact, as
/// `StringModel::helix_contact_n`), except that where the well does not walk it is
/// |W_lat − T·build| without the square root of its square: the same number (in binary
/// floating point √(x²) rounds back to |x| unless x² underflows, below 1e-154 N) at a fraction
/// of the cost, and chosen per node so that it cannot depend on how nodes are grouped.
#[inline(always)]
fn update<
    V: Lanes,
    L: TransitionLaw,
    const ACCUMULATE: bool,
    const WALKS: bool,
    const HELIX: bool,
    const WB: bool,
>(
    law: L,
    here: &NodeCursor<WB>,
    k: &Constants<V>,
    lane: usize,
    u_here: V,
    above: V,
    below: V,
) {
    let shape = |field: usize| here.shape::<V>(field, lane);
    let tn = V::splat(0.5).mul(above.add(below));
    let normal = contact_force::<V, WALKS, HELIX>(
        tn,
        shape(ShapeField::LATERAL_WEIGHT_N),
        shape(ShapeField::BUILD),
        || shape(ShapeField::WALK),
        || {
            (
                shape(ShapeField::HELIX_PER_N2),
                shape(ShapeField::HELICAL_N),
            )
        },
    );
    let v = here.v::<V>(lane);
    let fs = law.mu_lanes(k.mu_dynamic, k.mu_span, v.abs()).mul(normal);
    let spring_normal = if HELIX {
        shape(ShapeField::SPRING_NORMAL_CAP_N).min(normal)
    } else {
        normal
    };
    let f = here
        .friction::<V>(lane)
        .add(k.spring_per_normal.mul(spring_normal).mul(v))
        .clip(fs);
    here.set_friction(lane, f);
    let force = below.sub(above).add(shape(ShapeField::STEADY_N)).sub(f);
    let v_new = k.keep.mul(v).add(k.gain.mul(force));
    here.set_v(lane, v_new);
    here.set_u(lane, u_here.add(k.dt.mul(v_new)));
    if ACCUMULATE {
        // The window sums: friction, contact and axial force, the axial force's extremes,
        // and the friction's work over the step at the new velocity.
        let add = |field: usize, x: V| {
            here.set_window(field, lane, here.window::<V>(field, lane).add(x));
        };
        add(WindowSums::FRICTION_SUM_N, f);
        add(WindowSums::NORMAL_SUM_N, normal);
        add(WindowSums::AXIAL_SUM_N, tn);
        // The extremes change less and less often as the window goes on: natively they are
        // stored only when a lane's does (the window's steps are bound by their stores). In
        // WebAssembly the test of the lanes costs more than the store; where nothing changed,
        // the store writes back the same bits.
        let (lo, hi) = (WindowSums::AXIAL_MIN_N, WindowSums::AXIAL_MAX_N);
        let (lo_before, hi_before) = (here.window::<V>(lo, lane), here.window::<V>(hi, lane));
        let always = cfg!(target_arch = "wasm32");
        if always || V::any_gt(lo_before, tn) {
            here.set_window(lo, lane, tn.min(lo_before));
        }
        if always || V::any_gt(tn, hi_before) {
            here.set_window(hi, lane, tn.max(hi_before));
        }
        add(WindowSums::FRICTION_WORK_J, f.mul(v_new).mul(k.dt));
    }
}

/// The contact force N(T) of nodes whose axial force is `tn`: √((T·walk)² + (W_lat − T·build)²)
/// (`string::normal_force`), plus with `HELIX` the helix's wall contact r·ℓ/(4EI)·T² where the
/// compression passes the helical buckling load (`StringModel::helix_contact_n`). Without
/// `WALKS` the well does not walk there and N is |W_lat − T·build|; with it, lanes whose walk
/// is zero take that too (the same number: √(x²) rounds back to |x| unless x² underflows). One
/// code for the sweep and the space-time map's friction limits, so both judge alike.
#[inline(always)]
fn contact_force<V: Lanes, const WALKS: bool, const HELIX: bool>(
    tn: V,
    lateral_weight: V,
    build: V,
    walk: impl FnOnce() -> V,
    helix: impl FnOnce() -> (V, V),
) -> V {
    let b = lateral_weight.sub(tn.mul(build));
    let soft = if WALKS {
        let walk = walk();
        let a = tn.mul(walk);
        V::select_zero(walk, b.abs(), a.mul(a).add(b.mul(b)).sqrt())
    } else {
        b.abs()
    };
    if HELIX {
        let (coefficient, helical) = helix();
        let contact = coefficient.mul(tn).mul(tn);
        soft.add(V::select_gt(tn.neg(), helical, contact, V::splat(0.0)))
    } else {
        soft
    }
}

/// Segment forces k·(u[s+1] − u[s]) from u^j, for the recorder, in the sweep's vectors.
pub(super) struct SegmentForces<'a> {
    pub stiffness_n_per_m: &'a [f64],
    pub displacement_m: &'a [f64],
    pub out_n: &'a mut [f64],
}

impl Vectorised for SegmentForces<'_> {
    type Output = ();
    #[inline(always)]
    fn run<V: Lanes>(self) {
        segment_forces::<V>(self.stiffness_n_per_m, self.displacement_m, self.out_n)
    }
}

#[inline(always)]
fn segment_forces<V: Lanes>(k: &[f64], u: &[f64], seg: &mut [f64]) {
    let n = seg.len();
    let (k, u) = (&k[..n], &u[..n + 1]);
    let mut s = 0;
    while s + V::N <= n {
        let f = V::from_slice(&k[s..]).mul(V::from_slice(&u[s + 1..]).sub(V::from_slice(&u[s..])));
        f.write_to(&mut seg[s..]);
        s += V::N;
    }
    while s < n {
        seg[s] = k[s] * (u[s + 1] - u[s]);
        s += 1;
    }
}

/// Each node's friction limit μ(v_before)·N(T) into `out_n` and T into `axial_n`, T the node's
/// axial force from the segment forces (`recorder::node_force`) and N
/// `StringModel::normal_force_n`: the same operations as the sweep's, in its vectors.
pub(super) struct FrictionLimits<'a, L> {
    pub law: L,
    pub model: &'a StringModel,
    pub coefficients: &'a NodeCoefficients,
    pub segment_force_n: &'a [f64],
    pub wob_n: f64,
    pub velocity_before_m_s: &'a [f64],
    pub out_n: &'a mut [f64],
    pub axial_n: &'a mut [f64],
}

impl<L: TransitionLaw> Vectorised for FrictionLimits<'_, L> {
    type Output = ();
    #[inline(always)]
    fn run<V: Lanes>(self) {
        friction_limits::<V, L>(
            self.law,
            self.model,
            self.coefficients,
            self.segment_force_n,
            self.wob_n,
            self.velocity_before_m_s,
            self.out_n,
            self.axial_n,
        )
    }
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn friction_limits<V: Lanes, L: TransitionLaw>(
    law: L,
    m: &StringModel,
    c: &NodeCoefficients,
    seg: &[f64],
    wob: f64,
    v_before: &[f64],
    out: &mut [f64],
    axial: &mut [f64],
) {
    let n = m.n_nodes();
    assert!(n >= 2 && seg.len() == n - 1 && v_before.len() >= n);
    // Without walk anywhere (a well in one plane) no node takes the square root.
    let shape = (m.has_helix_contact(), m.walks);
    #[inline(always)]
    fn limit<V: Lanes, L: TransitionLaw>(
        law: L,
        m: &StringModel,
        c: &NodeCoefficients,
        (helix, walks): (bool, bool),
        v_before: &[f64],
        i: usize,
        tn: V,
    ) -> V {
        let at = |a: &[f64]| V::from_slice(&a[i..]);
        let (lateral, build) = (at(&m.lateral_weight_n), at(&m.build_factor));
        let walk = || at(&m.walk_factor);
        let coefficients = || (at(&m.helix_contact_per_n2), at(&m.helical_n));
        let normal = match (helix, walks) {
            (true, true) => contact_force::<V, true, true>(tn, lateral, build, walk, coefficients),
            (true, false) => {
                contact_force::<V, false, true>(tn, lateral, build, walk, coefficients)
            }
            (false, true) => {
                contact_force::<V, true, false>(tn, lateral, build, walk, coefficients)
            }
            (false, false) => {
                contact_force::<V, false, false>(tn, lateral, build, walk, coefficients)
            }
        };
        law.mu_lanes(at(&c.mu_dynamic), at(&c.mu_span), at(v_before).abs())
            .mul(normal)
    }
    // The hook node's axial force is the segment below it; the bit's has −WOB below it.
    axial[0] = seg[0];
    out[0] = limit::<f64, L>(law, m, c, shape, v_before, 0, seg[0]);
    let half = V::splat(0.5);
    let mut i = 1;
    while i + V::N < n {
        let tn = half.mul(V::from_slice(&seg[i - 1..]).add(V::from_slice(&seg[i..])));
        tn.write_to(&mut axial[i..]);
        limit::<V, L>(law, m, c, shape, v_before, i, tn).write_to(&mut out[i..]);
        i += V::N;
    }
    while i < n {
        let below = if i < n - 1 { seg[i] } else { -wob };
        let tn = 0.5 * (seg[i - 1] + below);
        axial[i] = tn;
        out[i] = limit::<f64, L>(law, m, c, shape, v_before, i, tn);
        i += 1;
    }
}

// @ts-check
// The paper's Figs. 4-21, one entry each: its caption, what its text says about it (quoted, with
// the section), what SlideLab runs to draw its own version, and how SlideLab's result is judged
// against the paper's words. The judgement is computed from the run or the study each time it is
// shown; nothing here states a verdict in advance. Where the model is known to part from the
// paper (docs/model.md, docs/paper-case.md), the reason is given beside the computed figures.
//
// Pure data and functions of SI results: no DOM, no solver (paper.js runs and draws).
import { withInterval, withUnit } from '../units.js';
import {
  detrendedRms,
  extremes,
  integral,
  jumpAcross,
  lineFit,
  mean,
  nearestIndex,
  raggedness,
  relDiff,
  rmsAboutMean,
  share,
  signChanges,
  trend,
  vibrationRms,
  windowRange,
} from './analysis.js';

/** The paper's friction reduction for its case (Section 4.2) and the field range it cites. */
export const PAPER_REDUCTION = 0.784;
export const FIELD_REDUCTION = [0.75, 0.8];

/** A list in words: "1, 2 and 3". */
const listed = (items) => (items.length < 2 ? items.join('') : `${items.slice(0, -1).join(', ')} and ${items[items.length - 1]}`);

// ------------------------------------------------------------------ what SlideLab runs

/** The amplitudes of Figs. 18-19: close between 10 and 30 kN, where the friction reduction
 * passes the paper's 78.4 % (docs/model.md: at 16.8 kN). */
const AMPLITUDES = [10e3, 15e3, 20e3, 25e3, 30e3, 40e3, 50e3];

/** The frequencies of the abstract's claim, at the case's amplitude: the paper's 5 Hz among the
 * field's 3–26 Hz tools (docs/paper-case.md, Field facts), from half of it to four times it. */
const FREQUENCIES = [2.5, 5, 10, 15, 20];

/** The sliding-limit search's resolution on the Paper tab: 50 m, against the Studies tab's 10 m,
 * so that the search tries fewer depths (each a 30 s run of the case). */
const LIMIT_TOLERANCE_M = 50;

/** Friction reductions within this many points count as the same number: the paper's field
 * range is 5 points wide (75–80 %), and Fig. 14 judges its 78.4 % with the same margin. */
const SAME_POINTS = 0.05;

/**
 * The runs behind the figures. `case`: the paper's case and its twin on the Calculator tab (one
 * run serves Figs. 4-14); the others: a parameter sweep on the Studies tab, from the paper's case.
 * `sweep` is the Studies tab's setup (SweepStudy.configure); `what(system)` says it in words.
 */
export const RUNS = {
  case: {
    what: () => "the paper's case (preset) with its twin without oscillators, on the Calculator tab; one run draws Figs. 4–14",
    // Snapshots at 8 s (the paper's) and a quarter cycle later: at 8 s itself the tools' sine is
    // at zero (40 whole cycles of 5 Hz), at 8.05 s it pushes with its full amplitude.
    caseFrom: (preset) => {
      const c = structuredClone(preset);
      c.numerics.snapshot_times_s = [8, 8.05, 15, 30];
      // Figs. 4-6 and 10 are at the paper's 600 m (the preset has a probe there already).
      if (!c.numerics.probe_md_m.includes(600)) c.numerics.probe_md_m = [600, ...c.numerics.probe_md_m];
      return c;
    },
  },
  forms: {
    what: (sys) =>
      `a sweep of the paper's case on the Studies tab: sine waveforms of equal impulse per cycle (that of the ${withUnit('force', sys, 30e3, 3)}, 5 Hz sine) at 2.5, 5, 10 and 20 Hz, so ${listed([15e3, 30e3, 60e3, 120e3].map((a) => withUnit('force', sys, a, 3)))}; draws Figs. 15–17`,
    sweep: { id: 'equal_impulse', forms: ['sine'], frequencies: [2.5, 5, 10, 20] },
  },
  amplitude: {
    what: (sys) =>
      `a sweep of the paper's case on the Studies tab: every tool's amplitude at ${listed(AMPLITUDES.map((a) => withUnit('force', sys, a, 3)))}; draws Figs. 18–19`,
    sweep: { id: 'amplitude', mode: 'list', list: AMPLITUDES },
  },
  count: {
    what: (sys) =>
      `a sweep of the paper's case on the Studies tab: 1 to 6 tools spread evenly from ${withUnit('depth', sys, 800)} to ${withUnit('depth', sys, 2700)} MD; draws Figs. 20–21 and judges Conclusion 3`,
    sweep: { id: 'count', list: [1, 2, 3, 4, 5, 6], fromMd: 800, toMd: 2700 },
  },
  frequency: {
    what: (sys) =>
      `a sweep of the paper's case on the Studies tab: every tool's frequency at ${listed(FREQUENCIES.map((f) => `${f} Hz`))}, the amplitude held at the case's ${withUnit('force', sys, 30e3, 3)} (not the equal impulse of Figs. 15–17); judges the abstract's claim`,
    sweep: { id: 'frequency', mode: 'list', list: FREQUENCIES },
  },
  limit: {
    what: (sys) =>
      `the Studies tab's sliding-limit search of the paper's case with and without its tools (each depth tried is a full run of the case, the TD moved), at a resolution of ${withUnit('depth', sys, LIMIT_TOLERANCE_M)} instead of the tab's ${withUnit('depth', sys, 10)} to keep it to a few runs; judges the title's claim`,
    // Every setting given, so that the verdict does not follow what was last set on the Studies
    // tab: its defaults (studies/limit.js) but the resolution.
    limit: {
      limit_min_hook_load_n: 0,
      limit_tolerance_m: LIMIT_TOLERANCE_M,
      limit_max_md_m: 12000,
      limit_basis: 'mean',
      limit_min_bit_speed_fraction: 0.9,
      limit_criteria: ['hook_load', 'sliding_to_bottom', 'lockup'],
    },
  },
};

// ------------------------------------------------------------------ wording

/** Formatting in the page's units: q(kind, si) → "12.3 kN". */
const units = (sys) => ({
  q: (kind, si, digits = 4) => withUnit(kind, sys, si, digits),
  pct: (x, digits = 1) => `${(x * 100).toFixed(digits)} %`,
  signedPct: (x, digits = 1) => `${x >= 0 ? '+' : '−'}${Math.abs(x * 100).toFixed(digits)} %`,
  n: (x, digits = 3) => (Number.isFinite(x) ? String(Number(x.toPrecision(digits))) : '–'),
});

/**
 * A judgement: verdict 'agrees', 'partly' (one part agrees, another does not) or 'disagrees';
 * `text` says what SlideLab computed, and `reason` why it parts from the paper where known.
 * @typedef {{verdict: 'agrees' | 'partly' | 'disagrees', text: string, reason?: string}} Judgement
 */

const verdictOf = (parts) => (parts.every(Boolean) ? 'agrees' : parts.some(Boolean) ? 'partly' : 'disagrees');

// ------------------------------------------------------------------ the run's figures

/** Everything a run-based judgement needs, from the page's results. */
function runFacts(ctx) {
  const { withRun: w, withoutRun: o, summary: s } = ctx;
  const t = w.time_s;
  const [i0, i1] = windowRange(t, s.analysis_window_s);
  return { w, o, s, t, i0, i1, im: (i0 + i1) >> 1 };
}

const probeAt = (run, md) => run.probes.reduce((a, p) => (Math.abs(p.md_m - md) < Math.abs(a.md_m - md) ? p : a));
const snapAt = (run, time) => run.snapshots.reduce((a, p) => (Math.abs(p.time_s - time) < Math.abs(a.time_s - time) ? p : a));
const hookSpeed = (c) => (c.operation.hook.kind === 'constant_speed' ? c.operation.hook.speed_m_per_s : NaN);
const toolFrequency = (c) => c.oscillators.find((x) => x.amplitude_n > 0)?.frequency_hz ?? NaN;

/** The build section of a build-and-hold well, [KOP, end of build] in MD. */
function buildSection(c) {
  const tr = c.well.trajectory;
  if (tr.kind !== 'build_and_hold') return [NaN, NaN];
  return [tr.kop_md_m, tr.kop_md_m + tr.final_inclination_deg / tr.build_rate_deg_per_m];
}

/**
 * Force of a tool at time t as a fraction of its amplitude (the solver's Waveform::fraction_at,
 * src/case/mod.rs, for the page's drawings and the jump expected at a snapshot).
 */
export function waveformFraction(waveform, phase) {
  const p = phase - Math.floor(phase);
  switch (waveform.kind) {
    case 'sine':
      return Math.sin(2 * Math.PI * p);
    case 'half_sine_pulse':
      return p < waveform.duty ? Math.sin((Math.PI * p) / waveform.duty) : 0;
    case 'square':
      return p < 0.5 ? 1 : -1;
    default:
      return NaN;
  }
}

export const toolForce = (o, t) =>
  t < o.start_time_s ? 0 : o.amplitude_n * waveformFraction(o.waveform, (t - o.start_time_s) * o.frequency_hz);

function fig4(ctx, sys) {
  const u = units(sys);
  const { w, t, i0, i1 } = runFacts(ctx);
  const p = probeAt(w, 600);
  const v = hookSpeed(ctx.case);
  const [, e1] = windowRange(t, [0, 1]);
  const early = p.displacement_m[e1 - 1];
  const { slope } = lineFit(t, p.displacement_m, i0, i1);
  const wobble = detrendedRms(t, p.displacement_m, i0, i1);
  const fastStart = early > 3 * v * t[e1 - 1];
  const steady = Math.abs(slope / v - 1) < 0.2 && wobble > 0;
  return {
    verdict: verdictOf([fastStart, steady]),
    text:
      `at ${u.q('depth', p.md_m)} MD the pipe moves ${u.q('displacement', early, 3)} in the first second (the hook ${u.q('displacement', v * t[e1 - 1], 3)}) as the string starts to slide, ` +
      `then ${steady ? 'steadily' : 'unsteadily'} at ${u.pct(slope / v, 0)} of the hook's pace over the window, oscillating ${u.q('displacement', wobble, 2)} rms about that trend`,
  };
}

/**
 * The strokes of a signed friction coefficient between its changes of sign over [i0, i1)
 * (values within ±dead of zero ignored): how many, how many reach near μd (within a quarter of
 * μs − μd) and afterwards, before the next reversal, come back near μs (the same margin): the
 * paper's "transitions from the static … to the dynamic … and then returns to the static".
 * {strokes, returns}.
 */
function strokesThatReturn(mu, i0, i1, dead, muS, muD) {
  const hi = muD + 0.75 * (muS - muD);
  const lo = muD + 0.25 * (muS - muD);
  const segments = [];
  let start = -1;
  let sign = 0;
  for (let i = i0; i < i1; i++) {
    const s = mu[i] > dead ? 1 : mu[i] < -dead ? -1 : 0;
    if (!s) continue;
    if (s !== sign) {
      if (sign && start >= 0) segments.push([start, i]);
      start = i;
      sign = s;
    }
  }
  // The first piece is cut by the window: only whole strokes count.
  const strokes = segments.slice(1);
  let returns = 0;
  let dips = 0;
  const peaks = [];
  // "First decreases and then increases": after its first peak, |μ| falls by at least a fifth
  // of μs − μd and then rises again by as much before the reversal (a fifth: well above the
  // ripple of a sliding stroke, well below the full swing the stronger test above asks for).
  const dip = 0.2 * (muS - muD);
  for (const [a, b] of strokes) {
    let top = 0;
    let low = Infinity;
    let fell = false;
    let rose = false;
    for (let i = a; i < b && !rose; i++) {
      const m = Math.abs(mu[i]);
      if (!fell) {
        top = Math.max(top, m);
        if (m <= top - dip) {
          fell = true;
          low = m;
        }
      } else {
        low = Math.min(low, m);
        if (m >= low + dip) rose = true;
      }
    }
    if (rose) dips++;
    let peak = 0;
    for (let i = a; i < b; i++) peak = Math.max(peak, Math.abs(mu[i]));
    peaks.push(peak);
    let dynamic = false;
    for (let i = a; i < b && !(dynamic && Math.abs(mu[i]) >= hi); i++) if (Math.abs(mu[i]) <= lo) dynamic = true;
    let back = false;
    if (dynamic) {
      let seen = false;
      for (let i = a; i < b; i++) {
        if (Math.abs(mu[i]) <= lo) seen = true;
        else if (seen && Math.abs(mu[i]) >= hi) back = true;
      }
    }
    if (back) returns++;
  }
  peaks.sort((x, y) => x - y);
  return { strokes: strokes.length, returns, dips, medianPeak: peaks.length ? peaks[peaks.length >> 1] : NaN };
}

function fig5(ctx, sys) {
  const u = units(sys);
  const { w, o, t, i0, i1 } = runFacts(ctx);
  const [p, q] = [probeAt(w, 600), probeAt(o, 600)];
  const f = ctx.case.friction;
  const cycles = (t[i1 - 1] - t[i0]) * toolFrequency(ctx.case);
  const dead = 0.005;
  const flips = signChanges(p.friction_coefficient, i0, i1, dead);
  const flipsWithout = signChanges(q.friction_coefficient, i0, i1, dead);
  const [lo, hi] = extremes(p.friction_coefficient, i0, i1);
  const { strokes, returns, dips, medianPeak } = strokesThatReturn(p.friction_coefficient, i0, i1, dead, f.mu_static, f.mu_dynamic);
  // The pipe reverses about twice a tool cycle, and within a stroke the coefficient comes down
  // to near μd and back up to near μs before the next reversal.
  const reciprocates = flips / cycles >= 1.5;
  const fallsThenRises = strokes > 0 && returns / strokes >= 0.5;
  const decreasesThenIncreases = strokes > 0 && dips / strokes >= 0.5;
  return {
    verdict: verdictOf([reciprocates, decreasesThenIncreases, fallsThenRises]),
    text:
      `at ${u.q('depth', p.md_m)} MD the friction coefficient changes direction ${flips} times in ${Math.round(cycles)} tool cycles (${u.n(flips / cycles, 2)} per cycle; without the tools ${flipsWithout} times), ranging ${u.n(lo)} to ${u.n(hi)}; ` +
      `in ${dips} of ${strokes} strokes between reversals it first decreases and then increases (by ${u.n(0.2 * (f.mu_static - f.mu_dynamic))} or more each way), ` +
      `in ${returns} of them all the way down to near μd = ${u.n(f.mu_dynamic)} and back up to near μs = ${u.n(f.mu_static)} before reversing. ` +
      `That it does so along a ${f.transition.kind} curve is the transition law SlideLab is given (docs/paper-case.md), not a result`,
    reason: fallsThenRises
      ? undefined
      : `In most strokes the coefficient peaks at ${u.n(medianPeak)} (the median), short of μs: as the pipe slows the limit μ(v)·N climbs back to μs·N, but the element's force rises only with its spring's travel, k_s·Δu, and the full climb takes ${u.q('small_length', ((f.mu_static - f.mu_dynamic) / f.mu_static) * f.slip_displacement_m, 2)} of it (${u.pct((f.mu_static - f.mu_dynamic) / f.mu_static, 0)} of x_s), which, a likely cause, the slowing pipe does not have left before it turns.`,
  };
}

function fig6(ctx, sys) {
  const u = units(sys);
  const { w, t, i0, i1, im } = runFacts(ctx);
  const p = probeAt(w, 600);
  const v = p.velocity_m_s;
  const [, e1] = windowRange(t, [0, 3]);
  const early = rmsAboutMean(v, 0, e1);
  const [a, b] = [rmsAboutMean(v, i0, im), rmsAboutMean(v, im, i1)];
  const m = mean(v, i0, i1);
  const stable = Math.abs(relDiff(b, a)) < 0.1;
  const aboutZero = Math.abs(m) < 0.2 * b;
  return {
    verdict: verdictOf([stable, aboutZero]),
    text:
      `at ${u.q('depth', p.md_m)} MD the velocity swings ${u.q('velocity', early, 3)} rms over the first 3 s, then ${u.q('velocity', a, 3)} and ${u.q('velocity', b, 3)} rms in the two halves of the window ` +
      `(${stable ? 'steady' : 'not steady'}: ${u.signedPct(relDiff(b, a))}), reciprocating about a mean of ${u.q('velocity', m, 2)} (the hook's pace), ${aboutZero ? 'small' : 'not small'} beside the swing`,
  };
}

function fig7(ctx, sys) {
  const u = units(sys);
  const { w, t, i0, i1, im } = runFacts(ctx);
  const h = w.hook_load_n;
  const m = mean(h, i0, i1);
  let k = 0;
  while (k < h.length && h[k] < 0.9 * m) k++;
  const halves = relDiff(mean(h, im, i1), mean(h, i0, im));
  const swing = ctx.summary.hook_load_cycle_swing_n;
  const rises = h[0] < 0.5 * m && k < h.length;
  const stable = Math.abs(halves) < 0.02 && swing > 0;
  return {
    verdict: verdictOf([rises, stable]),
    text:
      `the hook load starts at ${u.q('force', h[0])} (the static state), reaches 90 % of its mean at ${u.n(t[Math.min(k, t.length - 1)], 2)} s ` +
      `and then oscillates about ${u.q('force', m)} (mean-cycle swing ${u.q('force', swing)}); the window's two halves differ by ${u.signedPct(halves, 2)}`,
  };
}

/** The jumps of a snapshot quantity across every tool, and the tools' own force at that time. */
function jumps(run, c, snap, key) {
  const ds = c.numerics.ds_m;
  return c.oscillators.map((o) => ({
    md: o.md_m,
    force: toolForce(o, snap.time_s),
    ...jumpAcross(run.md_m, snap[key], o.md_m, 2 * ds, 10 * ds),
  }));
}

function fig8(ctx, sys) {
  const u = units(sys);
  const { w } = runFacts(ctx);
  const snap = snapAt(w, 8.05);
  const [b0, b1] = buildSection(ctx.case);
  const build = raggedness(w.md_m, snap.contact_force_n_per_m, b0, b1);
  const rest = raggedness(w.md_m, snap.contact_force_n_per_m, b1 + ctx.case.numerics.ds_m, ctx.case.well.td_md_m);
  // Uneven against what: the same build at the same time without the tools (the build's
  // curvature makes its contact force change along MD with or without them).
  const twin = raggedness(ctx.withoutRun.md_m, snapAt(ctx.withoutRun, 8.05).contact_force_n_per_m, b0, b1);
  const js = jumps(w, ctx.case, snap, 'contact_force_n_per_m');
  const marked = js.filter((j) => Math.abs(j.jump) > 5 * j.roughness && Math.abs(j.jump) > 1);
  const inBuild = js.filter((j) => j.md >= b0 && j.md <= b1);
  const uneven = build > 2 * twin && build > 2 * rest;
  const atTools = marked.length === js.length;
  const missing = js.filter((j) => !marked.includes(j));
  return {
    verdict: verdictOf([uneven, atTools]),
    text:
      `at ${u.n(snap.time_s, 3)} s the contact force is ${uneven ? 'uneven in the build section' : 'not especially uneven in the build'} (mean change ${u.q('force_per_length', build, 2)} from node to node between ${u.q('depth', b0)} and ${u.q('depth', b1)} MD, against ${u.q('force_per_length', twin, 2)} there without the tools and ${u.q('force_per_length', rest, 2)} in the straight hole below); ` +
      `it jumps at ${marked.length} of ${js.length} tools${marked.length ? ` (${listed(marked.map((j) => `${u.q('force_per_length', Math.abs(j.jump), 2)} at ${u.q('depth', j.md)}`))})` : ''}` +
      (missing.length ? `, not at ${listed(missing.map((j) => u.q('depth', j.md)))}` : ''),
    reason:
      [
        uneven
          ? ''
          : `With the tools the build's contact force changes ${u.n(build / twin, 2)} times as much from node to node as without them: the build's own curvature makes it vary along MD either way, and the tools add less than that again.`,
        missing.length && inBuild.length < js.length
          ? `In straight hole the soft-string contact force is the pipe’s buoyed weight alone, whatever the axial force, so only a tool in the build (${inBuild.length} of ${js.length} here), where tension lifts the pipe off the low side, marks the contact force.`
          : '',
      ]
        .filter(Boolean)
        .join(' ') || undefined,
  };
}

function fig9(ctx, sys) {
  const u = units(sys);
  const { w } = runFacts(ctx);
  const snap = snapAt(w, 8.05);
  const js = jumps(w, ctx.case, snap, 'axial_force_n');
  const close = js.filter((j) => Math.abs(Math.abs(j.jump) - Math.abs(j.force)) < 0.3 * Math.abs(j.force) + 5 * j.roughness);
  const allJump = js.every((j) => Math.abs(j.jump) > 5 * j.roughness);
  return {
    verdict: verdictOf([allJump, close.length === js.length]),
    text:
      `at ${u.n(snap.time_s, 3)} s the axial force jumps at ${js.filter((j) => Math.abs(j.jump) > 5 * j.roughness).length} of ${js.length} tools by ${listed(js.map((j) => u.q('force', Math.abs(j.jump), 3)))} ` +
      `(at ${listed(js.map((j) => u.q('depth', j.md)))}), against the tools' push of ${listed([...new Set(js.map((j) => u.q('force', Math.abs(j.force), 3)))])} at that instant; its node-to-node change elsewhere is about ${u.q('force', mean(js.map((j) => j.roughness)), 2)}`,
  };
}

function fig10(ctx, sys) {
  const u = units(sys);
  const { w, o, t, i0, i1 } = runFacts(ctx);
  const [p, q] = [probeAt(w, 600), probeAt(o, 600)];
  const end = t.length - 1;
  const [dw, dn] = [p.displacement_m[end], q.displacement_m[end]];
  // The vibration about the running mean over one tool cycle, with and without the tools.
  const period = 1 / toolFrequency(ctx.case);
  const [vw, vn] = [vibrationRms(t, p.displacement_m, i0, i1, period), vibrationRms(t, q.displacement_m, i0, i1, period)];
  // Without them: the jump as the string starts to move, and the creep after it.
  const [, s1] = windowRange(t, [0, 2]);
  const jump = q.displacement_m[s1 - 1];
  const creep = dn - jump;
  const pace = creep / (hookSpeed(ctx.case) * (t[end] - t[s1 - 1]));
  const stuck = share(q.velocity_m_s, (x) => Math.abs(x) < 1e-3, i0, i1);
  const further = dw > 1.2 * dn;
  const fluctuates = vw > 2 * vn;
  const stable = pace < 0.2;
  return {
    verdict: verdictOf([further, fluctuates, stable]),
    text:
      `at ${u.q('depth', p.md_m)} MD the pipe moves ${u.q('displacement', dw, 3)} over the run with the tools and ${u.q('displacement', dn, 3)} without (${u.signedPct(relDiff(dw, dn), 0)}), ` +
      `vibrating ${u.q('displacement', vw, 2)} rms about its running mean with them against ${u.q('displacement', vn, 2)} without; ` +
      `without them it jumps ${u.q('displacement', jump, 2)} in the first 2 s and then ${stable ? 'stays nearly still' : `is not still: it creeps ${u.q('displacement', creep, 2)} more in stick-slip (${u.pct(pace, 0)} of the hook's pace, stuck ${u.pct(stuck, 0)} of the window)`}`,
    reason: stable
      ? undefined
      : 'Without tools the hook still lowers the string at the ROP, and velocity-weakening friction at creep speed (μs above μd) makes it follow in stick-slip rather than stay put (docs/model.md, Findings).',
  };
}

function fig11(ctx, sys) {
  const u = units(sys);
  const { w, o, t, i0, i1 } = runFacts(ctx);
  const s = ctx.summary;
  const [lo, hi] = extremes(o.hook_load_n, i0, i1);
  const period = 1 / toolFrequency(ctx.case);
  const [vw, vn] = [vibrationRms(t, w.hook_load_n, i0, i1, period), vibrationRms(t, o.hook_load_n, i0, i1, period)];
  const rises = s.mean_hook_load_n > 1.2 * s.mean_hook_load_no_osc_n;
  const fluctuates = vw > 2 * vn;
  const stableWithout = hi - lo < 0.1 * s.mean_hook_load_no_osc_n;
  return {
    verdict: verdictOf([rises, fluctuates, stableWithout]),
    text:
      `mean hook load ${u.q('force', s.mean_hook_load_n)} with the tools against ${u.q('force', s.mean_hook_load_no_osc_n)} without (${u.signedPct(relDiff(s.mean_hook_load_n, s.mean_hook_load_no_osc_n), 0)}), ` +
      `vibrating ${u.q('force', vw, 3)} rms about its running mean with them against ${u.q('force', vn, 3)} without; ` +
      `without them it is ${stableWithout ? 'stable' : 'not stable'}: ${u.q('force', lo)} to ${u.q('force', hi)} in the window`,
    reason: stableWithout
      ? undefined
      : `Without tools SlideLab’s string slides in stick-slip (velocity-weakening friction at creep speed), which the hook load shows as slow swings of ${u.q('force', hi - lo, 2)} (docs/model.md, Findings).`,
  };
}

function fig12(ctx, sys) {
  const u = units(sys);
  const { w, o } = runFacts(ctx);
  const [b0, b1] = buildSection(ctx.case);
  const within = (r, lo, hi) => {
    const idx = [];
    for (let i = 0; i < r.md_m.length; i++) if (r.md_m[i] >= lo && r.md_m[i] <= hi) idx.push(i);
    return integral(
      idx.map((i) => r.md_m[i]),
      idx.map((i) => r.mean_contact_n_per_m[i]),
    );
  };
  const [cw, cn] = [integral(w.md_m, w.mean_contact_n_per_m), integral(o.md_m, o.mean_contact_n_per_m)];
  const [bw, bn] = [within(w, b0, b1), within(o, b0, b1)];
  const snapO = snapAt(o, 8.05);
  const smoothWithout = jumps(o, ctx.case, snapO, 'contact_force_n_per_m').every((j) => Math.abs(j.jump) < 5 * j.roughness + 1);
  const increased = cw > 1.05 * cn;
  return {
    verdict: verdictOf([smoothWithout, increased]),
    text:
      `without the tools the contact force is ${smoothWithout ? 'continuous, with no jump at the tools' : 'not smooth'}; with them the string's total contact force (window mean, ∫N ds) is ${u.q('force', cw)} against ${u.q('force', cn)} without ` +
      `(${u.signedPct(relDiff(cw, cn), 0)}), ${u.signedPct(relDiff(bw, bn), 0)} in the build section: ${increased ? 'increased, as the paper says' : 'lower with the tools, where the paper has it greatly increased'}`,
    reason: increased ? undefined : fig12Reason(ctx, u, [b0, b1], [bw, bn], [cw - bw, cn - bn]),
  };
}

/** Why the contact force falls with the tools, from the run: where it changed, and the axial
 * force in the build that it follows (soft string), with and without the tools. */
function fig12Reason(ctx, u, [b0, b1], [bw, bn], [sw, sn]) {
  const { withRun: w, withoutRun: o } = ctx;
  const axialIn = (r) => {
    const idx = [];
    for (let i = 0; i < r.md_m.length; i++) if (r.md_m[i] >= b0 && r.md_m[i] <= b1) idx.push(r.axial_force_mean_n[i]);
    return mean(idx);
  };
  const [tw, tn] = [axialIn(w), axialIn(o)];
  const model = ctx.case.friction.normal_force;
  const follows = model === 'soft_string' && tw > tn && bw < bn;
  const where = `the build's share of the change is ${u.q('force', bw - bn, 3)} of ${u.q('force', bw + sw - (bn + sn), 3)}`;
  return follows
    ? `In the build the window-mean axial force is ${u.q('force', tw, 3)} with the tools against ${u.q('force', tn, 3)} without (tension positive): the tools pull the build towards tension, and SlideLab’s soft-string contact force there falls with tension (it lifts the pipe off the low side); ${where}. In straight hole the contact force is the weight alone, with and without tools. The paper’s own Eq. (1) contact term, ρs·As·g·sin θ, does not change with the axial force either, so its equations do not explain a rise.`
    : `Not established from this run: the build's mean axial force is ${u.q('force', tw, 3)} with the tools against ${u.q('force', tn, 3)} without, and ${where} (contact force model: ${model}).`;
}

function fig13(ctx, sys) {
  const u = units(sys);
  const { w, o } = runFacts(ctx);
  const L = ctx.case.well.td_md_m;
  const [mw, mn] = [integral(w.md_m, w.axial_force_mean_n) / L, integral(o.md_m, o.axial_force_mean_n) / L];
  const snapO = snapAt(o, 8.05);
  const jo = jumps(o, ctx.case, snapO, 'axial_force_n');
  const smoothWithout = jo.every((j) => Math.abs(j.jump) < 5 * j.roughness + 0.05 * Math.abs(mn));
  const increased = mw > mn + 0.1 * Math.abs(mn);
  return {
    verdict: verdictOf([smoothWithout, increased]),
    text:
      `without the tools the axial force is ${smoothWithout ? 'continuous' : 'not continuous'} (at most ${u.q('force', Math.max(...jo.map((j) => Math.abs(j.jump))), 2)} across any tool position); ` +
      `with them the string's mean axial force (window mean, averaged along MD) is ${u.q('force', mw)} against ${u.q('force', mn)} without (tension positive): the tools ${increased ? 'raise it' : 'do not raise it'}, and the hook load with it`,
  };
}

function fig14(ctx, sys) {
  const u = units(sys);
  const { w } = runFacts(ctx);
  const s = ctx.summary;
  const ds = ctx.case.numerics.ds_m;
  const af = w.avg_friction_coefficient;
  // "Especially at the tools": the coefficient at each tool against the string's beside it.
  const local = ctx.case.oscillators.map((osc) => {
    const k = nearestIndex(w.md_m, osc.md_m);
    const r = Math.round(90 / ds);
    const g = Math.round(6 / ds);
    const around = [...af.slice(Math.max(0, k - r), Math.max(0, k - g)), ...af.slice(k + g + 1, k + r + 1)];
    return { md: osc.md_m, at: af[k], around: mean(around) };
  });
  const lowerAt = local.filter((l) => l.at < l.around);
  const reduced = s.string_avg_friction_coefficient < 0.5 * s.string_avg_friction_coefficient_no_osc;
  // The gap in percentage points (not relative): within 5 points is the same number.
  const gap = s.friction_reduction - PAPER_REDUCTION;
  const sameNumber = Math.abs(gap) < SAME_POINTS;
  const especially = lowerAt.length === local.length;
  return {
    verdict: verdictOf([reduced, especially, sameNumber]),
    text:
      `average friction coefficient ${u.n(s.string_avg_friction_coefficient)} with the tools against ${u.n(s.string_avg_friction_coefficient_no_osc)} without; ` +
      `at the tools it is lower than along the string beside them (±${u.q('depth', 90, 2)}) at ${lowerAt.length} of ${local.length} (${listed(local.map((l) => `${u.n(l.at, 2)} at ${u.q('depth', l.md)} against ${u.n(l.around, 2)}`))}); ` +
      `friction reduction ${u.pct(s.friction_reduction)} against the paper's ${u.pct(PAPER_REDUCTION)} (${gap >= 0 ? '+' : '−'}${Math.abs(gap * 100).toFixed(1)} points; field data ${u.pct(FIELD_REDUCTION[0], 0)}–${u.pct(FIELD_REDUCTION[1], 0)})`,
    reason: sameNumber ? undefined : fig14Reason(ctx, u),
  };
}

/** The share of the space-time map's cells stuck over the analysis window. */
function stuckShare(run, window) {
  const m = run.space_time;
  const bins = m.md_m.length;
  let stuck = 0;
  let all = 0;
  for (let k = 0; k < m.time_s.length; k++) {
    if (m.time_s[k] < window[0] || m.time_s[k] > window[1]) continue;
    for (let b = 0; b < bins; b++) {
      all++;
      if (m.state[k * bins + b] === 0) stuck++;
    }
  }
  return all ? stuck / all : NaN;
}

/** Why the friction reduction is not the paper's: what the run shows, and the inputs behind it. */
function fig14Reason(ctx, u) {
  const c = ctx.case;
  const win = ctx.summary.analysis_window_s;
  const [sw, so] = [stuckShare(ctx.withRun, win), stuckShare(ctx.withoutRun, win)];
  const f = c.friction;
  return (
    `The paper does not define its friction reduction, nor give the tools’ amplitude or the Iwan slip displacement x_s behind its 78.4 %. ` +
    `With this case’s (${u.q('force', c.oscillators[0].amplitude_n, 3)}, x_s = ${u.q('small_length', f.slip_displacement_m, 2)}) the tools leave ${u.pct(sw, 0)} of the string stuck over the window against ${u.pct(so, 0)} without them, so nearly all its friction is sliding friction that the vibration takes away. ` +
    'Varied one at a time, the amplitude and x_s drive the figure and the transition law hardly moves it: the paper’s 78.4 % comes out at about 16.8 kN, or at 30 kN with x_s = 3.75 mm (Figs. 18–19 compute it against the amplitude; docs/model.md, Where SlideLab departs from the paper).'
  );
}

// ------------------------------------------------------------------ the studies' figures

/** The finished points of a sweep, in the order of their swept value: {x, row, case, summary, label}. */
const pointsOf = (ctx) => ctx.points.filter((p) => p.row).sort((a, b) => a.x - b.x);

/** "0.162, 0.0219 and 0.0131 at 10, 20 and 30 kN". */
function series(u, pts, yOf, yKind, xOf) {
  const ys = pts.map((p) => (yKind ? u.q(yKind, yOf(p)) : u.n(yOf(p))));
  return `${listed(ys)} at ${listed(pts.map(xOf))}`;
}

/**
 * A trend in words: whether ys move `want` ('up' or 'down') over the points, a step under 2 % of
 * its larger end counting as level; {ok, at, text}. The first step against the trend is named
 * (`at` is the point it starts from), and where the trend stops and the values stay level.
 */
function trendWords(u, pts, yOf, want, yKind, xOf, name) {
  const ys = pts.map(yOf);
  const { rising, falling, firstAgainst, lastWith } = trend(ys, want, 0.02);
  const show = (y) => (yKind ? u.q(yKind, y) : u.n(y));
  const dir = want === 'up' ? 'rises' : 'falls';
  const last = ys.length - 1;
  if (firstAgainst < 0) {
    const k = lastWith || last;
    // "The larger, the larger": every step moves the claimed way by more than 2 %.
    const strict = (want === 'up' ? rising : falling) === last;
    const level =
      k < last ? `, then stays within 2 % (${show(ys[last])} at ${xOf(pts[last])})` : strict ? '' : ', with level steps between';
    return {
      ok: true,
      strict,
      at: -1,
      levelFrom: k < last ? k : null,
      text: `${name} ${dir} from ${show(ys[0])} at ${xOf(pts[0])} to ${show(ys[k])} at ${xOf(pts[k])}${level}`,
    };
  }
  const k = firstAgainst;
  const back = want === 'up' ? 'falls again' : 'rises again';
  return {
    ok: false,
    strict: false,
    at: k,
    text: `${name} ${dir} from ${show(ys[0])} at ${xOf(pts[0])} to ${show(ys[k])} at ${xOf(pts[k])}, then ${back}: ${series(u, pts.slice(k), yOf, yKind, xOf)}`,
  };
}

/** A claim "the more x, the more (or less) y": agrees only where every step goes that way;
 * partly where it goes that way and then levels off, or turns back after a first part that does. */
const trendVerdict = (tw) => (tw.strict ? 'agrees' : tw.ok || tw.at > 0 ? 'partly' : 'disagrees');
const worstOf = (...vs) => (vs.every((v) => v === 'agrees') ? 'agrees' : vs.every((v) => v === 'disagrees') ? 'disagrees' : 'partly');

const formName = (u, p) => `${u.q('force', p.case.oscillators[0].amplitude_n, 3)} (${u.n(p.case.oscillators[0].frequency_hz)} Hz)`;

function fig15(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  // The pushing impulse per cycle by quadrature of each run's tool force (its waveform here,
  // not the solver's factor), beside what the solver reports for the run.
  const quadrature = (o) => {
    const n = 4000;
    const period = 1 / o.frequency_hz;
    let s = 0;
    for (let k = 0; k < n; k++) s += Math.max(0, toolForce(o, o.start_time_s + ((k + 0.5) / n) * period));
    return (s / n) * period;
  };
  const byHand = pts.map((p) => quadrature(p.case.oscillators[0]));
  const reported = pts.map((p) => p.summary.oscillator_impulse_per_cycle_n_s[0]);
  const spread = (Math.max(...byHand) - Math.min(...byHand)) / mean(byHand);
  const agree = Math.max(...byHand.map((x, i) => Math.abs(x / reported[i] - 1)));
  const equal = spread < 1e-4 && agree < 1e-4;
  return {
    verdict: equal ? 'agrees' : 'disagrees',
    text:
      `by construction: the sweep sets each sine's amplitude to π·f times the ${u.q('force', 30e3, 3)}, 5 Hz sine's impulse (the paper's premise, not a result). ` +
      `The ${pts.length} forms, ${listed(pts.map((p) => formName(u, p)))}, push ${u.q('force', mean(byHand))}·s a cycle by quadrature of their force ` +
      `(${spread < 1e-6 ? 'equal to 1e-6' : `spread ${u.pct(spread, 3)}`}), and the solver reports ${agree < 1e-6 ? 'the same' : `within ${u.pct(agree, 3)}`} for each run`,
  };
}

function fig16(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const amp = (p) => p.case.oscillators[0].amplitude_n;
  const byAmp = [...pts].sort((a, b) => amp(a) - amp(b));
  const swing = trendWords(
    u,
    byAmp,
    (p) => p.row.hook_load_cycle_swing_n,
    'up',
    'force',
    (p) => formName(u, p),
    'the mean-cycle hook-load swing',
  );
  const hooks = pts.map((p) => p.row.mean_hook_load_n);
  const median = [...hooks].sort((a, b) => a - b)[Math.floor(hooks.length / 2)];
  const close = pts.filter((p) => Math.abs(relDiff(p.row.mean_hook_load_n, median)) < 0.1);
  const outliers = pts.filter((p) => !close.includes(p));
  const spreadOf = (ps) => {
    const h = ps.map((p) => p.row.mean_hook_load_n);
    return (Math.max(...h) - Math.min(...h)) / mean(h);
  };
  const base = pts.find((p) => p.case.oscillators[0].frequency_hz === 5) ?? pts[0];
  const text =
    `${swing.text}; mean hook load ${series(
      u,
      pts,
      (p) => p.row.mean_hook_load_n,
      'force',
      (p) => formName(u, p),
    )}: ` +
    (outliers.length
      ? `within ${u.pct(spreadOf(close))} for ${listed(close.map((p) => formName(u, p)))}, but ${listed(outliers.map((p) => `${u.signedPct(relDiff(p.row.mean_hook_load_n, base.row.mean_hook_load_n), 0)} at ${formName(u, p)} (friction reduction ${u.pct(p.row.friction_reduction, 0)})`))}`
      : `all within ${u.pct(spreadOf(pts))}`);
  return {
    verdict: verdictOf([swing.ok, outliers.length === 0]),
    text,
    reason: outliers.length
      ? `Equal impulse is not enough for equal effect: ${listed(outliers.map((p) => `at ${formName(u, p)} the friction reduction is ${u.pct(p.row.friction_reduction, 0)}`))}, against ${u.pct(base.row.friction_reduction, 0)} at ${formName(u, base)}: ${outliers.length > 1 ? 'those forms leave' : 'that form leaves'} much of the string’s friction static, and the mean hook load follows the friction left (docs/model.md, Findings).`
      : undefined,
  };
}

function fig17(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const amp = (p) => p.case.oscillators[0].amplitude_n;
  const freq = (p) => p.case.oscillators[0].frequency_hz;
  const byAmp = [...pts].sort((a, b) => amp(a) - amp(b));
  const mu = byAmp.map((p) => p.row.string_avg_friction_coefficient);
  const best = byAmp[mu.indexOf(Math.min(...mu))];
  const firstDrop = mu[0] - mu[1];
  const after = mu.slice(1);
  const laterSpread = Math.max(...after) - Math.min(...after);
  // The paper's two parts: (1) larger amplitude lowers the coefficient and then it levels off;
  // (2) the best forms are those of larger amplitude *and smaller frequency*.
  const falls = firstDrop > 0;
  const stabilises = laterSpread < 0.25 * firstDrop;
  const freqs = pts.map(freq).sort((a, b) => a - b);
  const median = freqs[Math.floor(freqs.length / 2)];
  const smallerFrequency = freq(best) < median;
  return {
    verdict: verdictOf([falls && stabilises, smallerFrequency]),
    text:
      `average friction coefficient ${series(
        u,
        byAmp,
        (p) => p.row.string_avg_friction_coefficient,
        null,
        (p) => formName(u, p),
      )}: ` +
      `it falls by ${u.n(firstDrop)} from the weakest form to the next and then ${stabilises ? 'stays low' : 'keeps changing'} (within ${u.n(laterSpread)}), lowest at ${formName(u, best)}, ` +
      `${smallerFrequency ? 'a smaller frequency than most' : `${freq(best) >= freqs[freqs.length - 1] ? 'the highest' : 'a higher'} frequency of the forms, not a smaller one`}; worst at ${formName(u, byAmp[mu.indexOf(Math.max(...mu))])}`,
    reason: smallerFrequency
      ? undefined
      : `At equal impulse a sine’s amplitude is π·f times the impulse (${listed(byAmp.map((p) => `${u.q('force', amp(p), 3)} at ${u.n(freq(p))} Hz`))}): the larger amplitude comes with the higher frequency, so the paper’s “larger amplitude and smaller frequency” is not a combination these forms can have; its forms must differ from sines in a way the paper does not give.`,
  };
}

const ampName = (u) => (p) => u.q('force', p.x, 3);
const countName = (p) => `${p.x} tool${p.x === 1 ? '' : 's'}`;

function fig18(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const hook = trendWords(u, pts, (p) => p.row.mean_hook_load_n, 'up', 'force', ampName(u), 'the mean hook load');
  const swing = trendWords(u, pts, (p) => p.row.hook_load_cycle_swing_n, 'up', 'force', ampName(u), 'the mean-cycle hook-load swing');
  return {
    verdict: worstOf(trendVerdict(hook), trendVerdict(swing)),
    text: `${hook.text}; ${swing.text}`,
    reason:
      hook.strict || !hook.ok
        ? undefined
        : `From ${ampName(u)(pts[hook.levelFrom ?? pts.length - 1])} on the friction reduction is already ${u.pct(pts[hook.levelFrom ?? pts.length - 1].row.friction_reduction, 0)}: nearly the whole string slides, and a larger amplitude has little friction left to take away, so the mean hook load stays level.`,
  };
}

/** Where the friction reduction of a sweep passes `target`, interpolated between its points. */
function crossing(pts, target) {
  for (let k = 1; k < pts.length; k++) {
    const [a, b] = [pts[k - 1], pts[k]];
    const [ra, rb] = [a.row.friction_reduction, b.row.friction_reduction];
    if ((ra - target) * (rb - target) <= 0 && ra !== rb) return a.x + ((target - ra) / (rb - ra)) * (b.x - a.x);
  }
  return NaN;
}

function fig19(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const mu = trendWords(u, pts, (p) => p.row.string_avg_friction_coefficient, 'down', null, ampName(u), 'the average friction coefficient');
  const at = crossing(pts, PAPER_REDUCTION);
  return {
    verdict: trendVerdict(mu),
    text: `${mu.text}; the friction reduction ${Number.isFinite(at) ? `passes the paper's ${u.pct(PAPER_REDUCTION)} at about ${u.q('force', at, 3)} (between the sweep's points)` : `does not pass the paper's ${u.pct(PAPER_REDUCTION)} in this sweep`}: ${listed(pts.map((p) => `${u.pct(p.row.friction_reduction, 0)} at ${ampName(u)(p)}`))}`,
    reason: mu.ok ? undefined : fig19Reason(u, pts, mu),
  };
}

/** Where the coefficient turns back up with the amplitude: the string's friction and contact
 * force either side of the turn (the coefficient is the one over the other), from the sweep. */
function fig19Reason(u, pts, mu) {
  const [a, b] = [pts[mu.at], pts[pts.length - 1]];
  const friction = (p) => p.row.string_friction_n;
  const contact = (p) => p.row.string_friction_n / p.row.string_avg_friction_coefficient;
  const [df, dn] = [relDiff(friction(b), friction(a)), relDiff(contact(b), contact(a))];
  // μ = F/N rises when F grows against N: say which way each went (within half a per cent
  // counts as staying).
  const still = Math.abs(df) <= 0.005;
  const why = still
    ? 'the friction stays while the contact falls'
    : df > 0
      ? dn <= 0
        ? 'the friction grows while the contact falls'
        : 'the friction grows faster than the contact'
      : 'the contact falls faster than the friction';
  const model = a.case.friction.normal_force;
  return (
    `From ${ampName(u)(a)} to ${ampName(u)(b)} the string's friction (window mean, ∫F̄ ds) goes from ${u.q('force', friction(a), 3)} to ${u.q('force', friction(b), 3)} (${u.signedPct(df, 0)}) and its contact force (∫N̄ ds) from ${u.q('force', contact(a), 3)} to ${u.q('force', contact(b), 3)} (${u.signedPct(dn, 0)}): the coefficient rises because ${why}. ` +
    (model === 'soft_string'
      ? 'The soft-string contact force follows the axial force in the build, which the tools swing harder at larger amplitudes: a likely cause, not settled by this sweep (the same sweep with the contact force model set to the paper’s Eq. 1, weight only, would test it).'
      : `(contact force model: ${model}.)`)
  );
}

function fig20(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const hook = trendWords(u, pts, (p) => p.row.mean_hook_load_n, 'up', 'force', countName, 'the mean hook load');
  const swing = trendWords(u, pts, (p) => p.row.hook_load_cycle_swing_n, 'up', 'force', countName, 'the mean-cycle hook-load swing');
  // How far apart in time the neighbouring tools' waves reach the hook, in tool cycles.
  const lags = pts
    .filter((p) => p.case.oscillators.length > 1)
    .map((p) => {
      const [a, b] = p.case.oscillators;
      const pipe = p.case.string[0];
      const c = Math.sqrt(pipe.youngs_modulus_pa / pipe.density_kg_m3);
      return `${u.n(((b.md_m - a.md_m) / c) * a.frequency_hz, 2)} with ${p.x}`;
    });
  return {
    verdict: worstOf(trendVerdict(hook), trendVerdict(swing)),
    text: `${hook.text}; ${swing.text}`,
    reason: swing.ok
      ? undefined
      : `Not established; a likely one: the tools push in phase, but the wave of each reaches the hook later than its neighbour's by their spacing over the wave speed, ${listed(lags)} tools (in tool cycles), so at the hook they add where that is near a whole cycle and partly cancel near half a cycle.`,
  };
}

function fig21(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const mu = trendWords(u, pts, (p) => p.row.string_avg_friction_coefficient, 'down', null, countName, 'the average friction coefficient');
  return {
    verdict: trendVerdict(mu),
    text: mu.text,
    reason: mu.strict ? undefined : fig21Reason(u, pts, mu),
  };
}

/** Where the coefficient does not fall with another tool: the numbers at that step, and a
 * likely cause from the tools' layout (the sweep spreads them evenly, so each count moves all). */
function fig21Reason(u, pts, mu) {
  if (mu.ok) {
    const k = mu.levelFrom ?? pts.length - 1;
    return `From ${countName(pts[k])} on the friction reduction is already ${u.pct(pts[k].row.friction_reduction, 0)}: nearly the whole string slides, and more tools have little friction left to remove.`;
  }
  const [a, b] = [pts[mu.at], pts[mu.at + 1]];
  const spacing = (p) => {
    const md = p.case.oscillators.map((o) => o.md_m).sort((x, y) => x - y);
    return md.length > 1 ? (md[md.length - 1] - md[0]) / (md.length - 1) : NaN;
  };
  const lag = (p) => {
    const pipe = p.case.string[0];
    const c = Math.sqrt(pipe.youngs_modulus_pa / pipe.density_kg_m3);
    return (spacing(p) / c) * p.case.oscillators[0].frequency_hz;
  };
  return (
    `Not established. From ${countName(a)} to ${countName(b)} the coefficient rises from ${u.n(a.row.string_avg_friction_coefficient)} to ${u.n(b.row.string_avg_friction_coefficient)} ` +
    `(friction reduction ${u.pct(a.row.friction_reduction, 1)} to ${u.pct(b.row.friction_reduction, 1)}). The sweep spreads the tools evenly over the same MD range, so every count moves every tool: ` +
    `their spacing goes from ${u.q('depth', spacing(a), 3)} to ${u.q('depth', spacing(b), 3)}, and the waves of neighbouring tools reach the hook ${u.n(lag(a), 2)} and then ${u.n(lag(b), 2)} tool cycles apart; ` +
    'where they arrive near half a cycle apart they partly cancel along the string, a likely cause the sweep alone cannot settle (the Oscillator design study on the Studies tab tries spacings as well as counts).'
  );
}

// ------------------------------------------------------------------ the title's, abstract's and conclusions' claims

/** The spread (largest less smallest) of the friction reduction over some points. */
function reductionSpread(pts) {
  const r = pts.map((p) => p.row.friction_reduction);
  return Math.max(...r) - Math.min(...r);
}

/**
 * The abstract: "the vibration frequency is nearly irrelevant to drag reduction". At the case's
 * amplitude, the friction reduction at every frequency swept within SAME_POINTS of each other
 * agrees; within it but for one frequency, partly; otherwise it disagrees.
 */
function frequencyClaim(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const hz = (p) => `${u.n(p.x)} Hz`;
  const spread = reductionSpread(pts);
  // The one frequency farthest from the median reduction: without it, is the rest level?
  const sorted = pts.map((p) => p.row.friction_reduction).sort((a, b) => a - b);
  const median = sorted[sorted.length >> 1];
  const far = pts.reduce((a, p) => (Math.abs(p.row.friction_reduction - median) > Math.abs(a.row.friction_reduction - median) ? p : a));
  const rest = pts.filter((p) => p !== far);
  const irrelevant = spread < SAME_POINTS;
  const mostly = reductionSpread(rest) < SAME_POINTS;
  const amp = pts[0].case.oscillators[0].amplitude_n;
  return {
    verdict: irrelevant ? 'agrees' : mostly ? 'partly' : 'disagrees',
    text:
      `with every tool at ${u.q('force', amp, 3)} the friction reduction is ${listed(pts.map((p) => `${u.pct(p.row.friction_reduction, 1)} at ${hz(p)}`))}: ` +
      `a spread of ${(spread * 100).toFixed(1)} points (${irrelevant ? 'within' : 'more than'} the ${SAME_POINTS * 100} points that count as the same number, the width of the field's 75–80 %)` +
      (irrelevant ? '' : mostly ? `, ${(reductionSpread(rest) * 100).toFixed(1)} points without ${hz(far)}` : '') +
      `; the mean-cycle hook-load swing ${series(u, pts, (p) => p.row.hook_load_cycle_swing_n, 'force', hz)}`,
    reason: irrelevant ? undefined : frequencyReason(u, pts, far, median),
  };
}

/** Where the frequency matters: the numbers at the frequency apart, and what a tool's push does
 * to the pipe there (the wave a point force F launches each way in a long rod moves it at
 * F/(2·ρ·c·A) whatever the frequency, through a stroke of F/(4π·f·ρ·c·A) that does depend on it;
 * e.g. Graff, Wave Motion in Elastic Solids, longitudinal waves in rods). */
function frequencyReason(u, pts, far, median) {
  const c = far.case;
  const pipe = c.string[0];
  // ρ·c·A, with the steel's cross-section A its mass per metre over its density (docs/paper-case.md).
  const impedance = pipe.linear_mass_kg_per_m * Math.sqrt(pipe.youngs_modulus_pa / pipe.density_kg_m3);
  const amp = c.oscillators[0].amplitude_n;
  const stroke = (p) => amp / (4 * Math.PI * p.x * impedance);
  const xs = c.friction.slip_displacement_m;
  const lower = far.row.friction_reduction < median;
  return (
    `Not established. At ${u.n(far.x)} Hz the friction reduction is ${u.pct(far.row.friction_reduction, 1)}, ${lower ? 'below' : 'above'} the sweep's median, ${u.pct(median, 1)}. ` +
    `A tool's push launches a wave that moves the pipe at about F/(2ρcA) = ${u.q('velocity', amp / (2 * impedance), 2)} at every frequency, but through a stroke of F/(4πf·ρcA): ${series(u, pts, stroke, 'small_length', (p) => `${u.n(p.x)} Hz`)}, against the friction element's slip displacement x_s = ${u.q('small_length', xs, 2)}; ` +
    `and the waves of tools ${u.q('depth', spacingOf(far), 3)} apart meet at the hook ${u.n((spacingOf(far) / Math.sqrt(pipe.youngs_modulus_pa / pipe.density_kg_m3)) * far.x, 2)} tool cycles apart at ${u.n(far.x)} Hz. Either may be why; the sweep alone does not settle which.`
  );
}

/** The spacing of a case's tools along the string (NaN for one tool). */
function spacingOf(p) {
  const md = p.case.oscillators.map((o) => o.md_m).sort((x, y) => x - y);
  return md.length > 1 ? (md[md.length - 1] - md[0]) / (md.length - 1) : NaN;
}

/**
 * Conclusion 3: "there exist the optimal number of oscillators": the friction reduction stops
 * growing with more tools (the fewest within a point of the sweep's best is fewer than the most
 * swept), while their cost grows: the paper names fatigue, here the peak stress of the mean
 * cycle, which must rise from that count to the most tools. Pump pressure (2–4 MPa a tool) adds
 * up tool by tool by construction and is not judged.
 */
function optimumClaim(ctx, sys) {
  const u = units(sys);
  const pts = pointsOf(ctx);
  const last = pts[pts.length - 1];
  const best = Math.max(...pts.map((p) => p.row.friction_reduction));
  const enough = pts.find((p) => p.row.friction_reduction >= best - 0.01) ?? last;
  const saturates = enough.x < last.x;
  const stress = (p) => p.row.peak_cycle_stress_pa;
  // The cost past the optimum, or over the whole sweep where there is none: a rise of more than
  // 2 %, what halving the grid moves the mean cycle's peak force by (docs/model.md,
  // verification: mean cycle, Δs 6 → 1.5 m).
  const from = saturates ? enough : pts[0];
  const costlier = stress(last) > 1.02 * stress(from);
  return {
    verdict: verdictOf([saturates, costlier]),
    text:
      `the friction reduction is ${listed(pts.map((p) => `${u.pct(p.row.friction_reduction, 1)} with ${countName(p)}`))}; ` +
      `it comes within a point of its best (${u.pct(best, 1)}) ${saturates ? `first with ${countName(enough)}` : `only with ${countName(last)}, the most swept`}; ` +
      `the peak stress of the mean cycle (the fatigue check's) is ${u.q('stress', stress(from), 3)} with ${countName(from)} and ${u.q('stress', stress(last), 3)} with ${countName(last)}` +
      (saturates && costlier ? `: ${countName(enough)} is the optimum of this sweep, the fewest tools for nearly all the reduction` : ''),
    reason:
      saturates && costlier
        ? undefined
        : [
            saturates
              ? ''
              : `The last tool still adds ${((last.row.friction_reduction - pts[pts.length - 2].row.friction_reduction) * 100).toFixed(1)} points of friction reduction: within 1 to ${last.x} tools no count is enough.`,
            costlier
              ? ''
              : `More tools do not load the pipe harder here: the peak stress of the mean cycle is ${series(u, pts, stress, 'stress', countName)}, since the tools' waves partly cancel along the string as well as add (Fig. 20).`,
          ]
            .filter(Boolean)
            .join(' '),
  };
}

/** What a sliding-limit criterion failing means, as the Studies tab says it (window means). */
const criterionFails = (u, name, settings) =>
  ({
    hook_load: `the mean hook load falls below ${u.q('force', settings.min_hook_load_n)}`,
    sliding_to_bottom: `the bit advances less than ${u.pct(settings.min_bit_speed_fraction, 0)} of the hook's advance`,
    lockup: 'the mean compression exceeds the helical buckling load in inclined hole (lock-up)',
    vertical_buckling: 'the mean compression exceeds the helical buckling load in near-vertical hole',
  })[name] ?? String(name).replace(/_/g, ' ');

/**
 * The title and Conclusion 2: the tools "increase sliding drilling limits". The limit with the
 * tools deeper than without by more than the extension's 95 % interval agrees; deeper within
 * it, partly; not deeper, or neither found, disagrees.
 */
function limitClaim(ctx, sys) {
  const u = units(sys);
  const R = ctx.result;
  const found = (x) => x !== null && x !== undefined;
  const [w, o] = [R.limit_md_m, R.limit_md_no_osc_m];
  const limitWords = (x, hw, g) =>
    found(x)
      ? `${withInterval('depth', sys, x, hw)} MD (95 % interval)${g ? `: deeper, ${criterionFails(u, g, ctx.settings)}` : ', the deepest TD searched'}`
      : 'no depth: it does not slide even at the shallowest TD searched';
  const ext = R.extension_m;
  const hw = R.extension_uncertainty_m;
  const bothDeepest = found(w) && found(o) && !R.governing && !R.governing_no_osc;
  const verdict =
    found(w) && !found(o)
      ? 'agrees'
      : !found(w) || !found(ext) || bothDeepest
        ? 'disagrees'
        : ext > hw
          ? 'agrees'
          : ext > 0
            ? 'partly'
            : 'disagrees';
  const extWords = found(ext)
    ? `: the tools extend it by ${withInterval('depth', sys, ext, hw)} (${u.pct(ext / o, 0)} of the limit without them)`
    : '';
  return {
    verdict,
    text:
      `with its tools the paper's case slides to ${limitWords(w, R.limit_uncertainty_m, R.governing)}; without them to ${limitWords(o, R.limit_uncertainty_no_osc_m, R.governing_no_osc)}${extWords}. ` +
      `The search tried ${R.tried.length} + ${R.tried_no_osc.length} depths at a resolution of ${u.q('depth', ctx.settings.tolerance_m)}`,
    reason:
      verdict === 'agrees'
        ? undefined
        : bothDeepest
          ? `Not established: with and without the tools the case slides to the deepest TD searched (${u.q('depth', ctx.settings.max_md_m)}); a deeper search would tell.`
          : found(ext) && ext > 0
            ? `The extension, ${u.q('depth', ext, 3)}, is inside its own 95 % interval (± ${u.q('depth', hw, 2)}): the runs' scatter near the limit is as large as what the tools buy.`
            : `Without the tools the limit is where ${R.governing_no_osc ? criterionFails(u, R.governing_no_osc, ctx.settings) : 'no criterion fails'}, with them where ${R.governing ? criterionFails(u, R.governing, ctx.settings) : 'no criterion fails'}: the tools do not take that depth deeper.`,
  };
}

// ------------------------------------------------------------------ the list

/** An entry's key in the page (its figure number, or the claim's name) and its name in words. */
export const keyOf = (fig) => (fig.n ? String(fig.n) : fig.key);
export const labelOf = (fig) => (fig.n ? `Fig. ${fig.n}` : fig.label);

/**
 * chart: what SlideLab draws. {kind: 'run', id, probeMd?, snapshotTime?, twin}: a chart of the
 * Calculator tab (charts.js), with the twin's curve or not; {kind: 'sweep', title, outputs}: outputs
 * of the sweep's points against the swept value; {kind: 'forms'}: the forms' force over a cycle.
 */
export const FIGURES = [
  {
    n: 4,
    caption: 'Displacement change of drillstring at 600 m hole depth in sliding drilling operations.',
    section: '4.1 Vibration behavior',
    quote:
      'when the drill bit breaks rock at the set drilling speed, the axial displacement of the drillstring increases. When the drillstring starts to move, the displacement increases more rapidly. As the time increases, the movement of the drillstring enters a stable state, the displacement oscillates around its average value.',
    run: 'case',
    compares: 'the displacement at the 600 m probe, with the tools: its start, its pace against the hook and its oscillation',
    chart: { kind: 'run', id: 'displacement', probeMd: 600, twin: false },
    judge: fig4,
  },
  {
    n: 5,
    caption: 'Friction coefficient change of drillstring at 600 m hole depth in sliding drilling operations.',
    section: '4.1 Vibration behavior',
    quote:
      'When the drillstring moves in the positive direction, it always transitions from the static friction coefficient to the dynamic friction coefficient in the form of a parabola, and then returns to the static friction coefficient with the same law, and finally changes the direction of movement and reciprocates with the same law. In other words, the friction coefficient first decreases and then increases',
    run: 'case',
    compares:
      'the friction coefficient at the 600 m probe, with the tools: how often it changes direction, whether it first decreases and then increases between reversals, and between which values',
    chart: { kind: 'run', id: 'probefriction', probeMd: 600, twin: false, lastCycles: 3 },
    judge: fig5,
  },
  {
    n: 6,
    caption: 'Velocity change of drillstring at 600 m hole depth in sliding drilling operations.',
    section: '4.1 Vibration behavior',
    quote:
      'the drillstring is in an unstable state at the beginning of the movement, and the fluctuation of the drillstring velocity is not stable. With an increase in time, the velocity change amplitude gradually stabilizes, and the velocity always reciprocates around the zero point.',
    run: 'case',
    compares: 'the velocity at the 600 m probe, with the tools: its swing early and in the two halves of the analysis window, and its mean',
    chart: { kind: 'run', id: 'velocity', probeMd: 600, twin: false },
    judge: fig6,
  },
  {
    n: 7,
    caption: 'Change of hook load in sliding drilling operations.',
    section: '4.1 Vibration behavior',
    quote:
      'At the beginning of drilling, the hook load is relatively small. With an increase in time, combined with the action of the down-hole oscillator, the hook load increases rapidly and reaches a stable state. The load always oscillates around an average value.',
    run: 'case',
    compares: 'the hook load with the tools: where it starts, how soon it rises, and whether it settles about a mean',
    chart: { kind: 'run', id: 'hook', twin: false },
    judge: fig7,
  },
  {
    n: 8,
    caption: 'Change of drillstring contact force during sliding drilling operations of 8 s time.',
    section: '4.1 Vibration behavior',
    quote:
      'due to the excitation of the oscillator, the contact force of the drillstring is particularly unstable in the bending section, the curve change is not smooth. But it can be found that where oscillators are installed are several obvious mutation points',
    run: 'case',
    compares:
      'the contact force along the string at 8.05 s (a quarter cycle after 8 s, when the tools push with their full amplitude; at 8 s their sine is at zero): how ragged it is in the build, and its jumps at the tools',
    chart: { kind: 'run', id: 'contact', snapshotTime: 8.05, twin: false },
    judge: fig8,
  },
  {
    n: 9,
    caption: 'Change of drillstring axial force during sliding drilling operation of 8 s time.',
    section: '4.1 Vibration behavior',
    quote:
      'the axial force of the drillstring jumps to varying degrees at the oscillator installation position, resulting in a discontinuous axial force.',
    run: 'case',
    compares: "the axial force along the string at 8.05 s: its jump across each tool against the tool's force at that instant",
    chart: { kind: 'run', id: 'axial', snapshotTime: 8.05, twin: false },
    judge: fig9,
  },
  {
    n: 10,
    caption: 'Change of drillstring displacement in sliding drilling operations.',
    section: '4.2 Drag reduction of oscillator',
    quote:
      'when the oscillator is installed on the drillstring, the displacement of the drillstring and the hook load increase greatly, showing a more severe fluctuation pattern. But the displacement of the drillstring and the hook load without the oscillator basically have no change, only a slight jump at the beginning of the movement, and then it is stable.',
    run: 'case',
    compares: 'the displacement at the 600 m probe with and without the tools: how far it goes and how much it fluctuates',
    chart: { kind: 'run', id: 'displacement', probeMd: 600, twin: true },
    judge: fig10,
  },
  {
    n: 11,
    caption: 'Change of hook load in sliding drilling operation.',
    section: '4.2 Drag reduction of oscillator',
    quote:
      'when the oscillator is installed on the drillstring, the displacement of the drillstring and the hook load increase greatly, showing a more severe fluctuation pattern. But the displacement of the drillstring and the hook load without the oscillator basically have no change, only a slight jump at the beginning of the movement, and then it is stable.',
    run: 'case',
    compares: 'the hook load with and without the tools: the means, and the swing without them',
    chart: { kind: 'run', id: 'hook', twin: true },
    judge: fig11,
  },
  {
    n: 12,
    caption: 'Change of drillstring contract force in sliding drilling operations.',
    section: '4.2 Drag reduction of oscillator',
    quote:
      'when the oscillator is not installed on the drillstring, the contact force and axial force are continuous, and the curve changes relatively smoothly. The contact force and axial force of the drillstring installed with the oscillator are greatly increased',
    run: 'case',
    compares:
      "the contact force along the string with and without the tools (8.05 s drawn): its smoothness without them, and the string's total contact force (window means)",
    chart: { kind: 'run', id: 'contact', snapshotTime: 8.05, twin: true },
    judge: fig12,
  },
  {
    n: 13,
    caption: 'Change of drillstring axial force in sliding drilling operations.',
    section: '4.2 Drag reduction of oscillator',
    quote:
      'when the oscillator is not installed on the drillstring, the contact force and axial force are continuous, and the curve changes relatively smoothly. The contact force and axial force of the drillstring installed with the oscillator are greatly increased',
    run: 'case',
    compares:
      "the axial force along the string with and without the tools (8.05 s drawn): its continuity without them, and the string's mean axial force (window means)",
    chart: { kind: 'run', id: 'axial', snapshotTime: 8.05, twin: true },
    judge: fig13,
  },
  {
    n: 14,
    caption: 'Change of average friction coefficient of drillstring in sliding drilling operations.',
    section: '4.2 Drag reduction of oscillator',
    quote:
      'The average friction coefficient of the drillstring with the oscillator will be greatly reduced, especially at the installation location of the oscillator. … The results of the model in this paper show that the friction of drillstring is reduced by 78.4%, which is basically consistent with the field data',
    run: 'case',
    compares:
      "the average friction coefficient along the string with and without the tools, at the tools against beside them, and the friction reduction against the paper's 78.4 %",
    chart: { kind: 'run', id: 'friction', twin: true },
    judge: fig14,
  },
  {
    n: 15,
    caption: 'The action form of the oscillator with excitation force.',
    section: '4.3 Oscillator optimization',
    quote:
      'oscillators with different amplitudes and vibration frequencies generate the same impulse in one cycle to ensure that the oscillator can provide the same load in the same cycle.',
    run: 'forms',
    compares: "each form's force over one cycle of the slowest, and the pushing impulse per cycle the solver reports for each run",
    chart: { kind: 'forms' },
    judge: fig15,
  },
  {
    n: 16,
    caption: 'Effect of the excitation force form on hook load.',
    section: '4.3 Oscillator optimization',
    quote:
      'the vibration force of larger amplitude has a greater impact on the hook load. The vibration function form has basically no effect on the average hook loads, because the oscillator can generate the same vibration impulse in the same period.',
    run: 'forms',
    compares: 'the mean hook load and the mean-cycle hook-load swing of each form',
    chart: { kind: 'sweep', title: 'hook load by form', outputs: ['mean_hook_load_n', 'hook_load_cycle_swing_n'] },
    judge: fig16,
  },
  {
    n: 17,
    caption: 'Effect of the excitation force form on the average friction coefficient.',
    section: '4.3 Oscillator optimization',
    quote:
      'when the vibration impulse is the same, the vibration function form with larger amplitude and smaller frequency has the most obvious effect on reducing the average friction coefficient. But when the amplitude increases and the frequency decreases to a certain degree, the drag reduction effect stabilizes in a good state.',
    run: 'forms',
    compares: "the string's average friction coefficient of each form, against its amplitude",
    chart: { kind: 'sweep', title: 'friction coefficient by form', outputs: ['string_avg_friction_coefficient'] },
    judge: fig17,
  },
  {
    n: 18,
    caption: 'Effect of vibration amplitude on hook load.',
    section: '4.3 Oscillator optimization',
    quote:
      'the larger the vibration force amplitude, the larger the average hook load and the fluctuation amplitude of hook load, indicating that large vibration force amplitude is the key factor improving the axial force transfer along the drillstring',
    run: 'amplitude',
    compares: 'the mean hook load and the mean-cycle hook-load swing against the amplitude',
    chart: { kind: 'sweep', title: 'hook load against amplitude', outputs: ['mean_hook_load_n', 'hook_load_cycle_swing_n'] },
    judge: fig18,
  },
  {
    n: 19,
    caption: 'Effect of vibration amplitude on average friction coefficient.',
    section: '4.3 Oscillator optimization',
    quote:
      'the amplitude increases, the average friction coefficient decreases, indicating that the large vibration force amplitude has a significant effect on reducing the average friction coefficient.',
    run: 'amplitude',
    compares: "the string's average friction coefficient against the amplitude",
    chart: { kind: 'sweep', title: 'friction coefficient against amplitude', outputs: ['string_avg_friction_coefficient'] },
    judge: fig19,
  },
  {
    n: 20,
    caption: 'Effect of the oscillator number on hook load.',
    section: '4.3 Oscillator optimization',
    quote:
      'the more oscillators there are, the more severe the hook loads fluctuation are, and the average hook load increases significantly, indicating that the number of oscillators is crucial to the transmission of axial force of the drillstring.',
    run: 'count',
    compares: 'the mean hook load and the mean-cycle hook-load swing against the number of tools',
    chart: { kind: 'sweep', title: 'hook load against the number of tools', outputs: ['mean_hook_load_n', 'hook_load_cycle_swing_n'] },
    judge: fig20,
  },
  {
    n: 21,
    caption: 'Effect of the oscillator number on average friction coefficient.',
    section: '4.3 Oscillator optimization',
    quote:
      'the more oscillators, the lower the average friction coefficient of the drillstring, indicating that multiple oscillators can significantly decrease the average friction coefficient. However, too many oscillators may lead to large hydraulic power loss and high risk of drillstring fatigue.',
    run: 'count',
    compares: "the string's average friction coefficient against the number of tools",
    chart: { kind: 'sweep', title: 'friction coefficient against the number of tools', outputs: ['string_avg_friction_coefficient'] },
    judge: fig21,
  },
  {
    key: 'abstract',
    label: 'Abstract',
    caption: 'Frequency and drag reduction.',
    section: 'Abstract',
    quote:
      'Increasing vibration amplitude of the drag reduction oscillator can decrease axial friction, but the vibration frequency is nearly irrelevant to drag reduction.',
    run: 'frequency',
    compares: 'the friction reduction against the frequency of every tool at a fixed amplitude, its spread against 5 points',
    chart: { kind: 'sweep', title: 'friction reduction against frequency', outputs: ['friction_reduction'] },
    judge: frequencyClaim,
  },
  {
    key: 'conclusion-3',
    label: 'Conclusion 3',
    caption: 'An optimal number of oscillators.',
    section: '5 Conclusions',
    quote:
      'With increases in the number of drag reduction oscillators and amplitude of vibration force, the average friction coefficient and the axial friction are both decreased. Meanwhile, the risk of drillstring fatigue and the loss of hydraulic energy are also increased a lot, which is detrimental to safe drilling operation. Therefore, there exist the optimal number of oscillators',
    run: 'count',
    compares:
      'the friction reduction against the number of tools (whether it stops growing before the most tools swept) and the peak stress of the mean cycle there',
    chart: { kind: 'sweep', title: 'friction reduction against the number of tools', outputs: ['friction_reduction'] },
    judge: optimumClaim,
  },
  {
    key: 'title',
    label: 'Title and Conclusion 2',
    caption: 'The tools increase the sliding drilling limit.',
    section: '5 Conclusions',
    quote:
      'Mechanical behavior of drillstring with drag reduction oscillators and its effects on sliding drilling limits. … downhole oscillators can decrease the axial friction force and increase sliding drilling limits.',
    run: 'limit',
    compares:
      "the sliding limits of the paper's case with and without its tools (the Studies tab's search: hook load, the bit following the hook, lock-up), and the extension against its 95 % interval",
    chart: { kind: 'limit' },
    judge: limitClaim,
  },
];

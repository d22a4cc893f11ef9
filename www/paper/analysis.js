// @ts-check
// Small numerical helpers of the Paper view: statistics over a run's analysis window, trends of
// a sweep, and the jump of a quantity across a tool along the string. Pure functions of SI
// arrays (no DOM, no solver), so that the figures' checks can be read and tried on their own.

/** Indices [i0, i1) of the samples of `t` inside [t0, t1]. */
export function windowRange(t, [t0, t1]) {
  let i0 = 0;
  while (i0 < t.length && t[i0] < t0) i0++;
  let i1 = i0;
  while (i1 < t.length && t[i1] <= t1) i1++;
  return [i0, i1];
}

/** Mean of y[i0..i1). */
export function mean(y, i0 = 0, i1 = y.length) {
  let s = 0;
  for (let i = i0; i < i1; i++) s += y[i];
  return i1 > i0 ? s / (i1 - i0) : NaN;
}

/** Smallest and largest of y[i0..i1). */
export function extremes(y, i0 = 0, i1 = y.length) {
  let lo = Infinity;
  let hi = -Infinity;
  for (let i = i0; i < i1; i++) {
    if (y[i] < lo) lo = y[i];
    if (y[i] > hi) hi = y[i];
  }
  return [lo, hi];
}

/** Least-squares line through (x, y) over [i0, i1): {slope, intercept}. */
export function lineFit(x, y, i0 = 0, i1 = x.length) {
  const n = i1 - i0;
  if (n < 2) return { slope: NaN, intercept: NaN };
  const mx = mean(x, i0, i1);
  const my = mean(y, i0, i1);
  let sxy = 0;
  let sxx = 0;
  for (let i = i0; i < i1; i++) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) ** 2;
  }
  const slope = sxx > 0 ? sxy / sxx : NaN;
  return { slope, intercept: my - slope * mx };
}

/** Root-mean-square distance of y from its least-squares line over [i0, i1). */
export function detrendedRms(x, y, i0 = 0, i1 = x.length) {
  const { slope, intercept } = lineFit(x, y, i0, i1);
  let s = 0;
  for (let i = i0; i < i1; i++) s += (y[i] - (intercept + slope * x[i])) ** 2;
  return i1 > i0 ? Math.sqrt(s / (i1 - i0)) : NaN;
}

/** Root-mean-square distance of y from its mean over [i0, i1). */
export function rmsAboutMean(y, i0 = 0, i1 = y.length) {
  const m = mean(y, i0, i1);
  let s = 0;
  for (let i = i0; i < i1; i++) s += (y[i] - m) ** 2;
  return i1 > i0 ? Math.sqrt(s / (i1 - i0)) : NaN;
}

/**
 * Root-mean-square distance of y from its running mean over `span` (a centred window of that
 * length in x), over [i0, i1): the vibration about the slow motion, whatever the slow motion's
 * shape (a steady advance, a creep in steps).
 */
export function vibrationRms(x, y, i0, i1, span) {
  const sum = new Float64Array(y.length + 1);
  for (let i = 0; i < y.length; i++) sum[i + 1] = sum[i] + y[i];
  let lo = 0;
  let hi = 0;
  let s = 0;
  let n = 0;
  for (let i = i0; i < i1; i++) {
    while (x[lo] < x[i] - span / 2) lo++;
    while (hi < x.length && x[hi] <= x[i] + span / 2) hi++;
    const m = (sum[hi] - sum[lo]) / (hi - lo);
    s += (y[i] - m) ** 2;
    n++;
  }
  return n ? Math.sqrt(s / n) : NaN;
}

/** How many times y changes sign over [i0, i1), ignoring values within ±`dead` of zero. */
export function signChanges(y, i0 = 0, i1 = y.length, dead = 0) {
  let n = 0;
  let last = 0;
  for (let i = i0; i < i1; i++) {
    const s = y[i] > dead ? 1 : y[i] < -dead ? -1 : 0;
    if (s && last && s !== last) n++;
    if (s) last = s;
  }
  return n;
}

/** Share of y[i0..i1) for which `test` holds. */
export function share(y, test, i0 = 0, i1 = y.length) {
  let n = 0;
  for (let i = i0; i < i1; i++) if (test(y[i])) n++;
  return i1 > i0 ? n / (i1 - i0) : NaN;
}

/** Index of the sample of increasing `xs` nearest x. */
export function nearestIndex(xs, x) {
  let best = 0;
  for (let i = 1; i < xs.length; i++) if (Math.abs(xs[i] - x) < Math.abs(xs[best] - x)) best = i;
  return best;
}

/**
 * The jump of y across MD `at`: straight lines fitted to y on either side (from `gap` to `reach`
 * metres away, so the node at the tool and its neighbours, which carry the jump half each, are
 * left out), both evaluated at `at`; below minus above. Also the typical node-to-node change
 * beside it (median of |Δy| over the same stretches), to tell a jump from the curve's own
 * roughness.
 */
export function jumpAcross(md, y, at, gap, reach) {
  const pick = (lo, hi) => {
    const idx = [];
    for (let i = 0; i < md.length; i++) if (md[i] >= lo && md[i] <= hi) idx.push(i);
    return idx;
  };
  const fitAt = (idx) => {
    const x = idx.map((i) => md[i]);
    const v = idx.map((i) => y[i]);
    const { slope, intercept } = lineFit(x, v);
    return intercept + slope * at;
  };
  const above = pick(at - reach, at - gap);
  const below = pick(at + gap, at + reach);
  if (above.length < 2 || below.length < 2) return { jump: NaN, roughness: NaN };
  const steps = [];
  for (const idx of [above, below]) for (let k = 1; k < idx.length; k++) steps.push(Math.abs(y[idx[k]] - y[idx[k - 1]]));
  steps.sort((a, b) => a - b);
  return { jump: fitAt(below) - fitAt(above), roughness: steps[Math.floor(steps.length / 2)] };
}

/** Mean |Δy| between neighbouring samples whose x lies in [lo, hi]: how ragged a curve is there. */
export function raggedness(x, y, lo, hi) {
  let s = 0;
  let n = 0;
  for (let i = 1; i < x.length; i++) {
    if (x[i - 1] < lo || x[i] > hi) continue;
    s += Math.abs(y[i] - y[i - 1]);
    n++;
  }
  return n ? s / n : NaN;
}

/** Trapezoidal ∫y dx. */
export function integral(x, y) {
  let s = 0;
  for (let i = 1; i < x.length; i++) s += 0.5 * (y[i] + y[i - 1]) * (x[i] - x[i - 1]);
  return s;
}

/**
 * The trend of ys over increasing xs, a step smaller than `flat` of the larger of its two ends
 * counting as level: {rising, falling} counts of steps, the index where the first step against
 * `want` ('up' or 'down') starts (-1 if none), and the index after the last step with `want`.
 */
export function trend(ys, want, flat = 0.02) {
  let rising = 0;
  let falling = 0;
  let firstAgainst = -1;
  let lastWith = 0;
  for (let i = 1; i < ys.length; i++) {
    const d = (ys[i] - ys[i - 1]) / (Math.max(Math.abs(ys[i]), Math.abs(ys[i - 1])) || 1);
    if (d > flat) rising++;
    else if (d < -flat) falling++;
    const along = want === 'up' ? d > flat : d < -flat;
    const against = want === 'up' ? d < -flat : d > flat;
    if (along) lastWith = i;
    if (against && firstAgainst < 0) firstAgainst = i - 1;
  }
  return { rising, falling, firstAgainst, lastWith };
}

/** (a − b) / |b|: the relative difference of a from b. */
export const relDiff = (a, b) => (a - b) / Math.abs(b);

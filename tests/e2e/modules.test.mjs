// The page's pure modules, tested in Node: share-link encoding, the embed snippet, units, file
// names, case paths, the rule for typed numbers and the Paper tab's judgements. (The CSV text is
// the solver's: src/export.rs.)

import assert from 'node:assert/strict';
import { test } from 'node:test';
import zlib from 'node:zlib';
import { getPath, parsePath, setPath } from '../../www/casepath.js';
import { embedSnippet, embedUrl, fullPageUrl } from '../../www/embed.js';
import { fileStem } from '../../www/exporter.js';
import { MAX_PHYSICAL_SI, parseList, readNumber, shownText } from '../../www/numbers.js';
import { jumpAcross, trend } from '../../www/paper/analysis.js';
import { FIGURES, RUNS, waveformFraction } from '../../www/paper/figures.js';
import { decodeFragment, diff, encodeFragment, fingerprint, LinkError, MAX_JSON_BYTES, patch } from '../../www/share.js';
import { fieldMessageShown, siTextToShown, warningShown } from '../../www/sitext.js';
import { formatReadout, fromDisplay, KINDS, toDisplay, unitLabel } from '../../www/units.js';

const base = {
  schema_version: 1,
  name: 'base',
  well: { td_md_m: 3000, trajectory: { kind: 'build_and_hold', kop_md_m: 500, build_rate_deg_per_m: 0.1 } },
  oscillators: [{ md_m: 800, amplitude_n: 30000, waveform: { kind: 'sine' } }],
  numerics: { dt: 4e-4, probe_md_m: [600, 1430] },
};

test('diff holds only what changed, and patch restores the case exactly', () => {
  const next = structuredClone(base);
  next.well.td_md_m = 3210.123456789;
  next.oscillators.push({ md_m: 2000.5, amplitude_n: 1e4, waveform: { kind: 'half_sine_pulse', duty: 0.3 } });
  next.numerics.dt = 'auto';
  next.numerics.analysis_start_s = 12;
  delete next.name;
  const d = diff(base, next);
  assert.deepEqual(Object.keys(d).sort(), ['name', 'numerics', 'oscillators', 'well']);
  assert.equal(d.name, null);
  assert.deepEqual(d.well, { td_md_m: 3210.123456789 });
  assert.deepEqual(patch(base, d), next);
  assert.equal(diff(base, structuredClone(base)), undefined);
  // A changed enum kind is stored whole.
  const surveyed = structuredClone(base);
  surveyed.well.trajectory = { kind: 'survey', stations: [{ md_m: 0, inclination_deg: 0, azimuth_deg: 0 }] };
  assert.deepEqual(patch(base, diff(base, surveyed)), surveyed);
});

test('a fragment round-trips through deflate-raw and base64url', async () => {
  const next = structuredClone(base);
  next.oscillators[0].amplitude_n = 12345.678;
  const frag = await encodeFragment('paper', base, next);
  assert.match(frag, /^#v1:[A-Za-z0-9_-]+$/);
  const { presetId, delta } = await decodeFragment(frag);
  assert.equal(presetId, 'paper');
  assert.deepEqual(patch(base, delta), next);
  const same = await decodeFragment(await encodeFragment('paper', base, base));
  assert.equal(same.delta, undefined);
  // The preset's fingerprint travels with the link, so a changed preset can be noticed.
  assert.equal(same.presetFingerprint, fingerprint(base));
  assert.notEqual(fingerprint({ ...base, name: 'changed' }), fingerprint(base));
});

test('damaged, unknown and oversized links are refused with a message', async () => {
  await assert.rejects(decodeFragment('#v1:not*base64'), LinkError);
  await assert.rejects(decodeFragment('#v1:AAAA'), /damaged/);
  await assert.rejects(decodeFragment('#v7:abc'), /version v7/);
  await assert.rejects(decodeFragment('#hello'), /not a SlideLab case link/);
  await assert.rejects(decodeFragment(`#v1:${'A'.repeat(300_000)}`), /characters long/);
  // A small link that inflates past the cap is stopped while streaming.
  const bomb = zlib.deflateRawSync(Buffer.alloc(MAX_JSON_BYTES * 4, 32)).toString('base64url');
  assert.ok(bomb.length < 10_000);
  await assert.rejects(decodeFragment(`#v1:${bomb}`), /expands to more than/);
  const notJson = zlib.deflateRawSync(Buffer.from('{"p": ')).toString('base64url');
  await assert.rejects(decodeFragment(`#v1:${notJson}`), /not JSON/);
  const notCase = zlib.deflateRawSync(Buffer.from('[1,2]')).toString('base64url');
  await assert.rejects(decodeFragment(`#v1:${notCase}`), /does not hold a SlideLab case/);
  assert.equal(await decodeFragment(''), null);
  // Found by scripts/fuzz-links.mjs: a 1 kB link nesting 100,000 deep overflowed the stack of
  // patch() with a RangeError; it is now refused while decoding.
  const deep = zlib
    .deflateRawSync(Buffer.from(`{"p":"paper","d":{"well":${'{"a":'.repeat(100_000)}1${'}'.repeat(100_000)}}}`))
    .toString('base64url');
  assert.ok(deep.length < 2000);
  await assert.rejects(decodeFragment(`#v1:${deep}`), (e) => e instanceof LinkError && /nests deeper than 64 levels/.test(e.message));
});

test('a deflate bomb at the link length cap is refused before it is inflated in full', async () => {
  // 100 MB of zeros compress to a link under the length cap; count what the decoder produces.
  const bomb = zlib.deflateRawSync(Buffer.alloc(100_000_000), { level: 9 }).toString('base64url');
  assert.ok(bomb.length < 200_000, `bomb link is ${bomb.length} characters`);
  const Original = globalThis.DecompressionStream;
  let produced = 0;
  globalThis.DecompressionStream = class {
    constructor(format) {
      const inner = new Original(format);
      this.writable = inner.writable;
      this.readable = inner.readable.pipeThrough(
        new TransformStream({
          transform(chunk, controller) {
            produced += chunk.length;
            controller.enqueue(chunk);
          },
        }),
      );
    }
  };
  try {
    const t0 = performance.now();
    await assert.rejects(decodeFragment(`#v1:${bomb}`), (e) => e instanceof LinkError && /expands to more than 1000 kB/.test(e.message));
    console.log(
      `bomb: ${bomb.length}-character link expanding to 100 MB refused after ${produced} bytes in ${(performance.now() - t0).toFixed(0)} ms`,
    );
  } finally {
    globalThis.DecompressionStream = Original;
  }
  assert.ok(produced > MAX_JSON_BYTES, 'the decoder stopped before the cap');
  assert.ok(produced < 4 * MAX_JSON_BYTES, `the decoder inflated ${produced} bytes before refusing`);
});

test('the embed snippet is an iframe of the embed URL with the case, attributes escaped', () => {
  const s = embedSnippet({
    pageUrl: 'https://example.org/slidelab/?fault=x#old',
    fragment: '#v1:abc',
    charts: ['hook', 'friction'],
    title: 'Case "A" <b>',
  });
  assert.equal(
    s,
    '<iframe src="https://example.org/slidelab/?embed=1&amp;charts=hook,friction#v1:abc" width="800" height="995" title="Case &quot;A&quot; &lt;b&gt;" style="border:1px solid #d6dbe3;max-width:100%" loading="lazy"></iframe>\n' +
      '<script src="https://example.org/slidelab/slidelab-embed.js" async></script>',
  );
  assert.equal(embedUrl('http://h/p/index.html', '', []), 'http://h/p/index.html?embed=1');
  assert.equal(fullPageUrl('http://h/?embed=1&charts=hook#v1:x'), 'http://h/#v1:x');
  // The unit system of the page goes with the embed and back to the full page.
  assert.equal(embedUrl('http://h/?units=oilfield#v1:x', '#v1:x', ['hook']), 'http://h/?embed=1&charts=hook&units=oilfield#v1:x');
  assert.equal(fullPageUrl('http://h/?embed=1&charts=hook&units=oilfield#v1:x'), 'http://h/?units=oilfield#v1:x');
  // Live mode instead of charts: ?mode=live on the same case, and back.
  assert.equal(embedUrl('http://h/?units=oilfield#v1:x', '#v1:x', ['hook'], true), 'http://h/?mode=live&units=oilfield#v1:x');
  assert.match(
    embedSnippet({ pageUrl: 'http://h/', fragment: '#v1:x', live: true }),
    /^<iframe src="http:\/\/h\/\?mode=live#v1:x" width="960" height="856"/,
  );
  assert.equal(fullPageUrl('http://h/?mode=live&units=si#v1:x'), 'http://h/?units=si#v1:x');
});

test('unit conversions invert each other and use the standard factors', () => {
  assert.ok(Math.abs(toDisplay('depth', 'oilfield', 3000) - 9842.519685) < 1e-6);
  assert.ok(Math.abs(toDisplay('force', 'oilfield', 40e3) - 8.992361) < 1e-5);
  assert.ok(Math.abs(toDisplay('density', 'oilfield', 1200) - 10.0145) < 1e-4);
  assert.ok(Math.abs(toDisplay('linear_mass', 'oilfield', 28.03) - 18.835) < 1e-3);
  assert.ok(Math.abs(toDisplay('diameter', 'oilfield', 0.2159) - 8.5) < 1e-9);
  assert.ok(Math.abs(toDisplay('hook_speed', 'oilfield', 15 / 3600) - 49.2126) < 1e-4);
  assert.equal(toDisplay('viscosity', 'oilfield', 0.2), 200);
  for (const kind of Object.keys(KINDS)) {
    for (const sys of ['si', 'oilfield']) {
      const x = 1234.5678;
      assert.ok(Math.abs(fromDisplay(kind, sys, toDisplay(kind, sys, x)) - x) < 1e-9, `${kind} ${sys}`);
    }
  }
});

test('file names and case paths', () => {
  assert.equal(fileStem('Case "A" / 3 km'), 'case-a-3-km');
  assert.equal(fileStem(''), 'slidelab');
  assert.deepEqual(parsePath('oscillators[2].waveform.duty'), ['oscillators', 2, 'waveform', 'duty']);
  const o = structuredClone(base);
  setPath(o, 'oscillators[0].md_m', 900);
  assert.equal(getPath(o, 'oscillators[0].md_m'), 900);
  setPath(o, 'numerics.analysis_start_s', undefined);
  assert.equal('analysis_start_s' in o.numerics, false);
});

test('a "__proto__" key in a link stays a plain key and does not replace the prototype', () => {
  const d = JSON.parse('{"well": {"__proto__": {"polluted": true}}, "__proto__": {"x": 1}}');
  const out = patch(base, d);
  assert.equal(Object.getPrototypeOf(out), Object.prototype);
  assert.equal(Object.getPrototypeOf(out.well), Object.prototype);
  assert.deepEqual(Object.keys(out.well), ['td_md_m', 'trajectory', '__proto__']);
  assert.equal(out.well.polluted, undefined);
  assert.equal({}.polluted, undefined);
});

test('one rule for a typed number, in the editor and the study inputs alike', () => {
  // A comma is a thousands separator in groups of three, and refused anywhere else.
  assert.deepEqual(readNumber(' 3,000 ', { kind: 'depth', system: 'si' }), { si: 3000 });
  assert.deepEqual(readNumber('1,234,567.5', { kind: 'depth', system: 'si' }), { si: 1234567.5 });
  for (const bad of ['3,5', '1,2', '3,00', '1.234,5', '3,0000', ',5'])
    assert.match(readNumber(bad, { kind: 'depth', system: 'si' }).error, /decimals with a point/, bad);
  assert.match(readNumber('1,2', { kind: 'density', system: 'si' }).error, /"1,2" is not read.*\(1\.2\)/);
  assert.ok(Math.abs(readNumber('1000', { kind: 'depth', system: 'oilfield' }).si - 304.8) < 1e-9);
  assert.deepEqual(readNumber('', { kind: 'depth', system: 'si' }), { error: 'a value is needed' });
  assert.deepEqual(readNumber('', { kind: 'depth', system: 'si', optional: true }), { si: undefined });
  assert.deepEqual(readNumber('abc', { kind: 'force', system: 'si' }), { error: '"abc" is not a number' });
  assert.deepEqual(readNumber('2.5', { kind: 'count', system: 'si', integer: true }), { error: '"2.5": a whole number is needed' });
  assert.deepEqual(readNumber('0', { kind: 'count', system: 'si', min: 1 }), { error: '"0": must be at least 1' });
  assert.deepEqual(readNumber('150', { kind: 'percent', system: 'si', max: 100 }), { error: '"150": must be at most 100' });
  assert.deepEqual(readNumber('90', { kind: 'percent', system: 'si' }), { si: 0.9 });
  assert.match(readNumber(String(MAX_PHYSICAL_SI * 10), { kind: 'modulus', system: 'si' }).error, /too large/);
  assert.deepEqual(parseList('1, 2; 3 4'), [1, 2, 3, 4]);
  assert.throws(() => parseList('1, x'), /"x" is not a number/);
  // In a list a comma separates values: "1,430" is refused, never read as 1 and 430.
  assert.throws(() => parseList('600, 1,430, 2500'), /"1,430" could be one number or two/);
  assert.deepEqual(parseList('8,15,30'), [8, 15, 30]);
  assert.deepEqual(parseList('600,1430,2500'), [600, 1430, 2500]);
});

test('converted values are shown with four significant digits; SI values with the digits they have', () => {
  assert.equal(shownText('depth', 'oilfield', 3000), '9843');
  assert.equal(shownText('depth', 'oilfield', 4000), '13123');
  assert.equal(shownText('density', 'oilfield', 1200), '10.01');
  assert.equal(shownText('force', 'oilfield', 40e3), '8.992');
  // Units a driller writes: the slip displacement in mil, pipe steel in lbm/ft³ (mud stays in ppg).
  assert.equal(shownText('small_length', 'oilfield', 1e-4), '3.937');
  assert.equal(unitLabel('small_length', 'oilfield'), 'mil');
  assert.equal(shownText('steel_density', 'oilfield', 7850), '490.1');
  assert.equal(unitLabel('steel_density', 'oilfield'), 'lbm/ft³');
  assert.equal(shownText('depth', 'si', 1234.5678), '1234.5678');
  assert.equal(shownText('diameter', 'si', 0.2159), '215.9');
  assert.equal(formatReadout(12345.6, 4), '12,346');
  assert.equal(formatReadout(7.7e-5, 3), '0.000077');
});

test("the solver's texts and field errors read in the chosen units, with labels for schema paths", () => {
  const w = 'The string is in compression in the curved hole (up to 151 kN at 1101 m MD): simulate longer (numerics.duration_s).';
  const labels = { 'numerics.duration_s': 'Simulated time' };
  const shown = siTextToShown(w, 'oilfield', (p) => labels[p]);
  assert.equal(
    shown,
    'The string is in compression in the curved hole (up to 33.95 klbf at 3,612 ft MD): simulate longer (“Simulated time”).',
  );
  assert.doesNotMatch(shown, /kN|\d m\b|numerics\./);
  assert.equal(siTextToShown(w, 'si', (p) => labels[p]).slice(0, 60), 'The string is in compression in the curved hole (up to 151 k');
  // A warning from its parts: the quantities come as numbers, in SI, and are shown in the units.
  const part = {
    template: 'The string is in compression in the curved hole (up to {0} at {1} MD): simulate longer (numerics.duration_s).',
    quantities: [
      { value: 150888.2, unit: 'N', si_text: '151 kN' },
      { value: 1101.0, unit: 'm', si_text: '1101 m' },
    ],
  };
  assert.equal(
    warningShown(part, 'oilfield', (p) => labels[p]),
    'The string is in compression in the curved hole (up to 33.92 klbf at 3,612 ft MD): simulate longer (“Simulated time”).',
  );
  assert.match(warningShown(part, 'si'), /up to 150\.9 kN at 1,101 m MD/);
  // Structured numbers are restated in the chosen units (never "got -1.5240000000000002").
  const td = { field: 'well.td_md_m', message: 'must be greater than 0 m, got -1.5240000000000002', value: -1.524, limit: 0, unit: 'm' };
  assert.equal(fieldMessageShown(td, 'oilfield'), 'must be greater than 0 ft, got -5 ft');
  const amp = {
    field: 'oscillators[0].amplitude_n',
    message: 'must be between 0 and 1000000 N, got -8896.44',
    value: -8896.44,
    limit: 0,
    unit: 'N',
  };
  assert.equal(fieldMessageShown(amp, 'oilfield'), 'must be at least 0 klbf, got -2 klbf');
  // With both ends of the range the message keeps the whole range.
  assert.equal(fieldMessageShown({ ...amp, range: [0, 1e6] }, 'oilfield'), 'must be between 0 klbf and 224.8 klbf, got -2 klbf');
  // The editor's kind of the field wins over the SI unit's: a diameter in metres shows in inches.
  const od = { field: 'string[0].outer_diameter_m', message: 'must be greater than 0 m, got -0.0254', value: -0.0254, limit: 0, unit: 'm' };
  assert.equal(fieldMessageShown(od, 'oilfield', { kind: 'diameter' }), 'must be greater than 0 in, got -1 in');
});

// ------------------------------------------------------------------ the Paper tab's judgements

test('the jump across a tool is the step of the force, beside the line either side', () => {
  const md = Float64Array.from({ length: 101 }, (_, i) => 3 * i);
  // A buoyed-weight slope with a 30 kN step at 150 m, as a tool's push makes it.
  const y = md.map((m) => 1000 - 10 * m - (m > 150 ? 30000 : 0));
  const { jump, roughness } = jumpAcross(md, y, 150, 6, 30);
  assert.ok(Math.abs(jump + 30000) < 1e-6, `jump ${jump}`);
  assert.ok(Math.abs(roughness - 30) < 1e-9, `roughness ${roughness}`);
});

test('a trend counts steps under 2 % as level and names the first step against it', () => {
  assert.deepEqual(trend([107, 198, 202.8, 203.7, 203.3], 'up'), { rising: 2, falling: 0, firstAgainst: -1, lastWith: 2 });
  const t = trend([0.162, 0.0219, 0.0131, 0.0115, 0.0122], 'down');
  assert.equal(t.firstAgainst, 3);
  assert.equal(t.falling, 3);
});

test("the waveforms drawn for Fig. 15 push the solver's impulse per cycle", () => {
  // Waveform::positive_impulse_factor in src/case/mod.rs: sine 1/π, half-sine pulses 2d/π, square 1/2.
  const factor = (w) => {
    const n = 100000;
    let s = 0;
    for (let k = 0; k < n; k++) s += Math.max(0, waveformFraction(w, (k + 0.5) / n));
    return s / n;
  };
  assert.ok(Math.abs(factor({ kind: 'sine' }) - 1 / Math.PI) < 1e-6);
  assert.ok(Math.abs(factor({ kind: 'half_sine_pulse', duty: 0.25 }) - 0.5 / Math.PI) < 1e-6);
  assert.ok(Math.abs(factor({ kind: 'square' }) - 0.5) < 1e-6);
});

test("a sweep figure's verdict follows the computed trend, with the reason only where SlideLab parts from the paper", () => {
  const fig = (n) => FIGURES.find((f) => f.n === n);
  // The string's friction held at 6 kN: its contact force is the friction over the coefficient.
  const sweep = (mu) => ({
    points: mu.map((m, i) => ({
      x: (i + 1) * 10e3,
      row: { string_avg_friction_coefficient: m, string_friction_n: 6e3 },
      case: { friction: { normal_force: 'soft_string' } },
    })),
  });
  const falls = fig(19).judge(sweep([0.16, 0.05, 0.02, 0.012]), 'si');
  assert.equal(falls.verdict, 'agrees');
  assert.equal(falls.reason, undefined);
  assert.match(falls.text, /falls from 0\.16 at 10 kN to 0\.012 at 40 kN/);
  const back = fig(19).judge(sweep([0.162, 0.0219, 0.0131, 0.0115, 0.0122]), 'oilfield');
  assert.equal(back.verdict, 'partly');
  assert.match(back.text, /to 0\.0115 at 8\.99 klbf, then rises again/);
  // The reason is the sweep's own numbers: from the lowest point on the contact force falls
  // (6 kN, 1.349 klbf, over 0.0115 and then over 0.0122: 117 and 111 klbf) while the friction stays.
  assert.match(
    back.reason,
    /contact force \(∫N̄ ds\) from 117 klbf to 111 klbf \(−6 %\): the coefficient rises because the friction stays while the contact falls/,
  );
  assert.match(back.reason, /soft-string contact force/);
  // Every figure from 4 to 21 is listed once, then the three claims, each with the paper's
  // words and a way to judge it.
  assert.deepEqual(
    FIGURES.map((f) => f.n ?? f.key),
    [...Array.from({ length: 18 }, (_, i) => i + 4), 'abstract', 'conclusion-3', 'title'],
  );
  for (const f of FIGURES) assert.ok(f.quote && f.section && RUNS[f.run] && typeof f.judge === 'function', `${f.n ?? f.key}`);
});

/** The case of a synthetic sweep point: the paper's pipe, two tools 630 m apart. */
const pointCase = (extra = {}) => ({
  oscillators: [
    { md_m: 800, amplitude_n: 30e3, frequency_hz: 5 },
    { md_m: 1430, amplitude_n: 30e3, frequency_hz: 5 },
  ],
  string: [{ linear_mass_kg_per_m: 28.03, youngs_modulus_pa: 206e9, density_kg_m3: 7850 }],
  friction: { slip_displacement_m: 1e-4, normal_force: 'soft_string' },
  ...extra,
});
const claim = (key) => FIGURES.find((f) => f.key === key);

test('the abstract’s frequency claim agrees only while the friction reduction stays within 5 points', () => {
  const at = (reductions) => ({
    points: reductions.map((r, i) => ({
      x: [2.5, 5, 10, 20][i],
      row: { friction_reduction: r, hook_load_cycle_swing_n: 3e4 },
      case: pointCase(),
    })),
  });
  const level = claim('abstract').judge(at([0.94, 0.95, 0.967, 0.955]), 'si');
  assert.equal(level.verdict, 'agrees');
  assert.match(level.text, /a spread of 2\.7 points \(within the 5 points/);
  assert.equal(level.reason, undefined);
  // One frequency apart: partly, and the reason names it with the tool's stroke there.
  const one = claim('abstract').judge(at([0.6, 0.95, 0.967, 0.955]), 'si');
  assert.equal(one.verdict, 'partly');
  assert.match(one.reason, /^Not established\. At 2\.5 Hz the friction reduction is 60\.0 %, below/);
  // F/(4π·f·m·c): 30 kN over 4π·2.5 Hz·28.03 kg/m·5123 m/s = 6.65 mm.
  assert.match(one.reason, /stroke of F\/\(4πf·ρcA\): 6\.65 mm, 3\.325 mm, 1\.663 mm and 0\.8313 mm at 2\.5 Hz/);
  const spread = claim('abstract').judge(at([0.3, 0.5, 0.7, 0.9]), 'si');
  assert.equal(spread.verdict, 'disagrees');
});

test('Conclusion 3 finds an optimum only where the reduction stops growing and the stress still rises', () => {
  const counts = (reductions, stresses) => ({
    points: reductions.map((r, i) => ({ x: i + 1, row: { friction_reduction: r, peak_cycle_stress_pa: stresses[i] }, case: pointCase() })),
  });
  const knee = claim('conclusion-3').judge(counts([0.5, 0.8, 0.94, 0.95, 0.95], [5e6, 6e6, 7e6, 8e6, 9e6]), 'si');
  assert.equal(knee.verdict, 'agrees');
  assert.match(knee.text, /first with 3 tools.*3 tools is the optimum of this sweep/);
  // Still growing by more than a point with the last tool: no optimum within the sweep.
  const growing = claim('conclusion-3').judge(counts([0.2, 0.4, 0.6, 0.8, 0.95], [5e6, 6e6, 7e6, 8e6, 9e6]), 'si');
  assert.equal(growing.verdict, 'partly');
  assert.match(growing.reason, /The last tool still adds 15\.0 points/);
  // Level, but no dearer in stress: the paper's cost is not there either.
  const neither = claim('conclusion-3').judge(counts([0.2, 0.4, 0.6, 0.8, 0.95], [9e6, 8e6, 7e6, 6e6, 5e6]), 'si');
  assert.equal(neither.verdict, 'disagrees');
});

test('the title’s claim agrees only where the limit with the tools is deeper by more than its interval', () => {
  const search = (over) => ({
    result: {
      limit_md_m: 6500,
      limit_uncertainty_m: 20,
      limit_md_no_osc_m: 4100,
      limit_uncertainty_no_osc_m: 60,
      extension_m: 2400,
      extension_uncertainty_m: 63,
      governing: 'hook_load',
      governing_no_osc: 'hook_load',
      tried: [{ td_m: 6000, friction_coefficient: 0.1 }],
      tried_no_osc: [{ td_m: 4000, friction_coefficient: 0.2 }],
      ...over,
    },
    settings: { tolerance_m: 50, max_md_m: 12000, min_hook_load_n: 0, min_bit_speed_fraction: 0.9 },
  });
  const deeper = claim('title').judge(search({}), 'si');
  assert.equal(deeper.verdict, 'agrees');
  assert.match(
    deeper.text,
    /slides to 6,500 m ± 20 m MD .*without them to 4,100 m ± 60 m MD.*extend it by 2,400 m ± 70 m \(59 % of the limit without them\)/,
  );
  const within = claim('title').judge(search({ limit_md_m: 4130, extension_m: 30, extension_uncertainty_m: 63 }), 'si');
  assert.equal(within.verdict, 'partly');
  assert.match(within.reason, /inside its own 95 % interval/);
  const shallower = claim('title').judge(search({ limit_md_m: 3900, extension_m: -200 }), 'si');
  assert.equal(shallower.verdict, 'disagrees');
  const deepest = claim('title').judge(
    search({ governing: null, governing_no_osc: null, limit_md_m: 12000, limit_md_no_osc_m: 12000, extension_m: 0 }),
    'si',
  );
  assert.equal(deepest.verdict, 'disagrees');
  assert.match(deepest.reason, /^Not established: with and without the tools the case slides to the deepest TD searched/);
});

test('what the solver reads otherwise than shown: the last hole section and the top string section to TD', async () => {
  const { readingNotes } = await import('../../www/editor/readings.js');
  const c = {
    well: { td_md_m: 4000 },
    hole: [
      { name: 'Casing', bottom_md_m: 1200 },
      { name: 'Open hole', bottom_md_m: 3000 },
    ],
    string: [
      { name: 'BHA', length_m: 100 },
      { name: 'Drill pipe', length_m: 2900 },
    ],
  };
  assert.deepEqual(readingNotes(c, 'si'), {
    hole: 'The last section, "Open hole", is read down to TD: bottom MD 3,000 m → 4,000 m.',
    string: 'The top section, "Drill pipe", fills the string to the surface: its length is read as 3,900 m (shown 2,900 m).',
  });
  assert.match(readingNotes(c, 'oilfield').hole, /9,842\.5 ft → 13,123 ft/);
  // Read as shown: no notes.
  c.hole[1].bottom_md_m = 4000;
  c.string[1].length_m = 3900;
  assert.deepEqual(readingNotes(c, 'si'), { hole: '', string: '' });
  // A section that reaches TD before the last: the ones below it are not used.
  c.hole[0].bottom_md_m = 4500;
  assert.match(readingNotes(c, 'si').hole, /"Casing" reaches TD \(4,000 m\): the section below it is not used/);
});

test('a case text over the limit is found wherever it is; the resize script sits beside the page', async () => {
  const { overlongText, MAX_TEXT_CHARS } = await import('../../www/share.js');
  const { embedScriptUrl, embedHeight } = await import('../../www/embed.js');
  assert.equal(MAX_TEXT_CHARS, 200);
  assert.equal(overlongText({ name: 'x'.repeat(200), oscillators: [{ name: 'ok' }] }), null);
  assert.deepEqual(overlongText({ oscillators: [{ name: 'ok' }, { name: 'y'.repeat(201) }] }), {
    path: 'oscillators[1].name',
    length: 201,
  });
  assert.equal(embedScriptUrl('https://example.org/slidelab/?embed=1#v1:x'), 'https://example.org/slidelab/slidelab-embed.js');
  assert.equal(embedScriptUrl('https://example.org/slidelab/index.html'), 'https://example.org/slidelab/slidelab-embed.js');
  // More charts are taller; at 1400 px two charts stand side by side.
  assert.ok(embedHeight(['hook', 'friction'], false, 800) > embedHeight(['hook'], false, 800));
  assert.equal(embedHeight(['hook', 'friction'], false, 1400), embedHeight(['hook'], false, 1400));
});

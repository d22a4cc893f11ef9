// The npm package in pkg/ (`npm run package`), used the way a user of it would: packed with
// `npm pack`, installed into a new project, imported by name from a script of that project. It
// runs the paper case and its twin and compares the summary with the command line's, every
// number to the bit; and checks that the page (dist/, scripts/build.sh) serves this same build.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const PKG = path.join(ROOT, 'pkg');

// What the package's README shows, with the summary printed as JSON.
const USER_SCRIPT = `
import { readFile } from 'node:fs/promises';
import { initSync, presetCase, twinCase, validateCase, Run, summarise } from 'slidelab';

initSync({ module: await readFile(new URL(import.meta.resolve('slidelab/slidelab_bg.wasm'))) });
const run = (c) => { const r = new Run(c); while (!r.advance(100_000)); return r.result(); };
const paper = presetCase('paper');
const t0 = performance.now();
const withTools = run(paper);
const twin = run(twinCase(paper));
const ms = performance.now() - t0;
const summary = summarise(paper, withTools.digest, twin.digest);
let thrown;
try { new Run({ ...paper, fluid: { ...paper.fluid, density_kg_m3: 'heavy' } }); } catch (e) { thrown = e; }
const bad = validateCase({ ...paper, string: [{ ...paper.string[0], inner_diameter_m: 1 }] });
// A study's run: its digest alone, without the space-time map.
const bare = Run.forDigest(twinCase(paper));
while (!bare.advance(100_000));
const bareDigest = bare.digestOnly().digest;
let refused;
try { bare.result(); } catch (e) { refused = e; }
process.stdout.write(JSON.stringify({ summary, ms, series: withTools.hook_load_n.length,
  seriesIsFloat64: withTools.hook_load_n instanceof Float64Array, thrown, bad,
  bareDigestSame: JSON.stringify(bareDigest) === JSON.stringify(twin.digest), refused }));
`;

// A TypeScript user of the package: strict type checking against the package's declarations,
// including one mistake each that the types must catch.
const USER_TS = `
import { initSync, presetCase, twinCase, Run, summarise, planSweep, type Case, type Summary, type SolverError, type RunResult } from 'slidelab';
declare const bytes: Uint8Array;
initSync({ module: bytes });
const paper: Case = presetCase('paper');
paper.numerics.dt = 'auto';
paper.well.trajectory = { kind: 'survey', stations: [{ md_m: 0, inclination_deg: 0, azimuth_deg: 0 }] };
const run = (c: Case): RunResult => { const r = new Run(c); while (!r.advance(100_000)); return r.result(); };
const s: Summary = summarise(paper, run(paper).digest, run(twinCase(paper)).digest);
const plan = planSweep({ schema_version: 1, preset: 'paper', parameters: [{ kind: 'field', path: 'wob', values: [1] }] });
const n: number = plan.points.length + s.friction_reduction + run(paper).hook_load_n[0];
try { new Run(paper); } catch (e) { const err = e as SolverError; console.log(err.kind, err.fields[0]?.field, n); }
// @ts-expect-error: a time step is seconds or "auto"
paper.numerics.dt = 'fast';
// @ts-expect-error: an unknown trajectory kind
paper.well.trajectory = { kind: 'spiral' };
// @ts-expect-error: a summary has no such figure
s.friction_reductoin;
`;

function sh(cmd, args, opts = {}) {
  return execFileSync(cmd, args, { cwd: ROOT, encoding: 'utf8', maxBuffer: 64 << 20, ...opts });
}

/** The numbers of `a` and `b` side by side, at every path: [path, a, b]. */
function pairs(a, b, at = 'summary', out = []) {
  if (typeof a === 'number' || typeof b === 'number') {
    out.push([at, a, b]);
  } else if (a === null || b === null || typeof a !== 'object') {
    assert.deepEqual(a, b, at);
  } else {
    assert.deepEqual(Object.keys(a).sort(), Object.keys(b).sort(), `${at}: keys`);
    for (const k of Object.keys(a)) pairs(a[k], b[k], `${at}.${k}`, out);
  }
  return out;
}

// The figures fixed before the first time step (grid, time step, statics, the tools' impulse),
// named so that the test can say they are there.
const SETUP = /^summary\.(static_hook_load_n|wob_n|dt_s|ds_m|n_steps|n_nodes|analysis_window_s\.\d|oscillator_impulse_per_cycle_n_s\.\d+)$/;

test('the package installs, declares its types, runs the paper case and its twin, and matches the command line', (t) => {
  assert.ok(
    fs.existsSync(path.join(PKG, 'package.json')),
    'pkg/ is missing: run `npm run package` first (it builds the package with wasm-pack)',
  );
  const meta = JSON.parse(fs.readFileSync(path.join(PKG, 'package.json'), 'utf8'));
  assert.equal(meta.name, 'slidelab');
  assert.match(meta.version, /^\d+\.\d+\.\d+$/);
  assert.equal(meta.license, 'MIT');
  assert.equal(meta.types, 'slidelab.d.ts');

  // The declarations are real types, generated from the Rust side, not `any`.
  const dts = fs.readFileSync(path.join(PKG, 'slidelab.d.ts'), 'utf8');
  for (const re of [
    /export interface Case \{/,
    /export interface Summary \{/,
    /export interface RunDigest \{/,
    /export interface RunResult \{/,
    /export interface SolverError \{/,
    /export type Trajectory = \{ kind: "build_and_hold";/,
    /friction_reduction: number;/,
    /export function presetCase\(name: string\): Case;/,
    /export function summarise\(case_value: Case, _?with: RunDigest, without: RunDigest\): Summary;/,
    /constructor\(value: Case\);/,
    /result\(\): RunResult;/,
    /export function validateCase\(value: Case\): FieldError\[\];/,
  ]) {
    assert.match(dts, re);
  }
  // The case, run and summary exports take and give those types, not `any`.
  for (const name of [
    'presetCase',
    'presetList',
    'validateCase',
    'normalizeCase',
    'twinCase',
    'refinedCase',
    'summarise',
    'parseSurveyCsv',
  ]) {
    const decl = dts.match(new RegExp(`export function ${name}\\(.*`))?.[0];
    assert.ok(decl && !/\bany\b/.test(decl), `${name}: ${decl}`);
  }
  const run = dts.slice(dts.indexOf('export class Run {'), dts.indexOf('}', dts.indexOf('export class Run {')));
  assert.ok(!/\bany\b/.test(run), run);

  // Packed and installed into a fresh project, as from the registry.
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'slidelab-pkg-'));
  try {
    const tgz = sh('npm', ['pack', '--silent', '--pack-destination', work, PKG]).trim().split('\n').pop();
    const packed = fs.statSync(path.join(work, tgz)).size;
    const project = path.join(work, 'project');
    fs.mkdirSync(project);
    fs.writeFileSync(path.join(project, 'package.json'), JSON.stringify({ name: 'user', private: true, type: 'module' }));
    sh('npm', ['install', '--silent', '--no-audit', '--no-fund', '--offline', path.join(work, tgz)], { cwd: project });
    fs.writeFileSync(path.join(project, 'user.mjs'), USER_SCRIPT);
    fs.writeFileSync(path.join(project, 'user.ts'), USER_TS);
    const tsc = path.join(ROOT, 'node_modules', 'typescript', 'bin', 'tsc');
    // Type-checks, or fails with tsc's messages.
    try {
      sh(
        process.execPath,
        [
          tsc,
          '--noEmit',
          '--strict',
          '--target',
          'es2022',
          '--module',
          'esnext',
          '--moduleResolution',
          'bundler',
          '--lib',
          'esnext,dom',
          'user.ts',
        ],
        { cwd: project },
      );
    } catch (e) {
      assert.fail(`the TypeScript user does not type-check:\n${e.stdout}${e.stderr}`);
    }
    const out = JSON.parse(sh(process.execPath, ['user.mjs'], { cwd: project }));

    // The command line's summary of the same case.
    const paper = sh('cargo', ['run', '--release', '--quiet', '--', 'preset', 'paper']);
    const cli = JSON.parse(sh('cargo', ['run', '--release', '--quiet', '--', 'run', '-'], { input: paper }));

    // Native and WebAssembly run the same arithmetic in the same order, and the crate takes its
    // sines and exponentials from the libm crate rather than the platform's: the same bits.
    const all = pairs(out.summary, cli);
    const differing = all.filter(([, a, b]) => !Object.is(a, b));
    assert.deepEqual(
      differing.map(([at, a, b]) => `${at}: package ${a}, command line ${b}`),
      [],
      "every summary number is the command line's to the bit",
    );
    assert.ok(all.filter(([at]) => SETUP.test(at)).length >= 7, 'the setup figures are missing');
    assert.ok(out.seriesIsFloat64 && out.series > 100, `hook-load series of ${out.series} samples`);
    assert.ok(out.bareDigestSame, 'Run.forDigest gives the digest of new Run');
    assert.match(out.refused?.message ?? '', /digest only/);
    assert.equal(out.thrown?.kind, 'invalid');
    assert.match(out.thrown.message, /fluid\.density_kg_m3/);
    assert.ok(Array.isArray(out.thrown.fields));
    assert.ok(
      out.bad.some((f) => f.field === 'string[0].inner_diameter_m'),
      JSON.stringify(out.bad),
    );
    const kib = (f) => `${(fs.statSync(path.join(PKG, f)).size / 1024).toFixed(0)} KiB`;
    t.diagnostic(
      `package ${(packed / 1024).toFixed(0)} KiB packed; wasm ${kib('slidelab_bg.wasm')}, JS ${kib('slidelab.js')}, types ${kib('slidelab.d.ts')}`,
    );
    t.diagnostic(
      `paper case and twin in the package: ${out.ms.toFixed(0)} ms; friction reduction ${out.summary.friction_reduction} ` +
        `(command line ${cli.friction_reduction}); all ${all.length} summary numbers the same bits`,
    );
  } finally {
    fs.rmSync(work, { recursive: true, force: true });
  }
});

test("the page serves the package's build of the solver, not a second one", () => {
  const dist = path.join(ROOT, 'dist', 'pkg');
  assert.ok(fs.existsSync(dist), 'dist/ is missing: run scripts/build.sh first (npm test does)');
  for (const f of ['slidelab_bg.wasm', 'slidelab.js', 'slidelab.d.ts']) {
    assert.ok(fs.readFileSync(path.join(dist, f)).equals(fs.readFileSync(path.join(PKG, f))), `dist/pkg/${f} differs from pkg/${f}`);
  }
});

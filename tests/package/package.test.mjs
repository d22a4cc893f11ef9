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

// A user's script: the summary of the paper case and its twin in one call, printed as JSON with
// the errors it meets.
const USER_SCRIPT = `
import { presetCase, twinCase, validateCase, Run, runPair, SlideLabError } from 'slidelab';

const paper = presetCase('paper');
const t0 = performance.now();
const fractions = [];
const { withTools, withoutTools, summary } = await runPair(paper, { onProgress: (p) => fractions.push(p.fraction) });
const ms = performance.now() - t0;
let thrown;
try { new Run({ ...paper, fluid: { ...paper.fluid, density_kg_m3: 'heavy' } }); } catch (e) { thrown = e; }
const bad = validateCase({ ...paper, string: [{ ...paper.string[0], inner_diameter_m: 1 }] });
// A study's run: its digest alone, without the space-time map.
const bare = Run.forDigest(twinCase(paper));
while (!bare.advance(100_000));
const bareDigest = bare.digestOnly().digest;
let refused;
try { bare.result(); } catch (e) { refused = e; }
bare.free();
process.stdout.write(JSON.stringify({ summary, ms, series: withTools.hook_load_n.length,
  seriesIsFloat64: withTools.hook_load_n instanceof Float64Array, fractions,
  thrown: { ...thrown.toJSON(), isError: thrown instanceof Error, isSlideLabError: thrown instanceof SlideLabError, stack: thrown.stack },
  bad, bareDigestSame: JSON.stringify(bareDigest) === JSON.stringify(withoutTools.digest), refused: refused?.message }));
`;

// A TypeScript user of the package: strict type checking against the package's declarations,
// including one mistake each that the types must catch.
const USER_TS = `
import { presetCase, twinCase, Run, summarise, planSweep, runPair, limit, SlideLabError, type Case, type Summary, type RunResult, type LimitResult } from 'slidelab';
const paper: Case = presetCase('paper');
paper.numerics.dt = 'auto';
paper.well.trajectory = { kind: 'survey', stations: [{ md_m: 0, inclination_deg: 0, azimuth_deg: 0 }] };
const run = (c: Case): RunResult => { using r = new Run(c); while (!r.advance(100_000)); return r.result(); };
const s: Summary = summarise(paper, run(paper).digest, run(twinCase(paper)).digest);
const plan = planSweep({ schema_version: 1, preset: 'paper', parameters: [{ kind: 'field', path: 'wob', values: [1] }] });
const n: number = plan.points.length + s.friction_reduction + run(paper).hook_load_n[0];
try { new Run(paper); } catch (e) { if (e instanceof SlideLabError) console.log(e.kind, e.fields[0]?.field, e.td_m, n); }
const pair = await runPair(paper, { signal: AbortSignal.timeout(1000), onProgress: (p) => console.log(p.fraction) });
const l: LimitResult = await limit(paper, { settings: { tolerance_m: 50 } });
const hook = l.criteria.hook_load;
const md: number | null = l.limit_md_m;
console.log(pair.summary.friction_reduction, hook, md);
// @ts-expect-error: the criteria are a plain object, not a Map
l.criteria.get('hook_load');
// @ts-expect-error: a limit that was not found is null, not a number
const md2: number = l.limit_md_m;
// @ts-expect-error: a time step is seconds or "auto"
paper.numerics.dt = 'fast';
// @ts-expect-error: an unknown trajectory kind
paper.well.trajectory = { kind: 'spiral' };
// @ts-expect-error: a summary has no such figure
s.friction_reductoin;
// @ts-expect-error: the test hook is not exported
import('slidelab').then((m) => m.debugPanic());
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

/** The package packed and installed into a fresh project, as from the registry (once). */
let project_ = null;
function installed() {
  if (project_) return project_;
  assert.ok(
    fs.existsSync(path.join(PKG, 'package.json')),
    'pkg/ is missing: run `npm run package` first (it builds the package with wasm-pack)',
  );
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'slidelab-pkg-'));
  process.once('exit', () => fs.rmSync(work, { recursive: true, force: true }));
  const tgz = sh('npm', ['pack', '--silent', '--pack-destination', work, PKG]).trim().split('\n').pop();
  const project = path.join(work, 'project');
  fs.mkdirSync(project);
  fs.writeFileSync(path.join(project, 'package.json'), JSON.stringify({ name: 'user', private: true, type: 'module' }));
  sh('npm', ['install', '--silent', '--no-audit', '--no-fund', '--offline', path.join(work, tgz)], { cwd: project });
  project_ = { project, packed: fs.statSync(path.join(work, tgz)).size };
  return project_;
}

// A Node-only project: ES2022 and Node's own types (the repository's @types/node), no DOM.
const NODE_ONLY = [
  '--module',
  'nodenext',
  '--moduleResolution',
  'nodenext',
  '--lib',
  'es2022',
  '--types',
  'node',
  '--typeRoots',
  path.join(ROOT, 'node_modules', '@types'),
];

function typeCheck(project, options, file) {
  const tsc = path.join(ROOT, 'node_modules', 'typescript', 'bin', 'tsc');
  try {
    sh(process.execPath, [tsc, '--noEmit', '--strict', '--target', 'es2022', ...options, file], { cwd: project });
  } catch (e) {
    assert.fail(`${file} does not type-check with ${options.join(' ')}:\n${e.stdout}${e.stderr}`);
  }
}

/** Run a script of the user's project; its stdout parsed as JSON. */
function runUser(project, name, script) {
  fs.writeFileSync(path.join(project, name), script);
  return JSON.parse(sh(process.execPath, [name], { cwd: project }));
}

test('the package installs, declares its types, runs the paper case and its twin, and matches the command line', (t) => {
  assert.ok(
    fs.existsSync(path.join(PKG, 'package.json')),
    'pkg/ is missing: run `npm run package` first (it builds the package with wasm-pack)',
  );
  const meta = JSON.parse(fs.readFileSync(path.join(PKG, 'package.json'), 'utf8'));
  assert.equal(meta.name, 'slidelab');
  assert.match(meta.version, /^\d+\.\d+\.\d+$/);
  assert.equal(meta.license, 'MIT');
  // Node takes the entry that loads itself, everything else the one with `await init()`.
  assert.equal(meta.exports['.'].node.default, './node.js');
  assert.equal(meta.exports['.'].default.default, './index.js');
  assert.ok(!meta.exports['./slidelab.js'], 'the raw glue (with its test hook) is not exported');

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

  const { project, packed } = installed();
  fs.writeFileSync(path.join(project, 'user.mjs'), USER_SCRIPT);
  fs.writeFileSync(path.join(project, 'user.ts'), USER_TS);
  // Type-checks as a browser or bundler project sees the package, and as a Node-only one
  // (no DOM), or fails with tsc's messages.
  typeCheck(project, ['--module', 'esnext', '--moduleResolution', 'bundler', '--lib', 'esnext,dom'], 'user.ts');
  typeCheck(project, NODE_ONLY, 'user.ts');
  {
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
    assert.match(out.refused ?? '', /digest only/);
    assert.ok(out.thrown.isError && out.thrown.isSlideLabError, 'an invalid case throws a SlideLabError');
    assert.match(out.thrown.stack, /SlideLabError: the case is not valid/);
    assert.equal(out.fractions.at(-1), 1, `progress ${out.fractions}`);
    assert.ok(
      out.fractions.every((f, k) => k === 0 || f >= out.fractions[k - 1]),
      `progress ${out.fractions}`,
    );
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
  }
});

test("the page serves the package's build of the solver, not a second one", () => {
  const dist = path.join(ROOT, 'dist', 'pkg');
  assert.ok(fs.existsSync(dist), 'dist/ is missing: run scripts/build.sh first (npm test does)');
  for (const f of ['slidelab_bg.wasm', 'slidelab.js', 'slidelab.d.ts']) {
    assert.ok(fs.readFileSync(path.join(dist, f)).equals(fs.readFileSync(path.join(PKG, f))), `dist/pkg/${f} differs from pkg/${f}`);
  }
});

// A short paper case (2 s of run rather than 30 s) for the tests that need many runs.
const SHORT = "const short = presetCase('paper'); short.numerics.duration_s = 2;";

test("the package README's Node example runs as it stands, and frees what it runs", (t) => {
  const { project } = installed();
  const readme = fs.readFileSync(path.join(ROOT, 'docs', 'package', 'README.md'), 'utf8');
  const example = readme.match(/## Node\n\n```js\n([\s\S]*?)```/)?.[1];
  assert.ok(example, 'the README has a Node example');
  fs.writeFileSync(
    path.join(project, 'readme.mjs'),
    `${example}\nconst { memoryBytes } = await import('slidelab');\nconsole.log(JSON.stringify({ memory: memoryBytes() }));\n`,
  );
  const out = sh(process.execPath, ['readme.mjs'], { cwd: project });
  t.diagnostic(out.trim().replaceAll('\n', ' | '));
  assert.match(out, /^friction reduction \d+\.\d %$/m);
  assert.match(out, /^mean hook load \d+ N \(without tools \d+ N\)$/m);
  assert.match(out, /^sliding limit (\d+(\.\d+)?|null) m \(without tools (\d+(\.\d+)?|null) m\)$/m);
});

test('100 runs through the package leave the WebAssembly memory flat', (t) => {
  const { project } = installed();
  const out = runUser(
    project,
    'memory.mjs',
    `import { presetCase, runPair, Run, memoryBytes } from 'slidelab';
${SHORT}
const warmup = 5;
const bytes = [];
for (let k = 0; k < 50; k++) {
  await runPair(short); // two runs, freed by runPair
  bytes.push(memoryBytes());
}
// The measure sees a leak: runs that are never freed grow the memory.
const before = memoryBytes();
const kept = [];
for (let k = 0; k < 5; k++) { const r = new Run(short); while (!r.advance(100_000)); kept.push(r); }
const leaked = memoryBytes() - before;
for (const r of kept) r[Symbol.dispose]();
process.stdout.write(JSON.stringify({ afterWarmup: bytes[warmup - 1], last: bytes.at(-1), max: Math.max(...bytes.slice(warmup)), leaked }));
`,
  );
  const mib = (b) => `${(b / 2 ** 20).toFixed(1)} MiB`;
  t.diagnostic(
    `wasm memory after ${2 * 5} runs ${mib(out.afterWarmup)}, after 100 runs ${mib(out.last)} (max ${mib(out.max)}); 5 runs not freed add ${mib(out.leaked)}`,
  );
  assert.ok(out.max - out.afterWarmup < 4 * 2 ** 20, `memory grew from ${mib(out.afterWarmup)} to ${mib(out.max)} over 90 runs`);
  assert.ok(out.leaked > 4 * 2 ** 20, `5 runs kept should hold megabytes, held ${mib(out.leaked)}`);
});

test('the browser entry refuses calls before init with a clear error, and works after it', () => {
  const { project } = installed();
  // The browser entry as a file (in Node the package name resolves to the Node entry).
  const out = runUser(
    project,
    'before-init.mjs',
    `import { readFile } from 'node:fs/promises';
const dir = new URL('./node_modules/slidelab/', import.meta.url);
const pkg = await import(new URL('index.js', dir));
let before;
try { pkg.presetCase('paper'); } catch (e) { before = { isError: e instanceof pkg.SlideLabError, kind: e.kind, message: e.message }; }
await pkg.default(await readFile(new URL('slidelab_bg.wasm', dir)));
await pkg.default(); // a second init does nothing
process.stdout.write(JSON.stringify({ before, after: pkg.presetCase('paper').well.td_md_m, exports: Object.keys(pkg) }));
`,
  );
  assert.ok(out.before?.isError, JSON.stringify(out.before));
  assert.equal(out.before.kind, 'uninitialised');
  assert.match(out.before.message, /presetCase\(\) was called before the WebAssembly was loaded; `await init\(\)` first/);
  assert.ok(out.after > 0);
  for (const hidden of ['debugPanic', 'initSync', 'start']) assert.ok(!out.exports.includes(hidden), `${hidden} is exported`);
  assert.ok(out.exports.includes('LineChart') && out.exports.includes('runPair'));
});

test('the limit runs in workers off the main thread, reports progress, and stops on abort', (t) => {
  const { project } = installed();
  const out = runUser(
    project,
    'limit.mjs',
    `import { presetCase, limit, sweep, LineChart, SlideLabError } from 'slidelab';
${SHORT}
const progress = [];
let ticks = 0;
const timer = setInterval(() => ticks++, 1);
const pending = limit(short, { settings: { tolerance_m: 200 }, onProgress: (p) => progress.push(p.fraction) });
let settled = false;
pending.then(() => { settled = true; });
// The main thread is free while the searches run: a timer fires before the limit is done.
await new Promise((r) => setTimeout(r, 0));
const pendingAfterATick = !settled;
const result = await pending;
clearInterval(timer);
const ac = new AbortController();
const aborted = limit(short, { signal: ac.signal }).catch((e) => ({ name: e.name }));
ac.abort();
const sweepAborted = sweep({ schema_version: 1, case: short, parameters: [{ kind: 'field', path: 'wob', values: [1, 2] }] },
  { signal: AbortSignal.abort() }).catch((e) => ({ name: e.name }));
let chart;
try { new LineChart('t', 'x', 'y'); } catch (e) { chart = { isError: e instanceof SlideLabError, kind: e.kind, message: e.message }; }
let invalid;
try { await limit({ ...short, well: { ...short.well, td_md_m: -5 } }); } catch (e) { invalid = { isError: e instanceof SlideLabError, kind: e.kind, fields: e.fields.map((f) => f.field) }; }
process.stdout.write(JSON.stringify({ progress, pendingAfterATick, ticks, criteria: result.criteria,
  criteriaIsMap: result.criteria instanceof Map, limit: result.limit_md_m, aborted: await aborted,
  sweepAborted: await sweepAborted, chart, invalid }));
`,
  );
  t.diagnostic(`limit ${out.limit} m; main-thread timer ticks during it: ${out.ticks}; progress ${out.progress.join(', ')}`);
  assert.ok(out.pendingAfterATick, 'the limit did not block the main thread');
  assert.deepEqual(out.progress, [0, 0.5, 1]);
  assert.equal(out.criteriaIsMap, false);
  assert.ok(out.criteria.hook_load && typeof out.criteria.hook_load === 'object', JSON.stringify(out.criteria));
  assert.equal(out.aborted.name, 'AbortError');
  assert.equal(out.sweepAborted.name, 'AbortError');
  assert.ok(out.chart?.isError && out.chart.kind === 'unsupported', JSON.stringify(out.chart));
  assert.match(out.chart.message, /LineChart is not in the Node entry: plotters measures chart text through a browser window/);
  assert.ok(out.invalid?.isError && out.invalid.kind === 'invalid', JSON.stringify(out.invalid));
  assert.ok(
    out.invalid.fields.some((f) => f.startsWith('well.td_md_m')),
    JSON.stringify(out.invalid),
  );
});

test("the Node entry's declarations need no DOM, and match the values at run time", () => {
  const { project } = installed();
  for (const f of ['node.d.ts', 'types.d.ts', 'api.d.ts']) {
    const text = fs.readFileSync(path.join(project, 'node_modules', 'slidelab', f), 'utf8');
    for (const dom of ['HTMLCanvasElement', 'RequestInfo', 'Response', 'debugPanic', 'Map<']) {
      assert.ok(!text.includes(dom), `${f} mentions ${dom}`);
    }
  }
  // Every declared export of the Node entry is there at run time, and the reverse.
  const out = runUser(project, 'exports.mjs', "import * as m from 'slidelab'; process.stdout.write(JSON.stringify(Object.keys(m)));");
  const declared = new Set();
  for (const f of ['types.d.ts', 'api.d.ts']) {
    const text = fs.readFileSync(path.join(project, 'node_modules', 'slidelab', f), 'utf8');
    for (const m of text.matchAll(/^export (?:declare )?(?:function|class|const) (\w+)/gm)) declared.add(m[1]);
  }
  declared.add('default');
  const runtime = new Set(out.filter((k) => !['LineChart', 'HeatMap'].includes(k)));
  assert.deepEqual(
    [...declared].filter((k) => !runtime.has(k)),
    [],
    'declared but not exported',
  );
  assert.deepEqual(
    [...runtime].filter((k) => !declared.has(k)),
    [],
    'exported but not declared',
  );
});

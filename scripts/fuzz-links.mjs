#!/usr/bin/env node
// Fuzzing of the share-link decoder (www/share.js) in Node, with fast-check.
//
//   node scripts/fuzz-links.mjs [--seconds N] [--runs N] [--seed N]   (npm run fuzz:links)
//   node scripts/fuzz-links.mjs --make-seeds                           (rewrite the seed corpus)
//
// Each execution decodes one fragment the way the page does (decodeFragment, then patch against
// the named preset, fingerprint and JSON round trip) and checks that it either succeeds or throws
// the decoder's own LinkError (never a TypeError, RangeError, …) and settles within 2 s. The
// fragments come from the seed corpus in tests/fuzz-links-seeds/ (real links of the presets,
// made by --make-seeds) mutated at three levels: characters of the link, bytes of the deflate
// stream, and values of the decoded JSON; plus random text, deflate bombs and deep nesting.
//
// A coverage-guided fuzzer was tried first: @jazzer.js/core 4 installs from npm but its prebuilt
// addon needs glibc 2.38 (this Debian has 2.36), and version 2 downloads its addon from GitHub at
// install time. fast-check is plain JavaScript: property-based, not coverage-guided.
//
// Prints the number of executions and the result; exits 1 on a finding (the fragment is written
// to target/fuzz-links-findings/).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import zlib from 'node:zlib';
import fc from 'fast-check';
import { decodeFragment, encodeFragment, fingerprint, LinkError, MAX_LINK_CHARS, patch } from '../www/share.js';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const SEED_DIR = path.join(ROOT, 'tests', 'fuzz-links-seeds');
const EXEC_TIMEOUT_MS = 2000;

/** The presets (JSON, as `slidelab preset NAME` prints them) and the seed links. */
export function loadCorpus() {
  const presets = {};
  for (const f of fs.readdirSync(path.join(SEED_DIR, 'presets'))) {
    presets[f.replace(/\.json$/, '')] = JSON.parse(fs.readFileSync(path.join(SEED_DIR, 'presets', f), 'utf8'));
  }
  const links = fs
    .readFileSync(path.join(SEED_DIR, 'links.txt'), 'utf8')
    .split('\n')
    .map((l) => l.trim())
    .filter((l) => l && !l.startsWith('//'));
  return { presets, links };
}

/** One execution: what the page does with a fragment. Throws only on a finding. */
export async function decodeLikeThePage(fragment, presets) {
  let timer;
  const work = (async () => {
    const decoded = await decodeFragment(fragment);
    if (!decoded) return;
    // The page asks the wasm for the preset and refuses an unknown id with a LinkError.
    if (!Object.hasOwn(presets, decoded.presetId)) throw new LinkError(`no preset named ${decoded.presetId}`);
    const preset = presets[decoded.presetId];
    const c = patch(preset, decoded.delta);
    fingerprint(c);
    JSON.parse(JSON.stringify(c));
  })();
  const hang = new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(`hang: no answer within ${EXEC_TIMEOUT_MS} ms`)), EXEC_TIMEOUT_MS);
  });
  try {
    await Promise.race([work, hang]);
  } catch (e) {
    if (!(e instanceof LinkError)) throw e;
  } finally {
    clearTimeout(timer);
  }
}

const b64 = (bytes) => Buffer.from(bytes).toString('base64url');
const bodyOf = (link) => link.replace(/^#v1:/, '');
const B64_CHARS = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_';

/** Fragments: every generator the fuzzer draws from. */
export function fragments({ presets, links }) {
  const seed = fc.constantFrom(...links);
  const payloads = links.map((l) => JSON.parse(zlib.inflateRawSync(Buffer.from(bodyOf(l), 'base64url')).toString()));
  const payload = fc.constantFrom(...payloads);
  const presetIds = [...Object.keys(presets), 'nope', '', '__proto__', 'constructor'];

  // 1. Characters of the link: replace, insert, delete, truncate, duplicate.
  const charEdit = fc.oneof(
    fc.record({ op: fc.constant('replace'), at: fc.nat(), ch: fc.oneof(fc.constantFrom(...B64_CHARS), fc.string({ maxLength: 1 })) }),
    fc.record({ op: fc.constant('insert'), at: fc.nat(), text: fc.string({ maxLength: 8 }) }),
    fc.record({ op: fc.constant('delete'), at: fc.nat(), n: fc.integer({ min: 1, max: 40 }) }),
    fc.record({ op: fc.constant('truncate'), at: fc.nat() }),
    fc.record({ op: fc.constant('duplicate'), at: fc.nat(), n: fc.integer({ min: 1, max: 200 }) }),
  );
  const applyChar = (s, e) => {
    const at = s.length ? e.at % (s.length + 1) : 0;
    switch (e.op) {
      case 'replace':
        return s.slice(0, at) + e.ch + s.slice(at + 1);
      case 'insert':
        return s.slice(0, at) + e.text + s.slice(at);
      case 'delete':
        return s.slice(0, at) + s.slice(at + e.n);
      case 'truncate':
        return s.slice(0, at);
      default:
        return s.slice(0, at) + s.slice(at, at + e.n) + s.slice(at);
    }
  };
  const charMutated = fc.tuple(seed, fc.array(charEdit, { minLength: 1, maxLength: 6 })).map(([l, edits]) => edits.reduce(applyChar, l));

  // 2. Bytes of the deflate stream: bit flips, random bytes, splices.
  const byteMutated = fc
    .tuple(seed, fc.array(fc.tuple(fc.nat(), fc.integer({ min: 0, max: 255 }), fc.boolean()), { minLength: 1, maxLength: 8 }))
    .map(([l, edits]) => {
      const bytes = Buffer.from(bodyOf(l), 'base64url');
      for (const [at, v, flip] of edits) {
        if (!bytes.length) break;
        const i = at % bytes.length;
        bytes[i] = flip ? bytes[i] ^ (1 << (v % 8)) : v;
      }
      return `#v1:${b64(bytes)}`;
    });

  // 3. Values of the decoded JSON: any JSON in place of a subtree, odd preset ids, odd keys.
  const replaceAt = (obj, pathBits, value) => {
    if (obj === null || typeof obj !== 'object') return value;
    const keys = Object.keys(obj);
    if (!keys.length || !pathBits.length) return value;
    const k = keys[pathBits[0] % keys.length];
    const copy = Array.isArray(obj) ? [...obj] : { ...obj };
    copy[k] = replaceAt(obj[k], pathBits.slice(1), value);
    return copy;
  };
  const jsonMutated = fc
    .tuple(payload, fc.array(fc.nat(), { maxLength: 6 }), fc.jsonValue({ maxDepth: 4 }), fc.constantFrom(...presetIds), fc.boolean())
    .map(([p, bits, value, id, changeId]) => {
      let next = replaceAt(p, bits, value);
      if (changeId && next && typeof next === 'object' && !Array.isArray(next)) next = { ...next, p: id };
      return `#v1:${b64(zlib.deflateRawSync(Buffer.from(JSON.stringify(next) ?? 'null')))}`;
    });
  const oddKeys = fc
    .tuple(
      payload,
      fc.constantFrom('__proto__', 'constructor', 'prototype', 'kind', 'schema_version', 'toString'),
      fc.jsonValue({ maxDepth: 2 }),
    )
    .map(([p, key, v]) => {
      const text = JSON.stringify(p)
        .replace(/^\{"p":/, `{${JSON.stringify(key)}:${JSON.stringify(v)},"d0":{${JSON.stringify(key)}:${JSON.stringify(v)}},"p":`)
        .replace(/"d":\{/, `"d":{${JSON.stringify(key)}:${JSON.stringify(v)},`);
      return `#v1:${b64(zlib.deflateRawSync(Buffer.from(text)))}`;
    });

  // 4. Random text, with and without a plausible prefix.
  const prefix = fc.constantFrom('', '#', '#v1:', '#v1', '#v2:', '#v01:', '#V1:', 'v1:', '#v1::', '#v99999999999999999999:');
  const random = fc
    .tuple(
      prefix,
      fc.oneof(
        fc.string({ maxLength: 300 }),
        fc.string({ unit: fc.constantFrom(...B64_CHARS), maxLength: 600 }),
        fc.string({ unit: 'binary', maxLength: 100 }),
      ),
    )
    .map(([p, s]) => p + s);
  const randomDeflate = fc.uint8Array({ maxLength: 400 }).map((bytes) => `#v1:${b64(zlib.deflateRawSync(bytes))}`);

  // 5. Deflate bombs and deep nesting: small links that expand a lot or nest deeply.
  const bomb = fc
    .tuple(fc.integer({ min: 900_000, max: 8_000_000 }), fc.integer({ min: 0, max: 255 }))
    .map(([n, v]) => `#v1:${b64(zlib.deflateRawSync(Buffer.alloc(n, v), { level: 9 }))}`);
  const deep = fc.tuple(fc.integer({ min: 10, max: 60_000 }), fc.constantFrom('{"a":', '[', '{"well":', '{"d":')).map(([n, open]) => {
    const close = open === '[' ? ']' : '}';
    return `#v1:${b64(zlib.deflateRawSync(Buffer.from(`{"p":"paper","d":{"well":${open.repeat(n)}1${close.repeat(n)}}}`)))}`;
  });
  const long = fc.integer({ min: MAX_LINK_CHARS - 2, max: MAX_LINK_CHARS + 2 }).map((n) => `#v1:${'A'.repeat(n - 3)}`);

  return fc.oneof(
    { arbitrary: charMutated, weight: 6 },
    { arbitrary: byteMutated, weight: 6 },
    { arbitrary: jsonMutated, weight: 6 },
    { arbitrary: oddKeys, weight: 2 },
    { arbitrary: random, weight: 4 },
    { arbitrary: randomDeflate, weight: 2 },
    { arbitrary: deep, weight: 1 },
    { arbitrary: bomb, weight: 1 },
    { arbitrary: long, weight: 1 },
    { arbitrary: seed, weight: 1 },
  );
}

/** Run the fuzzer for a time budget; returns {executions, failed, counterexample, error, ms}. */
export async function fuzzLinks({ seconds = 60, runs = Number.MAX_SAFE_INTEGER, seed } = {}) {
  const corpus = loadCorpus();
  let executions = 0;
  const property = fc.asyncProperty(fragments(corpus), async (frag) => {
    executions++;
    await decodeLikeThePage(frag, corpus.presets);
  });
  const t0 = performance.now();
  const details = await fc.check(property, {
    numRuns: runs,
    interruptAfterTimeLimit: seconds * 1000,
    markInterruptAsFailure: false,
    seed,
    endOnFailure: true,
  });
  return {
    executions,
    failed: details.failed,
    counterexample: details.counterexample?.[0],
    error: details.errorInstance ? String(details.errorInstance?.stack || details.errorInstance) : details.error,
    seed: details.seed,
    ms: performance.now() - t0,
  };
}

/** Real links of every preset and of typical edits, for the seed corpus. */
async function makeSeeds() {
  const { execFileSync } = await import('node:child_process');
  const bin = path.join(ROOT, 'target', 'release', 'slidelab');
  const names = ['paper', 'no_oscillators', 'one_tool_near_bit', 'long_lateral', 'tools_by_spec'];
  fs.mkdirSync(path.join(SEED_DIR, 'presets'), { recursive: true });
  const presets = {};
  for (const n of names) {
    const text = fs.existsSync(bin)
      ? execFileSync(bin, ['preset', n], { encoding: 'utf8' })
      : execFileSync('cargo', ['run', '--release', '-q', '--', 'preset', n], { encoding: 'utf8', cwd: ROOT });
    presets[n] = JSON.parse(text);
    // The page's presets have no pointer at the schema (the command line adds it for editors).
    delete presets[n].$schema;
    fs.writeFileSync(path.join(SEED_DIR, 'presets', `${n}.json`), `${JSON.stringify(presets[n], null, 2)}\n`);
  }
  const edits = [
    (c) => c,
    (c) => ({ ...c, name: 'Edited case "A" <b>' }),
    (c) => ({ ...c, well: { ...c.well, td_md_m: 3210.5 } }),
    (c) => ({ ...c, oscillators: c.oscillators.map((o) => ({ ...o, amplitude_n: 41500 })) }),
    (c) => ({
      ...c,
      oscillators: [
        ...c.oscillators,
        {
          name: 'Extra',
          md_m: 1200,
          amplitude_n: 20000,
          frequency_hz: 12,
          start_time_s: 0,
          waveform: { kind: 'half_sine_pulse', duty: 0.3 },
        },
      ],
    }),
    (c) => ({
      ...c,
      well: {
        ...c.well,
        trajectory: {
          kind: 'survey',
          stations: [
            { md_m: 0, inclination_deg: 0, azimuth_deg: 0 },
            { md_m: 500, inclination_deg: 0, azimuth_deg: 0 },
            { md_m: 1400, inclination_deg: 90, azimuth_deg: 10 },
            { md_m: c.well.td_md_m, inclination_deg: 90, azimuth_deg: 10 },
          ],
        },
      },
    }),
    (c) => ({ ...c, numerics: { ...c.numerics, dt: 'auto', analysis_start_s: 12, probe_md_m: [600, 1500, 2900] } }),
    (c) => ({ ...c, operation: { ...c.operation, wob: { kind: 'table', time_s: [0, 10, 30], force_n: [30000, 40000, 40000] } } }),
    // A tool given by its spec, its frequency from a table of flow rates.
    (c) => ({
      ...c,
      fluid: { ...c.fluid, flow_rate_m3_per_s: 0.025 },
      oscillators: c.oscillators.map((o, k) =>
        k
          ? o
          : {
              ...o,
              spec: {
                pressure_pulse_pa: 3.4e6,
                pump_open_area_m2: 0.0045,
                frequency: { kind: 'table', flow_rate_m3_per_s: [0.01, 0.04], frequency_hz: [6, 20] },
              },
            },
      ),
    }),
  ];
  const lines = ['// Share links of the presets and typical edits, made by `node scripts/fuzz-links.mjs --make-seeds`.'];
  for (const n of names) for (const e of edits) lines.push(await encodeFragment(n, presets[n], e(structuredClone(presets[n]))));
  fs.writeFileSync(path.join(SEED_DIR, 'links.txt'), `${lines.join('\n')}\n`);
  console.log(`fuzz-links: wrote ${lines.length - 1} seed links and ${names.length} presets to ${path.relative(ROOT, SEED_DIR)}`);
}

async function main() {
  const args = process.argv.slice(2);
  const arg = (name, dflt) => {
    const i = args.indexOf(name);
    return i >= 0 ? Number(args[i + 1]) : dflt;
  };
  if (args.includes('--make-seeds')) return makeSeeds();
  const seconds = arg('--seconds', 60);
  const r = await fuzzLinks({ seconds, runs: arg('--runs', Number.MAX_SAFE_INTEGER), seed: arg('--seed', undefined) });
  const rate = Math.round(r.executions / (r.ms / 1000));
  if (r.failed) {
    const dir = path.join(ROOT, 'target', 'fuzz-links-findings');
    fs.mkdirSync(dir, { recursive: true });
    const file = path.join(dir, `finding-${Date.now()}.txt`);
    fs.writeFileSync(file, `${r.counterexample}\n`);
    console.log(
      `fuzz-links: FINDING after ${r.executions} executions (seed ${r.seed}): ${r.error}\nfragment (${String(r.counterexample).length} characters) written to ${path.relative(ROOT, file)}`,
    );
    process.exitCode = 1;
  } else {
    console.log(
      `fuzz-links: ${r.executions} executions in ${(r.ms / 1000).toFixed(1)} s (${rate}/s, seed ${r.seed}): no finding (every fragment decoded or was refused with a LinkError, none took over ${EXEC_TIMEOUT_MS} ms)`,
    );
  }
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  main().catch((e) => {
    console.error(e);
    process.exitCode = 2;
  });
}

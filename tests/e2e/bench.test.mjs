// Speed figures of the page in headless Chromium (printed; only the wasm's download is a hard
// limit, since timings depend on the machine's load).
//
// The limit is on what a visitor fetches: the wasm compressed (every static host serves it
// gzipped or better; zlib at level 9 stands for that), at most 512 KiB, about 4 s on a 1 Mbit/s
// rig-site link. The uncompressed size (what the browser compiles) is held below 1.5 MiB.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import zlib from 'node:zlib';
import { launch, waitForRun } from './helpers.mjs';

const dist = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'dist');
let b;
before(async () => {
  b = await launch();
});
after(async () => {
  await b?.close();
});

test('benchmark: wasm size, navigation to drawn charts, Run to results', async (t) => {
  const wasm = fs.readFileSync(path.join(dist, 'pkg', 'slidelab_bg.wasm'));
  const wasmBytes = wasm.length;
  const wasmGzipBytes = zlib.gzipSync(wasm, { level: 9 }).length;
  const page = await b.newPage();
  const t0 = Date.now();
  await page.goto(b.url);
  await waitForRun(page, 'done');
  const loadMs = Date.now() - t0;
  const runs = [];
  const parts = [];
  for (let i = 0; i < 3; i++) {
    const r0 = Date.now();
    await page.click('#run');
    await waitForRun(page, 'done');
    const ms = Date.now() - r0;
    runs.push(ms);
    // Where the time went: each worker's run (set-up, steps, result), the rest until both
    // results were in, then drawing.
    const r = await page.evaluate(() => {
      const { runMs, withRun, withoutRun } = window.slidelab.state.results;
      return { runMs, workers: [withRun.elapsed_ms, withoutRun.elapsed_ms] };
    });
    parts.push(
      `workers ${r.workers.map((w) => w.toFixed(0)).join(' / ')} ms, both results in ${r.runMs.toFixed(0)} ms, ` +
        `drawn ${(ms - r.runMs).toFixed(0)} ms later`,
    );
  }
  const lines = [
    `wasm: ${(wasmGzipBytes / 1024).toFixed(0)} KiB to download, gzip (limit 512 KiB); ${(wasmBytes / 1024).toFixed(0)} KiB uncompressed (limit 1536 KiB)`,
    `navigation to paper case drawn: ${loadMs} ms (target 2000 ms)`,
    `Run to results drawn, paper case and its twin: ${runs.join(', ')} ms (target 350 ms)`,
    ...parts.map((p, i) => `  run ${i + 1}: ${p}`),
  ];
  for (const l of lines) {
    t.diagnostic(l);
    console.log(`bench: ${l}`);
  }
  assert.ok(wasmGzipBytes <= 512 * 1024, `the wasm's download is ${wasmGzipBytes} bytes gzipped`);
  assert.ok(wasmBytes <= 1536 * 1024, `the wasm is ${wasmBytes} bytes`);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('benchmark: a 10-point amplitude sweep and the sliding-limit search of the paper case in the page', async (t) => {
  const page = await b.newPage();
  await page.goto(b.url);
  await waitForRun(page, 'done');
  await page.click('#tab-studies');
  await page.waitForFunction(() => !document.getElementById('sweep-run').disabled);
  const workers = await page.evaluate(() => window.slidelab.studies.pool.size);
  const study = async (button) => {
    const t0 = Date.now();
    await page.click(button);
    await page.waitForFunction(() => document.body.dataset.studyState && document.body.dataset.studyState !== 'running', null, {
      timeout: 300000,
    });
    const ms = Date.now() - t0;
    assert.equal(await page.evaluate(() => document.body.dataset.studyState), 'done', await page.textContent('#study-status'));
    return ms;
  };
  await page.fill('#study-p0-start', '5');
  await page.fill('#study-p0-stop', '50');
  await page.fill('#study-p0-count', '10');
  const sweepMs = await study('#sweep-run');
  const limitMs = await study('#limit-run');
  const runs = await page.evaluate(() => {
    const L = window.slidelab.studies.limit;
    return [L.with.evaluations, L.without.evaluations];
  });
  const lines = [
    `10-point amplitude sweep of the paper case (11 runs, ${workers} workers): ${sweepMs} ms to the drawn charts (target 1500 ms)`,
    `sliding-limit search of the paper case, with and without oscillators in two workers (${runs[0]} + ${runs[1]} runs): ${limitMs} ms (target 5000 ms)`,
  ];
  for (const l of lines) {
    t.diagnostic(l);
    console.log(`bench: ${l}`);
  }
  assert.deepEqual(page.errors, []);
  await page.close();
});

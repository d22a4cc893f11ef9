// The package's browser entry in Chromium: `await init()` fetches the WebAssembly, a call before
// it is refused by name, runPair resolves with its progress, the limit's searches run in module
// Web Workers while the page's own timer keeps firing, an abort stops them, and LineChart draws.
// The page is pkg/ as a user's site would serve it, with one script of the user's.

import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';
import { CHROME_FLAGS, chromePath } from '../e2e/helpers.mjs';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');

const USER_PAGE = `
import init, { presetCase, runPair, limit, LineChart, SlideLabError } from './slidelab/index.js';
const out = {};
try { presetCase('paper'); } catch (e) { out.before = { isError: e instanceof SlideLabError, kind: e.kind, message: e.message }; }
await init();
const short = presetCase('paper');
short.numerics.duration_s = 2;
const fractions = [];
const pair = await runPair(short, { onProgress: (p) => fractions.push(p.fraction) });
out.reduction = pair.summary.friction_reduction;
out.fractions = fractions;
let ticks = 0;
const timer = setInterval(() => ticks++, 1);
const searching = limit(short, { settings: { tolerance_m: 200 } });
let settled = false;
searching.then(() => { settled = true; });
await new Promise((r) => setTimeout(r, 0));
out.pendingAfterATick = !settled;
const result = await searching;
clearInterval(timer);
out.ticks = ticks;
out.criteria = Object.keys(result.criteria);
const ac = new AbortController();
const aborted = limit(short, { signal: ac.signal }).catch((e) => e.name);
ac.abort();
out.aborted = await aborted;
const chart = new LineChart('Hook load', 'time (s)', 'N');
chart.addSeries('with tools', pair.withTools.time_s, pair.withTools.hook_load_n, '#1f77b4', false);
const canvas = document.createElement('canvas');
canvas.width = 400;
canvas.height = 300;
document.body.append(canvas);
chart.draw(canvas).free();
out.svg = chart.toSvg(400, 300).startsWith('<svg');
chart.free();
window.result = out;
`;

test('the browser entry: init, runPair, the limit in Web Workers, an abort, and a chart', async (t) => {
  const pkg = path.join(ROOT, 'pkg');
  assert.ok(fs.existsSync(path.join(pkg, 'index.js')), 'pkg/ is missing: run `npm run package` first');
  const site = fs.mkdtempSync(path.join(os.tmpdir(), 'slidelab-site-'));
  fs.cpSync(pkg, path.join(site, 'slidelab'), { recursive: true });
  fs.writeFileSync(
    path.join(site, 'index.html'),
    '<!doctype html><title>user</title><link rel="icon" href="data:,"><script type="module" src="user.js"></script>',
  );
  fs.writeFileSync(path.join(site, 'user.js'), USER_PAGE);
  const { server, url } = await startServer(site, 0, { fallback: false });
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'slidelab-profile-'));
  const context = await chromium.launchPersistentContext(profile, { executablePath: chromePath(), headless: true, args: CHROME_FLAGS });
  try {
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    page.on('response', (r) => r.status() >= 400 && errors.push(`${r.status()} ${r.url()}`));
    await page.goto(url);
    await page.waitForFunction(() => window.result || null, null, { timeout: 300_000 });
    const out = await page.evaluate(() => window.result);
    t.diagnostic(`friction reduction ${out.reduction}; main-thread timer ticks during the limit ${out.ticks}`);
    assert.deepEqual(errors, []);
    assert.ok(out.before?.isError && out.before.kind === 'uninitialised', JSON.stringify(out.before));
    assert.match(out.before.message, /`await init\(\)` first/);
    assert.ok(out.reduction > 0 && out.reduction < 1, `${out.reduction}`);
    assert.equal(out.fractions.at(-1), 1);
    assert.ok(out.pendingAfterATick, 'the limit blocked the page');
    assert.ok(out.criteria.includes('hook_load'), JSON.stringify(out.criteria));
    assert.equal(out.aborted, 'AbortError');
    assert.ok(out.svg);
  } finally {
    await context.close();
    server.close();
    fs.rmSync(site, { recursive: true, force: true });
    fs.rmSync(profile, { recursive: true, force: true });
  }
});

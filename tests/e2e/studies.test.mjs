// Browser tests of the Studies tab (issue 5): sweeps in several workers with one progress bar,
// the heat map of a two-parameter sweep, the sliding limit and its buckling chart, the
// oscillator design search, and Cancel. Short cases (the paper case simulated for 4 s) keep
// them quick.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { launch, waitForRun, inkedPixels } from './helpers.mjs';

let b;
before(async () => {
  b = await launch();
});
after(async () => {
  await b?.close();
});

/** The paper case, simulated for `seconds`, with the Studies tab open. */
async function studiesPage(seconds = 4) {
  const page = await b.newPage();
  await page.addInitScript(() => {
    try {
      localStorage.removeItem('slidelab.units');
    } catch {
      // storage refused
    }
  });
  await page.goto(b.url);
  await waitForRun(page, 'done');
  await page.fill('[data-path="numerics.duration_s"]', String(seconds));
  await page.waitForFunction(() => !document.getElementById('run').disabled);
  await page.click('#run');
  await waitForRun(page, 'done');
  await page.click('#tab-studies');
  await page.waitForFunction(() => !document.getElementById('sweep-run').disabled);
  return page;
}

async function waitForStudy(page, state = 'done', timeout = 60000) {
  await page.waitForFunction(
    (s) => {
      const v = document.body.dataset.studyState;
      return v && v !== 'running' ? (v === s || `ended as ${v}: ${document.getElementById('study-status').textContent}`) : false;
    },
    state,
    { timeout },
  ).then(async (h) => {
    const v = await h.jsonValue();
    if (v !== true) throw new Error(`study ${v}, expected ${state}`);
  });
}

test('a 3-point amplitude sweep runs in the pool, draws every output and exports its table', async () => {
  const page = await studiesPage(4);
  await page.fill('#study-p0-start', '10');
  await page.fill('#study-p0-stop', '50');
  await page.fill('#study-p0-count', '3');
  await page.click('#sweep-run');
  await waitForStudy(page);
  assert.match(await page.textContent('#study-status'), /Sweep done: 3 of 3 points/);
  assert.equal(await page.$$eval('#sweep-table tbody tr[data-done="true"]', (r) => r.length), 3);
  for (const key of ['mean_hook_load_n', 'hook_load_swing_n', 'string_friction_n', 'friction_reduction', 'string_avg_friction_coefficient', 'peak_alternating_stress_pa']) {
    const n = await inkedPixels(page, `#chart-sweep-${key}`);
    assert.ok(n > 3000, `sweep chart ${key} has only ${n} drawn pixels`);
  }
  // Friction reduction grows with the amplitude.
  const reduction = await page.$$eval('#sweep-table tbody tr', (rows) => rows.map((r) => Number(r.children[4].textContent.replace(/,/g, ''))));
  assert.ok(reduction[0] < reduction[2], `friction reduction ${reduction}`);
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#sweep-csv')]);
  const csv = fs.readFileSync(await dl.path(), 'utf8').trim().split('\n');
  assert.match(csv[0], /^oscillators\[\*\]\.amplitude_n,label,mean_hook_load_n,/);
  assert.equal(csv.length, 4);
  assert.equal(Number(csv[1].split(',')[0]), 10000);
  // The same study as a file for `slidelab sweep`.
  const [sf] = await Promise.all([page.waitForEvent('download'), page.click('#sweep-save')]);
  const study = JSON.parse(fs.readFileSync(await sf.path(), 'utf8'));
  assert.deepEqual(study.parameters, [{ kind: 'field', path: 'oscillators[*].amplitude_n', values: [10000, 30000, 50000] }]);
  assert.equal(study.case.numerics.duration_s, 4);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('a two-parameter sweep draws a heat map', async () => {
  const page = await studiesPage(4);
  await page.selectOption('#study-p0-mode', 'list');
  await page.fill('#study-p0-list', '10, 40');
  await page.selectOption('#study-p1', 'count');
  await page.fill('#study-p1-list', '1, 3');
  await page.click('#sweep-run');
  await waitForStudy(page);
  assert.equal(await page.isVisible('#sweep-heat-label'), true);
  const n = await inkedPixels(page, '#chart-sweep-heat');
  assert.ok(n > 20000, `the heat map has only ${n} drawn pixels`);
  await page.selectOption('#sweep-heat-output', 'mean_hook_load_n');
  assert.ok(await inkedPixels(page, '#chart-sweep-heat') > 20000);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('the sliding limit shows both limits, the extension and what binds; the buckling chart is drawn', async () => {
  const page = await studiesPage(4);
  assert.ok(await inkedPixels(page, '#chart-buckling') > 3000, 'no buckling chart');
  await page.fill('#study-limit-tolerance', '50');
  await page.click('#limit-run');
  await waitForStudy(page, 'done', 120000);
  const text = await page.textContent('#limit-result');
  assert.match(text, /Limit with oscillators[\d,.]+ m MD/);
  assert.match(text, /Limit without oscillators[\d,.]+ m MD/);
  assert.match(text, /Extension the oscillators buy-?[\d,.]+ m/);
  assert.match(await page.textContent('#limit-words'), /slides to [\d,.]+ m MD/);
  console.log(`limit: ${text}`);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('the design search names a best design and draws the trade-off curve', async () => {
  const page = await studiesPage(4);
  await page.fill('#study-design-counts', '1, 2, 3');
  await page.fill('#study-design-spacings', '400');
  await page.fill('#study-design-pressure_budget_pa', '6');
  await page.fill('#study-design-pressure_drop_per_tool_pa', '2.5');
  await page.click('#design-run');
  await waitForStudy(page);
  const words = await page.textContent('#design-words');
  assert.match(words, /^Best design: 2 tools, 400 m apart/);
  assert.match(words, /3 tools would need 7\.5 MPa, over the pressure budget/);
  assert.equal(await page.$$eval('#design-table tbody tr', (r) => r.length), 3);
  assert.ok(await inkedPixels(page, '#chart-design') > 3000);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('Cancel stops a study at once and terminates its workers; inputs are kept', async () => {
  const page = await studiesPage(4);
  await page.click('#tab-calc');
  await page.fill('[data-path="numerics.duration_s"]', '100');
  await page.click('#tab-studies');
  await page.waitForFunction(() => !document.getElementById('sweep-run').disabled);
  const before = page.workers().length;
  await page.fill('#study-p0-count', '4');
  await page.click('#sweep-run');
  await page.waitForFunction(() => /\d+ %/.test(document.getElementById('study-progress-text').textContent) && !/ 0 %/.test(document.getElementById('study-progress-text').textContent));
  assert.ok(page.workers().length > before, 'the study did not start its workers');
  const t0 = Date.now();
  await page.click('#study-cancel');
  await waitForStudy(page, 'cancelled', 2000);
  assert.ok(Date.now() - t0 < 1000, `cancel took ${Date.now() - t0} ms`);
  assert.equal(await page.isHidden('#study-progress-box'), true);
  for (let i = 0; i < 50 && page.workers().length > before; i++) await new Promise((r) => setTimeout(r, 100));
  assert.equal(page.workers().length, before, 'the study workers were not terminated');
  assert.equal(await page.inputValue('#study-p0-count'), '4');
  assert.equal(await page.isEnabled('#sweep-run'), true);
  assert.deepEqual(page.errors, []);
  await page.close();
});

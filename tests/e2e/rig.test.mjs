// Browser tests of the Studies tab's rig data: the broomstick with sliding with the tools from
// the workers, measured hook loads pasted onto it (each bad line named, the good ones kept), the
// friction fitted to them and put into the case (one Undo away), and the limit's odds.

import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { assertSeriesDrawn, launch, SERIES, until, waitForRun } from './helpers.mjs';

let b;
before(async () => {
  b = await launch();
});
after(async () => {
  await b?.close();
});

async function studiesPage(seconds) {
  const page = await b.newPage();
  await page.goto(b.url);
  await waitForRun(page, 'done');
  if (seconds) {
    await page.fill('[data-path="numerics.duration_s"]', String(seconds));
    await page.waitForFunction(() => !document.getElementById('run').disabled);
  }
  await page.click('#tab-studies');
  await page.waitForFunction(() => !document.getElementById('rig-run').disabled);
  return page;
}

async function waitForStudy(page, timeout = 120000) {
  await until(
    page,
    () => {
      const v = document.body.dataset.studyState;
      return v && v !== 'running' ? v : false;
    },
    null,
    { timeout, what: 'the study to end' },
  );
  const state = await page.evaluate(() => document.body.dataset.studyState);
  assert.equal(state, 'done', await page.textContent('#study-status'));
}

test('the broomstick draws its fans, sliding with the tools, and the measured points on it', async () => {
  const page = await studiesPage(10);
  await page.fill('#study-rig-step', '100');
  await page.fill('#study-rig-dynamics', '2');
  await page.click('#rig-run');
  await waitForStudy(page);
  assert.match(await page.textContent('#study-status'), /Broomstick drawn in [\d.]+ s \(25 depths, 2 dynamic runs\)/);
  // Pick-up (blue), slack-off (orange) and sliding with the tools (green) are drawn.
  await assertSeriesDrawn(page, '#chart-broomstick', [SERIES.with, SERIES.without, SERIES.green]);
  assert.match(await page.textContent('#broomstick-note'), /dynamic runs at 1800 m, 3000 m/);
  // Paste a sheet with two bad lines: each named, the good ones kept and drawn.
  const sheet = [
    'Bit depth (m),Hook load (kN),Operation',
    '2000,260,PU',
    '2000,175,SO',
    '2500,272,PU',
    '2500,165,SO',
    '2600,abc,PU',
    '2700,150,jump',
    '3000,285,PU',
    '3000,150,SO',
  ].join('\n');
  await page.fill('#rig-measured', sheet);
  await until(page, () => document.querySelectorAll('#rig-measured-problems li').length === 3, null, {
    what: 'the sheet to be read',
  });
  const items = await page.$$eval('#rig-measured-problems li', (li) => li.map((x) => x.textContent));
  assert.match(items[0], /6 points read \(bit MD in m, hook load in kN\)/);
  assert.match(items[1], /Line 6: column 2 \(hook load\): "abc" is not a number/);
  assert.match(items[2], /Line 7: column 3 \(operation\): "jump" is not an operation/);
  await page.click('#rig-calibrate');
  await until(page, () => document.querySelectorAll('#rig-fits tbody tr').length === 3, null, { what: 'the fit table' });
  const fits = await page.$$eval('#rig-fits tbody tr', (rows) => rows.map((r) => [...r.children].map((c) => c.textContent)));
  assert.deepEqual(
    fits.map((f) => f[0]),
    ['pick-up', 'slack-off', 'joint (pick-up + slack-off)'],
  );
  // The paper well is all open hole: only its factor is fitted, with an interval.
  for (const f of fits) {
    assert.equal(f[1], 'open only');
    assert.match(f[3], /^0\.\d{3} ± 0\.\d{3}$/);
  }
  await assertSeriesDrawn(page, '#chart-residuals', [SERIES.with, SERIES.without]);
  // Put the fit into the case: the friction field changes, and Undo brings the case back.
  const joint = Number(fits[2][3].split(' ')[0]);
  await page.click('#rig-apply');
  await until(page, () => !document.getElementById('undo-note').hidden, null, { what: 'the Undo offer' });
  const undo = await page.textContent('#undo-text');
  assert.match(undo, /fitted friction factors/);
  assert.ok(undo.includes(`open hole ${joint.toFixed(3)}`), undo);
  await page.close();
  assert.ok(joint > 0 && joint < 1.5);
});

test('the limit odds give ordered P10/P50/P90 with and without the tools', async () => {
  const page = await studiesPage(10);
  await page.fill('#study-limit-tolerance', '50');
  await page.fill('#study-odds-open', '0.15, 0.2, 0.3');
  await page.click('#odds-run');
  await waitForStudy(page, 300000);
  assert.match(await page.textContent('#study-status'), /Limit odds found in [\d.]+ s \(6 searches\)/);
  const rows = await page.$$eval('#odds-table tbody tr', (rs) =>
    rs.map((r) => [...r.children].slice(1).map((c) => Number(c.textContent.split(' ')[0].replace(/,/g, '')))),
  );
  for (const [p10, p50, p90] of rows.slice(0, 2)) assert.ok(p10 < p50 && p50 < p90, `${p10} < ${p50} < ${p90}`);
  // The tools buy depth at every quantile.
  assert.ok(rows[0].every((x, k) => x > rows[1][k]));
  await page.close();
});

// Browser tests of the Paper tab (issues 12 and 28): each of the paper's Figs. 4-21, and the
// claims of its title, abstract and conclusions, shows the paper's words before it runs, and after
// its run a chart of SlideLab's version and a line, computed from the result, saying whether
// SlideLab agrees. The runs are the page's own: the paper's case on the Calculator tab, sweeps
// and the sliding-limit search on the Studies tab.

import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { assertSeriesDrawn, clearUnits, launch, SERIES, waitForRun } from './helpers.mjs';

let b;
before(async () => {
  b = await launch();
});
after(async () => {
  await b?.close();
});

/** The entries in page order: Figs. 4-21, then the claims of the abstract, Conclusion 3 and the
 * title (with Conclusion 2). */
const FIGS = [...Array.from({ length: 18 }, (_, i) => String(i + 4)), 'abstract', 'conclusion-3', 'title'];

/** The verdict of each figure on the paper's case and its sweeps (tests/e2e/paper.test.mjs
 * pins them; www/paper/figures.js computes them from the runs, with the reasons). */
const VERDICTS = {
  4: 'agrees',
  5: 'partly',
  6: 'agrees',
  7: 'agrees',
  8: 'disagrees',
  9: 'agrees',
  10: 'partly',
  11: 'partly',
  12: 'partly',
  13: 'agrees',
  14: 'partly',
  15: 'agrees',
  16: 'partly',
  17: 'partly',
  18: 'partly',
  19: 'partly',
  20: 'partly',
  21: 'partly',
  abstract: 'agrees',
  'conclusion-3': 'agrees',
  title: 'agrees',
};
/** Figures drawn with two series: the twin without tools, or two outputs of a sweep, or forms;
 * the limit search's depths with and without the tools. */
const TWO_SERIES = ['10', '11', '12', '13', '14', '15', '16', '18', '20', 'title'];

async function paperPage() {
  const page = await b.newPage();
  await page.addInitScript(clearUnits);
  await page.goto(b.url);
  await waitForRun(page, 'done');
  await page.click('#tab-paper');
  return page;
}

/** Wait until the Paper tab's run (or runs) ended; fails with its status if one failed. */
async function waitForPaper(page, timeout) {
  await page.waitForFunction(() => document.body.dataset.paperState && !window.slidelab.paper.running, null, { timeout });
  const state = await page.evaluate(() => document.body.dataset.paperState);
  assert.equal(state, 'done', await page.textContent('#paper-status'));
}

/**
 * Press `selector` once the page is idle (the Paper tab refuses to start beside a run or a
 * study: a study's last workers may still be retiring), see that the press started a run, and
 * wait until it ended.
 */
async function pressAndWait(page, selector, timeout) {
  await page.waitForFunction(
    () => document.body.dataset.runState !== 'running' && document.body.dataset.studyState !== 'running' && !window.slidelab.paper.running,
  );
  await page.click(selector);
  const started = await page.evaluate(() => Boolean(window.slidelab.paper.running) || document.body.dataset.paperState === 'running');
  assert.ok(started, `${selector} did not start: ${await page.textContent('#paper-status')}`);
  await waitForPaper(page, timeout);
}

/** Each entry's state, verdict and chart. */
async function entries(page) {
  return page.$$eval('li.paper-fig', (lis) =>
    lis.map((li) => ({
      n: li.dataset.fig,
      state: li.dataset.state,
      quote: li.querySelector('.paper-quote p').textContent,
      runs: li.querySelector('.paper-runs').textContent,
      verdict: li.querySelector('.paper-verdict').dataset.verdict ?? null,
      text: li.querySelector('.paper-verdict').textContent,
      reason: li.querySelector('.paper-reason').hidden ? '' : li.querySelector('.paper-reason').textContent,
      chartHidden: li.querySelector('figure.paper-chart').hidden,
      drawn: li.querySelector('figure.paper-chart').dataset.drawn ?? null,
    })),
  );
}

test('every figure and claim of the paper runs, draws SlideLab’s version and says whether SlideLab agrees', {
  timeout: 600000,
}, async () => {
  const page = await paperPage();
  const idle = await entries(page);
  assert.deepEqual(
    idle.map((e) => e.n),
    FIGS,
  );
  for (const e of idle) {
    // Before it runs: the paper's words and what will be run, no chart, no verdict.
    assert.ok(e.quote.length > 60, `${e.n} quotes the paper`);
    assert.match(
      e.runs,
      /^SlideLab runs (the paper's case|a sweep of the paper's case|the Studies tab's sliding-limit search)/,
      `${e.n} says what runs`,
    );
    assert.equal(e.verdict, null);
    assert.match(e.text, /^Not run yet/);
    assert.equal(e.chartHidden, true);
  }

  await pressAndWait(page, '#paper-run-all', 580000);
  assert.match(await page.textContent('#paper-status'), /Every figure and claim has run/);
  // The page's own unedited case was replaced: nothing to undo.
  assert.equal(await page.isVisible('#undo-note'), false);
  const done = await entries(page);
  for (const e of done) {
    assert.equal(e.state, 'done', `${e.n}`);
    assert.equal(e.drawn, 'true', `${e.n} is drawn`);
    // Each verdict pinned: a flipped one fails here (the paper case and its sweeps run the same
    // to the bit every time, so a verdict changes only when the model or its judgement does).
    assert.equal(e.verdict, VERDICTS[e.n], `${e.n}: ${e.text}`);
    // The line is SlideLab's result in words: a verdict and at least one number.
    assert.match(e.text, /^SlideLab (agrees|partly agrees|disagrees): .*\d/, `${e.n}: ${e.text}`);
    // A figure where SlideLab parts from the paper says which part, and why where known.
    if (e.verdict !== 'agrees') assert.ok(e.reason.startsWith('Why they differ: '), `${e.n} gives a reason`);
    // The chart draws its series (the first in the "with" colour; the twin or a second output
    // in the "without" colour), not only axes and grid.
    await assertSeriesDrawn(page, `#paper-fig-${e.n} canvas`, TWO_SERIES.includes(e.n) ? [SERIES.with, SERIES.without] : [SERIES.with]);
  }
  // The reasons are computed from the runs, not fixed words: they carry the runs' numbers.
  for (const n of ['5', '12', '14', '16', '17', '19', '21', 'abstract', 'conclusion-3', 'title']) {
    const e = done.find((x) => x.n === n);
    if (e.reason) assert.match(e.reason, /\d/, `Fig. ${n}'s reason has no number: ${e.reason}`);
  }
  const fig14 = done.find((x) => x.n === '14');
  assert.match(fig14.text, /points; field data/, 'Fig. 14 gives the gap to 78.4 % in points');
  assert.match(fig14.reason, /stuck over the window/);
  assert.match(done.find((x) => x.n === '19').text, /passes the paper's 78\.4 % at about [\d.]+ kN/);

  // The numbers come from the runs: Fig. 14's friction reduction is the Calculator's summary,
  // Fig. 18's mean hook load at 10 kN is the sweep's first point.
  const facts = await page.evaluate(() => {
    const p = window.slidelab.paper;
    return {
      reduction: p.data.case.summary.friction_reduction,
      calcReduction: window.slidelab.state.results?.summary.friction_reduction,
      amp10: p.data.amplitude.points.find((x) => x.x === 10000).row.mean_hook_load_n,
      impulses: p.data.forms.points.map((x) => x.summary.oscillator_impulse_per_cycle_n_s[0]),
      sweepRows: document.querySelectorAll('#sweep-table tbody tr[data-done="true"]').length,
      sweepParam: document.getElementById('study-p0').value,
      caseName: window.slidelab.case().name,
      byFrequency: p.data.frequency.points.map((x) => [x.x, x.row.friction_reduction]),
      byCount: p.data.count.points.map((x) => [x.x, x.row.friction_reduction]),
      limit: p.data.limit.result,
      limitTolerance: p.data.limit.settings.tolerance_m,
      limitTab: window.slidelab.studies.limit?.result === p.data.limit.result,
    };
  });
  const fig = (n) => done.find((e) => e.n === String(n));
  assert.ok(fig(14).text.includes(`friction reduction ${(facts.reduction * 100).toFixed(1)} % against the paper's 78.4 %`), fig(14).text);
  assert.equal(facts.reduction, facts.calcReduction, 'Figs. 4-14 judge the Calculator tab’s own run');
  assert.ok(fig(18).text.includes(`from ${Number((facts.amp10 / 1000).toPrecision(4))} kN at 10 kN`), fig(18).text);
  assert.equal(facts.impulses.length, 4);
  for (const i of facts.impulses) assert.ok(Math.abs(i / facts.impulses[0] - 1) < 1e-9, 'the forms push the same impulse');
  // The last sweep was the frequency sweep, left on the Studies tab with its table.
  assert.equal(facts.sweepParam, 'frequency');
  assert.equal(facts.sweepRows, 5);
  assert.match(facts.caseName, /^Paper case/);

  // The claims' numbers come from their runs too. The abstract: each frequency's friction
  // reduction, and a spread under 5 points (its verdict).
  for (const [f, r] of facts.byFrequency)
    assert.ok(fig('abstract').text.includes(`${(r * 100).toFixed(1)} % at ${f} Hz`), fig('abstract').text);
  const reductions = facts.byFrequency.map(([, r]) => r);
  assert.ok(Math.max(...reductions) - Math.min(...reductions) < 0.05, 'the abstract agrees only on a spread under 5 points');
  // Conclusion 3: the fewest tools within a point of the best reduction, fewer than the most.
  const best = Math.max(...facts.byCount.map(([, r]) => r));
  const optimum = facts.byCount.find(([, r]) => r >= best - 0.01)[0];
  assert.ok(optimum < 6, `optimum ${optimum}`);
  assert.ok(fig('conclusion-3').text.includes(`first with ${optimum} tools`), fig('conclusion-3').text);
  // The title: the Studies tab's own search, at the Paper tab's 50 m, deeper with the tools by
  // more than the extension's 95 % interval; the limits in the words as the interval rounds them.
  const L = facts.limit;
  assert.equal(facts.limitTab, true, 'the search is the Studies tab’s own');
  assert.equal(facts.limitTolerance, 50);
  assert.ok(L.extension_m > L.extension_uncertainty_m, `extension ${L.extension_m} ± ${L.extension_uncertainty_m}`);
  const step = (h) => (h < 100 ? 10 : h < 500 ? 50 : 100);
  const rounded = (x, h) => (Math.round(x / step(h)) * step(h)).toLocaleString('en-US');
  for (const [x, h] of [
    [L.limit_md_m, L.limit_uncertainty_m],
    [L.limit_md_no_osc_m, L.limit_uncertainty_no_osc_m],
  ])
    assert.ok(fig('title').text.includes(`${rounded(x, h)} m ±`), `${x}: ${fig('title').text}`);
  // Fig. 5's "first decreases and then increases" is judged stroke by stroke, its own part of
  // the verdict: it holds in most strokes, the full return to μs in few (so "partly").
  const [, dips, strokes] = fig(5).text.match(/in (\d+) of (\d+) strokes between reversals it first decreases and then increases/) ?? [];
  assert.ok(Number(dips) >= Number(strokes) / 2 && Number(strokes) > 0, fig(5).text);

  // The words follow the unit system without running again.
  await page.check('input[name="units"][value="oilfield"]');
  const oil = await entries(page);
  assert.match(oil.find((e) => e.n === '11').text, /klbf/);
  assert.match(oil.find((e) => e.n === '14').text, /78\.4 %/);
  assert.match(oil.find((e) => e.n === 'title').text, / ft MD/);
  assert.match(oil.find((e) => e.n === 'abstract').text, /klbf/);
  assert.equal(await page.evaluate(() => document.body.dataset.paperState), 'done');
  assert.deepEqual(page.errors, []);
});

test('one figure’s Run sets up its sweep on the Studies tab, replaces an edited case with Undo offered, and fills in only its figures', {
  timeout: 120000,
}, async () => {
  const page = await paperPage();
  await page.click('#tab-calc');
  await page.fill('[data-path="operation.wob.force_n"]', '35');
  await page.evaluate(() => window.slidelab.validateNow());
  await page.click('#tab-paper');
  await pressAndWait(page, '#paper-fig-19 button.paper-run', 100000);
  const all = await entries(page);
  for (const e of all) {
    if (e.n === '18' || e.n === '19') {
      assert.equal(e.state, 'done', `${e.n}`);
      assert.equal(e.drawn, 'true');
      assert.match(e.text, /^SlideLab (agrees|partly agrees|disagrees): .*\d/);
    } else {
      assert.equal(e.state, 'idle', `${e.n} did not run`);
      assert.match(e.text, /^Not run yet/);
    }
  }
  // The sweep is the Studies tab's own, from the paper's case (the edit is gone, one Undo away).
  assert.equal(await page.isVisible('#undo-note'), true);
  assert.match(await page.textContent('#undo-text'), /was replaced by the paper's case \(Paper tab\)/);
  assert.equal(await page.evaluate(() => window.slidelab.case().operation.wob.force_n), 40000);
  await page.click('#paper-fig-19 .paper-open');
  assert.equal(await page.isVisible('#view-studies'), true);
  assert.equal(await page.inputValue('#study-p0'), 'amplitude');
  assert.equal(await page.locator('#sweep-table tbody tr[data-done="true"]').count(), 7);
  // Another figure swaps the Paper tab's own case without an Undo of its own: Undo still brings
  // back the user's edited case.
  await page.click('#tab-paper');
  await pressAndWait(page, '#paper-fig-7 button.paper-run', 60000);
  assert.equal(await page.getAttribute('#paper-fig-7', 'data-state'), 'done');
  assert.deepEqual(await page.evaluate(() => window.slidelab.case().numerics.snapshot_times_s), [8, 8.05, 15, 30]);
  await page.click('#undo');
  // Undo puts the case back once the links of both cases are written (asynchronous).
  await page.waitForFunction(() => window.slidelab.case().operation.wob.force_n === 35000, null, { timeout: 10000 });
  assert.equal(await page.evaluate(() => window.slidelab.case().operation.wob.force_n), 35000);
  assert.deepEqual(page.errors, []);
});

test('Cancel on the Paper tab stops the sweep at once and leaves its figures not run', { timeout: 60000 }, async () => {
  const page = await paperPage();
  await page.click('#paper-fig-20 button.paper-run');
  await page.waitForFunction(() => document.body.dataset.studyState === 'running' && !document.getElementById('paper-progress').hidden);
  assert.equal(await page.isEnabled('#paper-run-all'), false);
  await page.click('#paper-cancel');
  await page.waitForFunction(() => document.body.dataset.paperState === 'cancelled');
  assert.equal(await page.evaluate(() => document.body.dataset.studyState), 'cancelled');
  assert.match(await page.textContent('#paper-status'), /^Cancelled: Figs\. 20–21 and Conclusion 3 did not run/);
  for (const n of [20, 21]) {
    assert.equal(await page.getAttribute(`#paper-fig-${n}`, 'data-state'), 'idle');
    assert.match(await page.textContent(`#paper-fig-${n} .paper-verdict`), /^Not run yet/);
    assert.equal(await page.isHidden(`#paper-fig-${n} figure.paper-chart`), true);
  }
  assert.equal(await page.isEnabled('#paper-fig-20 button.paper-run'), true);
  assert.equal(await page.isEnabled('#paper-cancel'), false);
  assert.deepEqual(page.errors, []);
});

// Browser tests of the charts (issue 11): canvases sized by the device pixel ratio with hover
// read-outs that still match the data, the time window and "last N cycles" view of the time
// charts, the crosshair read-out by mouse and keyboard, and the PNG export.

import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { clearUnits, launch, waitForRun } from './helpers.mjs';

let b;
before(async () => {
  b = await launch();
});
after(async () => {
  await b?.close();
});

/** The paper case at a screen of `dpr` device pixels per CSS pixel. */
async function pageAt(dpr, width = 1280, height = 800) {
  const page = await b.newPage();
  await page.addInitScript(clearUnits);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setDeviceMetricsOverride', { width, height, deviceScaleFactor: dpr, mobile: false });
  await page.goto(b.url);
  await waitForRun(page, 'done');
  return page;
}

/** Parse "name: 123.4 kN" parts of a read-out into {name: number}. */
function values(text) {
  const out = {};
  for (const part of text.split(' · ')) {
    const m = part.match(/^(.+?):? (-?[\d.,]+(?:e[+-]?\d+)?)(?: |$)/);
    if (m) out[m[1]] = Number(m[2].replace(/,/g, ''));
  }
  return out;
}

/** Hook load (kN) of a run at time t (s), linearly interpolated. */
function hookAt(page, which, t) {
  return page.evaluate(
    ([which, t]) => {
      const r = window.slidelab.state.results[which];
      const xs = r.time_s;
      let i = 1;
      while (i < xs.length - 1 && xs[i] < t) i++;
      const f = (t - xs[i - 1]) / (xs[i] - xs[i - 1]);
      return (r.hook_load_n[i - 1] + f * (r.hook_load_n[i] - r.hook_load_n[i - 1])) / 1000;
    },
    [which, t],
  );
}

test('at a device pixel ratio of 2 the canvases have twice the pixels and hover still reads the data', async () => {
  const page = await pageAt(2);
  assert.equal(await page.evaluate(() => devicePixelRatio), 2);
  for (const id of ['hook', 'axial', 'section']) {
    const [w, h, cw, ch] = await page.$eval(`#chart-${id}`, (c) => [c.width, c.height, c.clientWidth, c.clientHeight]);
    assert.equal(w, Math.round(cw * 2), `${id}: backing width ${w} for ${cw} CSS px`);
    assert.equal(h, Math.round(ch * 2), `${id}: backing height ${h} for ${ch} CSS px`);
  }
  await page.locator('#chart-hook').scrollIntoViewIfNeeded();
  const box = await page.locator('#chart-hook').boundingBox();
  const times = [];
  for (const f of [0.5, 0.85]) {
    await page.mouse.move(box.x + box.width * f, box.y + box.height * 0.5);
    const text = await page.textContent('#readout-hook');
    const v = values(text);
    assert.ok(Number.isFinite(v.time), `no time in "${text}"`);
    times.push(v.time);
    // The value read out is the run's hook load at the time read out.
    for (const [name, run] of [
      ['with oscillators', 'withRun'],
      ['without oscillators', 'withoutRun'],
    ]) {
      const want = await hookAt(page, run, v.time);
      assert.ok(Math.abs(v[name] - want) <= 0.01 * Math.abs(want) + 0.5, `${name}: read ${v[name]} kN at ${v.time} s, data ${want}`);
    }
  }
  // The mapping uses the canvas's own pixels: the middle of a 30 s chart reads about 15 s
  // (a mapping in CSS pixels against device pixels would read half of it).
  assert.ok(times[0] > 11 && times[0] < 19, `time at the middle ${times[0]}`);
  assert.ok(times[1] > 22 && times[1] < 30, `time at 85 % ${times[1]}`);
  assert.deepEqual(page.errors, []);
  await page.close();
});

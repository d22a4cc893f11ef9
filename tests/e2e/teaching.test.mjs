// The teaching views as a trainer uses them: live mode's changes make one marker per setting held
// (30 arrow-key steps are one change), its speed is chosen from what the machine sustains; the
// animation says where in the run it opens and plays from the start on request.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { clearUnits, launch, pixelsOfColor, waitForRun } from './helpers.mjs';

let b;
before(async () => {
  b = await launch();
});
after(async () => {
  await b?.close();
});

async function open(query) {
  const page = await b.newPage();
  await page.addInitScript(clearUnits);
  await page.goto(`${b.url}${query}`);
  return page;
}

test('live: thirty arrow-key steps of the amplitude make one marker; the speed is what the machine sustains', async () => {
  const page = await open('?mode=live');
  await page.waitForFunction(() => document.getElementById('view-live').dataset.state === 'running', null, { timeout: 30000 });
  assert.equal(await page.inputValue('#live-speed'), 'auto');
  await page.focus('#live-amplitude');
  for (let i = 0; i < 30; i++) await page.keyboard.press('ArrowRight');
  assert.equal(await page.inputValue('#live-amplitude'), '60000');
  await page.waitForFunction(() => globalThis.slidelabLive.markers().some((m) => /amplitude 60 kN/.test(m.text)), null, { timeout: 30000 });
  const markers = await page.evaluate(() => globalThis.slidelabLive.markers());
  assert.equal(markers.length, 1, JSON.stringify(markers));
  // The machine's rate is measured and a speed it sustains is taken: faster than real time here.
  await page.waitForFunction(() => Number(document.getElementById('view-live').dataset.autoSpeed) > 1, null, { timeout: 30000 });
  const chosen = Number(await page.getAttribute('#view-live', 'data-auto-speed'));
  const s = await page.evaluate(() => globalThis.slidelabLive.stats());
  const capacity = s.simS / s.computeS;
  console.log(`live speed chosen ×${chosen} for a solver rate of ×${capacity.toFixed(1)}`);
  assert.ok(chosen <= 0.6 * capacity * 1.5, `×${chosen} for a rate of ×${capacity}`);
  assert.match(await page.textContent('#live-speed option[value="auto"]'), new RegExp(`^×${chosen}: what this machine sustains$`));
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('the animation says it opens at the end of the run, and plays from the start on request', async () => {
  const page = await open('');
  await waitForRun(page, 'done');
  await page.locator('#animation').scrollIntoViewIfNeeded();
  await page.waitForFunction(() => document.getElementById('animation-canvas')?.dataset.drawn === 'true');
  const where = await page.textContent('#anim-where');
  assert.match(where, /^It opens at 27\.6 s, the last 2\.4 s of the 30 s run/);
  const status = await page.evaluate(() => globalThis.slidelabAnimation.status());
  assert.ok(Math.abs(status.time_s - 27.6) < 0.01, `opens at ${status.time_s} s`);
  await page.click('#anim-from-start');
  const now = await page.evaluate(() => globalThis.slidelabAnimation.status());
  assert.equal(now.playing, true);
  assert.ok(now.time_s < 1, `plays from ${now.time_s} s`);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('the whole-run charts at the probe show the run without the tools on top of the band of the run with them', async () => {
  const page = await open('');
  await waitForRun(page, 'done');
  const counts = {};
  for (const id of ['velocity', 'probefriction']) {
    await page.locator(`#chart-${id}`).scrollIntoViewIfNeeded();
    await page.waitForFunction((c) => document.querySelector(`figure[data-chart="${c}"]`)?.dataset.drawn === 'true', id);
    assert.equal(await page.inputValue(`#zoom-${id}`), 'full');
    counts[id] = await pixelsOfColor(page, `#chart-${id}`, '#d55e00', 40);
  }
  console.log(`"without" pixels on the whole-run charts: ${JSON.stringify(counts)}`);
  // (Drawn under the band, 34 and 319 pixels showed, most of them the legend's.)
  assert.ok(counts.velocity > 300, `velocity: only ${counts.velocity} pixels of the run without the tools show`);
  assert.ok(counts.probefriction > 450, `probefriction: only ${counts.probefriction} pixels of the run without the tools show`);
  await page.close();
});

test('oilfield units, field by field: what a driller writes for each quantity', async () => {
  const page = await open('?units=oilfield');
  await waitForRun(page, 'done');
  const shown = await page.evaluate(() => {
    const out = {};
    for (const i of document.querySelectorAll('#editor input.num, #editor input[type=text], #editor textarea')) {
      const f = i.closest('[data-field]');
      const path = (i.dataset.path || f?.dataset.field || '').replace(/\[\d+\]/, '[0]');
      const unit = f?.querySelector('.unit')?.textContent ?? /\(([^)]+)\)$/.exec(f?.dataset.label ?? '')?.[1] ?? '';
      out[path] ??= unit;
    }
    return out;
  });
  const want = {
    'well.td_md_m': 'ft',
    'well.trajectory.kop_md_m': 'ft',
    'well.trajectory.build_rate_deg_per_m': '°/100 ft',
    'string[0].outer_diameter_m': 'in',
    'string[0].inner_diameter_m': 'in',
    'string[0].linear_mass_kg_per_m': 'lbm/ft',
    'string[0].plain_end_mass_kg_per_m': 'lbm/ft',
    'string[0].youngs_modulus_pa': 'Mpsi',
    'string[0].density_kg_m3': 'lbm/ft³',
    'string[0].length_m': 'ft',
    'hole[0].bottom_md_m': 'ft',
    'hole[0].diameter_m': 'in',
    'fluid.density_kg_m3': 'ppg',
    'fluid.viscosity_pa_s': 'cP',
    'fluid.flow_rate_m3_per_s': 'gpm',
    'friction.transition.critical_velocity_m_s': 'ft/s',
    'friction.slip_displacement_m': 'mil',
    'oscillators[0].md_m': 'ft',
    'oscillators[0].amplitude_n': 'klbf',
    'operation.hook.speed_m_per_s': 'ft/h',
    'operation.wob.force_n': 'klbf',
    'numerics.ds_m': 'ft',
    'numerics.probe_md_m': 'ft',
  };
  for (const [path, unit] of Object.entries(want)) assert.equal(shown[path], unit, path);
  // Nothing in a mud unit but the mud, nothing in a bare inch that is smaller than a thousandth.
  assert.deepEqual(
    Object.entries(shown)
      .filter(([p, u]) => u === 'ppg' && p !== 'fluid.density_kg_m3')
      .map(([p]) => p),
    [],
  );
  const tiny = await page.$$eval('#editor input.num', (is) =>
    is
      .filter(
        (i) =>
          i.closest('[data-field]')?.querySelector('.unit')?.textContent === 'in' &&
          Math.abs(Number(i.value)) < 0.01 &&
          Number(i.value) !== 0,
      )
      .map((i) => i.dataset.path),
  );
  assert.deepEqual(tiny, []);
  assert.match(await page.textContent('#summary'), /Δs 9\.84 ft/);
  assert.deepEqual(page.errors, []);
  await page.close();
});

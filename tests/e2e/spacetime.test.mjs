// Browser tests of "Where the string sticks": the space-time maps of the run and its twin
// side by side, the share of the string stuck in words, the cells read out by mouse and
// keyboard, and the velocity colouring.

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

const share = (text, label) => Number(text.match(new RegExp(`${label}: (\\d+) % of the string stuck`, 'i'))[1]);

test('the space-time maps show the tools setting the stuck string sliding', async () => {
  const page = await b.newPage();
  await page.addInitScript(clearUnits);
  await page.goto(b.url);
  await waitForRun(page, 'done');
  await page.waitForSelector('#space-time-canvas[data-drawn="true"]');
  assert.equal(await page.$eval('#space-time', (s) => s.hidden), false);
  const words = await page.textContent('#space-time-words');
  // The paper case: about 72 % stuck without tools, 31 % with them (tests/dynamics.rs).
  const withTools = share(words, 'with oscillators');
  const without = share(words, 'without oscillators');
  assert.ok(without > 60 && withTools < 45, words);
  // Both states are drawn: stuck grey and sliding-up orange (only the tools make it slide up).
  assert.ok((await pixelsOfColor(page, '#space-time-canvas', '#9aa3ad', 12)) > 1000);
  const orange = await pixelsOfColor(page, '#space-time-canvas', '#e07b1a', 12);
  assert.ok(orange > 1000, `${orange} orange pixels`);

  // A cell in words under the mouse, and along with the arrow keys.
  const box = await page.$eval('#space-time-canvas', (c) => {
    c.scrollIntoView({ block: 'center' });
    const r = c.getBoundingClientRect();
    return { x: r.x, y: r.y, w: r.width, h: r.height };
  });
  await page.mouse.move(box.x + 64 + 40, box.y + box.h / 2);
  const read = await page.textContent('#space-time-readout');
  assert.match(read, /^with oscillators: [\d.,]+ s, [\d.,]+ m MD: (stuck|sliding down|sliding up) \(mean velocity -?[\d.,e+-]+ m\/s\)$/);
  await page.mouse.move(box.x + box.w - 20, box.y + box.h / 2);
  assert.match(await page.textContent('#space-time-readout'), /^without oscillators: /);
  await page.focus('#space-time-canvas');
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowDown');
  assert.match(await page.textContent('#space-time-readout'), /oscillators: [\d.,]+ s, /);

  // Coloured by velocity the state colours go (a ramp from white to blue and orange).
  await page.selectOption('#space-time-colour', 'velocity');
  const grey = await pixelsOfColor(page, '#space-time-canvas', '#9aa3ad', 12);
  assert.ok(grey < 200, `${grey} grey pixels left`);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('a case without oscillators draws one map, in the chosen units', async () => {
  const page = await b.newPage();
  await page.addInitScript(clearUnits);
  await page.goto(b.url);
  await waitForRun(page, 'done');
  await page.selectOption('#preset', 'no_oscillators');
  await page.click('#run');
  await waitForRun(page, 'done');
  await page.waitForSelector('#space-time-canvas[data-drawn="true"]');
  const words = await page.textContent('#space-time-words');
  assert.match(words, /^The run: \d+ % of the string stuck/);
  assert.doesNotMatch(words, /with oscillators/);
  await page.close();
});

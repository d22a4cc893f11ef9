// Live mode's Web Worker (a module worker): one live run that never ends. It advances the run
// in ticks of about 1/15 s, paced to the asked speed (simulated seconds per wall second, or as
// fast as it can), takes the changes the page posted at the start of each tick, and posts an
// update per tick: the samples since the last one (transferred), the friction along the string,
// the changes with the simulated time they took effect, and the clock.

import { toSolverError } from './errors.js';
import { LIVE, liveError, liveReady, liveUpdate, UPDATES_PER_S } from './live-protocol.js';
import { LiveRun, ready } from './solver.js';

const loaded = ready();
const TICK_MS = 1000 / UPDATES_PER_S;
/** Bins of the friction profile: about a pixel row each in the page's along-string plot. */
const PROFILE_BINS = 150;
/** Falling this far behind the asked pace (simulated s) drops the debt instead of racing to
 * catch up, so a slow machine shows a steady slower speed rather than bursts. */
const MAX_DEBT_S = 0.5;

let run = null;
let speed = 1;
let paused = false;
/** The changes posted since the last tick, merged (a drag posts many; the last value wins). */
let pending = null;
let changes = [];
let timer = null;
// Pacing: the simulated time that wall time `wallAnchor` should see, `speed` per wall second on.
let simAnchor = 0;
let wallAnchor = 0;
// The clock: wall time while running (pauses left out), compute time, steps per advance call.
let wallS = 0;
let lastTick = 0;
let computeS = 0;
let simStart = 0;
let updates = 0;
let chunk = 100;

function anchor() {
  simAnchor = run ? run.timeS() : 0;
  wallAnchor = performance.now();
}

function schedule(delayMs) {
  if (timer === null && run && !paused) timer = setTimeout(tick, Math.max(0, delayMs));
}

function apply(settings) {
  if (settings.tools_on !== undefined) run.setToolsOn(!!settings.tools_on);
  if (settings.amplitude_n !== undefined || settings.frequency_hz !== undefined) {
    const tool = run.info().tools[0];
    if (tool) run.setTools(settings.amplitude_n ?? tool.amplitude_n, settings.frequency_hz ?? tool.frequency_hz);
  }
  if (settings.hook_speed_m_s !== undefined) run.setHookSpeed(settings.hook_speed_m_s);
  if (settings.wob_n !== undefined) run.setWob(settings.wob_n);
}

function fail(err) {
  self.postMessage(liveError(toSolverError(err)));
  stop();
}

function stop() {
  if (timer !== null) clearTimeout(timer);
  timer = null;
  run?.free();
  run = null;
}

function tick() {
  timer = null;
  if (!run || paused) return;
  const t0 = performance.now();
  wallS += (t0 - lastTick) / 1000;
  lastTick = t0;
  try {
    // Changes take effect at the next step, on the state as it is.
    if (pending) {
      const settings = pending;
      pending = null;
      apply(settings);
      changes.push({ time_s: run.timeS(), settings });
    }
    const fast = !Number.isFinite(speed);
    // Leave room in each tick for the update's post and the page's messages, also when the
    // machine is busy and a chunk takes longer than it did.
    const budgetMs = 0.7 * TICK_MS;
    const target = fast ? Infinity : simAnchor + (speed * (t0 - wallAnchor)) / 1000;
    const dt = run.info().dt_s;
    while (run.timeS() < target && performance.now() - t0 < budgetMs) {
      const steps = fast ? chunk : Math.min(chunk, Math.ceil((target - run.timeS()) / dt));
      const c0 = performance.now();
      run.advance(steps);
      const took = performance.now() - c0;
      // About 4 ms a call: fine-grained enough to keep to the budget.
      if (took > 0 && steps === chunk) chunk = Math.max(10, Math.min(20000, Math.round((chunk * 4) / took)));
    }
    if (!fast && target - run.timeS() > MAX_DEBT_S) anchor();
    computeS += (performance.now() - t0) / 1000;
    updates += 1;
    const samples = run.takeSamples();
    const profile = run.frictionProfile(PROFILE_BINS);
    const stats = { simS: run.timeS() - simStart, wallS, computeS, updates, speed };
    const buffers = [...Object.values(samples), profile.md_m, profile.mu].map((a) => a.buffer);
    self.postMessage(liveUpdate(run.info(), samples, profile, changes, stats), buffers);
    changes = [];
  } catch (err) {
    fail(err);
    return;
  }
  schedule(TICK_MS - (performance.now() - t0));
}

async function start(msg) {
  stop();
  try {
    await loaded;
    run = new LiveRun(msg.case);
  } catch (err) {
    fail(err);
    return;
  }
  speed = msg.speed ?? 1;
  pending = null;
  changes = [];
  wallS = 0;
  computeS = 0;
  updates = 0;
  simStart = run.timeS();
  lastTick = performance.now();
  anchor();
  self.postMessage(liveReady(run.info()));
  schedule(0);
}

self.onmessage = (event) => {
  const msg = event.data;
  if (msg?.type === LIVE.START) start(msg);
  else if (msg?.type === LIVE.SET) {
    pending = { ...pending, ...msg.settings };
  } else if (msg?.type === LIVE.SPEED) {
    speed = msg.speed;
    anchor();
  } else if (msg?.type === LIVE.PAUSE) {
    paused = !!msg.paused;
    if (!paused && run) {
      lastTick = performance.now();
      anchor();
      schedule(0);
    }
  }
};

// Browser tests of the worker client (www/jobs.js) with real solver workers: a run pre-empted on
// a busy worker rejects while the newer one completes, a stale abort leaves the newer run alone,
// errors arrive in the solver's shape, and a study's pool retires its workers when it is done.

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

test('real workers: pre-emption, a stale abort, the error shape and the pool retiring its workers', async () => {
  const page = await b.newPage();
  await page.addInitScript(clearUnits);
  await page.goto(b.url);
  await waitForRun(page, 'done');
  const out = await page.evaluate(async () => {
    const { SolverWorker, WorkerPool } = await import('./jobs.js');
    const solver = await import('./solver.js');
    await solver.ready();
    const c = solver.presetCase('paper');
    c.numerics.duration_s = 4;
    const settle = (p) =>
      p.then(
        (r) => ({ steps: r.total_steps, elapsed: r.elapsed_ms }),
        (e) => ({ name: e.name, message: e.message, kind: e.kind, fields: e.fields }),
      );
    const w = new SolverWorker();
    const stale = new AbortController();
    const first = settle(w.run(c, { signal: stale.signal }));
    const second = settle(w.run(c));
    const firstOutcome = await first;
    stale.abort();
    const secondOutcome = await second;
    // A case the solver refuses: the error keeps the solver's kind and fields.
    const bad = structuredClone(c);
    bad.numerics.ds_m = -1;
    const invalid = await settle(w.run(bad));
    // The twin without tools does not settle: it goes on past its planned steps, which the
    // result's step count must say.
    const twin = solver.twinCase(c);
    twin.numerics.duration_s = 0.4;
    const planned = await settle(w.run(twin));
    twin.numerics.settle = { tolerance: 1e-9, max_duration_s: 0.8 };
    const extended = await settle(w.run(twin));
    // A run planned shorter than the first chunk (200 steps) goes on at its planned end within
    // that chunk: its progress then counts against what it plans now, below 100 %.
    const short = structuredClone(twin);
    short.numerics.duration_s = 0.06;
    const progress = [];
    const goesOn = await settle(w.run(short, { onProgress: (p) => progress.push(p) }));
    const pool = new WorkerPool(2);
    let results = 0;
    await pool.map([c, c, c], (worker, x) => worker.run(x), { onResult: () => results++ });
    return {
      firstOutcome,
      secondOutcome,
      invalid,
      planned,
      extended,
      goesOn,
      progress: progress.map((p) => ({ fraction: p.fraction, stepsDone: p.stepsDone, totalSteps: p.totalSteps })),
      results,
      retired: pool.workers.map((x) => x.worker === null && !x.busy),
    };
  });
  assert.equal(out.firstOutcome.name, 'AbortError', JSON.stringify(out.firstOutcome));
  assert.match(out.firstOutcome.message, /pre-empted/);
  assert.ok(
    out.secondOutcome.steps > 0 && out.secondOutcome.elapsed > 0,
    `the newer run did not complete: ${JSON.stringify(out.secondOutcome)}`,
  );
  assert.ok(out.extended.steps > out.planned.steps, `a run that went on reports its steps: ${JSON.stringify(out)}`);
  // 0.06 s at Δt 0.4 ms: 150 steps planned, done in the first chunk, which then goes on.
  const first = out.progress[0];
  assert.ok(first, JSON.stringify(out.progress));
  assert.equal(first.stepsDone, 150, JSON.stringify(out.progress));
  assert.ok(first.totalSteps > 150 && first.fraction < 1, `progress while going on: ${JSON.stringify(out.progress)}`);
  assert.ok(out.goesOn.steps > 150, JSON.stringify(out.goesOn));
  assert.equal(out.invalid.name, 'SolverError');
  assert.equal(out.invalid.kind, 'invalid');
  assert.ok(
    out.invalid.fields.some((f) => f.field === 'numerics.ds_m'),
    JSON.stringify(out.invalid),
  );
  assert.equal(out.results, 3);
  assert.deepEqual(out.retired, [true, true]);
  assert.deepEqual(page.errors, []);
  await page.close();
});

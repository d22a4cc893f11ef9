// The worker client (www/jobs.js) and the worker protocol (www/protocol.js, www/errors.js),
// tested in Node against a stand-in Worker that answers as the page's worker does.

import assert from 'node:assert/strict';
import { test } from 'node:test';
import { problemsText, SolverError, toSolverError } from '../../www/errors.js';
import { SolverWorker, WorkerPool } from '../../www/jobs.js';
import { errorMessage, MSG, progressMessage, resultMessage, runMessage } from '../../www/protocol.js';

/** Every stand-in worker made, in order. `FakeWorker.answer(worker, msg)` may reply at once. */
class FakeWorker extends EventTarget {
  static made = [];
  static answer = null;
  constructor(url, options) {
    super();
    this.url = url;
    this.options = options;
    this.sent = [];
    this.terminated = false;
    FakeWorker.made.push(this);
  }
  postMessage(msg) {
    this.sent.push(msg);
    FakeWorker.answer?.(this, msg);
  }
  terminate() {
    this.terminated = true;
  }
  /** Reply as the worker would (nothing arrives from a terminated worker). */
  reply(data) {
    if (this.terminated) return;
    const ev = new Event('message');
    ev.data = data;
    this.dispatchEvent(ev);
  }
}
globalThis.Worker = FakeWorker;

function fresh(answer = null) {
  FakeWorker.made = [];
  FakeWorker.answer = answer;
}

/** The promise's outcome, or 'pending' if it has not settled within `ms`. */
function outcome(promise, ms = 50) {
  return Promise.race([
    promise.then(
      (v) => ({ value: v }),
      (e) => ({ error: e }),
    ),
    new Promise((r) => setTimeout(() => r('pending'), ms)),
  ]);
}

test('a job sent to a busy worker pre-empts the running one, which rejects with an AbortError', async () => {
  fresh();
  const w = new SolverWorker();
  const first = w.run({ name: 'a' });
  const second = w.run({ name: 'b' });
  const out = await outcome(first);
  assert.notEqual(out, 'pending', 'the pre-empted job never settled');
  assert.equal(out.error?.name, 'AbortError');
  assert.match(out.error.message, /pre-empted/);
  assert.equal(FakeWorker.made.length, 2);
  assert.equal(FakeWorker.made[0].terminated, true);
  const [msg] = FakeWorker.made[1].sent;
  assert.equal(msg.type, MSG.RUN);
  FakeWorker.made[1].reply(resultMessage(msg.id, { digest: 'b' }, { elapsedMs: 3, totalSteps: 10 }));
  assert.deepEqual(await second, { digest: 'b', elapsed_ms: 3, total_steps: 10 });
});

test('aborting a pre-empted job later leaves the newer job and its worker alone', async () => {
  fresh();
  const w = new SolverWorker();
  const stale = new AbortController();
  const first = w.run({ name: 'a' }, { signal: stale.signal });
  const second = w.run({ name: 'b' });
  await outcome(first);
  stale.abort();
  const live = FakeWorker.made[1];
  assert.equal(live.terminated, false, "the stale abort terminated the newer job's worker");
  const progress = [];
  const third = w.run({ name: 'c' }, { onProgress: (p) => progress.push(p.fraction) });
  // The second was pre-empted in turn by the third, on a worker of its own.
  assert.equal((await outcome(second)).error?.name, 'AbortError');
  const worker = FakeWorker.made.at(-1);
  const { id } = worker.sent[0];
  worker.reply(progressMessage(id, { fraction: 0.5, stepsDone: 5, totalSteps: 10, elapsedMs: 1 }));
  worker.reply(resultMessage(id, { digest: 'c' }, { elapsedMs: 2, totalSteps: 10 }));
  assert.equal((await third).digest, 'c');
  assert.deepEqual(progress, [0.5]);
  assert.equal(w.busy, false);
});

test('abort of the running job terminates its worker; the next job starts a fresh one', async () => {
  fresh();
  const w = new SolverWorker();
  const c = new AbortController();
  const p = w.run({}, { signal: c.signal });
  c.abort();
  assert.equal((await outcome(p)).error?.name, 'AbortError');
  assert.equal(FakeWorker.made[0].terminated, true);
  fresh((worker, msg) => setTimeout(() => worker.reply(resultMessage(msg.id, { ok: true }, { elapsedMs: 1 }))));
  assert.equal((await w.run({})).ok, true);
  assert.equal(FakeWorker.made.length, 1);
});

test('an error message becomes a SolverError with its kind, fields and TD; the worker is replaced', async () => {
  fresh((worker, msg) =>
    setTimeout(() =>
      worker.reply(
        errorMessage(msg.id, {
          kind: 'invalid',
          message: 'at TD 812.0 m the case is not valid: well.td_md_m: too short',
          fields: [{ field: 'well.td_md_m', message: 'too short' }],
          td_m: 812,
        }),
      ),
    ),
  );
  const w = new SolverWorker();
  const out = await outcome(w.limit({}, {}), 200);
  assert.ok(out.error instanceof SolverError);
  assert.equal(out.error.kind, 'invalid');
  assert.equal(out.error.td_m, 812);
  assert.deepEqual(out.error.fields, [{ field: 'well.td_md_m', message: 'too short' }]);
  assert.equal(FakeWorker.made[0].terminated, true);
  assert.equal(w.worker, null);
});

test('the pool retires its idle workers when a study finishes', async () => {
  fresh((worker, msg) => setTimeout(() => worker.reply(resultMessage(msg.id, { n: msg.case.n }, { elapsedMs: 1 })), 5));
  const pool = new WorkerPool(2);
  const got = [];
  await pool.map([{ n: 1 }, { n: 2 }, { n: 3 }], (w, c) => w.run(c), { onResult: (i, r) => got.push([i, r.n]) });
  assert.deepEqual(got.sort(), [
    [0, 1],
    [1, 2],
    [2, 3],
  ]);
  assert.equal(FakeWorker.made.length, 2);
  assert.ok(
    FakeWorker.made.every((w) => w.terminated),
    'an idle pool worker was left running',
  );
  assert.ok(pool.workers.every((w) => w.worker === null && !w.busy));
});

test('the protocol: one constructor per message, result fields added in one place', () => {
  assert.deepEqual(runMessage(7, { a: 1 }, 'throw'), { type: 'run', id: 7, case: { a: 1 }, fault: 'throw' });
  assert.deepEqual(runMessage(8, { a: 1 }, null, true), { type: 'run', id: 8, case: { a: 1 }, fault: null, digestOnly: true });
  const r = resultMessage(3, { x: 1 }, { elapsedMs: 12.5 });
  assert.deepEqual(r, { type: 'result', id: 3, result: { x: 1, elapsed_ms: 12.5 } });
  assert.deepEqual(errorMessage(4, new SolverError({ kind: 'diverged', message: 'non-finite' })), {
    type: 'error',
    id: 4,
    kind: 'diverged',
    message: 'non-finite',
    fields: [],
  });
});

test("thrown values become SolverErrors in one place: the solver's own shape kept, anything else a crash", () => {
  const invalid = toSolverError({
    kind: 'invalid',
    message: 'the case is not valid: numerics.ds_m: too large',
    fields: [{ field: 'numerics.ds_m', message: 'too large', value: 50, limit: 10, unit: 'm' }],
  });
  assert.equal(invalid.kind, 'invalid');
  assert.equal(invalid.message, 'the case is not valid: numerics.ds_m: too large');
  assert.deepEqual(invalid.fields, [{ field: 'numerics.ds_m', message: 'too large', value: 50, limit: 10, unit: 'm' }]);
  assert.equal(problemsText(invalid), 'numerics.ds_m: too large');
  const diverged = toSolverError({ kind: 'diverged', message: 'at TD 900.0 m the run became non-finite', fields: [], td_m: 900 });
  assert.equal(diverged.kind, 'diverged');
  assert.equal(diverged.td_m, 900);
  assert.equal(toSolverError({ kind: 'internal', message: 'not a run digest', fields: [] }).kind, 'internal');
  // Nothing is guessed from a value's JS type: all that is not the solver's shape is a crash.
  for (const thrown of [
    'a bare string',
    [{ field: 'x', message: 'y' }],
    new TypeError('x is undefined'),
    { kind: 'nonsense', message: 'm' },
  ]) {
    assert.equal(toSolverError(thrown).kind, 'crash', String(thrown));
  }
  const trap = toSolverError(new WebAssembly.RuntimeError('unreachable'));
  assert.equal(trap.kind, 'crash');
  assert.match(trap.message, /internal error \(unreachable\)/);
  const fault = new SolverError({ kind: 'fault', message: 'Test fault' });
  assert.equal(toSolverError(fault), fault);
});

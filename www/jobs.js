// @ts-check
// Worker client: one solver worker, one job at a time, and a pool of them for studies. Every
// job takes an AbortSignal; abort terminates the worker at once, and the next job starts a fresh
// one. So does any error, since a worker whose wasm trapped cannot be trusted. A job sent to a
// busy worker pre-empts the one running there, which rejects with an AbortError.
import { ERROR_KINDS, SolverError } from './errors.js';
import { broomstickPointMessage, limitMessage, MSG, runMessage } from './protocol.js';

/** @typedef {import('./protocol.js').ProgressMessage} ProgressMessage */

let nextId = 1;

const abortError = (message) => new DOMException(message, 'AbortError');

export class SolverWorker {
  constructor(url = new URL('./worker.js', import.meta.url)) {
    this.url = url;
    /** @type {Worker | null} */
    this.worker = null;
    /** The job in the worker ({id, worker, settle}), or null when it is idle. */
    this.job = null;
  }

  get busy() {
    return this.job !== null;
  }

  /** The live worker, created when first needed. */
  ensure() {
    if (!this.worker) this.worker = new Worker(this.url, { type: 'module', name: 'slidelab-solver' });
    return this.worker;
  }

  /** End the worker (and reject its job with an AbortError, if one is running). */
  terminate() {
    this.job?.settle(null, abortError('The run was cancelled'));
    this.stop();
  }

  /** Terminate the worker without touching its job. */
  stop() {
    if (this.worker) {
      this.worker.terminate();
      this.worker = null;
    }
  }

  /**
   * Run a case. Resolves with the result object; rejects with a SolverError, or with an
   * AbortError DOMException when the signal aborts (the worker is terminated then) or a newer
   * job pre-empts this one.
   * `digestOnly`: the result is only `{digest}` (what a sweep reads), not the series.
   * @param {object} caseObj
   * @param {{signal?: AbortSignal, onProgress?: (p: ProgressMessage) => void, fault?: string | null, digestOnly?: boolean}} [options]
   */
  run(caseObj, { signal, onProgress, fault, digestOnly = false } = {}) {
    return this.request((id) => runMessage(id, caseObj, fault, digestOnly), { signal, onProgress });
  }

  /**
   * One sliding-limit search of a case; no progress, abort terminates.
   * @param {object} caseObj
   * @param {object} settings
   * @param {{signal?: AbortSignal}} [options]
   */
  limit(caseObj, settings, { signal } = {}) {
    return this.request((id) => limitMessage(id, caseObj, settings), { signal });
  }

  /**
   * Sliding with the tools at one bit depth of the broomstick (a settled run); abort terminates.
   * @param {object} caseObj
   * @param {number} bitMdM
   * @param {number} blockWeightN
   * @param {{signal?: AbortSignal}} [options]
   */
  broomstickPoint(caseObj, bitMdM, blockWeightN, { signal } = {}) {
    return this.request((id) => broomstickPointMessage(id, caseObj, bitMdM, blockWeightN), { signal });
  }

  /**
   * Send one job message (made by `make(id)`) and settle with its result (see run for the rules).
   * @param {(id: number) => import('./protocol.js').Request} make
   * @param {{signal?: AbortSignal, onProgress?: (p: ProgressMessage) => void}} [options]
   */
  request(make, { signal, onProgress } = {}) {
    return new Promise((resolve, reject) => {
      if (signal?.aborted) {
        reject(abortError('The run was cancelled'));
        return;
      }
      if (this.job) {
        // Pre-empted: the older job ends here, its worker with it.
        this.job.settle(null, abortError('The run was pre-empted by a newer one'));
        this.stop();
      }
      const worker = this.ensure();
      const id = nextId++;
      const job = {
        id,
        worker,
        /** Settle once: detach every listener, free the slot, resolve or reject. */
        settle: (value, error) => {
          worker.removeEventListener('message', onMessage);
          worker.removeEventListener('error', onError);
          worker.removeEventListener('messageerror', onError);
          signal?.removeEventListener('abort', onAbort);
          if (this.job === job) this.job = null;
          if (error) reject(error);
          else resolve(value);
        },
      };
      // Whatever happens to this job touches only its own worker: a stale abort after a newer
      // job took the slot does nothing to the newer one.
      const stopOwnWorker = () => {
        if (this.worker === worker) this.stop();
      };
      const onMessage = (event) => {
        const msg = event.data;
        if (!msg || msg.id !== id) return;
        if (msg.type === MSG.PROGRESS) {
          onProgress?.(msg);
        } else if (msg.type === MSG.RESULT) {
          job.settle(msg.result, null);
        } else if (msg.type === MSG.ERROR) {
          job.settle(null, new SolverError(msg));
          stopOwnWorker();
        }
      };
      const onError = (event) => {
        event.preventDefault?.();
        const where = event.filename ? ` (${event.filename.split('/').pop()}:${event.lineno})` : '';
        job.settle(
          null,
          new SolverError({
            kind: ERROR_KINDS.CRASH,
            message: `The solver worker failed to start or crashed${where}: ${event.message || 'unknown error'}`,
          }),
        );
        stopOwnWorker();
      };
      const onAbort = () => {
        if (this.job !== job) return;
        job.settle(null, abortError('The run was cancelled'));
        stopOwnWorker();
      };
      this.job = job;
      worker.addEventListener('message', onMessage);
      worker.addEventListener('error', onError);
      worker.addEventListener('messageerror', onError);
      signal?.addEventListener('abort', onAbort, { once: true });
      worker.postMessage(make(id));
    });
  }
}

/** How many workers a study may use: the machine's cores, at least 2 and at most 8. */
export function poolSize() {
  const n = Number(globalThis.navigator?.hardwareConcurrency) || 2;
  return Math.max(2, Math.min(8, Math.floor(n)));
}

/**
 * Several solver workers for a study. `map` runs `job(worker, item, index)` for every item with
 * at most one job per worker, calls onResult / onError as each settles (results appear as they
 * finish; one failed item does not stop the others), and resolves when all have settled; the
 * workers, idle then, are retired. Abort terminates every worker at once and rejects with an
 * AbortError. Workers are re-created lazily for the next study.
 */
export class WorkerPool {
  constructor(size = poolSize()) {
    this.workers = Array.from({ length: size }, () => new SolverWorker());
  }

  get size() {
    return this.workers.length;
  }

  terminate() {
    for (const w of this.workers) w.terminate();
  }

  /** Start every worker now (each loads its wasm), so that they are ready when the jobs come. */
  start() {
    for (const w of this.workers) w.ensure();
  }

  /** Terminate the workers that have no job (after a study, they all are idle). */
  retireIdle() {
    for (const w of this.workers) if (!w.busy) w.stop();
  }

  /**
   * @template T, R
   * @param {T[]} items
   * @param {(worker: SolverWorker, item: T, index: number) => Promise<R>} job
   * @param {{signal?: AbortSignal, onResult?: (i: number, r: R) => void, onError?: (i: number, e: any) => void}} [options]
   * @returns {Promise<void>}
   */
  map(items, job, { signal, onResult, onError } = {}) {
    return new Promise((resolve, reject) => {
      if (signal?.aborted) {
        reject(abortError('The study was cancelled'));
        return;
      }
      let next = 0;
      let settled = 0;
      let stopped = false;
      const finish = () => {
        stopped = true;
        signal?.removeEventListener('abort', onAbort);
        this.retireIdle();
        resolve();
      };
      const onAbort = () => {
        stopped = true;
        this.terminate();
        reject(abortError('The study was cancelled'));
      };
      signal?.addEventListener('abort', onAbort, { once: true });
      const safely = (fn, ...args) => {
        try {
          fn?.(...args);
        } catch (e) {
          console.error('SlideLab study callback failed:', e);
        }
      };
      // A worker's next job is sent before its last result is handed on, so that it does not
      // wait while the page reads the result (or draws it).
      const settle = (worker, report) => {
        if (stopped) return;
        take(worker);
        report();
        if (stopped) return;
        settled++;
        if (settled === items.length) finish();
      };
      const take = (worker) => {
        if (stopped || next >= items.length) return;
        const i = next++;
        Promise.resolve()
          .then(() => job(worker, items[i], i))
          .then(
            (v) => settle(worker, () => safely(onResult, i, v)),
            (e) => settle(worker, () => e?.name !== 'AbortError' && safely(onError, i, e)),
          );
      };
      if (items.length === 0) finish();
      for (const w of this.workers) take(w);
    });
  }
}

// Worker client: one solver worker, one job at a time. Every job takes an AbortSignal; abort
// terminates the worker at once, and the next job starts a fresh worker. So does any error,
// since a worker whose wasm trapped cannot be trusted.

export class SolverError extends Error {
  constructor(info) {
    super(info.message);
    this.name = 'SolverError';
    this.kind = info.kind || 'crash';
    this.fields = info.fields || [];
    // The TD of a sliding-limit search's depth that could not be judged (else undefined).
    if (Number.isFinite(info.td_m)) this.td_m = info.td_m;
  }
}

let nextId = 1;

export class SolverWorker {
  constructor(url = new URL('./worker.js', import.meta.url)) {
    this.url = url;
    this.worker = null;
    this.busy = false;
  }

  /** The live worker, created when first needed. */
  ensure() {
    if (!this.worker) this.worker = new Worker(this.url, { type: 'module', name: 'slidelab-solver' });
    return this.worker;
  }

  terminate() {
    if (this.worker) {
      this.worker.terminate();
      this.worker = null;
    }
    this.busy = false;
  }

  /**
   * Run a case. Resolves with the result object; rejects with a SolverError, or with an
   * AbortError DOMException when the signal aborts (the worker is terminated then).
   */
  run(caseObj, { signal, onProgress, fault } = {}) {
    return this.request({ type: 'run', case: caseObj, fault }, { signal, onProgress });
  }

  /** One sliding-limit search of a case (`searchSlidingLimit`); no progress, abort terminates. */
  limit(caseObj, settings, { signal } = {}) {
    return this.request({ type: 'limit', case: caseObj, settings }, { signal });
  }

  /** Send one job message and settle with its result (see run for the rules). */
  request(message, { signal, onProgress } = {}) {
    return new Promise((resolve, reject) => {
      if (signal?.aborted) {
        reject(new DOMException('The run was cancelled', 'AbortError'));
        return;
      }
      if (this.busy) this.terminate();
      const worker = this.ensure();
      const id = nextId++;
      this.busy = true;
      const cleanup = () => {
        worker.removeEventListener('message', onMessage);
        worker.removeEventListener('error', onError);
        worker.removeEventListener('messageerror', onError);
        signal?.removeEventListener('abort', onAbort);
        this.busy = false;
      };
      const onMessage = (event) => {
        const msg = event.data;
        if (!msg || msg.id !== id) return;
        if (msg.type === 'progress') {
          onProgress?.(msg);
        } else if (msg.type === 'result') {
          cleanup();
          msg.result.elapsed_ms = msg.elapsedMs;
          resolve(msg.result);
        } else if (msg.type === 'error') {
          cleanup();
          this.terminate();
          reject(new SolverError(msg));
        }
      };
      const onError = (event) => {
        event.preventDefault?.();
        cleanup();
        this.terminate();
        const where = event.filename ? ` (${event.filename.split('/').pop()}:${event.lineno})` : '';
        reject(new SolverError({ kind: 'crash', message: `The solver worker failed to start or crashed${where}: ${event.message || 'unknown error'}` }));
      };
      const onAbort = () => {
        cleanup();
        this.terminate();
        reject(new DOMException('The run was cancelled', 'AbortError'));
      };
      worker.addEventListener('message', onMessage);
      worker.addEventListener('error', onError);
      worker.addEventListener('messageerror', onError);
      signal?.addEventListener('abort', onAbort, { once: true });
      worker.postMessage({ ...message, id });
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
 * finish; one failed item does not stop the others), and resolves when all have settled. Abort
 * terminates every worker at once and rejects with an AbortError; the workers are re-created
 * lazily for the next study.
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

  map(items, job, { signal, onResult, onError } = {}) {
    return new Promise((resolve, reject) => {
      if (signal?.aborted) {
        reject(new DOMException('The study was cancelled', 'AbortError'));
        return;
      }
      let next = 0;
      let settled = 0;
      let stopped = false;
      const finish = () => {
        stopped = true;
        signal?.removeEventListener('abort', onAbort);
        resolve();
      };
      const onAbort = () => {
        stopped = true;
        this.terminate();
        reject(new DOMException('The study was cancelled', 'AbortError'));
      };
      signal?.addEventListener('abort', onAbort, { once: true });
      const safely = (fn, ...args) => {
        try {
          fn?.(...args);
        } catch (e) {
          console.error('SlideLab study callback failed:', e);
        }
      };
      const take = (worker) => {
        if (stopped || next >= items.length) return;
        const i = next++;
        Promise.resolve()
          .then(() => job(worker, items[i], i))
          .then((v) => !stopped && safely(onResult, i, v), (e) => !stopped && e?.name !== 'AbortError' && safely(onError, i, e))
          .finally(() => {
            if (stopped) return;
            settled++;
            if (settled === items.length) finish();
            else take(worker);
          });
      };
      if (items.length === 0) finish();
      for (const w of this.workers) take(w);
    });
  }
}

/** The case with every oscillator's amplitude set to zero: the "without oscillators" twin. */
export function twinWithoutOscillators(caseObj) {
  const twin = structuredClone(caseObj);
  for (const tool of twin.oscillators || []) tool.amplitude_n = 0;
  return twin;
}

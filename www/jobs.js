// Worker client: one solver worker, one job at a time. Every job takes an AbortSignal; abort
// terminates the worker at once, and the next job starts a fresh worker. So does any error,
// since a worker whose wasm trapped cannot be trusted.

export class SolverError extends Error {
  constructor(info) {
    super(info.message);
    this.name = 'SolverError';
    this.kind = info.kind || 'crash';
    this.fields = info.fields || [];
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
      worker.postMessage({ type: 'run', id, case: caseObj, fault });
    });
  }
}

/** The case with every oscillator's amplitude set to zero: the "without oscillators" twin. */
export function twinWithoutOscillators(caseObj) {
  const twin = structuredClone(caseObj);
  for (const tool of twin.oscillators || []) tool.amplitude_n = 0;
  return twin;
}

// The package's internals, shared by its entries and not exported by them: the error class's
// conversion, the loaded instance, the wrappers of the glue, and the limit's search runner.

/** What the errors' `kind` can be; the solver's own are the first three. */
const KINDS = new Set(['invalid', 'diverged', 'internal', 'crash', 'uninitialised', 'unsupported']);

/**
 * The one error class of the package: `kind` says what failed, `fields` lists the input's
 * problems by field (`{field, message, value?, limit?, unit?, range?}`, SI), `td_m` is the TD of
 * a sliding-limit depth that could not be judged.
 */
export class SlideLabError extends Error {
  constructor(info, options) {
    super(String(info?.message ?? info), options);
    this.name = 'SlideLabError';
    this.kind = KINDS.has(info?.kind) ? info.kind : 'crash';
    this.fields = Array.isArray(info?.fields) ? info.fields : [];
    this.td_m = Number.isFinite(info?.td_m) ? info.td_m : null;
  }

  /** The plain shape, e.g. to post across a worker boundary. */
  toJSON() {
    return { kind: this.kind, message: this.message, fields: this.fields, td_m: this.td_m };
  }
}

/** Any thrown value as a SlideLabError: the solver's `{kind, message, fields}` as it is, a wasm
 * trap or another exception as a 'crash' (the original kept as `cause`). */
export function toSlideLabError(thrown) {
  if (thrown instanceof SlideLabError) return thrown;
  const isReport = thrown && typeof thrown === 'object' && !(thrown instanceof Error) && typeof thrown.message === 'string';
  if (isReport) return new SlideLabError(thrown);
  const what = thrown instanceof WebAssembly.RuntimeError ? 'stopped with an internal error' : 'failed';
  return new SlideLabError({ kind: 'crash', message: `the solver ${what}: ${thrown?.message ?? thrown}` }, { cause: thrown });
}

// ---------------------------------------------------------------- loading

/** The wasm instance's exports once loaded (its memory, for `memoryBytes`). */
let wasm = null;

/** The loaded instance's exports, or null. */
export const instance = () => wasm;

/** Record a loaded instance (the Node entry loads it synchronously at import). */
export function loaded(exports) {
  wasm = exports;
}

export function ensureLoaded(name) {
  if (!wasm) {
    throw new SlideLabError({
      kind: 'uninitialised',
      message: `slidelab: ${name} was called before the WebAssembly was loaded; \`await init()\` first (the Node entry loads it on import)`,
    });
  }
}

export function wrapFunction(name, fn) {
  const wrapped = (...args) => {
    ensureLoaded(`${name}()`);
    try {
      return fn(...args);
    } catch (e) {
      throw toSlideLabError(e);
    }
  };
  Object.defineProperty(wrapped, 'name', { value: name });
  return wrapped;
}

/** A subclass of a glue class whose constructor, methods and static factories check loading
 * and throw SlideLabError; instances the glue makes (statics) get the subclass's prototype. */
export function wrapClass(Base, name) {
  const Wrapped = {
    [name]: class extends Base {
      constructor(...args) {
        ensureLoaded(`new ${name}()`);
        try {
          super(...args);
        } catch (e) {
          throw toSlideLabError(e);
        }
      }
    },
  }[name];
  for (const key of Object.getOwnPropertyNames(Base.prototype)) {
    if (key === 'constructor' || key.startsWith('__')) continue;
    const method = Base.prototype[key];
    if (typeof method !== 'function') continue;
    Wrapped.prototype[key] = function (...args) {
      try {
        return method.apply(this, args);
      } catch (e) {
        throw toSlideLabError(e);
      }
    };
  }
  for (const key of Object.getOwnPropertyNames(Base)) {
    if (['length', 'name', 'prototype'].includes(key) || key.startsWith('__')) continue;
    const factory = Base[key];
    if (typeof factory !== 'function') continue;
    Wrapped[key] = (...args) => {
      ensureLoaded(`${name}.${key}()`);
      try {
        const made = factory.apply(Base, args);
        return made instanceof Base ? Object.setPrototypeOf(made, Wrapped.prototype) : made;
      } catch (e) {
        throw toSlideLabError(e);
      }
    };
  }
  return Wrapped;
}

// The limit's two searches (with and without the tools) are each one long call into the
// WebAssembly (tens of seconds for the paper case). Where the platform has workers they run in
// two, in parallel, so that the caller's thread stays free and an abort terminates them at
// once; the entries set the runner (Node: worker_threads, browsers: module Web Workers).
let searchRunner = null;

/** The entry's search runner, or null. */
export const getSearchRunner = () => searchRunner;

/** The entry's way to run one search off this thread: `(case, settings, signal) => Promise<Search>`. */
export function setSearchRunner(runner) {
  searchRunner = runner;
}

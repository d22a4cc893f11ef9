// @ts-check
// The solver's errors as the page sees them: the SolverError class, its one conversion, its words.
// A wasm export that fails throws {kind, message, fields, td_m?}; it is kept as it is. Anything
// else (a JS exception, a wasm trap) is a 'crash'.

/**
 * One problem with one input. `field` is the schema path (`well.td_md_m`); `value` and `limit`
 * are SI numbers and `unit` the SI unit when the check is numeric.
 * @typedef {{field: string, message: string, value?: number, limit?: number, unit?: string}} FieldError
 */

/**
 * What failed: 'invalid' (the input is wrong, `fields` says where), 'diverged' (a run became
 * non-finite; `td_m` when it happened in a sliding-limit search at that TD), 'internal' (a bug in
 * the solver, or data it could not decode), 'crash' (a JS exception or a wasm trap), 'fault' (a
 * test fault the page asked for).
 * @typedef {'invalid' | 'diverged' | 'internal' | 'crash' | 'fault'} ErrorKind
 */

/**
 * The plain shape of an error: what a wasm export throws and what the worker posts.
 * @typedef {{kind: ErrorKind, message: string, fields?: FieldError[], td_m?: number}} ErrorInfo
 */

export const ERROR_KINDS = Object.freeze({
  INVALID: 'invalid',
  DIVERGED: 'diverged',
  INTERNAL: 'internal',
  CRASH: 'crash',
  FAULT: 'fault',
});

const KNOWN = new Set(Object.values(ERROR_KINDS));

export class SolverError extends Error {
  /** @param {ErrorInfo} info */
  constructor(info) {
    super(info.message);
    this.name = 'SolverError';
    /** @type {ErrorKind} */
    this.kind = KNOWN.has(info.kind) ? info.kind : ERROR_KINDS.CRASH;
    /** @type {FieldError[]} */
    this.fields = info.fields || [];
    /** The TD of a sliding-limit search's depth that could not be judged (else undefined). @type {number | undefined} */
    this.td_m = Number.isFinite(info.td_m) ? info.td_m : undefined;
  }

  /** The plain object that crosses the worker boundary. @returns {ErrorInfo} */
  toJSON() {
    /** @type {ErrorInfo} */
    const out = { kind: this.kind, message: this.message, fields: this.fields };
    if (this.td_m !== undefined) out.td_m = this.td_m;
    return out;
  }
}

/** @param {unknown} list @returns {FieldError[]} */
function fieldList(list) {
  if (!Array.isArray(list)) return [];
  return list.map((e) => {
    /** @type {FieldError} */
    const f = { field: String(e?.field ?? ''), message: String(e?.message ?? e) };
    for (const k of /** @type {const} */ (['value', 'limit'])) if (Number.isFinite(e?.[k])) f[k] = e[k];
    if (typeof e?.unit === 'string') f.unit = e.unit;
    return f;
  });
}

/** "field: message" of one problem. @param {FieldError} f */
export const fieldText = (f) => (f.field ? `${f.field}: ${f.message}` : f.message);

/** How problemsText puts one field error in words; the page sets its labels and units here. */
let fieldWords = fieldText;

/**
 * Put field errors in the page's words from now on ("Total depth (MD): must be greater than
 * 0 ft, got −5 ft"); without a function, back to "field: message".
 * @param {((f: FieldError) => string) | null} fn
 */
export function setFieldWords(fn) {
  fieldWords = fn || fieldText;
}

/**
 * "field: message; …" of an error's problems, or its message when it names none (or of a list
 * of field errors, as validateCase returns them), in the words setFieldWords chose.
 * @param {unknown} problems
 */
export function problemsText(problems) {
  if (Array.isArray(problems)) return fieldList(problems).map(fieldWords).join('; ');
  const p = /** @type {any} */ (problems);
  if (p?.fields?.length) return fieldList(p.fields).map(fieldWords).join('; ');
  return String(p?.message || p);
}

/** Whether a thrown value is the solver's own error object: {kind, message, fields, td_m?}. */
const isReport = (v) => !!v && typeof v === 'object' && !(v instanceof Error) && KNOWN.has(v.kind) && typeof v.message === 'string';

/**
 * The one conversion of a thrown value into a SolverError. Every wasm export that fails throws
 * a plain object {kind, message, fields, td_m?}, which is kept as it is; anything else (a JS
 * exception, a wasm trap) is a 'crash'. A test fault is thrown as a SolverError of kind 'fault'.
 * @param {unknown} thrown
 * @returns {SolverError}
 */
export function toSolverError(thrown) {
  const err = /** @type {any} */ (thrown);
  if (err instanceof SolverError) return err;
  if (isReport(err)) return new SolverError({ kind: err.kind, message: err.message, fields: fieldList(err.fields), td_m: err.td_m });
  if (typeof WebAssembly !== 'undefined' && err instanceof WebAssembly.RuntimeError) {
    return new SolverError({ kind: ERROR_KINDS.CRASH, message: `The solver stopped with an internal error (${err.message})` });
  }
  return new SolverError({ kind: ERROR_KINDS.CRASH, message: `The solver failed: ${err?.message ? err.message : String(err)}` });
}

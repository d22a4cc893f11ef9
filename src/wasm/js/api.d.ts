// The package's own declarations, beside the solver's generated types (./types.js).
import type { Case, FieldError, LimitResult, LimitSettings, RunDigest, RunResult, Study, StudyPoint, Summary } from './types.js';

/** What failed: the solver's kinds ("invalid": `fields` says where; "diverged"; "internal"),
 * "crash" (a wasm trap or another exception), "uninitialised" (called before `init()`),
 * "unsupported" (not on this platform). */
export type SlideLabErrorKind = 'invalid' | 'diverged' | 'internal' | 'crash' | 'uninitialised' | 'unsupported';

/** The one error class of the package. */
export class SlideLabError extends Error {
  constructor(info: { kind?: string; message: string; fields?: FieldError[]; td_m?: number | null }, options?: { cause?: unknown });
  readonly name: 'SlideLabError';
  kind: SlideLabErrorKind;
  /** The input's problems, by field (schema paths such as `well.td_md_m`), SI. */
  fields: FieldError[];
  /** The TD of a sliding-limit depth that could not be judged, else null. */
  td_m: number | null;
  toJSON(): { kind: SlideLabErrorKind; message: string; fields: FieldError[]; td_m: number | null };
}

/** Bytes of WebAssembly memory the solver holds now (flat over many runs when each is freed). */
export function memoryBytes(): number;

/** Progress of a run pair or a sweep: the fraction of their planned time steps done. */
export interface RunProgress {
  fraction: number;
  runsDone: number;
  runs: number;
}

export interface StudyOptions {
  onProgress?: (progress: RunProgress) => void;
  /** Stops at the next slice of a run (every 20,000 time steps); the promise rejects with the
   * signal's reason. */
  signal?: AbortSignal;
}

export interface RunPair<R> {
  withTools: R;
  withoutTools: R;
  summary: Summary;
}

/** Run a case and its twin without oscillators, in slices on this thread (the event loop runs
 * between slices), and summarise them; both runs are freed before it resolves. */
export function runPair(c: Case, options?: StudyOptions & { digestOnly?: false }): Promise<RunPair<RunResult>>;
export function runPair(c: Case, options: StudyOptions & { digestOnly: true }): Promise<RunPair<{ digest: RunDigest }>>;

/** A sweep study, as `slidelab sweep` runs it: digests only, each distinct run once. */
export function sweep(study: Study, options?: StudyOptions): Promise<{ parameters: string[]; points: StudyPoint[] }>;

export interface LimitProgress {
  fraction: number;
  searchesDone: number;
  searches: 2;
}

/** The sliding limit with and without the tools (`slidelab limit`). Its two searches run in
 * two workers (worker_threads in Node, Web Workers in browsers) unless `inWorker` is false or
 * the platform has none; then they block this thread, one after the other. */
export function limit(
  c: Case,
  options?: {
    settings?: LimitSettings | null;
    onProgress?: (progress: LimitProgress) => void;
    /** Terminates the searches' workers; the promise rejects with the signal's reason. */
    signal?: AbortSignal;
    inWorker?: boolean;
  },
): Promise<LimitResult>;

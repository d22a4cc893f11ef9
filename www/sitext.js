// @ts-check
// Text from the solver in the chosen units: the one place that restates a message the Rust side
// wrote with SI numbers ("up to 151 kN at 1101 m MD", "must be greater than 0 m, got -1.524").
// A field error with structured numbers (value, limit, unit) is restated from those numbers, a
// summary warning from its template and quantities (warningShown); anything else goes through
// siTextToShown, a parser of "<number> <SI unit>" in text.
import { formatReadout, withUnit } from './units.js';

/** The quantity kind a number in SI units is shown as, by its SI unit. */
const KIND_OF_SI_UNIT = {
  m: 'depth',
  N: 'force',
  kN: 'force',
  s: 'time',
  Pa: 'pressure',
  MPa: 'pressure',
  'kg/m³': 'density',
  kg_m3: 'density',
  'kg/m': 'linear_mass',
  'm/s': 'velocity',
  Pa·s: 'viscosity',
  'm³/s': 'flow_rate',
  'm²': 'area',
  'Hz/(m³/s)': 'frequency_per_flow',
  Hz: 'frequency',
  '°': 'angle',
  '': 'ratio',
};
/** SI value of one unit as the text writes it. */
const SCALE = { kN: 1e3, MPa: 1e6 };

// Schema paths the solver's text may name that have no field in the editor.
const EXTRA_LABELS = {
  'numerics.settle': 'the settle option of the case file',
};

/**
 * A text of the solver with its SI numbers in the chosen system ("151 kN" → "33.95 klbf",
 * "1101 m MD" → "3612 ft MD"), long floats rounded, and schema paths replaced by the labels
 * `labelOf` gives (a path it does not know stays as it is).
 * @param {string} text
 * @param {string} system
 * @param {(path: string) => string | undefined} [labelOf]
 */
export function siTextToShown(text, system, labelOf = () => undefined) {
  const converted = String(text)
    .replace(/(-?\d+(?:\.\d+)?(?:e[-+]?\d+)?) ?(kN|MPa|N|m³\/s|m|s)(?:(?<=m³\/s)|\b(?![/²³·]))/g, (_all, num, unit) => {
      const kind = KIND_OF_SI_UNIT[unit];
      return withUnit(kind, system, Number(num) * (SCALE[unit] ?? 1));
    })
    .replace(/-?\d+\.\d{5,}(?:e[-+]?\d+)?/g, (x) => formatReadout(Number(x), 4));
  return pathsToLabels(converted, labelOf);
}

/** Schema paths in a text replaced by the labels `labelOf` gives (unknown paths stay). */
function pathsToLabels(text, labelOf) {
  return text.replace(/\b(?:well|string|hole|fluid|friction|oscillators|operation|numerics)(?:\.[a-z_]+|\[\d+\])+/g, (path) => {
    const label = labelOf(path) ?? EXTRA_LABELS[path];
    return label ? `“${label}”` : path;
  });
}

/**
 * A summary warning in the chosen units, from its parts (`Summary.warning_parts`): the template's
 * `{0}`, `{1}`, … filled with each quantity's SI value shown in the system's unit.
 * @param {{template: string, quantities: {value: number, unit: string}[]}} part
 * @param {string} system
 * @param {(path: string) => string | undefined} [labelOf]
 */
export function warningShown(part, system, labelOf = () => undefined) {
  const filled = String(part.template).replace(/\{(\d+)\}/g, (all, k) => {
    const q = part.quantities[Number(k)];
    const kind = q && KIND_OF_SI_UNIT[q.unit];
    return q && kind ? withUnit(kind, system, q.value) : all;
  });
  return pathsToLabels(filled, labelOf);
}

/**
 * One field error in words, in the chosen units. With its structured numbers (value and limit
 * in SI with their SI unit) the message is restated from them; `kind` (the editor's kind of the
 * field) wins over the kind of the SI unit, so a diameter's metres show in inches or mm.
 * @param {{field?: string, message: string, value?: number, limit?: number, unit?: string, range?: number[]}} e
 * @param {string} system
 * @param {{kind?: string, labelOf?: (path: string) => string | undefined}} [o]
 */
export function fieldMessageShown(e, system, { kind, labelOf } = {}) {
  const k = kind || (e.unit !== undefined ? KIND_OF_SI_UNIT[e.unit] : undefined);
  const { value, limit } = e;
  if (k && Number.isFinite(value) && Number.isFinite(limit)) {
    const v = withUnit(k, system, /** @type {number} */ (value));
    const l = withUnit(k, system, /** @type {number} */ (limit));
    const msg = String(e.message);
    if (/^must be greater than/.test(msg)) return `must be greater than ${l}, got ${v}`;
    if (/^must not be negative/.test(msg)) return `must not be negative, got ${v}`;
    if (/^must be between/.test(msg)) {
      // The whole range where the solver gives both ends, else the end that was broken.
      const [lo, hi] = Array.isArray(e.range) ? e.range : [];
      if (Number.isFinite(lo) && Number.isFinite(hi))
        return `must be between ${withUnit(k, system, lo)} and ${withUnit(k, system, hi)}, got ${v}`;
      return `must be ${/** @type {number} */ (value) < /** @type {number} */ (limit) ? 'at least' : 'at most'} ${l}, got ${v}`;
    }
  }
  return siTextToShown(e.message, system, labelOf);
}

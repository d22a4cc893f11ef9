// @ts-check
// Typed numbers: the one rule that reads and checks them (editor and study inputs), and SI ↔ shown.
// The kinds are those of units.js plus 'count' (a plain number) and 'percent' (a fraction × 100).
import { formatNumber, fromDisplay, toDisplay, unitLabel } from './units.js';

/**
 * No input of a case is larger than this in SI (the largest, Young's modulus, is about 2e11 Pa):
 * a bigger number is a typing slip (1e300), refused here before it reaches the solver.
 */
export const MAX_PHYSICAL_SI = 1e13;

/** The value shown for an SI value. */
export const show = (kind, system, si) => (kind === 'count' ? si : kind === 'percent' ? si * 100 : toDisplay(kind, system, si));
/** The SI value of a shown one. */
export const unshow = (kind, system, x) => (kind === 'count' ? x : kind === 'percent' ? x / 100 : fromDisplay(kind, system, x));
/** The unit shown beside a kind ('' for none). */
export const unitOf = (kind, system) => (kind === 'count' ? '' : kind === 'percent' ? '%' : unitLabel(kind, system));
/** "name (unit)", or the name alone for a kind without a unit. */
export const withUnits = (name, kind, system) => (unitOf(kind, system) ? `${name} (${unitOf(kind, system)})` : name);

/**
 * Read a typed number. `min` and `max` bound the value as typed (in the shown unit). Returns
 * {si} (undefined for an empty optional input) or {error} in words.
 * @param {string} raw
 * @param {{kind: string, system: string, optional?: boolean, integer?: boolean, min?: number | null, max?: number | null}} rule
 * @returns {{si?: number, error?: string}}
 */
export function readNumber(raw, { kind, system, optional = false, integer = false, min = null, max = null }) {
  const text = String(raw).trim().replace(',', '.');
  if (text === '') return optional ? { si: undefined } : { error: 'a value is needed' };
  const x = Number(text);
  if (!Number.isFinite(x)) return { error: `"${raw}" is not a number` };
  if (integer && !Number.isInteger(x)) return { error: 'a whole number is needed' };
  if (min !== null && x < min) return { error: `must be at least ${min}` };
  if (max !== null && x > max) return { error: `must be at most ${max}` };
  const si = unshow(kind, system, x);
  if (Math.abs(si) > MAX_PHYSICAL_SI) return { error: `${raw} is too large to be a value of this input` };
  return { si };
}

/** The text an input shows for an SI value ('' for none). */
export const shownText = (kind, system, si, digits = undefined) =>
  typeof si === 'number' ? formatNumber(show(kind, system, si), digits) : '';

/** Numbers from "1, 2; 3 4" text; throws with the offending piece. */
export function parseList(text) {
  const parts = String(text)
    .split(/[,;\s]+/)
    .filter(Boolean);
  const nums = parts.map(Number);
  const bad = parts.find((_, i) => !Number.isFinite(nums[i]));
  if (bad !== undefined) throw new Error(`"${bad}" is not a number`);
  return nums;
}

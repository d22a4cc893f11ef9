// @ts-check
// Typed numbers: the one rule that reads and checks them (editor and study inputs), and SI ↔ shown.
// The kinds are those of units.js plus 'count' (a plain number) and 'percent' (a fraction × 100).
import { formatInput, formatNumber, fromDisplay, isDecimalScale, toDisplay, unitLabel } from './units.js';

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
 * The rule for commas in a typed number, stated once: a comma is a thousands separator only in
 * groups of exactly three digits after one to three leading digits ("3,000", "1,234,567.5");
 * any other comma ("1,2", "3,00", "1.234,5") is refused, never read as a decimal point.
 * Returns the text without its separators, or {error}.
 * @param {string} text  trimmed
 * @returns {{text: string} | {error: string}}
 */
export function readSeparators(text) {
  if (!text.includes(',')) return { text };
  if (/^[+-]?\d{1,3}(,\d{3})+(\.\d*)?([eE][+-]?\d+)?$/.test(text)) return { text: text.replace(/,/g, '') };
  const asPoint = text.replace(/,/g, '.');
  const hint = /^[+-]?\d*\.\d+$/.test(asPoint) ? ` (${asPoint})` : '';
  return {
    error: `"${text}" is not read: write decimals with a point${hint}; a comma is only a thousands separator (3,000)`,
  };
}

/**
 * Read a typed number. `min` and `max` bound the value as typed (in the shown unit). Returns
 * {si} (undefined for an empty optional input) or {error} in words; every message quotes the
 * text as typed, so it always describes the value now in the box.
 * @param {string} raw
 * @param {{kind: string, system: string, optional?: boolean, integer?: boolean, min?: number | null, max?: number | null}} rule
 * @returns {{si?: number, error?: string}}
 */
export function readNumber(raw, { kind, system, optional = false, integer = false, min = null, max = null }) {
  const trimmed = String(raw).trim();
  if (trimmed === '') return optional ? { si: undefined } : { error: 'a value is needed' };
  const read = readSeparators(trimmed);
  if ('error' in read) return { error: read.error };
  const x = Number(read.text);
  if (!Number.isFinite(x)) return { error: `"${trimmed}" is not a number` };
  if (integer && !Number.isInteger(x)) return { error: `"${trimmed}": a whole number is needed` };
  if (min !== null && x < min) return { error: `"${trimmed}": must be at least ${min}` };
  if (max !== null && x > max) return { error: `"${trimmed}": must be at most ${max}` };
  const si = unshow(kind, system, x);
  if (Math.abs(si) > MAX_PHYSICAL_SI) return { error: `"${trimmed}" is too large to be a value of this input` };
  return { si };
}

/**
 * The text an input shows for an SI value ('' for none): a value converted to another unit
 * (ft, ppg, klbf) with four significant digits (formatInput, never fewer than its whole-number
 * digits), one only scaled by a power of ten (m, mm, kN, s, counts) with every digit it has.
 */
export function shownText(kind, system, si) {
  if (typeof si !== 'number') return '';
  const x = show(kind, system, si);
  if (kind === 'count' || kind === 'percent' || isDecimalScale(kind, system)) return formatNumber(x, 8);
  return formatInput(x, 4);
}

/**
 * Numbers from "1, 2; 3 4" text; throws with the offending piece. A comma separates values
 * here, so "1,430" (one to three digits, a comma, three digits, no space) could be one number
 * or two: it is refused rather than guessed.
 */
export function parseList(text) {
  const ambiguous = /(?<![\d.])\d{1,3},\d{3}(?![\d.])/.exec(String(text));
  if (ambiguous) {
    throw new Error(
      `"${ambiguous[0]}" could be one number or two: separate values with ", " or ";" and write thousands without a separator`,
    );
  }
  const parts = String(text)
    .split(/[,;\s]+/)
    .filter(Boolean);
  const nums = parts.map(Number);
  const bad = parts.find((_, i) => !Number.isFinite(nums[i]));
  if (bad !== undefined) throw new Error(`"${bad}" is not a number`);
  return nums;
}

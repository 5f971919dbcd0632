// @ts-check
// Display units. The state and the wasm API are always SI (m, m/s); only what people read and type
// is converted.

export const FT_PER_M = 1 / 0.3048;
export const KT_PER_MS = 3600 / 1852;

let length = 'm';
let speed = 'ms';

/** @typedef {'length' | 'speed' | string} Kind a quantity: 'length', 'speed', or anything else (never converted) */

/** @param {{ length?: string, speed?: string }} units */
export function setUnits(units) {
  length = units.length === 'ft' ? 'ft' : 'm';
  speed = units.speed === 'kt' ? 'kt' : 'ms';
}

/** Unit label for a quantity kind ('' for other kinds). @param {Kind} kind */
export function unitLabel(kind) {
  if (kind === 'length') return length;
  if (kind === 'speed') return speed === 'kt' ? 'kt' : 'm/s';
  return '';
}

/**
 * SI → display (null, undefined and non-finite values returned as they are).
 * @template {number | null | undefined} V
 * @param {Kind} kind @param {V} si
 * @returns {V}
 */
export function toDisplay(kind, si) {
  if (si === null || si === undefined || !Number.isFinite(si)) return si;
  if (kind === 'length' && length === 'ft') return /** @type {V} */ (si * FT_PER_M);
  if (kind === 'speed' && speed === 'kt') return /** @type {V} */ (si * KT_PER_MS);
  return si;
}

/**
 * Display → SI.
 * @template {number | null | undefined} V
 * @param {Kind} kind @param {V} value
 * @returns {V}
 */
export function fromDisplay(kind, value) {
  if (value === null || value === undefined || !Number.isFinite(value)) return value;
  if (kind === 'length' && length === 'ft') return /** @type {V} */ (value / FT_PER_M);
  if (kind === 'speed' && speed === 'kt') return /** @type {V} */ (value / KT_PER_MS);
  return value;
}

/** Factor from SI to display for a kind (for scaling whole arrays). @param {Kind} kind */
export function factor(kind) {
  return toDisplay(kind, 1);
}

/** A length for reading: "123 m" / "404 ft". @param {number} si */
export function showLength(si, decimals = 0) {
  if (!Number.isFinite(si)) return '–';
  return `${toDisplay('length', si).toFixed(decimals)} ${unitLabel('length')}`;
}
/** A speed for reading: "5.0 m/s" / "9.7 kt". @param {number} si */
export function showSpeed(si, decimals = 1) {
  if (!Number.isFinite(si)) return '–';
  return `${toDisplay('speed', si).toFixed(decimals)} ${unitLabel('speed')}`;
}

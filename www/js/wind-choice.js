// @ts-check
// Choosing one sounding of a wind input that holds several (pure: tests/js/wind_choice.test.mjs).
// The package's listSoundings gives the entries; an entry is chosen by what tells it apart from
// the others: the station (the stations of an FB product, the profiles of an IEM RAOB document),
// the time (the hours of an Open-Meteo or BUFKIT forecast) or both, plus `pick`, the index
// among the entries that share them (0 unless the input repeats a station and time). These are the
// `station`, `time` and `pick` fields of the scenario's sounding wind (src/wind/sounding/select.rs).
// Observed soundings a format reads without a choice (a Wyoming month page, an IGRA 2 file) keep
// choosing by `pick` alone: the page switches to station/time only when the package asks for one
// (a ParafoilError on `wind.station` or `wind.time`) or the state already holds one.

/**
 * @typedef {{ identifier?: string | null, number?: number | null, name?: string | null }} StationLike
 * @typedef {{ index: number, station: StationLike, time: string | null, level_count: number }} Entry
 * @typedef {{ station: string | null, time: string | null, pick: number }} Choice
 */

/** The longest station and time the core accepts (src/wind/source.rs `checked_choice`). */
export const MAX_STATION_CHARS = 20;
export const MAX_TIME_CHARS = 40;

/**
 * A station or time as the state keeps it: trimmed printable ASCII of 1 to `max` characters, else
 * null (what the core would refuse is not kept).
 * @param {unknown} v
 * @param {number} max
 * @returns {string | null}
 */
export function sanitizeChoice(v, max) {
  if (typeof v !== 'string') return null;
  const t = v.trim();
  return t.length >= 1 && t.length <= max && /^[\x20-\x7e]+$/.test(t) ? t : null;
}

/** The name a station is chosen by: its identifier, else its WMO number. @param {StationLike | null | undefined} st */
export function stationKey(st) {
  if (!st) return null;
  if (typeof st.identifier === 'string' && st.identifier) return st.identifier;
  return Number.isInteger(st.number) ? String(st.number) : null;
}

/**
 * Which fields tell the entries apart.
 * @param {Entry[]} list
 * @returns {{ byStation: boolean, byTime: boolean }}
 */
export function distinguishing(list) {
  const stations = new Set(list.map((e) => stationKey(e.station)));
  const times = new Set(list.map((e) => e.time));
  return { byStation: stations.size > 1 && !stations.has(null), byTime: times.size > 1 && !times.has(null) };
}

/**
 * The station, time and pick that choose entry `index` of `list`.
 * @param {Entry[]} list
 * @param {number} index
 * @returns {Choice}
 */
export function choiceOf(list, index) {
  const entry = list.find((e) => e.index === index);
  if (!entry) return { station: null, time: null, pick: 0 };
  const { byStation, byTime } = distinguishing(list);
  const station = byStation ? stationKey(entry.station) : null;
  const time = byTime ? entry.time : null;
  if (station === null && time === null) return { station, time, pick: entry.index };
  const same = list.filter((e) => (station === null || stationKey(e.station) === station) && (time === null || e.time === time));
  return { station, time, pick: Math.max(0, same.indexOf(entry)) };
}

/**
 * The index of the entry chosen by `at` (the station and time of a parse report, or those the
 * state holds: a null field matches any; the station case-insensitively, as the core matches
 * it), the `pick`-th among equal ones; null when no entry matches or nothing is chosen.
 * @param {Entry[]} list
 * @param {{ station: string | null, time: string | null } | null} at
 * @param {number} pick
 * @returns {number | null}
 */
export function chosenIndex(list, at, pick) {
  if (!at || (at.station === null && at.time === null)) return null;
  const want = at.station?.toUpperCase() ?? null;
  const same = list.filter((e) => (want === null || stationKey(e.station)?.toUpperCase() === want) && (at.time === null || e.time === at.time));
  const entry = same[Math.min(pick, same.length - 1)];
  return entry ? entry.index : null;
}

/**
 * What the chooser is called and what each option says.
 * @param {Entry[]} list
 * @returns {{ label: string, placeholder: string, options: { value: string, text: string }[] }}
 */
export function chooserOptions(list) {
  const { byStation, byTime } = distinguishing(list);
  const label = byStation && byTime ? 'Station and time' : byStation ? 'Station' : byTime ? 'Time (UTC)' : 'Sounding';
  const placeholder = `Choose a ${byStation && byTime ? 'sounding' : byStation ? 'station' : byTime ? 'time' : 'sounding'}…`;
  const options = list.map((e) => {
    const st = e.station || {};
    const station = [stationKey(st), st.name].filter((v, i, a) => v && a.indexOf(v) === i).join(' ');
    const parts = [byStation || !byTime ? station : '', byTime || !byStation ? e.time || '' : ''].filter(Boolean);
    return { value: String(e.index), text: `${parts.join(' · ') || `sounding ${e.index + 1}`} (${e.level_count} levels)` };
  });
  return { label, placeholder, options };
}

/** Whether a package error asks for a station or a time. @param {unknown} e */
export function asksForChoice(e) {
  const path = e && typeof e === 'object' && 'path' in e ? /** @type {{ path: unknown }} */ (e).path : null;
  return path === 'wind.station' || path === 'wind.time';
}

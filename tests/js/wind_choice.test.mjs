// Choosing one sounding of a multi-sounding input (www/js/wind-choice.js): the station, time and
// pick that choose each entry, the entry a parse report is of, and the sanitising of what the
// link or a scenario file holds.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import * as wc from '../../www/js/wind-choice.js';

const st = (identifier, number = null, name = null) => ({ identifier, number, name });
// An FB product: stations at one time (times null), as listSoundings gives them.
const fb = ['BDL', 'PSB', 'CAR'].map((id, index) => ({ index, station: st(id), time: null, level_count: 9 }));
// A BUFKIT file: one station, hours.
const buf = ['2018-12-19 04:00Z', '2018-12-19 05:00Z', '2018-12-19 06:00Z'].map((time, index) => ({ index, station: st('OUN', 723570), time, level_count: 40 }));
// IEM RAOB: two stations at two times, one repeated entry.
const iem = [
  { index: 0, station: st('OUN'), time: '2024-05-01 00:00Z', level_count: 50 },
  { index: 1, station: st('OUN'), time: '2024-05-01 12:00Z', level_count: 50 },
  { index: 2, station: st(null, 72357), time: '2024-05-01 12:00Z', level_count: 50 },
  { index: 3, station: st('OUN'), time: '2024-05-01 12:00Z', level_count: 20 },
];

test('an FB entry is chosen by its station, a forecast entry by its hour', () => {
  assert.deepEqual(wc.distinguishing(fb), { byStation: true, byTime: false });
  assert.deepEqual(wc.choiceOf(fb, 2), { station: 'CAR', time: null, pick: 0 });
  assert.deepEqual(wc.distinguishing(buf), { byStation: false, byTime: true });
  assert.deepEqual(wc.choiceOf(buf, 1), { station: null, time: '2018-12-19 05:00Z', pick: 0 });
  assert.equal(wc.chooserOptions(fb).label, 'Station');
  assert.equal(wc.chooserOptions(buf).label, 'Time (UTC)');
  assert.deepEqual(wc.chooserOptions(fb).options[2], { value: '2', text: 'CAR (9 levels)' });
  assert.deepEqual(wc.chooserOptions(buf).options[0], { value: '0', text: '2018-12-19 04:00Z (40 levels)' });
});

test('station and time together, a WMO number when there is no identifier, pick among repeats', () => {
  assert.deepEqual(wc.distinguishing(iem), { byStation: true, byTime: true });
  assert.deepEqual(wc.choiceOf(iem, 2), { station: '72357', time: '2024-05-01 12:00Z', pick: 0 });
  assert.deepEqual(wc.choiceOf(iem, 3), { station: 'OUN', time: '2024-05-01 12:00Z', pick: 1 });
  assert.deepEqual(wc.choiceOf(iem, 9), { station: null, time: null, pick: 0 });
  // Entries nothing tells apart fall back to the index.
  const same = [0, 1].map((index) => ({ index, station: st('X'), time: 't', level_count: 1 }));
  assert.deepEqual(wc.choiceOf(same, 1), { station: null, time: null, pick: 1 });
});

test('the entry a report or a state is of is found back, every choice round-trips', () => {
  for (const list of [fb, buf, iem]) {
    for (const e of list) {
      const c = wc.choiceOf(list, e.index);
      // What the core reports for the chosen sounding: its station and time.
      assert.equal(wc.chosenIndex(list, { station: wc.stationKey(e.station), time: e.time }, c.pick), e.index);
      // What the state holds (only the fields that choose).
      assert.equal(wc.chosenIndex(list, { station: c.station, time: c.time }, c.pick), e.index);
    }
  }
  assert.equal(wc.chosenIndex(fb, { station: 'car', time: null }, 0), 2, 'case-insensitive like the core');
  assert.equal(wc.chosenIndex(fb, { station: 'XYZ', time: null }, 0), null);
  assert.equal(wc.chosenIndex(fb, null, 0), null);
  assert.equal(wc.chosenIndex(fb, { station: null, time: null }, 0), null, 'nothing chosen');
});

test('a station or time kept only as printable text the core accepts', () => {
  assert.equal(wc.sanitizeChoice(' CAR ', wc.MAX_STATION_CHARS), 'CAR');
  for (const bad of ['', '   ', 'x'.repeat(21), 'CA\u0007R', 'Zürich', 7, null, undefined, {}, ['CAR']]) {
    assert.equal(wc.sanitizeChoice(bad, wc.MAX_STATION_CHARS), null, JSON.stringify(bad));
  }
  assert.equal(wc.sanitizeChoice('2026-06-21T13:00', wc.MAX_TIME_CHARS), '2026-06-21T13:00');
  assert.equal(wc.sanitizeChoice('1'.repeat(41), wc.MAX_TIME_CHARS), null);
});

test('what asks for a choice', () => {
  assert.equal(wc.asksForChoice({ path: 'wind.station' }), true);
  assert.equal(wc.asksForChoice({ path: 'wind.time' }), true);
  assert.equal(wc.asksForChoice({ path: 'wind.ground_elevation_m' }), false);
  assert.equal(wc.asksForChoice(new Error('x')), false);
  assert.equal(wc.asksForChoice(null), false);
});

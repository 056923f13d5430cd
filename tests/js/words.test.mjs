// The form's words without a browser: errors composed from a core error's
// parts (the field's label, the value as typed, the rule in plain words),
// numbers typed with a decimal point or, where the language writes one, a
// decimal comma, and the compact numbers of the results tables.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { errorText, fieldLabel, ruleWords } from '../../www/js/words.js';
import { parseNumber, localeDecimalComma } from '../../www/js/state.js';
import { compact, percentText, signedCompact } from '../../www/js/format.js';

const params = [
  { key: 'ms', label: 'body mass', unit: 'kg' },
  { key: 'cs2', label: 'rear suspension damping', unit: 'N s/m' },
];

/** A range rule as the core sends it ({code: 'range', …}). */
const rangeRule = (lo, hi, unit, { loOpen = false, hiOpen = false, supported = false } = {}) => ({ code: 'range', lo, hi, lo_open: loOpen, hi_open: hiOpen, unit, supported });

test('labels are the form\'s, not field paths', () => {
  assert.equal(fieldLabel('parameters.cs2.mean', params), 'Rear suspension damping, mean');
  assert.equal(fieldLabel('parameters.ms.cov', params), 'Body mass, CoV n');
  assert.equal(fieldLabel('band_rad_s', params), 'Band');
  assert.equal(fieldLabel('samples', params), 'Samples N');
  assert.equal(fieldLabel('road.speed', params), 'Speed v');
});

test('an error of the core in the user\'s words and units', () => {
  const band = { kind: 'invalid', field: 'band_rad_s', value: '[628.3185307179587, 502.6548245743669]', rule: 'the lower edge must be below the upper edge', check: { code: 'ordered' } };
  assert.equal(errorText(band, { params, typed: () => 'from 100 Hz to 80 Hz' }), 'Band: from 100 Hz to 80 Hz — the lower edge must be below the upper edge');
  const range = { kind: 'invalid', field: 'parameters.cs2.mean', value: '1e9', rule: 'must lie within [1e1, 1e6] N s/m (supported range)', check: rangeRule(10, 1e6, 'N s/m', { supported: true }) };
  assert.equal(errorText(range, { params, typed: () => '1e9 N s/m' }), 'Rear suspension damping, mean: 1e9 N s/m — must be between 10 and 1\u202f000\u202f000 N s/m (the range halfcar supports)');
  // Without the typed text, the core's value.
  assert.equal(errorText({ kind: 'invalid', field: 'parameters.ms.cov', value: '1.5', rule: 'must be in [0, 1)', check: rangeRule(0, 1, '', { hiOpen: true }) }, { params }), 'Body mass, CoV n: 1.5 — must be at least 0 and below 1 (0.1 is 10 %)');
  assert.equal(ruleWords('band_rad_s', 'edges must lie within [1e-6, 1e7] rad/s', rangeRule(1e-6, 1e7, 'rad/s')), 'the edges must lie between 1.6e-7 and 1.6e6 Hz');
  assert.equal(ruleWords('samples', 'must be an integer from 1 to 10000000', { code: 'integer', lo: 1, hi: 10000000 }), 'must be a whole number from 1 to 10\u202f000\u202f000');
  // The parser's words for a negative whole number: the field's own lower limit.
  assert.equal(ruleWords('samples', 'invalid value: integer `-5`, expected u64', { code: 'integer', lo: 0, hi: null }), 'must be a whole number ≥ 1');
  assert.equal(ruleWords('seed', 'invalid value: integer `-1`, expected u64', { code: 'integer', lo: 0, hi: null }), 'must be a whole number ≥ 0');
  // A numerical failure keeps the core's message.
  assert.equal(errorText({ kind: 'numerical', field: '', rule: 'r', message: 'mean vehicle: r (outside the supported range)' }, { params }), 'mean vehicle: r (outside the supported range)');
});

test('the ride fields: road class, rear input and seat in the form\'s words', () => {
  assert.equal(fieldLabel('road.class', params), 'Road class');
  assert.equal(fieldLabel('road.rear_input', params), 'Rear wheel input');
  assert.equal(fieldLabel('seat.x', params), 'Seat position x');
  const seat = { kind: 'invalid', field: 'seat.x', value: '5', rule: 'must lie within the mean vehicle\'s wheelbase, [−l2, l1] = [-1.716, 1.271] m', check: { code: 'wheelbase', lo: -1.716, hi: 1.271 } };
  assert.equal(errorText(seat, { params, typed: () => '5 m' }),
    'Seat position x: 5 m — must lie on the mean vehicle\'s wheelbase, from −1.716 m (the rear axle, −l2) to 1.271 m (the front axle, l1)');
  // An unknown class (a parse error of the core, no value): the choice as the form holds it.
  const cls = { kind: 'parse', field: 'road.class', value: null, rule: 'unknown variant `Z`, expected one of `A`, `B`, `C`, `D`, `E`, `F`, `G`, `H`', check: { code: 'one_of', allowed: ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'] } };
  assert.equal(errorText(cls, { params, typed: () => '“Z”' }), 'Road class: “Z” — must be one of A, B, C, D, E, F, G, H');
  const rear = { kind: 'parse', field: 'road.rear_input', value: null, rule: 'unknown variant `both`, expected `independent` or `delayed`', check: { code: 'one_of', allowed: ['independent', 'delayed'] } };
  assert.equal(errorText(rear, { params }), 'Rear wheel input — must be independent or delayed');
});

test('the form\'s own errors: empty, not a number, a decimal comma', () => {
  assert.equal(errorText({ field: 'parameters.ms.mean', local: 'empty', text: '' }, { params }), 'Body mass, mean: empty — enter a number');
  assert.equal(errorText({ field: 'parameters.cs2.mean', local: 'number', text: 'abc' }, { params }), 'Rear suspension damping, mean: “abc” is not a number');
  assert.equal(errorText({ field: 'samples', local: 'whole', text: '12abc' }, { params }), 'Samples N: “12abc” is not a whole number');
  assert.equal(errorText({ field: 'parameters.ms.cov', local: 'comma', text: '0,2' }, { params }), 'Body mass, CoV n: “0,2” is not a number — write decimals with a point (0.2)');
  const long = 'x'.repeat(100);
  assert.ok(errorText({ field: 'seed', local: 'number', text: long }, { params }).length < 80);
});

test('numbers typed: a point always; a comma where the language writes decimals with one', () => {
  assert.deepEqual(parseNumber(' 1.5 ', { comma: false }), { value: 1.5 });
  assert.deepEqual(parseNumber('1,5', { comma: false }), { error: 'comma' });
  assert.deepEqual(parseNumber('1,5', { comma: true }), { value: 1.5 });
  assert.deepEqual(parseNumber('-2,5e-3', { comma: true }), { value: -0.0025 });
  assert.deepEqual(parseNumber('1,5', { comma: true }).value, parseNumber('1.5', { comma: true }).value);
  for (const bad of ['1,2,3', '1.2,3', '0x10', 'Infinity', 'NaN', '1e', ',', 'abc']) {
    assert.equal(parseNumber(bad, { comma: true }).value, undefined, bad);
  }
  assert.deepEqual(parseNumber('', { comma: true }), { error: 'empty' });
  assert.equal(localeDecimalComma('de-DE'), true);
  assert.equal(localeDecimalComma('fr-FR'), true);
  assert.equal(localeDecimalComma('en-US'), false);
});

test('compact numbers: four significant digits, exponent form outside [0.01, 1e5)', () => {
  assert.equal(compact(0.0017107), '1.711e-3');
  assert.equal(compact(4.6434), '4.643');
  assert.equal(compact(0.078069), '0.07807');
  assert.equal(compact(8652000), '8.652e6');
  assert.equal(compact(0), '0');
  assert.equal(compact(null), '—');
  assert.equal(signedCompact(-2.3349e-4), '−2.335e-4');
  assert.equal(signedCompact(0.5), '+0.5000');
  assert.equal(percentText(25.000000000001), '+25.0 %');
  assert.equal(percentText(-0.0013888), '−0.0014 %');
  assert.equal(percentText(null), '—');
});

test('a threshold error is labelled by its output, an unknown one echoing its name', () => {
  assert.equal(fieldLabel('limits.body', params), 'Threshold body');
  assert.equal(fieldLabel('limits.body_rsm', params), 'Threshold body_rsm');
  assert.equal(fieldLabel('target.relative_se', params), 'Target relative SE');
  const unknown = { kind: 'invalid', field: 'limits.body_rsm', value: 'body_rsm', rule: 'is not an output of the modal method (one of: omega_1, body)' };
  assert.equal(errorText(unknown, { params }), 'Threshold body_rsm: body_rsm — is not an output of the modal method (one of: omega_1, body)');
  const negative = { kind: 'invalid', field: 'limits.body', value: '-0.0001', rule: 'must be ≥ 0: the output is never negative, so every sample would exceed it' };
  assert.match(errorText(negative, { params }), /^Threshold body: -0\.0001 — must be ≥ 0/);
});

test('the rule\'s words come from its data, never from its text', () => {
  // The same data under any wording: the page's sentence does not change.
  const odd = 'a rule worded some other way';
  assert.equal(ruleWords('road.speed', odd, rangeRule(1e-3, 1e3, 'm/s')), 'must be between 0.001 and 1\u202f000 m/s');
  assert.equal(ruleWords('road.a_b', odd, rangeRule(1e-12, 1, 'm')), 'must be between 1e-12 and 1 m');
  assert.equal(ruleWords('correlation[0].rho', odd, rangeRule(-1, 1, '', { loOpen: true, hiOpen: true })), 'must be in (−1, 1)');
  assert.equal(ruleWords('parameters.ms.mean', odd, { code: 'positive' }), 'must be a number above 0');
  assert.equal(ruleWords('band_rad_s', odd, { code: 'positive' }), 'the lower edge must be above 0 Hz (the displacement mean squares grow without limit towards 0)');
  assert.equal(ruleWords('band_rad_s', odd, { code: 'finite' }), 'both edges must be numbers');
  assert.equal(ruleWords('seed', odd, { code: 'integer', lo: 0, hi: 9007199254740991 }), 'must be a whole number from 0 to 9\u202f007\u202f199\u202f254\u202f740\u202f991');
  assert.equal(ruleWords('samples', odd, { code: 'type', expected: 'u64', found: 'floating point', value: '2.5' }), 'must be a whole number');
  assert.equal(ruleWords('samples', odd, { code: 'type', expected: 'u64', found: 'floating point', value: '1e20' }), 'is out of range');
  assert.equal(ruleWords('method', odd, { code: 'one_of', allowed: ['modal'] }), 'must be modal');
  // The text of a rule the core words only (no data), or the form's serde text without data: as it is.
  assert.equal(ruleWords('samples', 'invalid value: integer `-5`, expected u64'), 'invalid value: integer `-5`, expected u64');
  assert.equal(ruleWords('x', 'must lie within [1e1, 1e6] N s/m'), 'must lie within [1e1, 1e6] N s/m');
  const cls = { kind: 'parse', field: 'samples', value: null, rule: odd, check: { code: 'integer', lo: 0, hi: null } };
  assert.equal(errorText(cls, { params, typed: () => '-5' }), 'Samples N: -5 — must be a whole number ≥ 1');
});

test('words.js reads no rule text: its only patterns are over field paths', async () => {
  const { readFile } = await import('node:fs/promises');
  const src = await readFile(new URL('../../www/js/words.js', import.meta.url), 'utf8');
  // Every regular expression is applied to a field path, never to a rule or a message.
  const uses = [...src.matchAll(/\/\^[^\n]*?\/\.(exec|test)\(([^)]*)\)/g)].map((m) => m[2]);
  assert.ok(uses.length > 0);
  for (const arg of uses) assert.match(arg, /^(field|e\.field \|\| '')$/, arg);
  for (const word of ['must', 'expected', 'invalid', 'unknown variant', 'lie within']) {
    for (const m of src.matchAll(/\/\^?[^/\n]*\/[gimsuy]*\.(exec|test|match|replace)/g)) assert.ok(!m[0].includes(word), m[0]);
  }
  assert.ok(!/\.(match|replace|split)\(\/[^/]*(must|expected|`)/.test(src), 'no pattern over the core\'s words');
});

// The one settings sentence of the Paper study, Sensitivity, Speed sweep and
// Ride views (format.js settingsText): what each view's line says, from a
// config, and that the four views take it from there rather than each
// writing its own road words.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { settingsText } from '../../www/js/format.js';

const cfg = {
  samples: 10000, seed: 1, method: 'modal', band_rad_s: [Math.PI, 160 * Math.PI],
  road: { class: 'C', a_b: 7e-4, speed: 20, rear_input: 'independent' }, seat: { x: 0.5 },
};
const RUN = 'N = 10\u202f000, seed 1, modal, band 3.1416–502.65 rad/s';

test('the run settings alone (the paper study)', () => {
  const t = settingsText(cfg);
  // int() groups digits with a narrow no-break space; accept any space there.
  assert.equal(t.replace(/\s/g, ' '), RUN.replace(/\s/g, ' '));
  assert.equal(settingsText(cfg, { road: 'none' }), t);
});

test('with the road at its speed (Sensitivity, Ride) and at every speed of a sweep', () => {
  const norm = (x) => x.replace(/\s/g, ' ');
  assert.equal(norm(settingsText(cfg, { road: 'speed' })), norm(`${RUN}; ISO 8608 class C at 20 m/s, independent wheel inputs`));
  assert.equal(norm(settingsText(cfg, { road: 'sweep' })), norm(`${RUN}; ISO 8608 class C, independent wheel inputs, seat at x = 0.5 m`));
  const typed = { ...cfg, road: { a_b: 1.4e-5, speed: 50, rear_input: 'delayed' }, seat: undefined };
  assert.equal(norm(settingsText(typed, { road: 'speed' })), norm(`${RUN}; A_b = 0.000014 m at 50 m/s, rear wheel on the front's track`));
  assert.equal(norm(settingsText(typed, { road: 'sweep' })), norm(`${RUN}; A_b = 0.000014 m, rear wheel on the front's track, seat at x = 0 m`));
  assert.throws(() => settingsText(cfg, { road: 'fast' }), /road must be/);
});

test('the four views write their settings line with settingsText and no road words of their own', () => {
  const js = new URL('../../www/js/', import.meta.url);
  const want = { 'study.js': 'study-settings', 'sensitivity.js': 'sens-settings', 'sweep.js': 'sweep-settings', 'ride.js': 'ride-settings' };
  for (const [file, id] of Object.entries(want)) {
    const text = readFileSync(new URL(file, js), 'utf8');
    const lines = text.split('\n').filter((l) => l.includes(`'${id}'`));
    assert.ok(lines.length > 0, `${file} writes #${id}`);
    for (const l of lines) assert.match(l, /settingsText\(/, `${file}: ${l.trim()}`);
    assert.doesNotMatch(text, /ISO 8608 class \$|function roadWords/, `${file} has no road words of its own`);
  }
});

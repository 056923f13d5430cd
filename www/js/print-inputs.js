// The inputs of the run shown, for the printed Calculator (hidden on
// screen): a printout of the results carries what they were computed from,
// every input as the config holds it (exact: no rounding of what was typed).

import { h, replace, symbol, rich } from './dom.js';
import { exact, int } from './format.js';

const TWO_PI = 2 * Math.PI; // rad/s -> Hz, a unit conversion for display
const FAMILY = { normal: 'normal, redrawn when ≤ 0', lognormal: 'lognormal', uniform: 'uniform, mean ± √3σ', triangular: 'triangular, mean ± √6σ', fixed: 'fixed (the mean)' };
const SAMPLING = { random: 'random (independent samples)', lhs: 'Latin hypercube', sobol: 'Sobol′ (scrambled)' };

/**
 * Fill `container` with the inputs of `cfg` (a complete config), or empty it.
 * @param params  parameterInfo()
 */
export function renderPrintInputs(container, cfg, params, { title = 'Inputs of the results shown' } = {}) {
  if (!cfg) {
    replace(container);
    return;
  }
  const hz = (rad) => Number((rad / TWO_PI).toPrecision(12));
  const rows = params.map((p) => {
    const e = cfg.parameters[p.key];
    return h('tr', {}, h('th', { scope: 'row' }, symbol(p.symbol)), h('td', {}, p.label), h('td', { class: 'num' }, exact(e.mean)), h('td', { class: 'num' }, exact(e.cov)), h('td', {}, p.unit),
      h('td', {}, FAMILY[e.distribution || 'normal'] || e.distribution));
  });
  const [lo, hi] = cfg.band_rad_s;
  replace(container,
    h('h3', {}, title),
    h('div', { class: 'print-columns' },
      h('table', { class: 'summary compact' },
        h('thead', {}, h('tr', {}, ['', 'parameter', 'mean', 'CoV n', 'unit', 'distribution'].map((t) => h('th', { scope: 'col' }, t)))),
        h('tbody', {}, rows)),
      h('table', { class: 'summary compact' }, h('tbody', {},
        [cfg.road.class ? ['Road class', `ISO 8608 class ${cfg.road.class}`] : ['Roughness A_b', `${exact(cfg.road.a_b)} m`], ['Speed v', `${exact(cfg.road.speed)} m/s`],
          ['Rear wheel input', cfg.road.rear_input === 'delayed' ? 'delayed: on the front wheel\'s track' : 'independent (the paper)'],
          ['Seat position x', `${exact(cfg.seat ? cfg.seat.x : 0)} m from the CG`],
          ['Band', `${hz(lo)}–${hz(hi)} Hz (${exact(lo)}–${exact(hi)} rad/s, as the config holds it)`],
          ['Method', cfg.method], ['Samples N', int(cfg.samples)], ['Seed', String(cfg.seed)],
          ['Sampling', SAMPLING[cfg.sampling || 'random']],
          ['Wheelbase', cfg.geometry && cfg.geometry.wheelbase === 'fixed' ? 'fixed: l2 = L − l1 (the CG moves)' : 'free (the paper)'],
          ['Correlations', (cfg.correlation || []).length ? cfg.correlation.map((c) => `${c.a}–${c.b} ρ = ${exact(c.rho)}`).join(', ') : 'none']]
          .map(([k, v]) => h('tr', {}, h('th', { scope: 'row' }, rich(k)), h('td', {}, v)))))));
}

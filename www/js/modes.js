// The animated mode shape of the mean-vehicle section: pick a mode and a
// kind (undamped, with its modal damping, or the exact complex mode), and
// the half car oscillates in it. Every displacement is the core's
// (modeMotion: the frames, the points' phases, the slow-motion factor); this
// file picks the frame for the time shown and maps it to pixels. The
// playing (Play/Pause, Step, the keys, reduced motion, the loop only while on
// screen) is player.js's, shared with the ride.

import { byId, h, s, replace } from './dom.js';
import { sig, message as messageOf } from './format.js';
import { halfCarDrawing } from './plots.js';
import { createPlayer } from './player.js';

/** Frames per period asked of the core, and the most periods of a damped motion before it restarts. */
const FRAMES_PER_PERIOD = 60;
const PERIODS = 12;
const POINT_WORDS = { body_front: 'body front x_s1', body_rear: 'body rear x_s2', front_wheel: 'front wheel x_u1', rear_wheel: 'rear wheel x_u2' };
const KIND_WORDS = {
  undamped: 'undamped, φ cos ωt',
  damped: 'with its modal damping, φ e^(−ζωt) cos ω_d t',
  exact: 'the exact complex damped mode, Re(u e^(λt))',
};

/** @param bindings  the wasm bindings (modeMotion) */
export function createModeAnimation(bindings) {
  const svg = byId('mode-anim-svg');
  const playBtn = byId('mode-play');
  const stepBtn = byId('mode-step');
  const status = byId('mode-status');
  const caption = byId('mode-caption');
  const { car, W, H, GROUND, AMP } = halfCarDrawing;
  let motion = null;
  let config = null;
  let frame = 0;
  let clock = 0; // motion time shown, s
  let moved = null; // the <g> of the displaced car
  const player = createPlayer({
    play: playBtn,
    step: stepBtn,
    surface: svg,
    advance: (seconds) => {
      // Shown time advances at speed / slow_factor of real time; the frames cover one loop.
      clock += (seconds * speed()) / motion.slow_factor;
      const n = Math.floor(clock / motion.dt_s);
      if (n >= motion.frames.length) clock = 0;
      const next = Math.min(n, motion.frames.length - 1) % motion.frames.length;
      if (next !== frame) {
        frame = next;
        draw();
      }
    },
    onStep: (direction) => {
      const n = motion.frames.length;
      frame = (frame + direction + n) % n;
      clock = frame * motion.dt_s;
      draw();
      setStatus(` Stepped to frame ${frame + 1}.`);
    },
    onChange: () => setStatus(),
  });

  const speed = () => Number(byId('mode-speed').value) || 1;

  function setStatus(extra = '') {
    if (!motion) return;
    const m = motion;
    const slow = m.slow_factor === 1 ? 'shown in real time' : `shown ${m.slow_factor}× slower`;
    const rate = speed() === 1 ? '' : ` at ${speed()}× speed`;
    const playing = player.playing;
    status.textContent = `Mode ${m.mode}, ${KIND_WORDS[m.kind]}: f = ${sig(m.frequency_hz, 4)} Hz (period ${sig(m.period_s, 3)} s), ${slow}${rate}`
      + ` (one period takes ${sig(m.shown_period_s / speed(), 3)} s)${m.zeta > 0 ? `, ζ = ${sig(m.zeta, 3)}` : ''}. ${playing ? 'Playing.' : 'Paused.'}${extra}`;
  }

  function draw() {
    if (!motion) return;
    const p = motion.points[frame];
    // points [x_s1, x_s2, x_u1, x_u2] -> car()'s [body front, front wheel, body rear, rear wheel], down positive in SVG.
    const d = [p[0], p[2], p[1], p[3]].map((v) => -v * AMP);
    const g = car(XR, XF, d, 'moved');
    if (moved) moved.replaceWith(g); else svg.append(g);
    moved = g;
    svg.dataset.frame = String(frame);
    byId('mode-frame').textContent = `frame ${frame + 1} of ${motion.frames.length}, t = ${sig(frame * motion.dt_s, 3)} s`;
  }

  const XR = 45;
  const XF = W - 45;

  function base() {
    replace(svg,
      s('title', {}, 'The half car moving in the chosen mode'),
      s('line', { x1: 10, y1: GROUND, x2: W - 10, y2: GROUND, class: 'ground' }),
      car(XR, XF, [0, 0, 0, 0], 'rest'),
      s('text', { x: XR, y: 24, 'text-anchor': 'middle', class: 'label' }, 'rear'),
      s('text', { x: XF, y: 24, 'text-anchor': 'middle', class: 'label' }, 'front'));
    svg.setAttribute('viewBox', `0 0 ${W} ${H}`);
    moved = null;
  }

  function phases() {
    const m = motion;
    replace(byId('mode-phases'), h('table', { class: 'summary compact', id: 'mode-phase-table' },
      h('caption', {}, m.kind === 'exact'
        ? 'Each point of the exact mode: amplitude (largest 1) and phase; the points do not reach their peaks together'
        : 'Each point: amplitude (largest 1) and phase; in a real mode every point is in phase (0°) or opposite (180°)'),
      h('thead', {}, h('tr', {}, ['point', 'amplitude', 'phase (°)'].map((c) => h('th', { scope: 'col' }, c)))),
      h('tbody', {}, m.point_names.map((name, k) => h('tr', { 'data-point': name },
        h('th', { scope: 'row' }, POINT_WORDS[name] || name),
        h('td', { class: 'num', 'data-value': m.amplitude[k] }, sig(m.amplitude[k], 4)),
        h('td', { class: 'num', 'data-value': m.phase_deg[k] }, sig(m.phase_deg[k], 4)))))));
  }

  function load() {
    if (!config) return;
    const mode = Number(byId('mode-pick').value);
    const kind = byId('mode-kind').value;
    try {
      motion = bindings.modeMotion(config, mode, kind, FRAMES_PER_PERIOD, PERIODS);
    } catch (e) {
      motion = null;
      base();
      status.textContent = `Mode ${mode}: ${messageOf(e)}`;
      byId('mode-phases').replaceChildren();
      player.enable(false);
      return;
    }
    frame = 0;
    clock = 0;
    base();
    phases();
    caption.textContent = `The dashed car is at rest; the solid car is displaced by the mode, its largest point by ${AMP} px `
      + '(a mode has no size of its own: the drawing is exaggerated to be seen). Front on the right.'
      + (motion.kind === 'undamped' ? '' : ` The motion restarts when it has decayed to ${sig(motion.final_envelope * 100, 2)} % or after ${PERIODS} periods.`);
    draw();
    player.enable(true);
    player.autoplay();
  }

  for (const id of ['mode-pick', 'mode-kind']) byId(id).addEventListener('change', load);
  byId('mode-speed').addEventListener('change', () => setStatus());

  return {
    /** The mean vehicle of `cfg` (valid) changed: recompute the motion. */
    show(cfg) {
      config = cfg;
      load();
    },
    /** For the tests: the frame shown, whether it plays, the motion. */
    state: () => ({ frame, playing: player.playing, frames: motion ? motion.frames.length : 0, kind: motion && motion.kind }),
    setPlaying: (on) => player.set(on),
  };
}

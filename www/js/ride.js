// The "Ride" view: one road realisation and the half car driving over it
// (simulateRide: the same numbers as `halfcar simulate`), drawn to scale in
// a side view with the vertical displacements enlarged, the traces against
// time, and the running r.m.s. converging to the spectral value. Every
// number is the core's; this file maps them to pixels and runs the clock.

import { h, byId, replace, download, rich } from './dom.js';
import { sig, settingsText, message as messageOf } from './format.js';
import { OKABE_ITO, uPlot, lineWidthFactor } from './plots.js';
import { numberOf, parseNumber } from './state.js';
import { createStaleMark, inputsKey, withRunSettingsOf } from './stale.js';
import { errorText } from './words.js';
import { createPlayer } from './player.js';

/** Points of each running r.m.s. curve. */
const RUNNING_POINTS = 400;
/** The traces plotted, by chart: [title, unit, [[key, label, colour]]]. */
const CHARTS = [
  ['Body and wheels', 'm', [['body', 'body x_s', OKABE_ITO.blue], ['front_wheel', 'front wheel x_u1', OKABE_ITO.orange], ['rear_wheel', 'rear wheel x_u2', OKABE_ITO.green]]],
  ['Seat acceleration', 'm/s²', [['seat_accel', 'seat ẍ_s + x·θ̈', OKABE_ITO.vermillion]]],
];
/** Outputs whose running r.m.s. is drawn against its spectral value. */
const RUNNING = [['seat_accel', 'seat acceleration', 'm/s²'], ['front_suspension', 'front suspension deflection', 'm'], ['rear_tyre', 'rear tyre deflection', 'm']];
/** The table's rows: the outputs `halfcar simulate` reports, in its order. */
const TABLE = [['seat_accel', 'seat acceleration'], ['pitch_accel', 'pitch acceleration'], ['front_suspension', 'front suspension deflection'],
  ['rear_suspension', 'rear suspension deflection'], ['front_tyre', 'front tyre deflection'], ['rear_tyre', 'rear tyre deflection'],
  ['body', 'body bounce'], ['pitch', 'pitch'], ['front_wheel', 'front wheel'], ['rear_wheel', 'rear wheel']];

/**
 * What a ride depends on (or its settings line states): the config but the Calculator's run settings
 * `target` and `limits`, the duration (s; undefined: not a number) and the vehicle; null without a config.
 */
export function rideKey(cfg, duration, vehicle) {
  if (!cfg) return null;
  const { target: _t, limits: _l, ...rest } = cfg;
  return inputsKey([rest, duration === undefined ? null : duration, vehicle]);
}

/** `fn` in a task of its own after the next frame. */
const afterFrame = (fn) => requestAnimationFrame(() => setTimeout(fn, 0));

/** A chart's width in `container` (px): two side by side. */
const chartWidth = (container) => Math.max(300, Math.floor(container.clientWidth / 2) - 24 || 480);

/**
 * The samples (indices, ascending) a chart of `traces` (arrays of `n` samples, plotted together) needs
 * at `columns` columns: in each column's range of samples, the first, the last and each trace's lowest
 * and highest. Their line is the full traces' picture (every peak kept) at a fraction of the points;
 * every value plotted is a sample of the core's. All of them when they fit.
 */
export function envelopeIndices(traces, n, columns) {
  if (n <= 4 * columns) return Int32Array.from({ length: n }, (_, i) => i);
  const out = new Int32Array(columns * (2 + 2 * traces.length));
  let m = 0;
  const pick = [];
  for (let c = 0; c < columns; c += 1) {
    const a = Math.floor((c * n) / columns);
    const b = Math.floor(((c + 1) * n) / columns); // exclusive
    pick.length = 0;
    pick.push(a, b - 1);
    for (const tr of traces) {
      let lo = a;
      let hi = a;
      for (let i = a + 1; i < b; i += 1) {
        const x = tr[i];
        if (x < tr[lo]) lo = i;
        else if (x > tr[hi]) hi = i;
      }
      pick.push(lo, hi);
    }
    pick.sort((x, y) => x - y);
    for (let k = 0; k < pick.length; k += 1) if (k === 0 || pick[k] !== pick[k - 1]) out[m++] = pick[k];
  }
  return out.subarray(0, m);
}

/** The values of `trace` at `indices`. */
function at(trace, indices) {
  const out = new Float64Array(indices.length);
  for (let k = 0; k < indices.length; k += 1) out[k] = trace[indices[k]];
  return out;
}

/** Whether min..max are the ends of `u`'s x data (an automatic range, not a drag's). */
const isDataEnds = (u, min, max) => {
  const x = u.data && u.data[0];
  return !x || !x.length || (min === x[0] && max === x[x.length - 1]);
};

/** A time chart of `series` ([[label, colour, values]]) against `t` (s). */
function timeChart(container, width, title, unit, t, series, { span, refine } = {}) {
  const el = h('div', { class: 'plot-card', role: 'img', 'aria-label': `${title} against time` }, h('h3', {}, title));
  container.append(el);
  // A chart of picked samples (`refine`): zoomed (drag) or reset (double click), it is given the
  // samples of the range shown, in the next frame; its automatic x range is the whole ride (`span`).
  let shown = span;
  let queued = false;
  const hooks = refine ? {
    setScale: [(u, key) => {
      if (key !== 'x' || queued || (u.scales.x.min === shown[0] && u.scales.x.max === shown[1])) return;
      queued = true;
      requestAnimationFrame(() => {
        queued = false;
        shown = [u.scales.x.min, u.scales.x.max];
        // New data, the scales kept; redraw() rebuilds the paths (setData without a reset does not).
        u.setData(refine(shown[0], shown[1], u.width), false);
        u.redraw();
      });
    }],
  } : {};
  return new uPlot({
    width,
    height: 240,
    legend: { show: true, live: false },
    cursor: { drag: { x: true, y: false } },
    // uPlot ranges x from the data's ends (a reset: the whole ride, whatever range the data is of) and
    // from a drag's ends (kept).
    scales: { x: span ? { time: false, range: (u, min, max) => (isDataEnds(u, min, max) ? span : [min, max]) } : { time: false } },
    hooks,
    series: [{ label: 't (s)' }, ...series.map(([label, stroke, dash]) => ({ label, stroke, width: 1.5, dash, points: { show: false } }))],
    axes: [{ label: 't (s)' }, { label: unit, size: 70, values: (u, v) => v.map((x) => sig(x, 3)) }],
  }, [t, ...series.map((s) => s[2])], el);
}

/**
 * @param o.compute     (cfg, duration, dt, vehicle, points) => Promise of the wasm simulateRide's result
 *                      (on a worker: the pool's call)
 * @param o.baseConfig  () => the Calculator's valid config, or null
 * @param o.putInputs   (merge) => void: the Calculator's form gets merge(its config, null while not valid)
 */
export function createRideView({ compute, baseConfig, putInputs = () => {} }) {
  const canvas = byId('ride-canvas');
  const ctx = canvas.getContext('2d');
  const playBtn = byId('ride-play');
  const stepBtn = byId('ride-step');
  const csvBtn = byId('ride-csv');
  const status = byId('ride-status');
  const errEl = byId('ride-err');
  let ride = null; // {r: simulateRide result, cfg}
  let charts = [];
  // The canvas's backing store follows its displayed size × devicePixelRatio, and its text the page's
  // type (projector mode's 22 px included): read when it is laid out anew, not on every frame.
  let size = null; // {w, h, dpr, fontPx} in CSS px
  const measure = () => {
    const w = canvas.clientWidth;
    const fontPx = parseFloat(getComputedStyle(canvas).fontSize) || 16;
    size = w > 0 ? { w, h: canvas.clientHeight, dpr: window.devicePixelRatio || 1, fontPx } : null;
  };
  // Redrawn in the next frame: a new backing store in the observer's callback would lay the page out
  // again in the frame that has just been laid out (the projector toggle's).
  let drawQueued = false;
  const drawSoon = () => {
    if (drawQueued) return;
    drawQueued = true;
    requestAnimationFrame(() => {
      drawQueued = false;
      draw();
    });
  };
  if (typeof ResizeObserver === 'function') new ResizeObserver(() => { measure(); drawSoon(); }).observe(canvas);
  window.addEventListener('resize', () => { measure(); drawSoon(); }); // and projector mode (present.js)
  const legend = h('ul', { id: 'ride-legend', class: 'ride-legend', hidden: '' });
  canvas.after(legend);
  let clock = 0; // simulated time shown, s
  const total = () => ride.r.steps * ride.r.dt; // the ride's length, s
  const player = createPlayer({
    play: playBtn,
    step: stepBtn,
    surface: canvas,
    advance: (seconds) => {
      clock = (clock + seconds * Number(byId('ride-slow').value)) % total();
      draw();
    },
    onStep: (direction) => {
      clock = (clock + 0.1 * direction + total()) % total();
      draw();
    },
  });
  let computeMs = null; // the last simulateRide call's wall time (on the worker, with the messages)
  let rideSeq = 0; // the latest ride asked for
  const durationNow = () => numberOf(byId('ride-duration').value);
  const vehicleNow = () => byId('ride-vehicle').value.trim() || 'mean';
  // The ride shown is of the inputs it was simulated with (its settings line), marked when they differ.
  // Its button puts back the ride's duration, vehicle and inputs, but the Calculator's target and limits (unused here).
  const mark = createStaleMark({
    root: byId('ride-results'),
    banner: byId('ride-stale'),
    current: () => rideKey(baseConfig(), durationNow(), vehicleNow()),
    putBack: {
      button: byId('ride-restore'),
      focus: byId('ride-run'),
      put: ({ cfg, duration, vehicle }) => {
        byId('ride-duration').value = String(duration);
        byId('ride-vehicle').value = vehicle;
        errEl.hidden = true;
        putInputs((cur) => withRunSettingsOf(cfg, cur));
      },
    },
  });

  function writeSettings(cfg) {
    replace(byId('ride-settings'), rich(cfg ? settingsText(cfg, { road: 'speed' }) : 'the inputs are not valid yet'));
  }

  /** The Calculator's inputs changed (`cfg`, null while not valid): the settings line follows them while no ride is shown. */
  function showSettings(cfg) {
    if (!mark.showing) writeSettings(cfg);
    mark.check();
  }

  function fail(text) {
    errEl.textContent = text;
    errEl.hidden = false;
  }

  /**
   * Run the ride of `cfg`; resolves to the document `halfcar simulate --json` prints. No `dt`: the
   * core's step for the band (`halfcar simulate` without --dt), so any valid band has a ride.
   */
  function run(cfg, { duration, dt, vehicle } = {}) {
    errEl.hidden = true;
    const typed = byId('ride-duration').value.trim();
    // The Calculator's number fields' rules (durationNow's too): a decimal comma only where the language writes one.
    const parsed = duration === undefined || duration === null ? parseNumber(typed) : { value: duration };
    const d = parsed.value;
    const v = String(vehicle ?? vehicleNow());
    if (!cfg) {
      fail('The Calculator\'s inputs are not valid: mend them there first.');
      return Promise.reject(new Error('invalid inputs'));
    }
    if (parsed.error) {
      fail(errorText({ field: 'duration', local: parsed.error, text: typed }, { params: [] }));
      return Promise.reject(new Error('bad duration'));
    }
    status.textContent = 'Simulating…';
    // The simulation runs on a worker (the pool's call), so the page keeps drawing; a newer
    // ride supersedes this one (its result is dropped when it arrives).
    const seq = ++rideSeq;
    const t0 = performance.now();
    return compute(cfg, d, dt, v, RUNNING_POINTS).then((r) => {
      if (seq !== rideSeq) return r.doc;
      computeMs = performance.now() - t0;
      show(r, cfg, d, v);
      return r.doc;
    }, (e) => {
      if (seq === rideSeq) {
        fail(messageOf(e));
        status.textContent = 'Not run.';
      }
      throw e;
    });
  }

  /** Show the ride `r` of `cfg`: the table and the side view at once, the charts one per frame. */
  function show(r, cfg, d, v) {
    ride = { r, cfg };
    writeSettings(cfg);
    mark.set(rideKey(cfg, d, v), { cfg, duration: d, vehicle: v });
    clock = 0;
    showTable(r);
    player.enable(true);
    csvBtn.disabled = false;
    status.textContent = `${sig(r.doc.duration, 4)} s in ${r.steps} steps of ${sig(r.dt * 1000, 4)} ms, road seed ${r.doc.seed}, vehicle ${r.doc.vehicle}.`;
    byId('ride-caption').textContent = `Side view to scale along the road; vertical displacements ×${exaggeration()}. `
      + `Wheelbase ${sig(r.l1 + r.l2, 3)} m, CG ${sig(r.l1, 3)} m behind the front axle; the road moves past at ${sig(r.speed, 4)} m/s`
      + `${player.playing || !player.reduced ? '' : ' (paused: your system asks for reduced motion; Play starts it)'}.`;
    showLegend(cfg);
    draw();
    player.autoplay();
    showCharts(r);
  }

  /** What the drawing's symbols are, for this ride's road and seat. */
  function showLegend(cfg) {
    const delayed = cfg.road.rear_input === 'delayed';
    const x = cfg.seat ? cfg.seat.x : 0;
    const seat = x === 0 ? 'above the CG' : `${Math.abs(x)} m ${x > 0 ? 'ahead of' : 'behind'} the CG`;
    const item = (cls, text) => h('li', {}, h('span', { class: `ride-key ${cls}`, 'aria-hidden': 'true' }), ` ${text}`);
    replace(legend,
      item('ride-key-road', delayed ? 'road profile: the front wheel\'s track, which the rear wheel follows (rear wheel on the front\'s track)'
        : 'road profile under the front wheel'),
      delayed ? null : item('ride-key-rear', 'road profile under the rear wheel (dashed: its own, independent track)'),
      item('ride-key-body', 'the body (sprung mass): its bounce and pitch, ×' + exaggeration()),
      item('ride-key-wheel', 'the wheels (unsprung masses) on their tyres'),
      item('ride-key-spring', 'suspension springs (zigzag) and dampers (bars)'),
      item('ride-key-seat', `the seat, ${seat}: where the seat acceleration (top left) is taken`));
    legend.hidden = false;
  }

  function showTable(r) {
    const rows = TABLE.map(([key, label]) => {
      const o = r.doc.outputs[key];
      return h('tr', {},
        h('th', { scope: 'row' }, label),
        h('td', { class: 'num' }, sig(o.rms, 4)),
        h('td', { class: 'num' }, sig(o.spectral_rms, 4)),
        h('td', { class: 'num' }, sig(o.rms / o.spectral_rms, 4)),
        h('td', {}, o.unit));
    });
    // The page's table style (table.summary), as the sweep's and the results' tables.
    replace(byId('ride-table'), h('table', { id: 'ride-rms-table', class: 'summary compact' },
      h('caption', {}, `r.m.s. over the ride and the spectral value of the same vehicle (exact method, band ${sig(r.doc.band_hz[0], 3)}–${sig(r.doc.band_hz[1], 3)} Hz)`),
      h('thead', {}, h('tr', {}, [['output'], ['ride r.m.s.', 'num'], ['spectral r.m.s.', 'num'], ['ratio', 'num'], ['unit']].map(([c, cls]) => h('th', { scope: 'col', class: cls }, c)))),
      h('tbody', {}, rows)));
  }

  /**
   * The five charts, one per animation frame (each is a task of its own, none freezes the page), of the
   * samples each pixel column shows: a trace's 65 536 samples on 600 px cost uPlot ~70 ms of stroking
   * per series, the same picture from its envelope (plotted) ~3 ms. A newer ride stops the old one's.
   */
  function showCharts(r) {
    charts.forEach((c) => c.destroy());
    charts = [];
    const container = byId('ride-plots');
    replace(container);
    const seq = rideSeq;
    let width;
    const n = r.steps;
    /** The chart data of `keys` between t0 and t1 (s) at `columns` columns: the samples they show. */
    const samplesOf = (keys, t0, t1, columns) => {
      const i0 = Math.max(0, Math.floor(t0 / r.dt));
      const i1 = Math.min(n, Math.ceil(t1 / r.dt) + 1);
      const pick = envelopeIndices(keys.map(([key]) => r.traces[key].subarray(i0, i1)), i1 - i0, columns);
      const t = new Float64Array(pick.length);
      for (let k = 0; k < pick.length; k += 1) t[k] = (pick[k] + i0) * r.dt;
      return [t, ...keys.map(([key]) => at(r.traces[key].subarray(i0, i1), pick))];
    };
    const span = [0, (n - 1) * r.dt];
    const jobs = CHARTS.map(([title, unit, keys]) => () => {
      const [t, ...values] = samplesOf(keys, span[0], span[1], width);
      return timeChart(container, width, title, unit, t, keys.map(([, label, colour], k) => [label, colour, values[k]]),
        { span, refine: (t0, t1, columns) => samplesOf(keys, t0, t1, columns) });
    });
    for (const [key, label, unit] of RUNNING) {
      jobs.push(() => {
        const run = r.running[key];
        const spectral = new Float64Array(run.t.length).fill(r.doc.outputs[key].spectral_rms);
        return timeChart(container, width, `Running r.m.s.: ${label}`, unit, run.t,
          [['over the ride so far', OKABE_ITO.blue, run.rms], ['spectral value', OKABE_ITO.black, spectral, [6, 4]]]);
      });
    }
    // Each in a task after the next frame: the table and the side view are painted first.
    const next = () => {
      if (seq !== rideSeq || !jobs.length) return;
      if (width === undefined) width = chartWidth(container);
      charts.push(jobs.shift()());
      if (jobs.length) afterFrame(next);
    };
    afterFrame(next);
  }

  const exaggeration = () => Number(byId('ride-exag').value) || 10;

  /** The side view at the current clock: the road under and around the car, the car on it. */
  function draw() {
    if (!size) measure();
    if (!size) return; // not laid out (its view hidden): drawn when shown
    const { dpr, fontPx } = size;
    const W = Math.round(size.w * dpr);
    const H = Math.round(size.h * dpr);
    if (canvas.width !== W || canvas.height !== H) {
      canvas.width = W;
      canvas.height = H;
    }
    canvas.dataset.fontPx = String(fontPx);
    ctx.clearRect(0, 0, W, H);
    if (!ride) return;
    const u = dpr; // backing pixels per CSS pixel: the drawing's fixed sizes are in CSS pixels
    const { r } = ride;
    const L = r.l1 + r.l2;
    // Pixels per metre: the wheelbase over 45 % of the width, unless the car (1.6 m from
    // the ground to the body, plus its motion) would not fit the height.
    const ppm = Math.min((W * 0.45) / L, (H * 0.55) / 1.6);
    const k = exaggeration() * ppm; // pixels per metre of displacement
    const xFront = W * 0.68;
    const xRear = xFront - L * ppm;
    const ground = H * 0.78;
    const n = Math.floor(clock / r.dt) % r.steps;
    const step = r.speed * r.dt; // metres of road per sample
    const roadAt = (track, metresAhead) => {
      // The front wheel is at road sample n; a point d metres ahead reaches it d/v later.
      const i = Math.round(n + metresAhead / step);
      return track[((i % r.steps) + r.steps) % r.steps];
    };
    // The road: the front wheel's track (the rear's too when delayed), the rear's own dashed.
    const delayed = ride.cfg.road.rear_input === 'delayed';
    const tracks = delayed ? [[r.road_front, OKABE_ITO.black, []]] : [[r.road_front, OKABE_ITO.black, []], [r.road_rear, '#888', [5, 4]]];
    for (const [track, colour, dash] of tracks) {
      ctx.beginPath();
      ctx.strokeStyle = colour;
      ctx.setLineDash(dash.map((d) => d * u));
      ctx.lineWidth = 2 * u * lineWidthFactor();
      for (let x = 0; x <= W; x += 2) {
        const y = ground - k * (track === r.road_rear ? roadAt(track, (x - xRear) / ppm) : roadAt(track, (x - xFront) / ppm));
        if (x === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
      }
      ctx.stroke();
    }
    ctx.setLineDash([]);
    const tr = r.traces;
    const wheelR = 0.32 * ppm;
    const wheelY = (xu) => ground - wheelR - k * xu;
    const yf = wheelY(tr.front_wheel[n]);
    const yr = wheelY(tr.rear_wheel[n]);
    // Body: x_s at the CG, pitch θ (nose up positive): the ends at x_s + l1θ (front), x_s − l2θ (rear).
    const bodyY = ground - 1.25 * ppm;
    const xs = tr.body[n];
    const th = tr.pitch[n];
    const yBodyF = bodyY - k * (xs + r.l1 * th);
    const yBodyR = bodyY - k * (xs - r.l2 * th);
    ctx.lineCap = 'round';
    // Suspension springs (zigzag) and dampers between the body's ends and the wheels.
    for (const [x, yTop, yBottom] of [[xFront, yBodyF, yf], [xRear, yBodyR, yr]]) {
      ctx.strokeStyle = '#555';
      ctx.lineWidth = 2 * u * lineWidthFactor();
      ctx.beginPath();
      const zig = 8;
      for (let i = 0; i <= zig; i += 1) {
        const y = yTop + ((yBottom - yTop) * i) / zig;
        const dx = i === 0 || i === zig ? 0 : (i % 2 ? 8 : -8) * u;
        if (i === 0) ctx.moveTo(x - 14 * u + dx, y); else ctx.lineTo(x - 14 * u + dx, y);
      }
      ctx.stroke();
      ctx.fillStyle = '#999';
      const mid = (yTop + yBottom) / 2;
      ctx.fillRect(x + 8 * u, Math.min(yTop, mid), 8 * u, Math.abs(mid - yTop));
      ctx.fillRect(x + 6 * u, mid, 12 * u, Math.max(2 * u, Math.abs(yBottom - mid) - 4 * u));
    }
    // Wheels.
    for (const [x, y] of [[xFront, yf], [xRear, yr]]) {
      ctx.beginPath();
      ctx.fillStyle = '#333';
      ctx.arc(x, y, wheelR, 0, 2 * Math.PI);
      ctx.fill();
    }
    // Body.
    ctx.strokeStyle = OKABE_ITO.blue;
    ctx.lineWidth = Math.min(14 * u, 0.2 * ppm) * lineWidthFactor();
    ctx.beginPath();
    ctx.moveTo(xRear - 0.3 * ppm, yBodyR - (yBodyF - yBodyR) * (0.3 / L));
    ctx.lineTo(xFront + 0.3 * ppm, yBodyF + (yBodyF - yBodyR) * (0.3 / L));
    ctx.stroke();
    // Seat marker at x (positive forward of the CG).
    const xCg = xFront - r.l1 * ppm;
    const xSeat = xCg + (ride.cfg.seat ? ride.cfg.seat.x : 0) * ppm;
    const ySeat = yBodyR + (yBodyF - yBodyR) * ((xSeat - xRear) / (xFront - xRear));
    ctx.fillStyle = OKABE_ITO.vermillion;
    ctx.beginPath();
    ctx.arc(xSeat, ySeat - 12 * u, 6 * u, 0, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = '#222';
    ctx.font = `${fontPx * u}px system-ui, sans-serif`;
    ctx.fillText(`t = ${clock.toFixed(2)} s   seat ${sig(tr.seat_accel[n], 3)} m/s²`, 8 * u, 1.3 * fontPx * u);
  }

  byId('ride-run').addEventListener('click', () => run(baseConfig()).catch(() => { /* shown beside the inputs */ }));
  byId('ride-exag').addEventListener('change', () => {
    if (ride) showLegend(ride.cfg);
    draw();
  });
  for (const id of ['ride-duration', 'ride-vehicle']) byId(id).addEventListener('input', () => mark.check());
  csvBtn.addEventListener('click', () => {
    if (!ride) return;
    const { r } = ride;
    const keys = Object.keys(r.traces);
    const lines = [['t_s', 'road_front_m', 'road_rear_m', ...keys].join(',')];
    for (let i = 0; i < r.steps; i += 1) {
      lines.push([i * r.dt, r.road_front[i], r.road_rear[i], ...keys.map((key) => r.traces[key][i])].join(','));
    }
    download('halfcar-ride.csv', lines.join('\n'), 'text/csv');
  });

  return {
    showSettings,
    run,
    /** Intervals between the frames drawn while playing (ms), how many exceeded 1.5 frames of 60 Hz, and the last ride's compute time (ms). */
    frameStats: () => {
      const frames = player.intervals();
      return { frames: frames.length, dropped: frames.filter((f) => f > 25).length, intervals: frames, computeMs };
    },
    setPlaying: (on) => player.set(on),
    get playing() { return player.playing; },
  };
}

// One animation player, shared by the mode animation (modes.js) and the ride
// playback (ride.js): the Play/Pause button (aria-pressed), the Step button,
// the requestAnimationFrame loop (one at a time, only while the drawing is on
// screen), prefers-reduced-motion (nothing starts by itself; Play still
// works) and the keyboard on the drawing (Space or K: play/pause; → and ←:
// step). What a frame shows is the caller's: the player hands it the real
// time elapsed.

const reducedMotion = () => typeof matchMedia === 'function' && matchMedia('(prefers-reduced-motion: reduce)').matches;

/** Frame intervals kept for frameStats (the most recent). */
const KEEP = 1000;

/**
 * @param o.play     the Play/Pause button
 * @param o.step     the Step button
 * @param o.surface  the drawing (canvas or svg): watched for being on screen, focusable, takes the keys
 * @param o.advance  (seconds) => void: real time passed since the last frame while playing; draw
 * @param o.onStep   (direction: 1 | -1) => void: one step forward or back (the player is paused first)
 * @param o.onChange (playing) => void: after every play/pause
 */
export function createPlayer({ play, step, surface, advance, onStep, onChange = () => {} }) {
  const reduced = reducedMotion();
  let enabled = false;
  let playing = false;
  let userPaused = reduced; // reduced motion: still until Play
  let looping = false;
  let last = null;
  let visible = true;
  let intervals = [];

  if (typeof IntersectionObserver === 'function') {
    new IntersectionObserver((entries) => {
      visible = entries.some((e) => e.isIntersecting);
      if (visible && playing && !looping) loop();
    }).observe(surface);
  }

  function loop() {
    looping = true;
    last = null;
    requestAnimationFrame(tick);
  }

  function tick(now) {
    if (!playing || !visible) {
      looping = false;
      return;
    }
    if (last !== null) {
      const ms = now - last;
      intervals.push(ms);
      if (intervals.length > 2 * KEEP) intervals = intervals.slice(-KEEP);
      advance(ms / 1000);
    }
    last = now;
    requestAnimationFrame(tick);
  }

  function set(on) {
    const was = playing;
    playing = Boolean(on && enabled);
    play.textContent = playing ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(playing));
    if (playing && !was && !looping) loop();
    onChange(playing);
  }

  /** A user's choice: kept for autoplay. */
  function choose(on) {
    userPaused = !on;
    set(on);
  }

  function stepBy(direction) {
    if (!enabled) return;
    choose(false);
    onStep(direction);
  }

  play.addEventListener('click', () => choose(!playing));
  step.addEventListener('click', () => stepBy(1));
  if (!surface.hasAttribute('tabindex')) surface.setAttribute('tabindex', '0');
  surface.setAttribute('aria-keyshortcuts', 'Space K ArrowRight ArrowLeft');
  surface.addEventListener('keydown', (ev) => {
    if (ev.altKey || ev.ctrlKey || ev.metaKey) return;
    if (ev.key === ' ' || ev.key === 'k' || ev.key === 'K') choose(!playing);
    else if (ev.key === 'ArrowRight') stepBy(1);
    else if (ev.key === 'ArrowLeft') stepBy(-1);
    else return;
    ev.preventDefault();
  });

  return {
    /** Whether there is something to play (the buttons follow); off pauses. */
    enable(on) {
      enabled = Boolean(on);
      play.disabled = !enabled;
      step.disabled = !enabled;
      if (!enabled) set(false);
    },
    /** Something new to show: play it unless the user paused (or the system asks for reduced motion). */
    autoplay() { set(!userPaused); },
    /** Play or pause as the user would (the tests' hooks). */
    set: choose,
    get playing() { return playing; },
    get reduced() { return reduced; },
    /** Intervals between the frames drawn while playing, ms (the most recent). */
    intervals: () => intervals.slice(),
  };
}

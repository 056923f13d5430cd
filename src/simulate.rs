//! A ride in the time domain: one road realisation from the run's road PSD,
//! and the equations of motion (eq. 8, in `z = [x_s, θ, x_u1, x_u2]`)
//! integrated over it, for one vehicle.
//!
//! **Road.** A sum of cosines on the grid `ω_k = kΔω`, `Δω = 2π/(N·Δt)`,
//! over the run's band `[a, b]`: `x_r1(t) = Σ_k A_k cos(ω_k t + φ_k)` with
//! `A_k = 2√(∫_{bin k} S dω)` (bin k: `[ω_k ∓ Δω/2] ∩ [a, b]`, S = A_b v/ω²
//! integrated in closed form) and independent uniform phases φ_k, so that its
//! mean square `Σ_k A_k²/2` is the band's `2∫_a^b S dω` exactly (the
//! two-sided S of eq. 9 over both signs of ω, as the spectral mean squares
//! count it; `shared/ride/standards.md` §1 warns of the `√(GΔn)` amplitude
//! that halves the variance). The rear wheel runs on the
//! front's track, `X₂(ω_k) = X₁(ω_k)e^{−iω_kτ}` (exactly the delay of the
//! N·Δt-periodic road), or on its own phases for independent inputs. The
//! samples `x_r(nΔt)` are one inverse FFT of length N, a power of two, and the
//! ride is one period of the road: `Δt = duration/N`, at or below the step
//! asked for. Over a whole period the cosines are orthogonal, so a response's
//! time-domain mean square is `Σ_k |T(ω_k)|² A_k²/2` whatever the phases:
//! the midpoint rule of the spectral value on the grid Δω (plus the hold's
//! error below); a shorter window fluctuates around it. Phases come from two streams of the run's seed that no
//! sample uses, so the same seed gives the same road.
//!
//! **Integrator.** `s = [z, ż]`, `ṡ = A s + B u`, `u = [x_r1, x_r2]`, with
//! `A = [[0, I], [−M⁻¹K, −M⁻¹C]]`, `B = [[0], [M⁻¹f₁, M⁻¹f₂]]`. Over a step the
//! road is taken linear between its samples (first-order hold), and the step
//! is then exact: `s_{n+1} = Φ s_n + Γ₀ u_n + Γ₁ (u_{n+1} − u_n)` with
//! `Φ = e^{AΔt}`, `Γ₀ = ∫₀^Δt e^{Aσ} dσ B`, `Γ₁ = ∫₀^Δt e^{A(Δt−σ)} σ/Δt dσ B`,
//! all three from one exponential of the block matrix
//! `Δt·[[A, B, 0], [0, 0, I/Δt], [0, 0, 0]]` (Van Loan 1978). The hold's only
//! error is the road's between samples: a component of frequency ω passes
//! with gain `sinc²(ωΔt/2) ≈ 1 − (ωΔt)²/12` (3e-4 at 10 Hz and 1 kHz; 2 % at
//! 80 Hz, where the responses have little of their power).
//!
//! **Start.** The state at t = 0 is the stationary one, the sum over the road's
//! components of `Re{R(ω_k)(f₁X₁ + f₂X₂)}` (and iω_k times it for ż), with the
//! receptance `R(ω) = (K − ω²M + iωC)⁻¹`, so the run has no start-up transient
//! and its running r.m.s. converges from the first second.
//!
//! The spectral figures beside the time-domain ones are the exact method's
//! (the integrator solves eq. 8 itself, with its full damping matrix).

use crate::error::{Error, Num, Result};
use crate::model::SystemMatrices;
use crate::numerics::{cis, solve4, Complex};
use crate::params::{Param, ParamValues};
use crate::ride::Seat;
use crate::road::{Band, RearInput, Road};
use crate::spectral::{Method, Options, Response, ResponseAnalysis};
use crate::stream::SampleStreams;
use nalgebra::{Matrix4, SMatrix, SVector, Vector4};
use serde::Serialize;
use std::f64::consts::PI;

/// Stream numbers of the road's phases (front, rear): beyond any sample's index.
const ROAD_STREAMS: [u64; 2] = [u64::MAX - 1, u64::MAX - 2];
/// Longest simulated ride, s.
pub const MAX_DURATION_S: f64 = 3600.0;
/// Most time steps of one simulation.
pub const MAX_STEPS: usize = 1 << 22;
/// Time step asked for by default, s (less for a band above 250 Hz: [`default_dt_s`]).
pub const DEFAULT_DT_S: f64 = 1e-3;

/// The traces a simulation records, in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trace {
    /// Body bounce x_s at the CG, m.
    Body,
    /// Pitch θ, rad.
    Pitch,
    /// Front wheel x_u1, m.
    FrontWheel,
    /// Rear wheel x_u2, m.
    RearWheel,
    /// Seat vertical acceleration ẍ_s + x·θ̈, m/s².
    SeatAccel,
    /// Pitch acceleration θ̈, rad/s².
    PitchAccel,
    /// Front suspension deflection x_s + l1θ − x_u1, m.
    FrontSuspension,
    /// Rear suspension deflection x_s − l2θ − x_u2, m.
    RearSuspension,
    /// Front tyre deflection x_u1 − x_r1, m.
    FrontTyre,
    /// Rear tyre deflection x_u2 − x_r2, m.
    RearTyre,
}

impl Trace {
    /// Every trace, in recording order.
    pub const ALL: [Trace; 10] = [
        Trace::Body,
        Trace::Pitch,
        Trace::FrontWheel,
        Trace::RearWheel,
        Trace::SeatAccel,
        Trace::PitchAccel,
        Trace::FrontSuspension,
        Trace::RearSuspension,
        Trace::FrontTyre,
        Trace::RearTyre,
    ];

    /// Its key (the spectral output's name) and unit.
    pub fn key_unit(self) -> (&'static str, &'static str) {
        match self {
            Trace::Body => ("body", "m"),
            Trace::Pitch => ("pitch", "rad"),
            Trace::FrontWheel => ("front_wheel", "m"),
            Trace::RearWheel => ("rear_wheel", "m"),
            Trace::SeatAccel => ("seat_accel", "m/s²"),
            Trace::PitchAccel => ("pitch_accel", "rad/s²"),
            Trace::FrontSuspension => ("front_suspension", "m"),
            Trace::RearSuspension => ("rear_suspension", "m"),
            Trace::FrontTyre => ("front_tyre", "m"),
            Trace::RearTyre => ("rear_tyre", "m"),
        }
    }

    /// The spectral output with the same meaning.
    pub fn response(self) -> Response {
        match self {
            Trace::Body => Response::Body,
            Trace::Pitch => Response::Pitch,
            Trace::FrontWheel => Response::FrontWheel,
            Trace::RearWheel => Response::RearWheel,
            Trace::SeatAccel => Response::SeatAccel,
            Trace::PitchAccel => Response::PitchAccel,
            Trace::FrontSuspension => Response::FrontSuspension,
            Trace::RearSuspension => Response::RearSuspension,
            Trace::FrontTyre => Response::FrontTyre,
            Trace::RearTyre => Response::RearTyre,
        }
    }
}

/// What to simulate: one vehicle on one road realisation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimSpec {
    /// The vehicle.
    pub vehicle: ParamValues,
    /// Road roughness, speed and rear input.
    pub road: Road,
    /// The band the road is limited to (and the spectral figures' band).
    pub band: Band,
    /// Seat position.
    pub seat: Seat,
    /// Seed of the road's phases.
    pub seed: u64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Time step, s.
    pub dt_s: f64,
}

/// A simulated ride: the road under each wheel and the traces, sampled every
/// `dt_s` over one period of the road (so its mean squares are the
/// realisation's exactly: with random phases and fixed amplitudes they do not
/// depend on the seed, only a shorter window's do).
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Time step used, s: `duration/N` with N the power of two of steps at or
    /// below the step asked for (the road is N-periodic).
    pub dt_s: f64,
    /// Steps recorded (the samples at t = 0, Δt, …, (steps − 1)Δt).
    pub steps: usize,
    /// Road displacement under the front and the rear wheel, m.
    pub road: [Vec<f64>; 2],
    /// The traces in [`Trace::ALL`] order.
    pub traces: Vec<Vec<f64>>,
    /// The exact method's band r.m.s. of each trace's output (same vehicle, road and band).
    pub spectral_rms: Vec<f64>,
}

impl Simulation {
    /// Root mean square of trace `t` over the whole ride.
    pub fn rms(&self, t: Trace) -> f64 {
        let x = &self.traces[t as usize];
        (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
    }

    /// The running r.m.s. of trace `t` at `points` evenly spaced times (the
    /// last is the whole ride's): `(time_s, rms)` pairs.
    pub fn running_rms(&self, t: Trace, points: usize) -> Vec<(f64, f64)> {
        let x = &self.traces[t as usize];
        let points = points.clamp(1, x.len());
        let mut out = Vec::with_capacity(points);
        let mut sum = 0.0;
        let mut next = 1;
        for (n, v) in x.iter().enumerate() {
            sum += v * v;
            let count = n + 1;
            if count * points >= next * x.len() {
                out.push((n as f64 * self.dt_s, (sum / count as f64).sqrt()));
                next += 1;
            }
        }
        out
    }
}

impl SimSpec {
    /// Every rule the spec breaks, each naming the input to change: a
    /// duration of at least four periods of the band's lower edge (so the
    /// road's grid, Δω = 2π/duration, has its bottom octave) and at most
    /// [`MAX_DURATION_S`], a step that resolves the band's upper edge
    /// (Δt ≤ 1/(4 f_hi): four samples per its period), and at most
    /// [`MAX_STEPS`] steps. A band for which no duration passes (its lower
    /// edge needs more than the longest ride, or its two edges together more
    /// than the most steps) is the band's error, not the duration's. Bounds
    /// are stated rounded inwards to four digits, so that the value shown passes.
    pub fn errors(&self) -> Vec<Error> {
        let mut e = Vec::new();
        let (lo, hi) = (self.band.lo_rad_s(), self.band.hi_rad_s());
        let [f_lo, f_hi] = self.band.hz();
        let edges = format!("[{}, {}]", Num(lo), Num(hi));
        let shortest = 4.0 / f_lo;
        let dt_max = 0.25 / f_hi;
        let longest = MAX_DURATION_S.min(MAX_STEPS as f64 * dt_max);
        if shortest > MAX_DURATION_S {
            e.push(Error::invalid(
                "band_rad_s",
                edges,
                format!(
                    "the band's lower edge, {} rad/s ({} Hz), needs a ride of at least {} s (four of its periods), \
                     longer than the longest ride, {} s: raise the lower edge to at least {} rad/s ({} Hz)",
                    Num(lo),
                    Num(round4(f_lo, false)),
                    Num(round4(shortest, true)),
                    Num(MAX_DURATION_S),
                    Num(round4(2.0 * PI * 4.0 / MAX_DURATION_S, true)),
                    Num(round4(4.0 / MAX_DURATION_S, true)),
                ),
            ));
            return e;
        }
        if shortest > longest {
            e.push(Error::invalid(
                "band_rad_s",
                edges,
                format!(
                    "too wide for a ride: its lower edge ({} Hz) needs at least {} s of road, its upper edge ({} Hz) \
                     steps of at most {} s, more than {MAX_STEPS} steps together: raise the lower edge or lower the upper edge",
                    Num(round4(f_lo, false)),
                    Num(round4(shortest, true)),
                    Num(round4(f_hi, true)),
                    Num(round4(dt_max, false)),
                ),
            ));
            return e;
        }
        if !(self.duration_s.is_finite() && self.duration_s >= shortest && self.duration_s <= longest) {
            let top = if longest < MAX_DURATION_S {
                format!(
                    "{MAX_STEPS} steps of the {} s the band's upper edge ({} Hz) allows",
                    Num(round4(dt_max, false)),
                    Num(round4(f_hi, true))
                )
            } else {
                "the longest ride".to_string()
            };
            e.push(Error::invalid(
                "duration",
                Num(self.duration_s),
                format!(
                    "must be in [{}, {}] s: at least four periods of the band's lower edge ({} Hz), at most {top}",
                    Num(round4(shortest, true)),
                    Num(round4(longest, false)),
                    Num(round4(f_lo, false)),
                ),
            ));
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0) {
            e.push(Error::invalid("dt", Num(self.dt_s), "must be a number > 0 s"));
        } else if self.dt_s > dt_max {
            e.push(Error::invalid(
                "dt",
                Num(self.dt_s),
                format!(
                    "must be ≤ {} s: four steps per period of the band's upper edge, {} Hz",
                    Num(round4(dt_max, false)),
                    Num(round4(f_hi, true))
                ),
            ));
        } else if e.is_empty() && self.duration_s / self.dt_s > MAX_STEPS as f64 {
            e.push(Error::invalid(
                "dt",
                Num(self.dt_s),
                format!(
                    "too small for a ride of {} s: at most {MAX_STEPS} steps, so at least {} s (or a shorter duration)",
                    Num(self.duration_s),
                    Num(round4(self.duration_s / MAX_STEPS as f64, true))
                ),
            ));
        }
        e
    }

    /// Simulate (module doc).
    pub fn run(&self) -> Result<Simulation> {
        if let Some(e) = self.errors().into_iter().next() {
            return Err(e);
        }
        // One period of the road: N = 2^m steps of Δt = duration/N ≤ the step asked for.
        let steps = ((self.duration_s / self.dt_s).ceil() as usize).max(2).next_power_of_two();
        let dt = self.duration_s / steps as f64;
        let sys = SystemMatrices::new(&self.vehicle);
        let wheelbase = self.vehicle.get(Param::L1) + self.vehicle.get(Param::L2);
        let (spectra, d_omega) = road_spectra(&self.road, &self.band, self.seed, steps, dt, wheelbase);
        let road = inverse_fft_pair(&spectra[0], &spectra[1], steps);
        let step = Stepper::new(&sys, dt)?;
        let mut s = stationary_state(&sys, &spectra, d_omega);
        let (l1, l2, x_seat) = (self.vehicle.get(Param::L1), self.vehicle.get(Param::L2), self.seat.x_m);
        let mut traces = vec![vec![0.0; steps]; Trace::ALL.len()];
        for n in 0..steps {
            let u = [road[0][n], road[1][n]];
            let acc = step.acceleration(&s, u);
            let (xs, th, xu1, xu2) = (s[0], s[1], s[2], s[3]);
            let values = [
                xs,
                th,
                xu1,
                xu2,
                acc[0] + x_seat * acc[1],
                acc[1],
                xs + l1 * th - xu1,
                xs - l2 * th - xu2,
                xu1 - u[0],
                xu2 - u[1],
            ];
            for (t, v) in traces.iter_mut().zip(values) {
                t[n] = v;
            }
            if n + 1 < steps {
                s = step.advance(&s, u, [road[0][n + 1], road[1][n + 1]]);
            }
        }
        if traces.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::numerical("simulate", "a trace is not finite"));
        }
        let options = Options { damped_modes: false, seat: self.seat };
        let spectral = ResponseAnalysis::with_options(&self.vehicle, &self.road, &self.band, Method::Exact, &options)?;
        let spectral_rms = Trace::ALL.iter().map(|t| spectral.mean_square[t.response() as usize].sqrt()).collect();
        Ok(Simulation { dt_s: dt, steps, road, traces, spectral_rms })
    }
}

/// The road's complex amplitudes `X_i[k]` (front, rear) on the grid `kΔω`,
/// `Δω = 2π/(NΔt)`, k < N, of an inverse FFT of length N:
/// `x_ri(nΔt) = Re Σ_k X_i[k] e^{2πikn/N}` (module doc). Returns `(X, Δω)`.
// k is a frequency and indexes two arrays at once.
#[allow(clippy::needless_range_loop)]
fn road_spectra(
    road: &Road,
    band: &Band,
    seed: u64,
    n: usize,
    dt_s: f64,
    wheelbase_m: f64,
) -> ([Vec<Complex>; 2], f64) {
    let d_omega = 2.0 * PI / (n as f64 * dt_s);
    let streams = SampleStreams::new(seed);
    let mut phase = ROAD_STREAMS.map(|i| streams.stream(i));
    let zero = Complex::new(0.0, 0.0);
    let mut x = [vec![zero; n], vec![zero; n]];
    let (a, b) = (band.lo_rad_s(), band.hi_rad_s());
    let k_lo = ((a / d_omega + 0.5).floor() as usize).max(1);
    let k_hi = ((b / d_omega + 0.5).floor() as usize).min(n / 2 - 1);
    let tau = road.delay_s(wheelbase_m);
    for k in k_lo..=k_hi {
        let omega = k as f64 * d_omega;
        // The bin's share of the band: 2∫ S dω over [ω_k ∓ Δω/2] ∩ [a, b], S = A_b v/ω².
        let (lo, hi) = ((omega - 0.5 * d_omega).max(a), (omega + 0.5 * d_omega).min(b));
        if hi <= lo {
            continue;
        }
        let amplitude = 2.0 * (road.velocity_psd() * (1.0 / lo - 1.0 / hi)).sqrt();
        let front = cis(2.0 * PI * phase[0].next_f64()) * amplitude;
        // Drawn in both modes, so the front road is the same whichever the rear input.
        let own = cis(2.0 * PI * phase[1].next_f64()) * amplitude;
        x[0][k] = front;
        x[1][k] = match (road.rear_input, tau) {
            (RearInput::Delayed, Some(tau)) => front * cis(-omega * tau),
            _ => own,
        };
    }
    (x, d_omega)
}

/// `e^{2πik/N}` for k < N/2 from libm's cos and sin on the first octant only:
/// the rest by the exact symmetries (swapping and negating cos and sin).
fn twiddles(n: usize) -> Vec<Complex> {
    let mut w = vec![Complex::new(0.0, 0.0); n / 2];
    let eighth = n / 8;
    for k in 0..n / 2 {
        w[k] = if n < 8 || k <= eighth {
            cis(2.0 * PI * k as f64 / n as f64)
        } else if k <= 2 * eighth {
            // angle π/2 − φ with φ = 2π(N/4 − k)/N: (sin φ, cos φ)
            let c = w[2 * eighth - k];
            Complex::new(c.im, c.re)
        } else {
            // angle π/2 + φ, φ = 2π(k − N/4)/N: (−sin φ, cos φ)
            let c = w[k - 2 * eighth];
            Complex::new(-c.im, c.re)
        };
    }
    w
}

/// `(Re Σ_k X₁[k] e^{2πikn/N}, Re Σ_k X₂[k] e^{2πikn/N})` for n < N by one
/// complex radix-2 FFT: each one-sided spectrum (X[0] = 0, X[k] = 0 from N/2
/// on) is extended to the Hermitian `Y[k] = X[k]/2`, `Y[N−k] = conj(X[k])/2`,
/// whose transform is real, and `Y₁ + iY₂` transforms to `y₁ + iy₂`.
/// Written here rather than taken from a crate because its twiddle factors
/// must come from libm (the house rule that keeps native and wasm
/// bit-identical); FFT crates compute them with the platform's `sin`/`cos`.
fn inverse_fft_pair(x1: &[Complex], x2: &[Complex], n: usize) -> [Vec<f64>; 2] {
    debug_assert!(n.is_power_of_two() && x1.len() == n && x2.len() == n);
    let i = Complex::new(0.0, 1.0);
    let mut y = vec![Complex::new(0.0, 0.0); n];
    for k in 1..n / 2 {
        let (a, b) = (x1[k] * 0.5, x2[k] * 0.5);
        y[k] = a + i * b;
        y[n - k] = a.conj() + i * b.conj();
    }
    let bits = n.trailing_zeros();
    let mut a: Vec<Complex> =
        if n == 1 { y } else { (0..n).map(|j| y[j.reverse_bits() >> (usize::BITS - bits)]).collect() };
    let w = twiddles(n);
    let mut len = 2;
    while len <= n {
        let (half, stride) = (len / 2, n / len);
        for block in a.chunks_exact_mut(len) {
            let (lo, hi) = block.split_at_mut(half);
            for (j, (p, q)) in lo.iter_mut().zip(hi.iter_mut()).enumerate() {
                let t = *q * w[j * stride];
                *q = *p - t;
                *p += t;
            }
        }
        len *= 2;
    }
    [a.iter().map(|c| c.re).collect(), a.iter().map(|c| c.im).collect()]
}

/// The stationary state at t = 0: `z = Re Σ_k R(ω_k)(f₁X₁[k] + f₂X₂[k])`,
/// `ż = Re Σ_k iω_k R(ω_k)(…)` (module doc).
#[allow(clippy::needless_range_loop)] // k is a frequency and indexes both wheels' arrays
fn stationary_state(sys: &SystemMatrices, x: &[Vec<Complex>; 2], d_omega: f64) -> SVector<f64, 8> {
    let mut s = SVector::<f64, 8>::zeros();
    let m = Matrix4::from_diagonal(&sys.mass_diag);
    for k in 0..x[0].len() {
        if x[0][k] == Complex::new(0.0, 0.0) && x[1][k] == Complex::new(0.0, 0.0) {
            continue;
        }
        let omega = k as f64 * d_omega;
        let dynamic = sys.stiffness.map(|v| Complex::new(v, 0.0)) - m.map(|v| Complex::new(omega * omega * v, 0.0))
            + sys.damping.map(|v| Complex::new(0.0, omega * v));
        let force: Vector4<Complex> = sys.road_force[0].map(|v| x[0][k] * v) + sys.road_force[1].map(|v| x[1][k] * v);
        if let Some(z) = solve4(&dynamic, &force) {
            for i in 0..4 {
                s[i] += z[i].re;
                s[4 + i] += (Complex::new(0.0, omega) * z[i]).re;
            }
        }
    }
    s
}

/// The exact first-order-hold step of the module doc, and the accelerations.
#[derive(Debug, Clone)]
struct Stepper {
    phi: SMatrix<f64, 8, 8>,
    gamma0: SMatrix<f64, 8, 2>,
    gamma1: SMatrix<f64, 8, 2>,
    /// `M⁻¹K`, `M⁻¹C`, `M⁻¹f_i`: z̈ = −M⁻¹K z − M⁻¹C ż + Σ M⁻¹f_i u_i.
    mk: Matrix4<f64>,
    mc: Matrix4<f64>,
    mf: [Vector4<f64>; 2],
}

impl Stepper {
    fn new(sys: &SystemMatrices, dt: f64) -> Result<Self> {
        let inv_m = sys.mass_diag.map(|m| 1.0 / m);
        let mk = Matrix4::from_fn(|i, j| inv_m[i] * sys.stiffness[(i, j)]);
        let mc = Matrix4::from_fn(|i, j| inv_m[i] * sys.damping[(i, j)]);
        let mf = sys.road_force.map(|f| f.component_mul(&inv_m));
        Self::from_state_space(&mk, &mc, &mf, dt).map(|(phi, gamma0, gamma1)| Stepper {
            phi,
            gamma0,
            gamma1,
            mk,
            mc,
            mf,
        })
    }

    /// Φ, Γ₀, Γ₁ from `z̈ = −mk z − mc ż + Σ mf_i u_i` (Van Loan's block exponential).
    #[allow(clippy::type_complexity)]
    fn from_state_space(
        mk: &Matrix4<f64>,
        mc: &Matrix4<f64>,
        mf: &[Vector4<f64>; 2],
        dt: f64,
    ) -> Result<(SMatrix<f64, 8, 8>, SMatrix<f64, 8, 2>, SMatrix<f64, 8, 2>)> {
        // Static, not dynamic: nalgebra multiplies dynamic matrices above 5 × 5 with
        // matrixmultiply, whose runtime-chosen FMA kernels would break native = wasm.
        let mut big = SMatrix::<f64, 12, 12>::zeros();
        for i in 0..4 {
            big[(i, 4 + i)] = dt;
            for j in 0..4 {
                big[(4 + i, j)] = -mk[(i, j)] * dt;
                big[(4 + i, 4 + j)] = -mc[(i, j)] * dt;
            }
            for (w, f) in mf.iter().enumerate() {
                big[(4 + i, 8 + w)] = f[i] * dt;
            }
        }
        big[(8, 10)] = 1.0;
        big[(9, 11)] = 1.0;
        let e = big.exp();
        if e.iter().any(|v| !v.is_finite()) {
            return Err(Error::numerical("simulate", "the step's matrix exponential is not finite"));
        }
        Ok((
            SMatrix::<f64, 8, 8>::from_fn(|i, j| e[(i, j)]),
            SMatrix::<f64, 8, 2>::from_fn(|i, j| e[(i, 8 + j)]),
            SMatrix::<f64, 8, 2>::from_fn(|i, j| e[(i, 10 + j)]),
        ))
    }

    fn advance(&self, s: &SVector<f64, 8>, u0: [f64; 2], u1: [f64; 2]) -> SVector<f64, 8> {
        let u = nalgebra::Vector2::new(u0[0], u0[1]);
        let du = nalgebra::Vector2::new(u1[0] - u0[0], u1[1] - u0[1]);
        self.phi * s + self.gamma0 * u + self.gamma1 * du
    }

    fn acceleration(&self, s: &SVector<f64, 8>, u: [f64; 2]) -> Vector4<f64> {
        let z = Vector4::new(s[0], s[1], s[2], s[3]);
        let v = Vector4::new(s[4], s[5], s[6], s[7]);
        -(self.mk * z) - self.mc * v + self.mf[0] * u[0] + self.mf[1] * u[1]
    }
}

/// Which vehicle a simulation drives: the mean vehicle or sample `i` of the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleChoice {
    /// The mean vehicle (the parameters' means).
    Mean,
    /// Sample i of the run ([`crate::montecarlo::RunSpec::sample`]: the vehicle the run evaluates as sample i).
    Sample(u64),
}

impl VehicleChoice {
    /// `"mean"` or a sample index `0 ≤ i < samples`.
    pub fn parse(text: &str, samples: u64) -> Result<Self> {
        if text == "mean" {
            return Ok(VehicleChoice::Mean);
        }
        match text.parse::<u64>() {
            Ok(i) if i < samples => Ok(VehicleChoice::Sample(i)),
            _ => Err(Error::invalid(
                "vehicle",
                crate::error::clip(text),
                format!("must be \"mean\" or a sample index from 0 to {}", samples.saturating_sub(1)),
            )),
        }
    }
}

/// The step asked for when none is given, s: 1 ms, or less where the band's
/// upper edge needs it (four steps per its period), so that any valid band
/// has a ride without a step to choose.
pub fn default_dt_s(band: &Band) -> f64 {
    DEFAULT_DT_S.min(0.25 / band.hz()[1])
}

/// `x` to four significant digits, rounded up (`up`) or down, for a bound
/// stated in a message: the value shown still passes the rule it states.
fn round4(x: f64, up: bool) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let near: f64 = format!("{x:.3e}").parse().unwrap_or(x);
    if (up && near >= x) || (!up && near <= x) {
        return near;
    }
    // libm, as every transcendental of the crate: the message is the same native and in wasm.
    let digit: f64 = format!("1e{}", libm::floor(libm::log10(x)) as i32 - 3).parse().unwrap_or(0.0);
    let moved = if up { near + digit } else { near - digit };
    format!("{moved:.3e}").parse().unwrap_or(moved)
}

/// One output's time-domain and spectral r.m.s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RmsPair {
    /// Over the simulated ride.
    pub rms: f64,
    /// The exact method's band value for the same vehicle and road.
    pub spectral_rms: f64,
    /// Unit of both.
    pub unit: &'static str,
}

/// The JSON document of `halfcar simulate` (and the page's time-domain view):
/// `{"duration", "dt", "steps", "seed", "vehicle", "band_hz", "outputs": {NAME: {"rms", "spectral_rms", "unit"}}}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationOutput {
    /// Simulated time, s.
    pub duration: f64,
    /// Time step used, s (module doc: duration/N with N a power of two).
    pub dt: f64,
    /// Steps.
    pub steps: usize,
    /// Seed of the road (the run's).
    pub seed: u64,
    /// `"mean"` or the sample index.
    pub vehicle: serde_json::Value,
    /// The band the road is limited to, Hz.
    pub band_hz: [f64; 2],
    /// Per trace (keys of [`Trace::key_unit`]).
    pub outputs: std::collections::BTreeMap<&'static str, RmsPair>,
}

impl SimulationOutput {
    /// The document of a finished simulation.
    pub fn new(spec: &SimSpec, vehicle: VehicleChoice, sim: &Simulation) -> Self {
        let outputs = Trace::ALL
            .iter()
            .map(|&t| {
                let (key, unit) = t.key_unit();
                (key, RmsPair { rms: sim.rms(t), spectral_rms: sim.spectral_rms[t as usize], unit })
            })
            .collect();
        SimulationOutput {
            duration: sim.dt_s * sim.steps as f64,
            dt: sim.dt_s,
            steps: sim.steps,
            seed: spec.seed,
            vehicle: match vehicle {
                VehicleChoice::Mean => serde_json::Value::from("mean"),
                VehicleChoice::Sample(i) => serde_json::Value::from(i),
            },
            band_hz: spec.band.hz(),
            outputs,
        }
    }
}

impl Simulation {
    /// The traces as CSV: `t_s`, the road under each wheel, then every trace
    /// (header names with units), one row per step.
    pub fn csv(&self) -> String {
        let mut s = String::from("t_s,road_front_m,road_rear_m");
        for t in Trace::ALL {
            let (key, unit) = t.key_unit();
            let unit = unit.replace('²', "2").replace('/', "_per_");
            s.push_str(&format!(",{key}_{unit}"));
        }
        s.push('\n');
        for n in 0..self.steps {
            s.push_str(&format!("{:e},{:e},{:e}", n as f64 * self.dt_s, self.road[0][n], self.road[1][n]));
            for t in &self.traces {
                s.push_str(&format!(",{:e}", t[n]));
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::modal::ModalAnalysis;

    fn spec(rear: RearInput, duration_s: f64, dt_s: f64) -> SimSpec {
        let mut road = Road::paper(1.4e-5, 20.0);
        road.rear_input = rear;
        SimSpec {
            vehicle: ParamValues::table1(),
            road,
            band: Band::iso2631(),
            seat: Seat { x_m: 0.3 },
            seed: 11,
            duration_s,
            dt_s,
        }
    }

    /// The FFT pair against the direct sums Re Σ_k X[k] e^{2πikn/N} of two
    /// one-sided spectra; the twiddles against libm at every k.
    #[test]
    fn inverse_fft_matches_the_direct_sum() {
        let mut rng = crate::numerics::tests::centred_uniform(3);
        for n in [2usize, 4, 8, 64, 256, 1024] {
            let one_sided = |rng: &mut dyn FnMut() -> f64| -> Vec<Complex> {
                (0..n)
                    .map(|k| if k == 0 || k >= n / 2 { Complex::new(0.0, 0.0) } else { Complex::new(rng(), rng()) })
                    .collect()
            };
            let (x1, x2) = (one_sided(&mut rng), one_sided(&mut rng));
            let got = inverse_fft_pair(&x1, &x2, n);
            for (x, got) in [(&x1, &got[0]), (&x2, &got[1])] {
                for (m, g) in got.iter().enumerate() {
                    let want: f64 = x
                        .iter()
                        .enumerate()
                        .map(|(k, c)| (c * cis(2.0 * PI * ((k * m) % n) as f64 / n as f64)).re)
                        .sum();
                    assert!((g - want).abs() < 1e-12, "n {n} m {m}: {g} vs {want}");
                }
            }
            for (k, w) in twiddles(n).iter().enumerate() {
                let want = cis(2.0 * PI * k as f64 / n as f64);
                assert!((w - want).norm() <= 2.0 * f64::EPSILON, "n {n} k {k}: {w} vs {want}");
            }
        }
    }

    /// The road's mean square is the band's 2∫S dω (Riemann sum on Δω, over
    /// the whole N-periodic road), and the delayed rear road is the front's
    /// shifted by τ.
    #[test]
    fn road_has_the_band_mean_square_and_the_delay() {
        let s = spec(RearInput::Delayed, 16.384, 1e-3);
        let n = 16384;
        let (x, d_omega) = road_spectra(&s.road, &s.band, s.seed, n, s.dt_s, 2.7);
        let [front, rear] = inverse_fft_pair(&x[0], &x[1], n);
        let ms = front.iter().map(|v| v * v).sum::<f64>() / n as f64;
        // 2∫_a^b A_b v/ω² dω = 2 A_b v (1/a − 1/b), exactly (Δω = 0.38 rad/s).
        let (a, b) = (s.band.lo_rad_s(), s.band.hi_rad_s());
        let want = 2.0 * 1.4e-5 * 20.0 * (1.0 / a - 1.0 / b);
        assert!((ms / want - 1.0).abs() < 1e-12, "{ms} vs {want} (Δω {d_omega})");
        // τ = 2.7/20 = 0.135 s = 135 steps.
        for m in 0..n {
            let shifted = front[(m + n - 135) % n];
            assert!((rear[m] - shifted).abs() < 1e-12 * want.sqrt(), "step {m}");
        }
    }

    /// Free response (no road) against the closed form of the modally damped
    /// system: with C replaced by `MΦ diag(2ζ_jω_j) ΦᵀM` the modes decouple and
    /// each coordinate is `η_j(t) = e^{−ζωt}(η₀ cos ω_d t + (η̇₀ + ζωη₀)/ω_d sin ω_d t)`.
    #[test]
    fn free_response_matches_the_modal_closed_form() {
        let p = ParamValues::table1();
        let sys = SystemMatrices::new(&p);
        let modal = ModalAnalysis::new(&sys).unwrap();
        let phi = &modal.shapes; // mass-normalised columns
        let m = Matrix4::from_diagonal(&sys.mass_diag);
        let d = Matrix4::from_diagonal(&Vector4::from_fn(|j, _| 2.0 * modal.zeta[j] * modal.omega_rad_s[j]));
        let c_modal = m * phi * d * phi.transpose() * m;
        let inv_m = sys.mass_diag.map(|v| 1.0 / v);
        let mk = Matrix4::from_fn(|i, j| inv_m[i] * sys.stiffness[(i, j)]);
        let mc = Matrix4::from_fn(|i, j| inv_m[i] * c_modal[(i, j)]);
        let zero = [Vector4::zeros(); 2];
        let dt = 1e-3;
        let (phi_step, _, _) = Stepper::from_state_space(&mk, &mc, &zero, dt).unwrap();
        let z0 = Vector4::new(0.02, 0.01, 0.005, -0.004);
        let v0 = Vector4::new(0.0, 0.1, -0.2, 0.3);
        // Modal coordinates η = ΦᵀM z.
        let (eta0, deta0) = (phi.transpose() * m * z0, phi.transpose() * m * v0);
        let mut s = SVector::<f64, 8>::from_fn(|i, _| if i < 4 { z0[i] } else { v0[i - 4] });
        let mut worst = 0.0f64;
        for n in 1..=3000 {
            s = phi_step * s;
            let t = n as f64 * dt;
            let eta = Vector4::from_fn(|j, _| {
                let (w, z) = (modal.omega_rad_s[j], modal.zeta[j]);
                let wd = w * (1.0 - z * z).sqrt();
                libm::exp(-z * w * t)
                    * (eta0[j] * libm::cos(wd * t) + (deta0[j] + z * w * eta0[j]) / wd * libm::sin(wd * t))
            });
            let want = phi * eta;
            for i in 0..4 {
                let err = (s[i] - want[i]).abs() / z0.amax();
                worst = worst.max(err);
            }
        }
        println!("free response: worst {worst:.1e} of the initial displacement");
        assert!(worst < 1e-12, "worst {worst:e}");
    }

    /// The integrated ride equals the stationary frequency-domain response
    /// `Re Σ_k R(ω_k)F X_k e^{iω_k t}` at every step, up to the hold's
    /// `(ωΔt)²/12` (tested at Δt = 62.5 µs, 8.192 s, both rear inputs).
    #[test]
    fn ride_matches_the_frequency_domain_response() {
        for rear in [RearInput::Independent, RearInput::Delayed] {
            let s = spec(rear, 8.192, 1e-4);
            let sim = s.run().unwrap();
            let sys = SystemMatrices::new(&s.vehicle);
            let n = sim.steps;
            let wheelbase = s.vehicle.get(Param::L1) + s.vehicle.get(Param::L2);
            let (x, d_omega) = road_spectra(&s.road, &s.band, s.seed, n, sim.dt_s, wheelbase);
            assert_eq!((n, sim.dt_s), (131072, 6.25e-5));
            let m = Matrix4::from_diagonal(&sys.mass_diag);
            // z(t_n) for each step, by an inverse FFT of R(ω_k)F X_k per coordinate.
            let mut zk = vec![vec![Complex::new(0.0, 0.0); n]; 4];
            for k in 0..n {
                let omega = k as f64 * d_omega;
                let dynamic = sys.stiffness.map(|v| Complex::new(v, 0.0))
                    - m.map(|v| Complex::new(omega * omega * v, 0.0))
                    + sys.damping.map(|v| Complex::new(0.0, omega * v));
                let f = sys.road_force[0].map(|v| x[0][k] * v) + sys.road_force[1].map(|v| x[1][k] * v);
                if let Some(z) = solve4(&dynamic, &f) {
                    for i in 0..4 {
                        zk[i][k] = z[i];
                    }
                }
            }
            let zero = vec![Complex::new(0.0, 0.0); n];
            let want: Vec<Vec<f64>> = zk.iter().map(|c| inverse_fft_pair(c, &zero, n)[0].clone()).collect();
            for (i, t) in [Trace::Body, Trace::Pitch, Trace::FrontWheel, Trace::RearWheel].iter().enumerate() {
                let got = &sim.traces[*t as usize];
                let scale = (want[i].iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt();
                let worst = got.iter().zip(&want[i]).map(|(g, w)| (g - w).abs()).fold(0.0, f64::max) / scale;
                println!("ride vs frequency domain, {rear:?} {t:?}: {worst:.1e} of the r.m.s.");
                assert!(worst < 1e-5, "{rear:?} {t:?}: {worst:e} of the r.m.s.");
            }
        }
    }

    /// A 60 s ride's mean squares against the spectral values of the same
    /// vehicle and band (the exact method). With the rear wheel on the front's
    /// track the two inputs' relative phases are fixed, and over the road's
    /// period the mean square is the grid's midpoint sum: within 1 % (the
    /// hold's loss at the band's top) for one seed. With independent inputs
    /// each frequency adds a cross term 2|T₁X₁||T₂X₂|cos ψ_k of random phase, so
    /// one ride is a random estimate: the mean over 16 seeds within 4 standard
    /// errors (of those 16) plus 1 %.
    #[test]
    fn long_ride_mean_squares_match_the_spectral_values() {
        let delayed = spec(RearInput::Delayed, 60.0, 1e-3).run().unwrap();
        for t in Trace::ALL {
            let (rms, want) = (delayed.rms(t), delayed.spectral_rms[t as usize]);
            println!("60 s delayed {t:?}: r.m.s. ratio {:.5}", rms / want);
            assert!((rms / want - 1.0).abs() < 0.01, "delayed {t:?}: {rms} vs {want}");
        }
        let runs: Vec<Simulation> =
            (0..16).map(|seed| SimSpec { seed, ..spec(RearInput::Independent, 60.0, 1e-3) }.run().unwrap()).collect();
        for t in Trace::ALL {
            let ms: Vec<f64> = runs.iter().map(|r| r.rms(t).powi(2)).collect();
            let mean = ms.iter().sum::<f64>() / 16.0;
            let se = (ms.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / 15.0 / 16.0).sqrt();
            let want = runs[0].spectral_rms[t as usize].powi(2);
            println!("60 s independent {t:?}: mean square {:.4} ± {:.4} of spectral", mean / want, se / want);
            assert!((mean - want).abs() <= 4.0 * se + 0.01 * want, "independent {t:?}: {mean} ± {se} vs {want}");
        }
    }

    #[test]
    fn bad_steps_are_refused() {
        assert!(spec(RearInput::Independent, 10.0, 0.01).run().is_err(), "Δt above 1/(4·80 Hz)");
        assert!(spec(RearInput::Independent, -1.0, 1e-3).run().is_err());
        assert!(spec(RearInput::Independent, 7.9, 1e-3).run().is_err(), "under four periods of 0.5 Hz");
        assert!(spec(RearInput::Independent, 8.0, 1e-3).run().is_ok());
        assert!(spec(RearInput::Independent, 1e4, 1e-3).run().is_err());
        assert!(spec(RearInput::Independent, 10.0, f64::NAN).run().is_err());
    }
}

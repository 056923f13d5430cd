//! A mode shape in motion, for the page's animated modes: the free vibration
//! of one mode of a vehicle sampled at evenly spaced instants, so that the
//! page only picks the frame for the time shown and maps it to pixels.
//!
//! Three kinds, in `z = [x_s, θ, x_u1, x_u2]` (m, rad, m, m):
//! - **undamped**: `z(t) = φ_j cos ω_j t`, with `K φ_j = ω_j² M φ_j` (eq. 13);
//! - **damped** (the modal approximation): `z(t) = φ_j e^{−ζ_j ω_j t} cos ω_d t`,
//!   `ω_d = ω_j √(1 − ζ_j²)`, ζ_j of eq. (14) (a coupled cluster's ratios where
//!   [`crate::modal::cluster`] keeps close modes coupled) — the free response
//!   of the decoupled modal equation `q̈ + 2ζω q̇ + ω² q = 0` started at
//!   `q = 1, q̇ = −ζω` (so that it is a pure damped cosine);
//! - **exact**: `z(t) = Re(u e^{λt})`, λ the eigenvalue of the exact damped
//!   mode (`Q(λ) u = 0`, `Q(λ) = K + λC + λ²M`, Im λ > 0) and u its complex
//!   null vector: a free motion of the full equations `M z̈ + C ż + K z = 0`,
//!   in which the points do not move in phase.
//!
//! The amplitudes are normalised so that the largest displacement of the four
//! points the drawing shows (body front `x_s1 = x_s + l1 θ`, body rear
//! `x_s2 = x_s − l2 θ`, the wheels `x_u1`, `x_u2`) is 1 at t = 0 envelope: a
//! mode has no absolute size, so the drawing's scale (pixels per unit) is an
//! exaggeration chosen for visibility. The phases are those of the points'
//! complex amplitudes relative to the largest one (0°): 0° or 180° for the
//! two modal kinds, anything for the exact kind.
//!
//! The damped kinds stop when the envelope has decayed to [`DECAYED`] (or
//! after the periods asked for), and the page restarts them.
//!
//! Time is shown slowed by a factor from the 1–2–5 series, the smallest
//! with which one period takes at least 1 s (so between 1 and 2.5 s, or
//! real time for a period already longer than 1 s).

use crate::error::{Error, Num, Result};
use crate::modal::{quadratic_matrix, DampedModes, ModalAnalysis};
use crate::model::SystemMatrices;
use crate::numerics::{cabs, Complex};
use crate::params::{Param, ParamValues};
use nalgebra::{Matrix3, Matrix4, Vector4};
use serde::Serialize;
use std::f64::consts::PI;

/// Envelope at which a damped motion has decayed and restarts.
pub const DECAYED: f64 = 0.02;
/// Accepted frames per period.
pub const FRAMES_PER_PERIOD: std::ops::RangeInclusive<usize> = 8..=240;
/// Accepted periods.
pub const PERIODS: std::ops::RangeInclusive<usize> = 1..=50;
/// The slow-motion factors offered (1–2–5 series).
const SLOW_FACTORS: [f64; 13] = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1e3, 2e3, 5e3, 1e4];

/// Which motion of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionKind {
    /// `φ cos ωt`.
    Undamped,
    /// `φ e^{−ζωt} cos ω_d t` (eq. 14's ζ).
    Damped,
    /// `Re(u e^{λt})`, the exact complex damped mode.
    Exact,
}

impl MotionKind {
    /// All kinds, in the page's order.
    pub const ALL: [MotionKind; 3] = [MotionKind::Undamped, MotionKind::Damped, MotionKind::Exact];

    /// `undamped`, `damped` or `exact`.
    pub fn name(self) -> &'static str {
        match self {
            MotionKind::Undamped => "undamped",
            MotionKind::Damped => "damped",
            MotionKind::Exact => "exact",
        }
    }

    /// The kind named `s`, or an error on field `kind`.
    pub fn from_name(s: &str) -> Result<Self> {
        Self::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| {
            Error::invalid("kind", crate::error::clip(s), "must be \"undamped\", \"damped\" or \"exact\"")
        })
    }
}

/// One mode's motion, sampled (module doc).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeMotion {
    /// The mode, 1 to 4 (ascending ω; the exact kind's j-th damped mode by |λ|).
    pub mode: usize,
    /// `undamped`, `damped` or `exact`.
    pub kind: &'static str,
    /// Undamped natural frequency ω_j, rad/s (eq. 13).
    pub omega_rad_s: f64,
    /// Frequency of the oscillation shown, rad/s: ω_j, ω_j√(1 − ζ_j²), or Im λ.
    pub omega_d_rad_s: f64,
    /// Damping ratio of the motion: 0, eq. (14)'s ζ_j, or −Re λ/|λ|.
    pub zeta: f64,
    /// `omega_d_rad_s / 2π`, Hz.
    pub frequency_hz: f64,
    /// One period of the oscillation, `2π/ω_d`, s.
    pub period_s: f64,
    /// Shown time = real time × this factor (the animation is this many times slower).
    pub slow_factor: f64,
    /// One period as shown, `slow_factor · period_s`, s.
    pub shown_period_s: f64,
    /// Points drawn, in the order of `amplitude`, `phase_deg` and each `points` frame.
    pub point_names: [&'static str; 4],
    /// Each point's amplitude, the largest 1.
    pub amplitude: [f64; 4],
    /// Each point's phase, degrees in (−180, 180], the largest point's 0:
    /// `x_k(t) = amplitude_k · e^{−ζω_n t} cos(ω_d t + phase_k)`.
    pub phase_deg: [f64; 4],
    /// Time between frames, s (`period_s / frames_per_period`).
    pub dt_s: f64,
    /// Frames `z(n·dt)` = `[x_s, θ, x_u1, x_u2]` (θ per metre of the normalised displacements).
    pub frames: Vec<[f64; 4]>,
    /// The same frames as the points drawn: `[x_s1, x_s2, x_u1, x_u2]`.
    pub points: Vec<[f64; 4]>,
    /// The envelope at the last frame (1 for the undamped kind).
    pub final_envelope: f64,
    /// CG to front axle, m.
    pub l1: f64,
    /// CG to rear axle, m.
    pub l2: f64,
}

/// Names of the drawn points.
pub const POINT_NAMES: [&str; 4] = ["body_front", "body_rear", "front_wheel", "rear_wheel"];

/// `[x_s1, x_s2, x_u1, x_u2]` of `z` (eqs. 5–6).
fn points_of<T: Copy + std::ops::Add<Output = T> + std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>>(
    z: &[T; 4],
    l1: f64,
    l2: f64,
) -> [T; 4] {
    [z[0] + z[1] * l1, z[0] - z[1] * l2, z[2], z[3]]
}

/// Degrees of `arg z` in (−180, 180].
fn degrees(z: Complex) -> f64 {
    let d = libm::atan2(z.im, z.re) * 180.0 / PI;
    if d <= -180.0 {
        d + 360.0
    } else {
        d
    }
}

/// The slowest factor of the 1–2–5 series with which `period_s` shows for at least 1 s.
pub fn slow_factor(period_s: f64) -> f64 {
    SLOW_FACTORS.into_iter().find(|s| s * period_s >= 1.0).unwrap_or(SLOW_FACTORS[SLOW_FACTORS.len() - 1])
}

/// A null vector of a singular 4×4 complex matrix: the column of its
/// adjugate with the largest norm (`Q adj Q = det Q · I = 0`, so every
/// column of adj Q is in the null space; for rank 3 they are parallel and
/// the largest is the best conditioned). Plain arithmetic, so the same on
/// every platform.
pub fn null_vector(q: &Matrix4<Complex>) -> Vector4<Complex> {
    let minor = |skip_r: usize, skip_c: usize| -> Complex {
        let rows: Vec<usize> = (0..4).filter(|&r| r != skip_r).collect();
        let cols: Vec<usize> = (0..4).filter(|&c| c != skip_c).collect();
        let m = Matrix3::from_fn(|i, j| q[(rows[i], cols[j])]);
        m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
            - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
            + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
    };
    // adj(Q)_{ij} = (−1)^{i+j} det(Q without row j, column i).
    let column = |j: usize| -> Vector4<Complex> {
        Vector4::from_fn(|i, _| {
            let c = minor(j, i);
            if (i + j) & 1 == 0 {
                c
            } else {
                -c
            }
        })
    };
    (0..4).map(column).max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared())).expect("four columns")
}

impl ModeMotion {
    /// The motion of mode `mode` (1–4) of vehicle `p`, of kind `kind`, with
    /// `frames_per_period` frames per period over at most `periods` periods.
    pub fn new(
        p: &ParamValues,
        mode: usize,
        kind: MotionKind,
        frames_per_period: usize,
        periods: usize,
    ) -> Result<Self> {
        if !(1..=4).contains(&mode) {
            return Err(Error::invalid("mode", mode, "must be 1, 2, 3 or 4"));
        }
        if !FRAMES_PER_PERIOD.contains(&frames_per_period) {
            return Err(Error::invalid(
                "frames_per_period",
                frames_per_period,
                format!("must be from {} to {}", FRAMES_PER_PERIOD.start(), FRAMES_PER_PERIOD.end()),
            ));
        }
        if !PERIODS.contains(&periods) {
            return Err(Error::invalid(
                "periods",
                periods,
                format!("must be from {} to {}", PERIODS.start(), PERIODS.end()),
            ));
        }
        let j = mode - 1;
        let (l1, l2) = (p.get(Param::L1), p.get(Param::L2));
        let sys = SystemMatrices::new(p);
        let modal = ModalAnalysis::new(&sys)?;
        let omega = modal.omega_rad_s[j];
        // The complex amplitude u in z and the exponent λ: z(t) = Re(u e^{λt}).
        let (u, lambda, zeta): (Vector4<Complex>, Complex, f64) = match kind {
            MotionKind::Undamped | MotionKind::Damped => {
                let zeta = if kind == MotionKind::Damped { modal.zeta[j] } else { 0.0 };
                if zeta >= 1.0 {
                    return Err(overdamped(mode, zeta));
                }
                let wd = omega * (1.0 - zeta * zeta).sqrt();
                let phi = modal.shapes.column(j).map(|x| Complex::new(x, 0.0));
                (phi, Complex::new(-zeta * omega, wd), zeta)
            }
            MotionKind::Exact => {
                let damped = DampedModes::from_modal(&sys, &modal)?;
                let target = damped.modes[j];
                if target.omega_d_rad_s <= 0.0 {
                    return Err(overdamped(mode, target.zeta));
                }
                // Its eigenvalue with Im λ > 0: the one of that |λ| and Im λ.
                let lambda = damped
                    .eigenvalues
                    .iter()
                    .copied()
                    .filter(|l| l.im > 0.0)
                    .min_by(|a, b| {
                        let d =
                            |l: &Complex| (l.im - target.omega_d_rad_s).abs() + (cabs(*l) - target.omega_n_rad_s).abs();
                        d(a).total_cmp(&d(b))
                    })
                    .ok_or_else(|| Error::internal("mode motion", "no eigenvalue of the damped mode"))?;
                (null_vector(&quadratic_matrix(&sys, lambda)), lambda, target.zeta)
            }
        };
        // Normalise: the largest point's complex amplitude becomes 1 (real, phase 0).
        let up = points_of(&[u[0], u[1], u[2], u[3]], l1, l2);
        let big = (0..4).max_by(|&a, &b| cabs(up[a]).total_cmp(&cabs(up[b]))).expect("four points");
        if !(cabs(up[big]) > 0.0 && cabs(up[big]).is_finite()) {
            return Err(Error::numerical("mode motion", format!("mode {mode} has no finite shape")));
        }
        let scale = Complex::new(1.0, 0.0) / up[big];
        let u = u.map(|x| x * scale);
        let mut up = up.map(|x| x * scale);
        up[big] = Complex::new(1.0, 0.0); // exactly, not to rounding
        let omega_d = lambda.im;
        let sigma = lambda.re;
        let period = 2.0 * PI / omega_d;
        let dt = period / frames_per_period as f64;
        let slow = slow_factor(period);
        let mut frames = Vec::new();
        let mut envelope = 1.0;
        for n in 0..frames_per_period * periods {
            let t = n as f64 * dt;
            let e = libm::exp(sigma * t);
            if n > 0 && e < DECAYED {
                break;
            }
            envelope = e;
            // Re(u e^{λt}) = e^{σt} (Re u cos ω_d t − Im u sin ω_d t).
            let (c, s) = (libm::cos(omega_d * t), libm::sin(omega_d * t));
            frames.push(std::array::from_fn(|k| envelope * (u[k].re * c - u[k].im * s)));
        }
        let motion = ModeMotion {
            mode,
            kind: kind.name(),
            omega_rad_s: omega,
            omega_d_rad_s: omega_d,
            zeta,
            frequency_hz: omega_d / (2.0 * PI),
            period_s: period,
            slow_factor: slow,
            shown_period_s: slow * period,
            point_names: POINT_NAMES,
            amplitude: up.map(cabs),
            phase_deg: up.map(degrees),
            dt_s: dt,
            points: frames.iter().map(|z| points_of(z, l1, l2)).collect(),
            frames,
            final_envelope: envelope,
            l1,
            l2,
        };
        if motion.frames.iter().flatten().any(|v| !v.is_finite()) {
            return Err(Error::numerical("mode motion", format!("mode {mode}'s motion is not finite")));
        }
        Ok(motion)
    }
}

fn overdamped(mode: usize, zeta: f64) -> Error {
    Error::numerical(
        "mode motion",
        format!("mode {mode} is overdamped (ζ = {}): it decays without oscillating; its undamped shape still shows with the kind \"undamped\"", Num(zeta)),
    )
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn slow_factor_gives_a_period_of_one_to_two_and_a_half_seconds() {
        for period in [0.0011, 0.01, 0.142, 0.215, 0.98, 0.999] {
            let shown = slow_factor(period) * period;
            assert!((1.0..2.5).contains(&shown), "{period}: {shown}");
        }
        assert_eq!(slow_factor(1.34), 1.0);
    }

    #[test]
    fn null_vector_of_a_rank_three_matrix() {
        // Q = A diag(1, 2, 3, 0) A⁻¹ has null vector A e₄.
        let a = Matrix4::new(1.0, 2.0, 0.0, 1.0, 0.0, 1.0, 3.0, -1.0, 2.0, 0.0, 1.0, 0.5, 1.0, 1.0, 1.0, 2.0);
        let q = a * Matrix4::from_diagonal(&Vector4::new(1.0, 2.0, 3.0, 0.0)) * a.try_inverse().unwrap();
        let v = null_vector(&q.map(|x| Complex::new(x, 0.0)));
        let w = a.column(3);
        let ratio = v[0] / Complex::new(w[0], 0.0);
        for k in 0..4 {
            assert!(cabs(v[k] - ratio * w[k]) < 1e-12 * cabs(ratio), "{k}");
        }
    }
}

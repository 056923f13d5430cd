//! The explain view's document: the paper's chain for a config's mean
//! vehicle with the numbers filled in — eq. (8) matrices → eigenproblem
//! (eq. 13) → modal damping (eq. 14) → transfer functions (eq. 17) → road PSD
//! (eq. 9) → mean squares (eq. 18) — each step with its equation (plain
//! Unicode text), its values and a sentence of what they mean, written from
//! the numbers. `halfcar explain --json` prints it and the page's Explain tab
//! renders it (`explain` in the bindings); neither computes anything.
//!
//! Everything but the transfer-function table and the road PSD values is
//! [`MeanVehicle`]'s, so the two views cannot disagree.

use crate::error::Result;
use crate::modal::ModalAnalysis;
use crate::model::SystemMatrices;
use crate::montecarlo::RunSpec;
use crate::numerics::cabs;
use crate::output::MeanVehicle;
use crate::params::Param;
use crate::road::RearInput;
use crate::spectral::{direct_transfer, Method, Response};
use serde::Serialize;
use std::f64::consts::PI;

/// The step ids, in order (also the page's element ids).
pub const STEP_IDS: [&str; 6] = [
    "explain-step-matrices",
    "explain-step-modes",
    "explain-step-damping",
    "explain-step-transfer",
    "explain-step-road",
    "explain-step-mean-squares",
];

/// One term of the [`glossary`]: the words that the page's "?" toggletips
/// (`data-term` marks), the reports' "Terms" section and the Explain view
/// define it with, written once here.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Term {
    /// The page's mark (`data-term="mean-square"`).
    pub key: &'static str,
    /// The term as the page writes it.
    pub term: &'static str,
    /// A plain definition (plain Unicode; symbols in the `x_y` notation of `rich`).
    pub definition: &'static str,
}

/// The terms the page, the reports and Explain define: mean square, r.m.s.,
/// CoV, PSD and the frequency band.
pub const GLOSSARY: [Term; 5] = [
    Term {
        key: "mean-square",
        term: "mean square",
        definition: "the average of the square of a response over time, E[y²]: for a ride on a random road, \
            the area under the response's PSD across the band. Its unit is the response's squared (m², rad², N²).",
    },
    Term {
        key: "rms",
        term: "r.m.s.",
        definition: "root mean square: the square root of the mean square, √E[y²], in the response's own unit \
            (m, rad, m/s²) — the typical size of the vibration.",
    },
    Term {
        key: "cov",
        term: "CoV",
        definition: "coefficient of variation n = σ/mean: the standard deviation as a share of the mean. \
            n = 0.1 means the vehicles' values spread by about 10 % of the mean.",
    },
    Term {
        key: "psd",
        term: "PSD",
        definition: "power spectral density S(ω): how a random signal's mean square is spread over frequency. \
            Its integral over a band is the mean square in that band; the road's PSD falls as 1/ω².",
    },
    Term {
        key: "band",
        term: "frequency band",
        definition: "the frequencies over which the mean squares are integrated (0.5–80 Hz unless set). \
            The road's PSD grows without limit at low frequency, so the body, pitch and wheel mean squares \
            depend on the band's lower edge: state the band with a result.",
    },
];

/// The [`GLOSSARY`] (the bindings' `glossary()`).
pub fn glossary() -> &'static [Term] {
    &GLOSSARY
}

/// The document (module doc).
#[derive(Debug, Clone, Serialize)]
pub struct Explanation {
    /// Tool version.
    pub version: &'static str,
    /// Which inputs it explains, in words.
    pub inputs: String,
    /// The steps, in the order of [`STEP_IDS`].
    pub steps: Vec<Step>,
}

/// One step of the chain.
#[derive(Debug, Clone, Serialize)]
pub struct Step {
    /// Element id (`explain-step-modes`, …).
    pub id: &'static str,
    /// Heading.
    pub title: String,
    /// The equations, one per line, in plain Unicode.
    pub equations: Vec<String>,
    /// What the values mean, from the numbers.
    pub meaning: String,
    /// Single values.
    pub facts: Vec<Fact>,
    /// Tables of values.
    pub tables: Vec<Table>,
}

/// One named value.
#[derive(Debug, Clone, Serialize)]
pub struct Fact {
    /// Stable key (`eigen_residual`, `a_b`, …).
    pub key: &'static str,
    /// Words.
    pub label: String,
    /// The value.
    pub value: f64,
    /// Its unit (`""` for none).
    pub unit: &'static str,
}

/// A table: a label per row and a number per column.
#[derive(Debug, Clone, Serialize)]
pub struct Table {
    /// Stable key (`paper_mass`, `transfer_front`, …).
    pub key: &'static str,
    /// Caption.
    pub caption: String,
    /// Header of the label column, then of each value column.
    pub columns: Vec<String>,
    /// The rows.
    pub rows: Vec<Row>,
}

/// One row of a [`Table`].
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Row label (words: an output's row names it by its label, not its key).
    pub label: String,
    /// The run output the row is of (`front_wheel`), where it is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub key: Option<&'static str>,
    /// Values; `None` where the value is infinite (ε of coincident frequencies).
    pub values: Vec<Option<f64>>,
}

/// The explain step that computes the run output `key` (`omega_2`, `zeta_1`,
/// `body`, `seat_accel_rms`, …): the calculator's "how is this computed?" links.
pub fn step_of_output(key: &str) -> &'static str {
    if key.starts_with("omega_damped_") || key.starts_with("zeta") {
        STEP_IDS[2]
    } else if key.starts_with("omega_") {
        STEP_IDS[1]
    } else {
        STEP_IDS[5]
    }
}

/// `x` with `n` significant digits, fixed notation for 1e-3 ≤ |x| < 1e5.
fn sig(x: f64, n: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = libm::floor(libm::log10(x.abs())) as i32;
    if (-3..5).contains(&e) {
        format!("{:.*}", (n as i32 - 1 - e).max(0) as usize, x)
    } else {
        format!("{:.*e}", n.saturating_sub(1), x)
    }
}

fn row(label: impl Into<String>, values: impl IntoIterator<Item = f64>) -> Row {
    Row { label: label.into(), key: None, values: values.into_iter().map(|v| v.is_finite().then_some(v)).collect() }
}

/// A 4×4 matrix with its columns named `names` and its rows `rows`.
fn matrix_table(key: &'static str, caption: &str, m: &[[f64; 4]; 4], names: &[&str; 4], rows: &[&str; 4]) -> Table {
    Table {
        key,
        caption: caption.into(),
        columns: std::iter::once(String::new()).chain(names.iter().map(|s| s.to_string())).collect(),
        rows: m.iter().zip(rows).map(|(r, n)| row(*n, r.iter().copied())).collect(),
    }
}

/// The rows of eq. (8): the equations (1)–(4), not coordinates (its matrices are not symmetric).
const PAPER_ROWS: [&str; 4] = ["eq. (1) bounce", "eq. (2) pitch", "eq. (3) front wheel", "eq. (4) rear wheel"];

const X_NAMES: [&str; 4] = ["x_s1", "x_u1", "x_s2", "x_u2"];
const Z_NAMES: [&str; 4] = ["x_s", "θ", "x_u1", "x_u2"];
const DOF_WORDS: [&str; 4] = ["body bounce", "pitch", "front wheel hop", "rear wheel hop"];

/// The ω at which the transfer functions and the road PSD are tabled: the
/// band's edges and the four natural frequencies, ascending, those outside
/// the band left out.
fn table_omegas(mv: &MeanVehicle) -> Vec<(String, f64)> {
    let [lo, hi] = mv.band_rad_s;
    let mut v: Vec<(String, f64)> = vec![("band bottom".into(), lo)];
    for (j, w) in mv.omega_rad_s.iter().enumerate() {
        if *w > lo && *w < hi {
            v.push((format!("ω{}", j + 1), *w));
        }
    }
    v.push(("band top".into(), hi));
    v.sort_by(|a, b| a.1.total_cmp(&b.1));
    v
}

/// Relative difference `(a − b)/|b|`, 0 where both are 0.
fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b) / b.abs()
    }
}

impl Explanation {
    /// The chain for the mean vehicle of `spec`.
    pub fn new(spec: &RunSpec) -> Result<Self> {
        let mv = MeanVehicle::new(spec)?;
        let p = spec.uncertainty.mean_vehicle();
        let sys = SystemMatrices::new(&p);
        let modal = ModalAnalysis::new(&sys)?;
        let [lo, hi] = mv.band_rad_s;
        let hz = |w: f64| w / (2.0 * PI);
        let road = &spec.road;
        let road_words = match road.class {
            Some(c) => format!("ISO 8608 class {} (A_b = {} m)", c.name(), sig(road.a_b, 4)),
            None => format!("A_b = {} m", sig(road.a_b, 4)),
        };
        let rear_words = match road.rear_input {
            RearInput::Independent => "independent front and rear inputs (the paper's eq. 10)",
            RearInput::Delayed => "the rear wheel on the front's track",
        };
        let inputs = format!(
            "The mean vehicle of the Calculator's inputs (each parameter at its mean; no sampling), on a road of {road_words} at v = {} m/s with {rear_words}, band {}–{} Hz; the seat {} m ahead of the CG.",
            sig(road.speed, 4),
            sig(hz(lo), 4),
            sig(hz(hi), 4),
            sig(spec.seat.x_m, 3),
        );

        // (a) eq. (8).
        let (ms, is) = (p.get(Param::Ms), p.get(Param::Is));
        let matrices = Step {
            id: STEP_IDS[0],
            title: "Equations of motion, eq. (8): [M], [C], [K]".into(),
            equations: vec![
                "[M]{Ẍ} + [C]{Ẋ} + [K]{X} = {P},   X = [x_s1, x_u1, x_s2, x_u2]".into(),
                "symmetric form:  M z̈ + C ż + K z = k_t1·e₃·x_r1 + k_t2·e₄·x_r2,   z = [x_s, θ, x_u1, x_u2]".into(),
                "x_s1 = x_s + l1·θ,   x_s2 = x_s − l2·θ   (eqs. 5–6)".into(),
            ],
            meaning: format!(
                "Rows 1–2 of eq. (8) are the bounce and pitch equations written in the body's end points, so the paper's matrices are not symmetric; in z the same equations have a diagonal M (m_s = {} kg, I_s = {} kg m²) and symmetric C and K, the form the eigenproblem of the next step needs.",
                sig(ms, 5),
                sig(is, 5)
            ),
            facts: vec![],
            tables: vec![
                Table {
                    key: "parameters",
                    caption: "The parameters (their means)".into(),
                    columns: vec!["parameter".into(), "value".into()],
                    rows: Param::ALL
                        .iter()
                        .map(|q| {
                            let i = q.info();
                            row(format!("{} {} ({})", i.symbol, i.label, i.unit), [p.get(*q)])
                        })
                        .collect(),
                },
                matrix_table("paper_mass", "[M] of eq. (8), X coordinates (kg)", &mv.paper_matrices.mass, &X_NAMES, &PAPER_ROWS),
                matrix_table(
                    "paper_damping",
                    "[C] of eq. (8), X coordinates (N s/m)",
                    &mv.paper_matrices.damping,
                    &X_NAMES,
                    &PAPER_ROWS,
                ),
                matrix_table(
                    "paper_stiffness",
                    "[K] of eq. (8), X coordinates (N/m)",
                    &mv.paper_matrices.stiffness,
                    &X_NAMES,
                    &PAPER_ROWS,
                ),
                matrix_table(
                    "symmetric_mass",
                    "M, z coordinates (kg, kg m²)",
                    &mv.symmetric_matrices.mass,
                    &Z_NAMES,
                    &Z_NAMES,
                ),
                matrix_table(
                    "symmetric_damping",
                    "C, z coordinates (N s/m, N s, N m s/rad)",
                    &mv.symmetric_matrices.damping,
                    &Z_NAMES,
                    &Z_NAMES,
                ),
                matrix_table(
                    "symmetric_stiffness",
                    "K, z coordinates (N/m, N, N m/rad)",
                    &mv.symmetric_matrices.stiffness,
                    &Z_NAMES,
                    &Z_NAMES,
                ),
            ],
        };

        // (b) eq. (13). Kinetic-energy shares m_k φ_jk² of a mass-normalised mode sum to 1.
        let share = |j: usize| -> [f64; 4] { std::array::from_fn(|k| sys.mass_diag[k] * mv.shapes_z[j][k].powi(2)) };
        let character = |j: usize| -> String {
            let s = share(j);
            let mut order = [0usize, 1, 2, 3];
            order.sort_by(|a, b| s[*b].total_cmp(&s[*a]));
            let first = format!("{} % {}", sig(100.0 * s[order[0]], 2), DOF_WORDS[order[0]]);
            if s[order[1]] > 0.1 {
                format!("{first}, {} % {}", sig(100.0 * s[order[1]], 2), DOF_WORDS[order[1]])
            } else {
                first
            }
        };
        let modes = Step {
            id: STEP_IDS[1],
            title: "Eigenproblem, eq. (13): natural frequencies and mode shapes".into(),
            equations: vec![
                "K φ_j = ω_j² M φ_j,   solved as (M^−½ K M^−½) ψ_j = ω_j² ψ_j,   φ_j = M^−½ ψ_j".into(),
                "φ_jᵀ M φ_k = δ_jk (mass-normalised),   f_j = ω_j / 2π".into(),
            ],
            meaning: format!(
                "Four ways the car vibrates freely without damping. By kinetic energy m_k·φ_jk² (which sums to 1 for each mode): mode 1 at {} Hz is {}; mode 2 at {} Hz is {}; mode 3 at {} Hz is {}; mode 4 at {} Hz is {}.",
                sig(mv.frequency_hz[0], 4),
                character(0),
                sig(mv.frequency_hz[1], 4),
                character(1),
                sig(mv.frequency_hz[2], 4),
                character(2),
                sig(mv.frequency_hz[3], 4),
                character(3),
            ),
            facts: vec![
                Fact {
                    key: "eigen_residual",
                    label: "largest ‖Kφ − ω²Mφ‖ / (‖K‖‖φ‖)".into(),
                    value: mv.eigen_residual,
                    unit: "",
                },
                Fact {
                    key: "orthonormality_error",
                    label: "largest |ΦᵀMΦ − I| entry".into(),
                    value: mv.orthonormality_error,
                    unit: "",
                },
            ],
            tables: vec![
                Table {
                    key: "modes",
                    caption: "Natural frequencies and mass-normalised mode shapes φ_j in z".into(),
                    columns: ["mode", "ω (rad/s)", "f (Hz)", "φ: x_s", "φ: θ", "φ: x_u1", "φ: x_u2"]
                        .map(String::from)
                        .to_vec(),
                    rows: (0..4)
                        .map(|j| {
                            row(
                                format!("{}", j + 1),
                                [mv.omega_rad_s[j], mv.frequency_hz[j]].into_iter().chain(mv.shapes_z[j]),
                            )
                        })
                        .collect(),
                },
                Table {
                    key: "energy_shares",
                    caption: "Kinetic-energy shares m_k·φ_jk² of each mode".into(),
                    columns: ["mode", "bounce", "pitch", "front wheel", "rear wheel"].map(String::from).to_vec(),
                    rows: (0..4).map(|j| row(format!("{}", j + 1), share(j))).collect(),
                },
            ],
        };

        // (c) eq. (14).
        let c = &mv.modal_coupling;
        let top = c.gaps.iter().max_by(|a, b| a.epsilon.total_cmp(&b.epsilon)).expect("three gaps");
        let zeta_gap = (0..4)
            .filter(|&j| j < mv.damped_modes.len())
            .map(|j| (j, rel(mv.zeta[j], mv.damped_modes[j].zeta)))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        let coupling_words = if c.coupled {
            let kept: Vec<String> = c
                .gaps
                .iter()
                .filter(|g| g.weight > 0.0)
                .map(|g| {
                    format!(
                        "modes {} and {} (ε = {}, weight {})",
                        g.modes[0],
                        g.modes[1],
                        sig(g.epsilon, 3),
                        sig(g.weight, 3)
                    )
                })
                .collect();
            format!(
                "Some modes are close: the code keeps {} coupled (their damping block of ΦᵀCΦ is kept), and their ζ are the cluster's true ratios.",
                kept.join(", ")
            )
        } else {
            format!(
                "The largest neglected coupling is ε = {} between modes {} and {}, below the onset {} from which the code keeps close modes coupled, so every mode is decoupled exactly as in the paper.",
                sig(top.epsilon, 3),
                top.modes[0],
                top.modes[1],
                c.onset
            )
        };
        let zeta_words = match zeta_gap {
            Some((j, r)) => format!(
                " Against the exact damped modes (no decoupling) eq. (14)'s ζ differ by at most {} % (mode {}).",
                sig(100.0 * r.abs(), 2),
                j + 1
            ),
            None => String::new(),
        };
        let damping = Step {
            id: STEP_IDS[2],
            title: "Modal damping, eq. (14)".into(),
            equations: vec![
                "ζ_j = φ_jᵀ C φ_j / (2 ω_j)   (the off-diagonal φ_jᵀ C φ_k, j ≠ k, dropped)".into(),
                "exact:  det(K + λC + λ²M) = 0,   ζ = −Re λ / |λ|,   ω_d = Im λ".into(),
                "ε_jk = |φ_jᵀ C φ_k| ω_k / (ω_k² − ω_j²)   (what the decoupling drops, relative to the spacing)".into(),
            ],
            meaning: format!(
                "Eq. (14) keeps only the diagonal of the modal damping matrix ΦᵀCΦ, so each mode decays on its own. {coupling_words}{zeta_words}"
            ),
            facts: vec![Fact {
                key: "coupling_onset",
                label: "ε from which close modes are kept coupled".into(),
                value: c.onset,
                unit: "",
            }],
            tables: vec![
                Table {
                    key: "damping",
                    caption: "Damping ratios: eq. (14) and the exact damped modes".into(),
                    columns: ["mode", "ζ (eq. 14)", "ζ exact", "|λ| exact (rad/s)", "ω_d exact (rad/s)"]
                        .map(String::from)
                        .to_vec(),
                    rows: (0..4)
                        .map(|j| {
                            let d = mv.damped_modes.get(j);
                            row(
                                format!("{}", j + 1),
                                [
                                    mv.zeta[j],
                                    d.map_or(f64::NAN, |d| d.zeta),
                                    d.map_or(f64::NAN, |d| d.omega_n_rad_s),
                                    d.map_or(f64::NAN, |d| d.omega_d_rad_s),
                                ],
                            )
                        })
                        .collect(),
                },
                Table {
                    key: "gaps",
                    caption: "Coupling across each gap between modes (0 = decoupled, 1 = fully coupled)".into(),
                    columns: ["modes", "ε", "weight"].map(String::from).to_vec(),
                    rows: c
                        .gaps
                        .iter()
                        .map(|g| row(format!("{} and {}", g.modes[0], g.modes[1]), [g.epsilon, g.weight]))
                        .collect(),
                },
            ],
        };

        // (d) eq. (17): displacement per unit road under each wheel.
        let omegas = table_omegas(&mv);
        let transfer_table = |i: usize, key: &'static str, wheel: &str| -> (Table, f64) {
            let mut worst: f64 = 0.0;
            let rows = omegas
                .iter()
                .map(|(label, w)| {
                    let e = direct_transfer(&sys, &modal, Method::Exact, i, *w);
                    let m = direct_transfer(&sys, &modal, Method::Modal, i, *w);
                    let mut v = vec![*w, hz(*w)];
                    for k in 0..4 {
                        v.extend([cabs(e[k]), cabs(m[k])]);
                    }
                    // In the mass-weighted norm √(Σ m_k |z_k|²), which weighs m and rad alike by inertia.
                    let norm = |z: &dyn Fn(usize) -> f64| (0..4).map(|k| sys.mass_diag[k] * z(k)).sum::<f64>().sqrt();
                    let diff = norm(&|k| (m[k] - e[k]).norm_sqr());
                    worst = worst.max(diff / norm(&|k| e[k].norm_sqr()));
                    row(label.clone(), v)
                })
                .collect();
            let mut columns = vec!["ω".into(), "ω (rad/s)".into(), "f (Hz)".into()];
            for n in Z_NAMES {
                columns.push(format!("|{n}| exact"));
                columns.push(format!("|{n}| modal"));
            }
            (
                Table {
                    key,
                    caption: format!("Response per unit road displacement under the {wheel} wheel (m/m, θ in rad/m)"),
                    columns,
                    rows,
                },
                worst,
            )
        };
        let (front, worst_f) = transfer_table(0, "transfer_front", "front");
        let (rear, worst_r) = transfer_table(1, "transfer_rear", "rear");
        let peaks: Vec<f64> =
            (0..4).map(|j| 1.0 / (2.0 * modal.zeta_diagonal[j] * mv.omega_rad_s[j].powi(2))).collect();
        let transfer = Step {
            id: STEP_IDS[3],
            title: "Transfer functions, eq. (17)".into(),
            equations: vec![
                "H_j(ω) = 1 / (ω_j² − ω² + 2i·ζ_j·ω_j·ω)   (eq. 17, the modal receptance)".into(),
                "modal:  z(ω) = Σ_j φ_j (φ_jᵀ f_i) H_j(ω),   exact:  z(ω) = (K − ω²M + iωC)⁻¹ f_i".into(),
                "f_1 = k_t1·e₃ (front), f_2 = k_t2·e₄ (rear): the force of a unit road displacement".into(),
            ],
            meaning: format!(
                "How much each coordinate moves per metre of road under one wheel, at the band's edges and the natural frequencies: the peaks at ω_j are the resonances, |H_j(ω_j)| = 1/(2ζ_jω_j²). Over these frequencies the modal sum differs from the exact receptance by at most {} % (front input) and {} % (rear input) in the mass-weighted norm √(Σ m_k|Δz_k|²): the coupling eq. (14) drops.",
                sig(100.0 * worst_f, 2),
                sig(100.0 * worst_r, 2)
            ),
            facts: vec![],
            tables: vec![
                front,
                rear,
                Table {
                    key: "resonance_peaks",
                    caption: "Peak of each modal receptance, |H_j(ω_j)| = 1/(2ζ_jω_j²), s²".into(),
                    columns: ["mode", "|H_j(ω_j)| (s²)"].map(String::from).to_vec(),
                    rows: peaks.iter().enumerate().map(|(j, v)| row(format!("{}", j + 1), [*v])).collect(),
                },
            ],
        };

        // (e) eq. (9).
        let mut road_facts = vec![
            Fact { key: "a_b", label: "roughness A_b".into(), value: road.a_b, unit: "m" },
            Fact { key: "speed", label: "speed v".into(), value: road.speed, unit: "m/s" },
            Fact {
                key: "velocity_psd",
                label: "A_b·v, the (white) PSD of the road's velocity".into(),
                value: road.velocity_psd(),
                unit: "m²/s",
            },
            Fact { key: "band_lo", label: "band bottom".into(), value: lo, unit: "rad/s" },
            Fact { key: "band_hi", label: "band top".into(), value: hi, unit: "rad/s" },
        ];
        let delay_words = match road.delay_s(p.get(Param::L1) + p.get(Param::L2)) {
            Some(tau) => {
                road_facts.push(Fact { key: "delay", label: "wheelbase delay τ = L/v".into(), value: tau, unit: "s" });
                format!(" The rear wheel meets the same road τ = L/v = {} s later, which the mean squares take into account (the wheelbase filter |T₁ + T₂e^{{−iωτ}}|²).", sig(tau, 3))
            }
            None => {
                " The rear wheel's road is independent of the front's, with the same PSD (the paper's eq. 10).".into()
            }
        };
        let road_step = Step {
            id: STEP_IDS[4],
            title: "Road PSD, eq. (9)".into(),
            equations: vec![
                "S(ω) = A_b·v / ω²   (two-sided, m²/(rad/s))".into(),
                "mean squares over the band:  E[y²] = 2 ∫_a^b S_y(ω) dω,   a, b the band's edges".into(),
            ],
            meaning: format!(
                "The road's velocity is white noise of PSD A_b·v = {} m²/s, so its displacement PSD falls as 1/ω²: from the band's bottom ({} Hz) to ω₁ ({} Hz) it drops by a factor {}. The displacements' mean squares grow without limit as the band's bottom goes to 0, which is why a band is given.{delay_words}",
                sig(road.velocity_psd(), 4),
                sig(hz(lo), 3),
                sig(mv.frequency_hz[0], 4),
                sig(road.psd(lo) / road.psd(mv.omega_rad_s[0]), 3),
            ),
            facts: road_facts,
            tables: vec![Table {
                key: "road_psd",
                caption: "S(ω) at the band's edges and the natural frequencies".into(),
                columns: ["ω", "ω (rad/s)", "f (Hz)", "S(ω) (m²/(rad/s))"].map(String::from).to_vec(),
                rows: omegas.iter().map(|(label, w)| row(label.clone(), [*w, hz(*w), road.psd(*w)])).collect(),
            }],
        };

        // (f) eq. (18).
        let diffs: Vec<(Response, f64, f64, f64)> = Response::ALL
            .iter()
            .map(|r| {
                let key = r.info().key;
                let (m, e) = (mv.mean_square_modal[key], mv.mean_square_exact[key]);
                (*r, m, e, rel(m, e))
            })
            .collect();
        let worst = diffs.iter().max_by(|a, b| a.3.abs().total_cmp(&b.3.abs())).expect("outputs");
        let least = diffs.iter().min_by(|a, b| a.3.abs().total_cmp(&b.3.abs())).expect("outputs");
        let ratios: Vec<f64> = (0..3).map(|g| mv.omega_rad_s[g + 1] / mv.omega_rad_s[g]).collect();
        let closest = (0..3).min_by(|a, b| ratios[*a].total_cmp(&ratios[*b])).expect("three gaps");
        let zeta_max = mv.zeta.iter().copied().fold(0.0, f64::max);
        let mean_squares = Step {
            id: STEP_IDS[5],
            title: "Mean squares, eq. (18)".into(),
            equations: vec![
                "mean square  E[y²] = 2 ∫_a^b |T_y(ω)|² S(ω) dω   (eq. 18; T_y the output's transfer, from z(ω) of eq. 17)".into(),
                "independent inputs: |T_y1|² + |T_y2|²;   rear on the front's track: |T_y1 + T_y2·e^{−iωτ}|²".into(),
                "r.m.s. (root mean square) = √E[y²]".into(),
            ],
            meaning: format!(
                "The mean square of an output is {} Its r.m.s. is {} \
                 The modal method (eqs. 14, 17) and the exact one differ most for {} (the modal value is {} % {} the exact one) and least for {} ({} %). The difference is the cross terms between modes that eq. (14)'s decoupling drops; they weigh more where modes are close (here modes {} and {}, ω{}/ω{} = {}) and where damping is large (ζ up to {}).",
                GLOSSARY[0].definition,
                GLOSSARY[1].definition.trim_start_matches("root mean square: "),
                worst.0.info().label,
                sig(100.0 * worst.3.abs(), 2),
                if worst.3 < 0.0 { "below" } else { "above" },
                least.0.info().label,
                sig(100.0 * least.3.abs(), 2),
                closest + 1,
                closest + 2,
                closest + 2,
                closest + 1,
                sig(ratios[closest], 3),
                sig(zeta_max, 3),
            ),
            facts: vec![],
            tables: vec![Table {
                key: "mean_squares",
                caption: format!("Mean squares over {}–{} rad/s, both methods", sig(lo, 5), sig(hi, 5)),
                columns: ["output (unit)", "modal", "exact", "(modal − exact)/exact", "r.m.s. exact"]
                    .map(String::from)
                    .to_vec(),
                rows: diffs
                    .iter()
                    .map(|(r, m, e, d)| {
                        let i = r.info();
                        // Words, not the code name: the key rides along for links and tests.
                        Row { key: Some(i.key), ..row(format!("mean square of {} ({})", i.label, i.unit), [*m, *e, *d, e.sqrt()]) }
                    })
                    .collect(),
            }],
        };

        Ok(Explanation {
            version: crate::VERSION,
            inputs,
            steps: vec![matrices, modes, damping, transfer, road_step, mean_squares],
        })
    }

    /// The step `id`, if there is one.
    pub fn step(&self, id: &str) -> Option<&Step> {
        self.steps.iter().find(|s| s.id == id)
    }
}

impl Step {
    /// The table `key`, if there is one.
    pub fn table(&self, key: &str) -> Option<&Table> {
        self.tables.iter().find(|t| t.key == key)
    }

    /// The fact `key`, if there is one.
    pub fn fact(&self, key: &str) -> Option<f64> {
        self.facts.iter().find(|f| f.key == key).map(|f| f.value)
    }
}

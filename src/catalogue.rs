//! The output catalogue: every column a run outputs (its key, name, unit and
//! block), below the Monte-Carlo layer and the convergence rules that both read it.

use crate::numerics::max_num;
use crate::spectral::{Method, Response, N_RESPONSES};
use serde::Serialize;
/// The quantities a run outputs, each a block of consecutive columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// ω₁…ω₄: undamped natural frequencies, ascending (eq. 13), rad/s.
    Omega,
    /// ζ₁…ζ₄: modal damping ratios (eq. 14).
    Zeta,
    /// The mean squares (eqs. 16–21 and the ride outputs, N_RESPONSES of them), in [`Response::ALL`] order.
    MeanSquare,
    /// Damped natural frequencies Im λ of the coupled system (exact method only), rad/s.
    OmegaDamped,
    /// True damping ratios −Re λ/|λ| of the coupled system (exact method only).
    ZetaExact,
}

/// The column table, in column order: each quantity, its number of
/// columns, and whether only the exact method outputs it. The exact-only
/// quantities come last, so a modal run's columns are a prefix of an exact
/// run's. Column offsets, counts, keys and labels all derive from this.
pub(crate) const COLUMNS: [(Quantity, usize, bool); 5] = [
    (Quantity::Omega, 4, false),
    (Quantity::Zeta, 4, false),
    (Quantity::MeanSquare, N_RESPONSES, false),
    (Quantity::OmegaDamped, 4, true),
    (Quantity::ZetaExact, 4, true),
];

impl Quantity {
    /// The columns this quantity occupies.
    pub const fn columns(self) -> std::ops::Range<usize> {
        let mut start = 0;
        let mut k = 0;
        while k < COLUMNS.len() {
            let (q, width, _) = COLUMNS[k];
            if q as usize == self as usize {
                return start..start + width;
            }
            start += width;
            k += 1;
        }
        panic!("every quantity is in the column table")
    }

    /// Description of column `j` (0-based) of this quantity.
    fn info(self, j: usize) -> OutputInfo {
        let n = j + 1;
        let (key, label, unit, group) = match self {
            Quantity::Omega => {
                (format!("omega_{n}"), format!("natural frequency ω{n} (undamped)"), "rad/s".into(), "frequency")
            }
            Quantity::Zeta => {
                (format!("zeta_{n}"), format!("modal damping ratio ζ{n} (eq. 14)"), "–".into(), "damping")
            }
            Quantity::MeanSquare => {
                let r = Response::ALL[j].info();
                (r.key.into(), format!("mean square of {}", r.label), r.unit.into(), "mean_square")
            }
            Quantity::OmegaDamped => (
                format!("omega_damped_{n}"),
                format!("damped natural frequency ω{n},d (exact)"),
                "rad/s".into(),
                "damped_mode",
            ),
            Quantity::ZetaExact => {
                (format!("zeta_exact_{n}"), format!("true damping ratio ζ{n} (exact)"), "–".into(), "damped_mode")
            }
        };
        OutputInfo { key, label, unit, group, of: None }
    }
}

/// Number of output columns of a run with `method`.
pub const fn n_outputs(method: Method) -> usize {
    let mut n = 0;
    let mut k = 0;
    while k < COLUMNS.len() {
        let (_, width, exact_only) = COLUMNS[k];
        if !exact_only || matches!(method, Method::Exact) {
            n += width;
        }
        k += 1;
    }
    n
}

/// Description of one Monte-Carlo output column.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputInfo {
    /// Output name (`omega_1`, `body`, …).
    pub key: String,
    /// Meaning.
    pub label: String,
    /// Unit.
    pub unit: String,
    /// `frequency`, `damping`, `mean_square`, `damped_mode`, or `rms`.
    pub group: &'static str,
    /// For an r.m.s.: the mean-square output it is the root of (its key in
    /// [`crate::montecarlo::RunSummary::rms`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub of: Option<String>,
}

/// Output columns of a run with `method`, in column order: ω₁…ω₄ (rad/s),
/// ζ₁…ζ₄ (eq. 14), the mean squares (all N_RESPONSES), and for the exact method the
/// damped natural frequencies and true damping ratios (the column table).
pub fn outputs(method: Method) -> Vec<OutputInfo> {
    COLUMNS
        .iter()
        .filter(|&&(_, _, exact_only)| !exact_only || method == Method::Exact)
        .flat_map(|&(q, width, _)| (0..width).map(move |j| q.info(j)))
        .collect()
}

/// The r.m.s. √max(0, x) of a mean square `x`: a mean square is ≥ 0, and the
/// max keeps a rounding −0 from becoming NaN. (`max_num`, not `f64::max`,
/// which is a call of libm's fmax in wasm: this runs once per value.)
#[inline]
pub fn rms_of(mean_square: f64) -> f64 {
    max_num(0.0, mean_square).sqrt()
}

/// The r.m.s. √(mean square) of each mean-square output, as
/// [`crate::montecarlo::RunSummary::rms`] gives them (under the mean square's key, `of`):
/// keys `body_rms`, …, group `rms`, in m, rad, N, m/s², rad/s².
pub fn rms_outputs() -> Vec<OutputInfo> {
    Response::ALL
        .iter()
        .map(|r| {
            let i = r.info();
            OutputInfo {
                key: i.rms_key.into(),
                label: format!("r.m.s. of {}", i.label),
                unit: i.rms_unit.into(),
                group: "rms",
                of: Some(i.key.into()),
            }
        })
        .collect()
}

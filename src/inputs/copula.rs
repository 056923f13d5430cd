//! Correlated inputs by a Gaussian copula (as OpenTURNS' `NormalCopula`):
//! the twelve parameters are x_k = F_k⁻¹(Φ(z'_k)) with z' = L z, z standard
//! normal and L L^T = R the correlation matrix of the underlying normals.
//! For normal marginals ρ is the Pearson correlation of the parameters (up
//! to their truncation at 0); for others it is the correlation of their
//! normal scores Φ⁻¹(F_k(x_k)), and the rank correlations follow from it
//! (Spearman ρ_S = (6/π) asin(ρ/2)).

use crate::error::{Error, Num, Result, Rule};
use crate::params::{Param, N_PARAMS};
use serde::{Deserialize, Serialize};

/// One pair of the config's `correlation` list.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Correlation {
    /// First parameter.
    pub a: Param,
    /// Second parameter.
    pub b: Param,
    /// ρ, the correlation of their underlying normals, |ρ| < 1.
    pub rho: f64,
}

/// A validated correlation matrix R and its Cholesky factor L (computed
/// once per run; only +, ×, ÷ and √, so identical on every platform).
#[derive(Debug, Clone, PartialEq)]
pub struct Copula {
    /// The lower-triangular factor, row by row.
    l: [[f64; N_PARAMS]; N_PARAMS],
    /// The rows of L that are not rows of the identity (the correlated
    /// parameters), ascending: the others keep z'_k = z_k.
    rows: Vec<usize>,
}

/// Smallest Cholesky pivot accepted: below it R is numerically singular
/// (a smallest eigenvalue about this small), and L would amplify rounding.
const MIN_PIVOT: f64 = 1e-10;

impl Copula {
    /// Every rule `pairs` break, at most one per pair (`correlation[i].rho`,
    /// `correlation[i].b`), then, if each pair is valid, positive
    /// definiteness of the whole matrix (`correlation`, naming the pairs that
    /// make it singular and its smallest eigenvalue).
    pub fn errors(pairs: &[Correlation]) -> Vec<Error> {
        let mut errors = Vec::new();
        for (i, c) in pairs.iter().enumerate() {
            if c.a == c.b {
                errors.push(Error::invalid(
                    format!("correlation[{i}].b"),
                    c.b.key(),
                    "a parameter cannot be correlated with itself (a and b must differ)",
                ));
            } else if let Some(j) = pairs[..i].iter().position(|d| same_pair(c, d)) {
                errors.push(Error::invalid(
                    format!("correlation[{i}]"),
                    format!("{}–{}", c.a.key(), c.b.key()),
                    format!("this pair is already given at correlation[{j}] (each pair once, in either order)"),
                ));
            } else if !(c.rho.is_finite() && c.rho.abs() < 1.0) {
                errors.push(Error::invalid(format!("correlation[{i}].rho"), Num(c.rho), "must be in (−1, 1)").with(
                    Rule::Range {
                        lo: -1.0,
                        hi: 1.0,
                        lo_open: true,
                        hi_open: true,
                        unit: String::new(),
                        supported: false,
                    },
                ));
            }
        }
        if errors.is_empty() {
            if let Err(e) = Self::new(pairs) {
                errors.push(e);
            }
        }
        errors
    }

    /// The copula of `pairs` (others 0), or None when there are none. The
    /// pairs must pass [`Copula::errors`]; a matrix that is not positive
    /// definite is an error at `correlation`.
    pub fn new(pairs: &[Correlation]) -> Result<Option<Copula>> {
        if pairs.is_empty() {
            return Ok(None);
        }
        let r = matrix(pairs);
        let mut l = [[0.0; N_PARAMS]; N_PARAMS];
        for j in 0..N_PARAMS {
            let d = r[j][j] - l[j][..j].iter().map(|x| x * x).sum::<f64>();
            if !(d > MIN_PIVOT) {
                return Err(not_positive_definite(pairs, &r));
            }
            let djj = d.sqrt();
            l[j][j] = djj;
            for i in j + 1..N_PARAMS {
                let s = r[i][j] - l[i][..j].iter().zip(&l[j][..j]).map(|(a, b)| a * b).sum::<f64>();
                l[i][j] = s / djj;
            }
        }
        let rows = (0..N_PARAMS).filter(|&i| (0..i).any(|k| l[i][k] != 0.0)).collect();
        Ok(Some(Copula { l, rows }))
    }

    /// z' = L z, in place (the uncorrelated parameters' z_k unchanged).
    pub fn correlate(&self, z: &mut [f64; N_PARAMS]) {
        let z0 = *z;
        for &i in &self.rows {
            let row = &self.l[i];
            z[i] = row[..=i].iter().zip(&z0[..=i]).map(|(a, b)| a * b).sum();
        }
    }

    /// The factor L, row by row.
    pub fn factor(&self) -> &[[f64; N_PARAMS]; N_PARAMS] {
        &self.l
    }
}

fn same_pair(c: &Correlation, d: &Correlation) -> bool {
    (c.a == d.a && c.b == d.b) || (c.a == d.b && c.b == d.a)
}

/// R: ones on the diagonal, ρ at each pair (both orders), zero elsewhere.
pub fn matrix(pairs: &[Correlation]) -> [[f64; N_PARAMS]; N_PARAMS] {
    let mut r = [[0.0; N_PARAMS]; N_PARAMS];
    for (i, row) in r.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for c in pairs {
        r[c.a.index()][c.b.index()] = c.rho;
        r[c.b.index()][c.a.index()] = c.rho;
    }
    r
}

/// The error for a matrix that is not positive definite, or too close to
/// singular (a pivot ≤ [`MIN_PIVOT`], so λ_min ≤ MIN_PIVOT): its smallest
/// eigenvalue (nalgebra's symmetric eigensolver) and the pairs among the
/// parameters its eigenvector involves (|v_k| > 0.05), which are the ones
/// to relax.
fn not_positive_definite(pairs: &[Correlation], r: &[[f64; N_PARAMS]; N_PARAMS]) -> Error {
    let m = nalgebra::SMatrix::<f64, N_PARAMS, N_PARAMS>::from_fn(|i, j| r[i][j]);
    let eig = nalgebra::SymmetricEigen::new(m);
    let (k, lambda) =
        eig.eigenvalues.iter().copied().enumerate().min_by(|a, b| a.1.total_cmp(&b.1)).expect("12 eigenvalues");
    let v = eig.eigenvectors.column(k);
    let involved = |p: Param| v[p.index()].abs() > 0.05;
    let named: Vec<String> = pairs
        .iter()
        .filter(|c| involved(c.a) && involved(c.b))
        .map(|c| format!("{}–{} ({})", c.a.key(), c.b.key(), Num(c.rho)))
        .collect();
    let pairs_named = if named.is_empty() { "given".to_string() } else { named.join(", ") };
    // A positive eigenvalue means the matrix is positive definite but too
    // close to singular for the draws (a Cholesky pivot ≤ MIN_PIVOT, which
    // bounds the smallest eigenvalue from above): say so, with the threshold.
    let what = if lambda > 0.0 {
        format!(
            "is too close to singular (smallest eigenvalue {lambda:.3e}, at most the {MIN_PIVOT:e} the draws need): \
             the pairs {pairs_named} make it so"
        )
    } else {
        format!(
            "is not positive definite (smallest eigenvalue {lambda:.3e}): the pairs {pairs_named} cannot hold together"
        )
    };
    Error::invalid(
        "correlation",
        format!("{} pair(s)", pairs.len()),
        format!("the correlation matrix {what}; reduce their |rho|"),
    )
}

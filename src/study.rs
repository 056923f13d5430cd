//! The paper's numerical study (section 4): Table 1 means, CoV 0.1 for one
//! parameter at a time or all together, N = 10 000; and the printed values
//! of Tables 2 and 3 to compare against.

use crate::error::{Error, Result};
use crate::montecarlo::{Distribution, ParamSpec, RunSpec, RunSummary, Uncertainty};
use crate::params::Param;
use crate::ride::Seat;
use crate::road::{Band, Road};
use crate::spectral::Method;
use serde::Serialize;

/// Which parameters are random in a study row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Varied {
    /// The deterministic mean vehicle (n = 0).
    None,
    /// One parameter with CoV 0.1, the others fixed at their means.
    One(Param),
    /// All twelve parameters with CoV 0.1.
    All,
}

impl Varied {
    /// Row label: `none`, a parameter key, or `all`.
    pub fn name(&self) -> &'static str {
        match self {
            Varied::None => "none",
            Varied::One(p) => p.key(),
            Varied::All => "all",
        }
    }

    /// The study row named `name` (`none`, a parameter key, `all`).
    pub fn from_name(name: &str) -> Result<Varied> {
        rows()
            .into_iter()
            .find(|v| v.name() == name)
            .ok_or_else(|| Error::invalid("varied", name, "must be none, all or a parameter key (ms, Is, mu1, …, l2)"))
    }
}

impl std::fmt::Display for Varied {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Serialize for Varied {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// The 14 rows of Table 3 in the paper's order (Table 2 omits the c_s rows).
pub fn rows() -> Vec<Varied> {
    // Table 3's parameter rows follow the paper's parameter order, which is Param::ALL's.
    std::iter::once(Varied::None).chain(Param::ALL.map(Varied::One)).chain(std::iter::once(Varied::All)).collect()
}

/// Coefficient of variation of the paper's study.
pub const STUDY_COV: f64 = 0.1;

/// The run of one study row: Table 1 means, CoV 0.1 for the varied
/// parameters, the paper's road, the given band, method, N and seed.
pub fn row_spec(varied: Varied, band: Band, method: Method, samples: u64, seed: u64) -> Result<RunSpec> {
    let specs = Param::ALL.map(|p| {
        let random = match varied {
            Varied::None => false,
            Varied::One(q) => q == p,
            Varied::All => true,
        };
        ParamSpec {
            mean: p.info().table1,
            cov: if random { STUDY_COV } else { 0.0 },
            distribution: Distribution::Normal,
        }
    });
    Ok(RunSpec {
        uncertainty: Uncertainty::new(specs)?,
        road: Road::default(),
        seat: Seat::default(),
        band,
        method,
        samples,
        seed,
        sampling: crate::sampling::Scheme::Random,
        target: None,
        limits: Default::default(),
    })
}

/// The fields of a config that a study asked for on its own (the page's
/// `window.halfcar.study(config)`) may give: its band, method, N and seed.
/// The rest is the paper's (Table 1 means, CoV 0.1, its road and seat).
pub const CONFIG_FIELDS: [&str; 4] = ["band_rad_s", "method", "samples", "seed"];

/// The config of a study asked for on its own, validated and complete:
/// only [`CONFIG_FIELDS`]; any other field is refused by name (as
/// `halfcar paper` takes no config), since the study would not use it.
pub fn config_of(value: serde_json::Value) -> Result<crate::config::Config> {
    if let serde_json::Value::Object(map) = &value {
        if let Some(key) = map.keys().find(|k| !CONFIG_FIELDS.contains(&k.as_str())) {
            return Err(Error::invalid(
                key.as_str(),
                crate::error::clip(&map[key].to_string()),
                format!(
                    "the paper study does not use it: it takes only {} (the parameters, road and seat are the paper's)",
                    CONFIG_FIELDS.join(", ")
                ),
            ));
        }
    }
    let spec = crate::config::Config::from_value(value)?.to_spec()?;
    Ok(crate::config::Config::from_spec(&spec))
}

/// A printed (mean, standard deviation) pair.
pub type Printed = (f64, f64);

/// Table 2 as printed: ω_j mean and standard deviation, rad/s, j = 1…4.
/// The OCR's `1.4463e6` (row m_u1, S_ω3) is read as 1.4463e-6.
pub fn table2(varied: Varied) -> Option<[Printed; 4]> {
    use Param::*;
    let row = match varied {
        Varied::None => [(4.6806, 0.0), (6.3951, 0.0), (29.2741, 0.0), (44.2143, 0.0)],
        Varied::One(Ms) => [(4.4124, 1.5346), (6.4156, 0.1570), (29.2744, 0.0030), (44.2159, 0.0181)],
        Varied::One(Is) => [(4.5001, 1.2705), (6.4191, 0.1757), (29.2746, 0.0046), (44.2158, 0.0153)],
        Varied::One(Mu1) => [(4.6806, 1.7761e-5), (6.3951, 0.0046), (29.2741, 1.4463e-6), (44.3664, 2.2328)],
        Varied::One(Mu2) => [(4.6806, 0.0011), (6.3951, 3.0496e-5), (29.3760, 1.4738), (44.2143, 4.3299e-7)],
        Varied::One(Ks1) => [(4.6804, 0.0015), (6.3863, 0.1854), (29.2741, 1.9989e-7), (44.2132, 0.9091)],
        Varied::One(Ks2) => [(4.6745, 0.1929), (6.3953, 0.0027), (29.2753, 0.2373), (44.2143, 2.2220e-6)],
        Varied::One(Kt1) => [(4.6805, 0.0010), (6.3851, 0.1336), (29.2741, 1.9962e-6), (44.1889, 1.2904)],
        Varied::One(Kt2) => [(4.6768, 0.0394), (6.3951, 5.5457e-4), (29.2400, 1.2322), (44.2143, 1.4359e-7)],
        Varied::One(L1) => [(4.3879, 1.5790), (6.4118, 0.3002), (29.2741, 1.3219e-5), (44.2162, 0.0294)],
        Varied::One(L2) => [(4.3393, 1.7091), (6.4089, 0.0377), (29.2746, 0.0091), (44.2143, 3.9161e-5)],
        Varied::All => [(4.0998, 2.3417), (6.4495, 0.4498), (29.3639, 2.0153), (44.3473, 2.7629)],
        Varied::One(Cs1 | Cs2) => return None,
    };
    Some(row)
}

/// Table 3 as printed (numbers only; the unit headers lost their exponent
/// signs, see `docs/validation.md`): mean and standard deviation of the mean
/// squares of body bounce, pitch, front wheel and rear wheel.
pub fn table3(varied: Varied) -> [Printed; 4] {
    use Param::*;
    match varied {
        Varied::None => [(2.7531, 0.0), (61.2658, 0.0), (1.0414, 0.0), (8.7759, 0.0)],
        Varied::One(Ms) => [(2.7873, 73.6973), (61.7905, 4.9045), (1.0245, 133.1999), (8.7487, 112.4368)],
        Varied::One(Is) => [(2.7309, 41.9330), (61.8825, 2.8877), (1.0242, 126.1182), (8.7191, 55.0714)],
        Varied::One(Mu1) => [(2.7508, 7.4168), (61.2414, 2.2477), (1.0405, 16.5686), (8.7733, 5.3070)],
        Varied::One(Mu2) => [(2.7454, 18.4273), (61.2085, 4.9764), (1.0371, 46.5648), (8.7515, 29.8518)],
        Varied::One(Cs1) => [(2.7531, 0.1774), (61.2657, 0.0353), (1.0414, 1.4590), (8.7758, 1.5383)],
        Varied::One(Cs2) => [(2.7542, 4.4651), (61.2821, 0.9915), (1.0430, 34.9298), (8.7874, 28.9713)],
        Varied::One(Ks1) => [(2.7830, 21.5635), (60.3418, 6.6719), (1.0294, 98.9414), (8.7456, 16.8911)],
        Varied::One(Ks2) => [(2.7690, 10.0367), (61.5951, 1.4093), (1.0403, 19.9863), (8.7749, 26.9630)],
        Varied::One(Kt1) => [(2.7814, 10.8305), (61.8612, 1.0039), (1.0606, 146.0841), (8.8048, 78.4056)],
        Varied::One(Kt2) => [(2.7536, 19.7375), (61.2539, 5.6703), (1.0405, 86.6988), (8.8639, 89.0602)],
        Varied::One(L1) => [(2.6483, 23.2473), (61.6481, 11.0713), (1.0239, 160.8900), (8.6768, 62.6106)],
        Varied::One(L2) => [(2.9052, 84.4541), (62.7997, 10.5128), (1.0301, 105.0050), (8.8633, 42.9070)],
        Varied::All => [(3.1133, 237.3606), (55.4829, 36.7227), (1.0395, 940.1963), (8.8847, 516.9753)],
    }
}

/// Output keys of Table 2's columns.
pub const TABLE2_KEYS: [&str; 4] = ["omega_1", "omega_2", "omega_3", "omega_4"];
/// Output keys of Table 3's columns.
pub const TABLE3_KEYS: [&str; 4] = ["body", "pitch", "front_wheel", "rear_wheel"];

/// One computed row of the study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    /// Which parameters are random (serialised as its name).
    pub varied: Varied,
    /// Statistics of every output, as `halfcar run` prints them.
    #[serde(flatten)]
    pub summary: RunSummary,
}

/// Half a unit of the last digit the paper prints for `printed`: four
/// decimals for |x| ≥ 10⁻³ (e.g. `4.6806`, `0.0030`), five significant
/// digits below (e.g. `1.7761e-5`).
pub fn printed_half_unit(printed: f64) -> f64 {
    let a = printed.abs();
    if a == 0.0 || a >= 1e-3 {
        0.5e-4
    } else {
        0.5 * 10f64.powi(libm::floor(libm::log10(a)) as i32 - 4)
    }
}

/// Deviation of a computed statistic from a printed one in combined
/// standard uncertainties: `(computed − printed)/√(2·se² + u²)`. `se` is our
/// Monte-Carlo standard error; the paper's estimate has its own, taken equal
/// to ours since it used the same N = 10 000 (hence 2·se²); `u = h/√3` is
/// the standard uncertainty of the paper's rounding to half-unit `h`.
pub fn deviation(computed: f64, se: f64, printed: f64) -> f64 {
    let u = printed_half_unit(printed) / 3f64.sqrt();
    (computed - printed) / (2.0 * se * se + u * u).sqrt()
}

/// The standard errors a deviation uses, of the mean and of the std: the
/// summary's, and 0 for a std that is exactly 0 (every sample equal, N ≥ 4:
/// no Monte-Carlo error); None where N is too small for one (N < 2, N < 4),
/// where no deviation can be given.
fn deviation_errors(o: &crate::stats::Summary, samples: u64) -> (Option<f64>, Option<f64>) {
    (o.se_mean, o.se_std.or((samples >= 4 && o.std == 0.0).then_some(0.0)))
}

/// Run every row of the study with `threads` native threads.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(band: Band, method: Method, samples: u64, seed: u64, threads: usize) -> Result<Vec<StudyRow>> {
    rows()
        .into_iter()
        .map(|v| {
            let spec = row_spec(v, band, method, samples, seed)?;
            let summary = spec.run(threads)?.summary(seed);
            complete(v, &summary)?;
            Ok(StudyRow { varied: v, summary })
        })
        .collect()
}

/// A study row's run must be complete: the tables compare rows of the same N,
/// so a row that stopped at a sample outside the supported range fails the
/// study (as it did before runs kept what they computed), with its reason.
pub fn complete(v: Varied, s: &RunSummary) -> Result<()> {
    match &s.stopped {
        None => Ok(()),
        Some(st) => Err(Error::numerical(
            format!("the study's row {}", v.name()),
            format!(
                "stopped at sample {}: {}",
                st.sample,
                st.reason.trim_end_matches(" (outside the supported range)")
            ),
        )),
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    /// A study asked for on its own takes its band, method, N and seed, and
    /// refuses any other field by name (it would not use it).
    #[test]
    fn a_study_config_refuses_what_the_study_does_not_use() {
        let c = config_of(serde_json::json!({"samples": 400, "seed": 3, "method": "exact"})).unwrap();
        assert_eq!((c.samples, c.seed, c.method), (Some(400.into()), Some(3.into()), Some(Method::Exact)));
        for (v, field) in [
            (serde_json::json!({"correlation": [{"a": "ms", "b": "Is", "rho": 0.5}]}), "correlation"),
            (serde_json::json!({"parameters": {"ms": {"cov": 0.1}}}), "parameters"),
            (serde_json::json!({"road": {"speed": 10}, "samples": 10}), "road"),
        ] {
            let e = config_of(v.clone()).expect_err(&v.to_string());
            assert_eq!(e.field(), field, "{v}: {e}");
            assert!(e.to_string().contains("the paper study does not use it"), "{e}");
        }
        assert_eq!(config_of(serde_json::json!({"samples": 0})).unwrap_err().field(), "samples");
    }

    #[test]
    fn fourteen_rows_in_the_papers_order() {
        let r = rows();
        assert_eq!(r.len(), 14);
        assert_eq!(r[0].name(), "none");
        assert_eq!(r[5].name(), "cs1");
        assert_eq!(r[13].name(), "all");
        assert_eq!(r.iter().filter(|v| table2(**v).is_some()).count(), 12);
        for v in &r {
            assert_eq!(Varied::from_name(v.name()).unwrap(), *v);
        }
    }

    #[test]
    fn an_unknown_row_name_is_an_error() {
        for bad in ["", "None", "ms ", "mz", "all_"] {
            assert_eq!(Varied::from_name(bad).unwrap_err().field(), "varied", "{bad:?}");
        }
    }

    /// Without a standard error (N < 2 for a mean, N < 4 for a std) there is
    /// no Δ, never one computed as if the error were 0; a std that is exactly
    /// 0 (the mean vehicle's row) has no Monte-Carlo error and keeps its Δ.
    #[test]
    fn no_deviation_without_a_standard_error() {
        for (n, std_has_se) in [(2, false), (4, true)] {
            let rows = run(Band::iso2631(), Method::Modal, n, 1, 1).unwrap();
            for r in &rows {
                let c = compare(r.varied, &r.summary);
                for cell in c.table2.iter().chain(&c.table3).filter(|c| c.paper_si.is_some()) {
                    let want = cell.statistic == "mean" || std_has_se;
                    assert_eq!(cell.se.is_some(), want, "N = {n}, {} {}", c.varied, cell.output);
                    assert_eq!(cell.deviation.is_some(), want, "N = {n}, {} {}", c.varied, cell.output);
                }
                if r.varied == Varied::None && n == 4 {
                    assert!(c.table2.iter().filter(|c| c.statistic == "std").all(|c| c.se == Some(0.0)));
                }
            }
            let text = render_text(&rows, Band::iso2631(), Method::Modal, n, 1);
            assert_eq!(text.contains("± – | 1.5346 | Δ –"), !std_has_se, "{text}");
        }
    }

    #[test]
    fn row_specs_vary_what_they_say() {
        let s = row_spec(Varied::One(Param::L2), Band::iso2631(), Method::Modal, 10, 1).unwrap();
        for p in Param::ALL {
            assert_eq!(s.uncertainty.spec(p).cov, if p == Param::L2 { 0.1 } else { 0.0 });
        }
    }
}

/// Scale that turns Table 3's printed numbers into SI, per column
/// (mean, standard deviation), where the garbled unit headers can be read
/// with confidence; None where they cannot (see `docs/validation.md`).
pub const TABLE3_SCALE: [Option<(f64, f64)>; 4] = [None, None, None, None];

/// One compared statistic: computed value, its standard error, the paper's
/// printed value (in SI where the scale is known) and the deviation.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Cell {
    /// Output key (`omega_1`, `body`, …).
    pub output: String,
    /// `mean` or `std`.
    pub statistic: String,
    /// Computed value.
    pub computed: f64,
    /// Its Monte-Carlo standard error.
    pub se: Option<f64>,
    /// The number the paper prints.
    pub printed: f64,
    /// The printed number in SI units, where its scale is known.
    pub paper_si: Option<f64>,
    /// [`deviation`] of computed from `paper_si`.
    pub deviation: Option<f64>,
}

/// Table 2 and Table 3 cells of one study row.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct RowComparison {
    /// `none`, a parameter key, or `all`.
    pub varied: String,
    /// Row title as in the paper (`n_m_s = 0.1`).
    pub title: String,
    /// Table 2 cells (absent for the c_s rows, which Table 2 lacks).
    pub table2: Vec<Cell>,
    /// Table 3 cells.
    pub table3: Vec<Cell>,
}

/// Compare a computed row with the paper's printed values.
pub fn compare(varied: Varied, summary: &RunSummary) -> RowComparison {
    let mut t2 = Vec::new();
    let mut t3 = Vec::new();
    let stats = |key: &'static str| summary.outputs.get(key);
    if let Some(paper) = table2(varied) {
        for (j, key) in TABLE2_KEYS.iter().enumerate() {
            if let Some(o) = stats(key) {
                let (se_mean, se_std) = deviation_errors(o, summary.samples);
                for (stat, x, se, p) in [("mean", o.mean, se_mean, paper[j].0), ("std", o.std, se_std, paper[j].1)] {
                    t2.push(Cell {
                        output: key.to_string(),
                        statistic: stat.to_string(),
                        computed: x,
                        se,
                        printed: p,
                        paper_si: Some(p),
                        deviation: se.map(|e| deviation(x, e, p)),
                    });
                }
            }
        }
    }
    let paper = table3(varied);
    for (j, key) in TABLE3_KEYS.iter().enumerate() {
        if let Some(o) = stats(key) {
            let scale = TABLE3_SCALE[j];
            let (se_mean, se_std) = deviation_errors(o, summary.samples);
            for (k, (stat, x, se, p)) in
                [("mean", o.mean, se_mean, paper[j].0), ("std", o.std, se_std, paper[j].1)].into_iter().enumerate()
            {
                let si = scale.map(|(a, b)| p * if k == 0 { a } else { b });
                t3.push(Cell {
                    output: key.to_string(),
                    statistic: stat.to_string(),
                    computed: x,
                    se,
                    printed: p,
                    paper_si: si,
                    deviation: si.zip(se).map(|(q, e)| deviation(x, e, q)),
                });
            }
        }
    }
    RowComparison { varied: varied.name().to_string(), title: row_title(varied), table2: t2, table3: t3 }
}

/// Plain-text rendering of the study beside the paper's Tables 2 and 3.
pub fn render_text(rows: &[StudyRow], band: Band, method: Method, samples: u64, seed: u64) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let [lo_hz, hi_hz] = band.hz();
    let _ = writeln!(
        s,
        "halfcar {} — the paper's study: Table 1 means, CoV n = 0.1, N = {samples}, seed {seed}, method {}, band {:.4}–{:.4} rad/s ({lo_hz:.3}–{hi_hz:.3} Hz)",
        crate::VERSION,
        method.name(),
        band.lo_rad_s(),
        band.hi_rad_s()
    );
    let _ = writeln!(s, "Each cell: computed ± Monte-Carlo standard error | paper's printed value | Δ = (computed − paper)/√(2se² + u²): our and the paper's Monte-Carlo errors (same N) and the printed rounding u = (half a last digit)/√3.\n");
    let comparisons: Vec<RowComparison> = rows.iter().map(|r| compare(r.varied, &r.summary)).collect();
    let _ = writeln!(s, "Table 2 — natural frequencies ω_j, rad/s");
    for c in comparisons.iter().filter(|c| !c.table2.is_empty()) {
        let _ = writeln!(s, "{}", c.title);
        for (j, pair) in c.table2.chunks(2).enumerate() {
            let _ = writeln!(s, "  ω{}  mean {} | std {}", j + 1, cell(&pair[0]), cell(&pair[1]));
        }
    }
    let _ = writeln!(s, "\nTable 3 — mean squares (computed in SI: m², rad²; the paper's numbers as printed, see docs/validation.md for their units)");
    let names = ["x_s  body   (m²)  ", "θ    pitch  (rad²)", "x_u1 front  (m²)  ", "x_u2 rear   (m²)  "];
    for c in &comparisons {
        let _ = writeln!(s, "{}", c.title);
        for (j, pair) in c.table3.chunks(2).enumerate() {
            let _ = writeln!(s, "  {}  mean {} | std {}", names[j], cell(&pair[0]), cell(&pair[1]));
        }
    }
    let _ = writeln!(s, "\nWhy entries differ from the paper: docs/validation.md");
    s
}

fn row_title(v: Varied) -> String {
    match v {
        Varied::None => "n = 0 (mean vehicle)".into(),
        Varied::One(p) => format!("n_{} = 0.1", p.info().symbol),
        Varied::All => "n = 0.1 (all twelve)".into(),
    }
}

/// At least five significant digits and four decimals (as the paper prints), fixed or scientific.
fn sig5(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        "0".into()
    } else if (1e-2..1e5).contains(&a) {
        let decimals = (4 - libm::floor(libm::log10(a)) as i32).max(4) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.4e}")
    }
}

fn cell(c: &Cell) -> String {
    // No standard error (N < 2 for a mean, N < 4 for a std): no Δ either.
    let se_txt = c.se.map_or("–".to_string(), |e| format!("{e:.1e}"));
    match (c.paper_si, c.deviation) {
        (Some(p), Some(d)) => format!("{} ± {se_txt} | {p} | Δ = {d:+.1}", sig5(c.computed)),
        (Some(p), None) => format!("{} ± {se_txt} | {p} | Δ –", sig5(c.computed)),
        _ => format!("{} ± {se_txt} | printed {}", sig5(c.computed), c.printed),
    }
}

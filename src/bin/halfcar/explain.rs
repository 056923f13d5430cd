//! The classroom subcommands: `halfcar explain --config FILE [--json]`, the
//! explain view's document ([`halfcar::explain::Explanation`]) as JSON or
//! plain text, and `halfcar modes`, a mode's motion as the page animates it
//! ([`halfcar::modes::ModeMotion`], JSON).

use super::{read_config, CliError, Options, Printed};
use halfcar::explain::Explanation;
use halfcar::modes::{ModeMotion, MotionKind};

/// `halfcar explain [--config FILE] [--json]`.
pub(super) fn explain(o: &mut Options) -> Result<Printed<Explanation>, CliError> {
    let path = o.path("--config")?;
    let json = o.flag("--json");
    o.finish()?;
    let spec = read_config(path)?.to_spec()?;
    Ok(Printed::either(Explanation::new(&spec)?, json, render))
}

/// `halfcar modes [--config FILE] [--mode J] [--kind undamped|damped|exact] [--frames F] [--periods P]`:
/// the motion of mode J of the mean vehicle (defaults 1, undamped, 60 frames per period, 12 periods), as JSON.
pub(super) fn modes(o: &mut Options) -> Result<Printed<ModeMotion>, CliError> {
    let path = o.path("--config")?;
    let mode = o.count("--mode", u64::MAX, "a mode 1 to 4")?.unwrap_or(1);
    let kind = MotionKind::from_name(o.value("--kind")?.unwrap_or("undamped"))?;
    let frames = o.count("--frames", u64::MAX, "a whole number of frames per period")?.unwrap_or(60);
    let periods = o.count("--periods", u64::MAX, "a whole number of periods")?.unwrap_or(12);
    o.finish()?;
    let spec = read_config(path)?.to_spec()?;
    Ok(Printed::json(ModeMotion::new(&spec.uncertainty.mean_vehicle(), mode, kind, frames, periods)?))
}

/// The document as text: each step's title, equations, meaning, facts and tables.
fn render(d: &Explanation) -> String {
    let mut s = format!("halfcar {} — explain\n{}\n", d.version, d.inputs);
    for step in &d.steps {
        s.push_str(&format!("\n== {} [{}]\n", step.title, step.id));
        for e in &step.equations {
            s.push_str(&format!("    {e}\n"));
        }
        s.push_str(&format!("{}\n", step.meaning));
        for f in &step.facts {
            s.push_str(&format!("  {} = {:.6e} {}\n", f.label, f.value, f.unit));
        }
        for t in &step.tables {
            s.push_str(&format!("\n  {}\n  {}\n", t.caption, t.columns.join(" | ")));
            for r in &t.rows {
                let values: Vec<String> =
                    r.values.iter().map(|v| v.map_or_else(|| "∞".to_string(), |x| format!("{x:.6e}"))).collect();
                s.push_str(&format!("  {} | {}\n", r.label, values.join(" | ")));
            }
        }
    }
    s
}

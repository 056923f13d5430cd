//! `halfcar explain --config FILE [--json]`: the explain view's document
//! ([`halfcar::explain::Explanation`]) as JSON, or as plain text.

use super::{read_config, CliError, Options, Printed};
use halfcar::explain::Explanation;

/// `halfcar explain [--config FILE] [--json]`.
pub(super) fn explain(o: &mut Options) -> Result<Printed<Explanation>, CliError> {
    let path = o.path("--config")?;
    let json = o.flag("--json");
    o.finish()?;
    let spec = read_config(path)?.to_spec()?;
    Ok(Printed::either(Explanation::new(&spec)?, json, render))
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

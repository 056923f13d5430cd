//! `halfcar presets [--json]` lists the vehicle presets; `halfcar presets KEY`
//! prints one preset's config document, usable as `--config`
//! (`halfcar presets compact > compact.json`). The presets: `src/presets.rs`.

use super::CliError;
use halfcar::error::clip;
use halfcar::presets::{Preset, ALL};
use std::ffi::OsString;

/// The subcommand, from the arguments after `presets`.
pub(super) fn command(args: &[OsString]) -> Result<String, CliError> {
    let texts = args
        .iter()
        .map(|a| a.to_str().ok_or_else(|| CliError::Input(format!("'{}': must be UTF-8 text", a.to_string_lossy()))))
        .collect::<Result<Vec<_>, _>>()?;
    match texts.as_slice() {
        [] => list(false),
        ["--json"] => list(true),
        [key] if !key.starts_with("--") => Preset::find(key)
            .map(|p| p.source.trim_end().to_string())
            .ok_or_else(|| CliError::Input(format!("unknown preset '{}': one of {}", clip(key), keys()))),
        _ => Err(CliError::Usage("presets takes --json, or one preset KEY".into())),
    }
}

fn keys() -> String {
    ALL.iter().map(|p| p.key).collect::<Vec<_>>().join(", ")
}

/// The list as text (key, title, summary) or as JSON `[{"key", "title", "summary"}]`.
fn list(json: bool) -> Result<String, CliError> {
    let mut rows = Vec::new();
    for p in &ALL {
        rows.push((p.key, p.title, p.summary()?));
    }
    if json {
        #[derive(serde::Serialize)]
        struct Row<'a> {
            key: &'a str,
            title: &'a str,
            summary: &'a str,
        }
        let doc: Vec<_> = rows.iter().map(|(key, title, summary)| Row { key, title, summary }).collect();
        return serde_json::to_string_pretty(&doc).map_err(|e| CliError::Internal(format!("cannot write JSON: {e}")));
    }
    let mut out = String::from("Vehicle presets (halfcar presets KEY prints the config; see docs/presets.md):\n");
    for (k, t, s) in rows {
        out.push_str(&format!("  {k:<8} {t}\n           {s}\n"));
    }
    Ok(out.trim_end().to_string())
}

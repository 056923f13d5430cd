//! Vehicle presets: complete configs (the files `presets/*.json`, compiled
//! in) for the page's "Vehicle preset" menu and `halfcar presets`. A preset
//! is nothing but a config: the strict reader reads it as it reads any
//! `--config` file. Values, sources and reasoning: `docs/presets.md`; the
//! arithmetic from target ride frequencies to spring and damper rates:
//! `presets/design.py`.

use crate::config::Config;
use crate::modal::ModalAnalysis;
use crate::model::SystemMatrices;
use crate::params::Param;
use crate::Result;

/// One preset: its key (the file name without `.json`, the CLI's argument),
/// its title for the menu, and the config document as written in the file.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Key, e.g. `compact` (`presets/compact.json`).
    pub key: &'static str,
    /// Title shown in the menu.
    pub title: &'static str,
    /// The config document (JSON text, complete: every field explicit).
    pub source: &'static str,
}

/// Every preset, the paper's vehicle first.
pub const ALL: [Preset; 5] = [
    Preset { key: "paper", title: "The paper's vehicle (Table 1)", source: include_str!("../presets/paper.json") },
    Preset { key: "compact", title: "Compact car", source: include_str!("../presets/compact.json") },
    Preset { key: "suv", title: "SUV", source: include_str!("../presets/suv.json") },
    Preset { key: "bus", title: "City bus (two axles)", source: include_str!("../presets/bus.json") },
    Preset { key: "race", title: "Race car (GT, stiff springs)", source: include_str!("../presets/race.json") },
];

impl Preset {
    /// The preset of a key, if there is one.
    pub fn find(key: &str) -> Option<&'static Preset> {
        ALL.iter().find(|p| p.key == key)
    }

    /// The config, read strictly (as `halfcar run --config` reads the file).
    pub fn config(&self) -> Result<Config> {
        Config::from_json(self.source)
    }

    /// One line for the menu and the CLI's list, from the mean vehicle:
    /// body mass m_s (kg), wheelbase L = l1 + l2 (m) and the undamped natural
    /// frequencies f_j = ω_j/2π (Hz) of eq. (13), the two body modes and the
    /// two wheel-hop modes.
    pub fn summary(&self) -> Result<String> {
        let p = self.config()?.to_spec()?.uncertainty.mean_vehicle();
        let modal = ModalAnalysis::new(&SystemMatrices::new(&p))?;
        let f = modal.omega_rad_s.map(|w| w / (2.0 * std::f64::consts::PI));
        Ok(format!(
            "m_s = {:.0} kg, L = {:.2} m; body modes {:.2} and {:.2} Hz, wheel hop {:.1} and {:.1} Hz",
            p.get(Param::Ms),
            p.get(Param::L1) + p.get(Param::L2),
            f[0],
            f[1],
            f[2],
            f[3]
        ))
    }
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_found() {
        for (i, p) in ALL.iter().enumerate() {
            assert_eq!(Preset::find(p.key).map(|q| q.key), Some(p.key));
            assert!(ALL[..i].iter().all(|q| q.key != p.key), "{} twice", p.key);
        }
        assert!(Preset::find("nope").is_none());
    }
}

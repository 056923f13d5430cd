//! # halfcar — the stochastic half-car model
//!
//! A four-degree-of-freedom half car (body bounce and pitch, front and rear
//! wheel hop) with twelve random parameters, driven by a random road with
//! displacement PSD `S(ω) = A_b·v/ω²`, after the paper *A half-car model for
//! dynamic analysis of vehicles with random parameters*. Monte Carlo gives
//! the distributions of the natural frequencies, damping ratios and
//! mean-square responses.
//!
//! Modules follow the paper:
//! [`params`] (Table 1), [`model`] (eqs. 1–8), [`modal`] (eqs. 13–14),
//! [`road`] (eq. 9, ISO 8608 classes, band), [`ride`] (the seat), [`spectral`] (eqs. 16–21), [`montecarlo`]
//! (section 3, with [`stream`], the per-sample random streams), [`stats`],
//! [`study`] (section 4, Tables 2–3), [`config`] (the JSON input shared by
//! the CLI and the page), [`output`] (the JSON documents it prints).

pub mod catalogue; // the output columns: keys, names, units
pub mod changes; // the inputs in which two runs differ
pub mod config;
pub mod convergence;
pub mod error;
pub mod explain; // the explain view's document (classroom)
pub mod inputs;
pub mod modal;
pub mod model;
pub mod modes; // the animated mode shapes' frames (classroom)
pub mod montecarlo;
pub mod numerics;
pub mod output;
pub mod params;
pub mod presets;
pub mod report;
pub mod ride;
pub mod road;
pub mod sampling;
pub mod sensitivity;
pub mod simulate;
pub mod spectral;
pub mod stats;
pub mod stream;
pub mod study;
pub mod sweep;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use error::{Error, Result};

/// Tool version, shown in every result and report.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

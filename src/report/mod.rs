//! What each command writes: tables, figures and provenance, built from the
//! results and analyses and written into an [`OutputDir`](crate::output::OutputDir).
//! The CLI only calls these.
pub mod modes;
pub mod montecarlo;
pub mod npy;
pub mod provenance;
pub mod receptance;
pub mod roughness;
pub mod run;
pub mod spectrum;
pub mod sweep;
pub mod tables;
pub mod validation;

pub use provenance::Provenance;
pub use tables::Tables;

/// `title — subtitle` (either may be empty).
pub fn heading(title: &str, subtitle: &str) -> String {
    match (title.is_empty(), subtitle.is_empty()) {
        (false, false) => format!("{title} — {subtitle}"),
        (false, true) => title.to_string(),
        (true, _) => subtitle.to_string(),
    }
}

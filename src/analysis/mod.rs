//! Analysis of results: spectra and impact forces.
pub mod impact;
pub mod modes;
pub mod peak_names;
pub mod prediction;
pub mod readings;
pub mod receptance;
pub mod response_spectra;
pub mod spectral_checks;
pub mod spectrum;
pub mod statistics;

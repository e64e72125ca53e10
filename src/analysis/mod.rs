//! Analysis of results: spectra and impact forces.
pub mod impact;
pub mod modes;
pub mod prediction;
pub mod readings;
pub mod receptance;
pub mod response_spectra;
pub mod spectrum;
pub mod statistics;

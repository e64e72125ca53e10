//! Analysis of results: spectra and impact forces.
pub mod impact;
pub mod modes;
pub mod receptance;
pub mod spectrum;

//! Analysis of results: spectra and impact forces.
pub mod impact;
pub mod spectrum;

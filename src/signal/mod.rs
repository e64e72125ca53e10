//! Pure signal processing below the recorders and the analyses: FFT, Welch
//! power spectral densities, windows, bands and peaks, order statistics.
//! It knows nothing of the model, the solver or the records (`results`
//! streams into its Welch accumulator; `analysis` builds on its spectra).
pub mod order;
pub mod rainflow;
pub mod spectrum;

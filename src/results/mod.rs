//! Recorded results: typed channels ([`channel`]), time histories with their
//! sample interval ([`history`]), streaming spectra ([`spectra`]), per-wheel
//! contact statistics ([`stats`]) and anti-aliased decimation
//! ([`decimate`]); a run's summary is the simulation's, which reads these
//! records (nothing here imports the analyses). Recorders are
//! [`Observer`](crate::solver::observe::Observer)s of the time loop.
pub mod channel;
pub mod decimate;
pub mod gaps;
pub mod history;
pub mod sleeper_loads;
pub mod spectra;
pub mod stats;

pub use channel::{BedLayer, Channel, RowCache};
pub use gaps::{GapClosures, GapRecorder};
pub use history::{History, HistoryRecorder, RowSink};
pub use sleeper_loads::{SleeperLoadRecorder, SleeperLoadSettings, SleeperLoads};
pub use stats::ContactStats;

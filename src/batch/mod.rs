//! Batch studies: parameter sweeps ([`sweep`]) and Monte Carlo studies
//! ([`montecarlo`]), their shards ([`shard`]), the quantities they report
//! ([`quantity`]), the parameters they draw ([`sample`]) and the modes they
//! follow across a sweep ([`tracked`]).

pub mod montecarlo;
pub mod quantity;
pub mod sample;
pub mod shard;
pub mod sweep;
pub mod tracked;
pub use montecarlo::{
    monte_carlo_stats, MonteCarlo, MonteCarloStats, ParameterStats, QuantityStats, Realisation,
};
pub use quantity::Quantity;
pub use sample::{Distribution, Sample};
pub use shard::{merge_parts, shard_range, Merged, Part, Study};
pub use sweep::{
    run_row, Analysis, Curves, ModeRow, PeakRow, Point, RunRow, Sweep, Vary, RECEPTANCE_GRID,
};

/// Most points of one sweep, and most runs of one Monte Carlo study.
pub const MAX_POINTS: usize = 100_000;

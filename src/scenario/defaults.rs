//! Defaults of `[run]` and `[output]` (the model's are in
//! [`crate::model::defaults`]).

/// Time step (s): converged (user guide, "Convergence and the defaults").
pub const DT_S: f64 = crate::solver::newmark::DEFAULT_DT_S;
/// Gravitational acceleration (m/s²).
pub const GRAVITY_M_PER_S2: f64 = 9.81;
/// Newmark average acceleration: β = 1/4, γ = 1/2 (unconditionally stable).
pub const NEWMARK_BETA: f64 = 0.25;
/// Newmark γ (1): ½, the trapezoidal rule (no numerical damping).
pub const NEWMARK_GAMMA: f64 = 0.5;
/// Contact force tolerance relative to the largest static wheel load.
pub const CONTACT_TOLERANCE: f64 = 1e-9;
/// Newton iterations allowed per step.
pub const CONTACT_ITERATIONS: usize = 50;
/// Record every n-th step.
pub const RECORD_EVERY: usize = 10;
/// Travel time (s) before the first and after the last excitation; a run
/// without excitations lasts 0.2 s (the planner's rules).
pub use crate::simulation::plan::{LEAD_TIME_S, PERFECT_TRACK_DURATION_S};

pub(crate) fn dt() -> f64 {
    DT_S
}
pub(crate) fn track_self_weight() -> bool {
    true
}
pub(crate) fn gravity() -> f64 {
    GRAVITY_M_PER_S2
}
pub(crate) fn beta() -> f64 {
    NEWMARK_BETA
}
pub(crate) fn gamma() -> f64 {
    NEWMARK_GAMMA
}
pub(crate) fn contact_tolerance() -> f64 {
    CONTACT_TOLERANCE
}
pub(crate) fn record_every() -> usize {
    RECORD_EVERY
}

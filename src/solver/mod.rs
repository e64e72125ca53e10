//! Solvers: static equilibrium and Newmark-β time integration.
pub mod banded;
pub mod newmark;
pub mod shapes;
pub mod statics;
pub mod track_operator;

use thiserror::Error;

/// The state of the whole system at one instant (global DOF order of
/// [`crate::model::system::System`]).
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Time (s).
    pub t: f64,
    /// Displacements (m, rad).
    pub x: Vec<f64>,
    /// Velocities (m/s, rad/s).
    pub v: Vec<f64>,
    /// Accelerations (m/s², rad/s²).
    pub a: Vec<f64>,
    /// Contact force of each wheel (N).
    pub contact: Vec<f64>,
}

/// Why a solve or a run stopped.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SolverError {
    #[error("cannot factor the system matrix: {0}")]
    Factor(String),
    #[error("simulation unstable at t = {time:.6} s: {quantity} = {value:e}")]
    Unstable {
        time: f64,
        quantity: String,
        value: f64,
    },
    #[error(
        "contact did not converge at t = {time:.6} s (wheel {wheel}) after {iterations} iterations"
    )]
    ContactNotConverged {
        time: f64,
        wheel: usize,
        iterations: usize,
    },
    #[error("wheel {wheel} at x = {position:.3} m left the modelled track (0..{length:.3} m) at t = {time:.6} s")]
    LeftTrack {
        time: f64,
        wheel: usize,
        position: f64,
        length: f64,
    },
}

impl From<track_operator::FactorError> for SolverError {
    fn from(e: track_operator::FactorError) -> Self {
        SolverError::Factor(e.to_string())
    }
}

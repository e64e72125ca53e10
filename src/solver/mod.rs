//! Solvers: static equilibrium and Newmark-β time integration, on the
//! structure of the track (Woodbury on the pads, folded mode shapes, banded
//! bed). The caller drives the time loop ([`newmark::Newmark::step`]) or
//! hands [`observe::Observer`]s to [`newmark::Newmark::run`].
pub mod modal;
pub mod newmark;
pub mod observe;
pub mod shapes;
pub mod statics;
pub mod window;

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

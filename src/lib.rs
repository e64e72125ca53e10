//! # trackdyn
//!
//! Vertical dynamic interaction of a railway wagon and a ballasted track, after
//! Sun & Dhanasekar (2002): a 10-DOF wagon on a four-layer track (modal
//! Timoshenko rail on discrete pads, sleepers, pyramid ballast and subballast
//! blocks with shear coupling, subgrade), coupled by nonlinear Hertz contact
//! and integrated by Newmark-β.
//!
//! Data flows one way: [`scenario`] → [`model`] → [`solver`] → [`results`] →
//! [`analysis`] / [`plot`]. The physics never touches files.
pub mod analysis;
pub mod model;
pub mod output;
pub mod plot;
pub mod results;
pub mod scenario;
pub mod simulation;
pub mod solver;

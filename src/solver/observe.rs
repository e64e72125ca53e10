//! What the time loop shows after each step ([`StepView`]), and the
//! [`Observer`]s that look at it: recorders, progress reports and stop
//! conditions. Observers do all I/O; the integrator does none.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use super::newmark::Newmark;
pub use super::newmark::{RailShapes, SleeperForces};
use super::State;
use crate::model::system::System;

/// Whether the loop goes on after an observer has looked at a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop the run after this step.
    Stop,
}

/// The solution after a step (or the initial state, step 0). Cheap
/// accessors give what recorders need; [`StepView::state`] builds the whole
/// physical state on first request (a transform of the bed, O(N_s²)).
#[derive(Clone, Copy)]
pub struct StepView<'a> {
    pub(crate) step: usize,
    pub(crate) nm: &'a Newmark,
}

impl std::fmt::Debug for StepView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StepView")
            .field("step", &self.step)
            .field("time", &self.time())
            .finish()
    }
}

impl<'a> StepView<'a> {
    /// Number of steps done (0 = the initial state).
    pub fn step(&self) -> usize {
        self.step
    }
    /// Time (s).
    pub fn time(&self) -> f64 {
        self.nm.time()
    }
    /// Time step (s).
    pub fn dt(&self) -> f64 {
        self.nm.params().dt
    }
    /// The system being integrated.
    pub fn system(&self) -> &'a System {
        self.nm.system()
    }
    /// The full state in physical coordinates (global DOF order).
    pub fn state(&self) -> &'a State {
        self.nm.state()
    }
    /// Contact force of each wheel (N).
    pub fn contact_forces(&self) -> &'a [f64] {
        self.nm.contact_forces()
    }
    /// Force of each gap element under a sleeper (N, compressive positive;
    /// [`crate::model::track::Track::gaps`] order).
    pub fn gap_forces(&self) -> &'a [f64] {
        self.nm.gap_forces()
    }
    /// Rail position of each wheel (m).
    pub fn wheel_positions(&self) -> &'a [f64] {
        self.nm.wheel_positions()
    }
    /// Rail deflection under each wheel (m).
    pub fn rail_under_wheels(&self) -> &'a [f64] {
        self.nm.rail_under_wheels()
    }
    /// Irregularity under each wheel (m).
    pub fn irregularities(&self) -> &'a [f64] {
        self.nm.irregularities()
    }
    /// Vehicle displacements, velocities and accelerations (vehicle DOF order).
    pub fn vehicle_motion(&self) -> (&'a [f64], &'a [f64], &'a [f64]) {
        self.nm.vehicle_motion()
    }
    /// Rail modal displacements `W_h` (m): the rail deflection at x is
    /// `Σ sin(k_h x) W_h`.
    pub fn rail_modes(&self) -> &'a [f64] {
        self.nm.rail_modes()
    }
    /// Deflection, velocity and acceleration of the rail section at `x` on
    /// the line (m, m/s, m/s²), O(N_c).
    pub fn rail_motion(&self, x: f64) -> [f64; 3] {
        self.nm.rail_motion(x)
    }
    /// [`StepView::rail_motion`] with the mode shapes at `x` kept in
    /// `shapes` between steps (the same numbers, paid once for a fixed
    /// section).
    pub fn rail_motion_at(&self, x: f64, shapes: &mut RailShapes) -> [f64; 3] {
        self.nm.rail_motion_at(x, shapes)
    }
    /// The acceleration of the rail section at `x` (m/s²), as
    /// `rail_motion(x)[2]`, O(N_c).
    pub fn rail_acceleration(&self, x: f64, shapes: &mut RailShapes) -> f64 {
        self.nm.rail_acceleration(x, shapes)
    }
    /// Displacement, velocity and acceleration of bed layer `layer`
    /// (0 = sleeper) of sleeper `i` (0-based), O(N_s).
    pub fn bed_motion(&self, i: usize, layer: usize) -> [f64; 3] {
        self.nm.bed_motion(i, layer)
    }
    /// Rail-seat and sleeper-support forces at every sleeper of the
    /// modelled track (N), into `out`, O(N_c + N_s²) (see
    /// [`Newmark::sleeper_forces`]).
    pub fn sleeper_forces(&self, out: &mut SleeperForces) {
        self.nm.sleeper_forces(out)
    }
}

/// Anything that looks at the solution after each step.
pub trait Observer {
    /// Look at a step; return [`Control::Stop`] to end the run there.
    fn observe(&mut self, view: &StepView<'_>) -> Control;
}

impl<F: FnMut(&StepView<'_>) -> Control> Observer for F {
    fn observe(&mut self, view: &StepView<'_>) -> Control {
        self(view)
    }
}

/// Calls `report(steps_done)` every `every` steps: a progress bar, a log line.
pub struct Progress<F: FnMut(usize)> {
    /// Steps between reports.
    pub every: usize,
    /// Called with the step number.
    pub report: F,
}

impl<F: FnMut(usize)> Observer for Progress<F> {
    fn observe(&mut self, view: &StepView<'_>) -> Control {
        if view.step.is_multiple_of(self.every.max(1)) {
            (self.report)(view.step);
        }
        Control::Continue
    }
}

/// Stops the run at the step nearest `time_s`: the first whose time is
/// within half a step of it or later (so that the round-off of the summed
/// steps cannot add one).
#[derive(Debug, Clone, Copy)]
pub struct StopAt {
    /// Simulated time to stop at (s).
    pub time_s: f64,
}

impl Observer for StopAt {
    fn observe(&mut self, view: &StepView<'_>) -> Control {
        if view.time() >= self.time_s - 0.5 * view.dt() {
            Control::Stop
        } else {
            Control::Continue
        }
    }
}

/// Stops the run when a flag is raised from elsewhere (a signal handler, a
/// user interface).
#[derive(Debug, Clone, Default)]
pub struct StopFlag(pub Arc<AtomicBool>);

impl StopFlag {
    /// Whether the flag was raised.
    pub fn raised(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl Observer for StopFlag {
    fn observe(&mut self, _view: &StepView<'_>) -> Control {
        if self.raised() {
            Control::Stop
        } else {
            Control::Continue
        }
    }
}

/// Show `view` to every observer; `Stop` if any says so (all still see it).
pub fn notify(observers: &mut [&mut dyn Observer], view: &StepView<'_>) -> Control {
    let mut c = Control::Continue;
    for o in observers.iter_mut() {
        if o.observe(view) == Control::Stop {
            c = Control::Stop;
        }
    }
    c
}

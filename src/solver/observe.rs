//! What the time loop shows after each step ([`StepView`]), and the
//! [`Observer`]s that look at it: recorders, progress reports and stop
//! conditions. Observers do all I/O; the integrator does none.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use super::State;
use crate::model::system::System;

/// Whether the loop goes on after an observer has looked at a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    Continue,
    Stop,
}

/// The solution after a step (or the initial state, step 0).
#[derive(Debug, Clone, Copy)]
pub struct StepView<'a> {
    pub(crate) step: usize,
    pub(crate) dt: f64,
    pub(crate) system: &'a System,
    pub(crate) state: &'a State,
    pub(crate) wheel_position: &'a [f64],
    pub(crate) rail_under_wheel: &'a [f64],
    pub(crate) irregularity: &'a [f64],
}

impl<'a> StepView<'a> {
    /// Number of steps done (0 = the initial state).
    pub fn step(&self) -> usize {
        self.step
    }
    /// Time (s).
    pub fn time(&self) -> f64 {
        self.state.t
    }
    /// Time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// The system being integrated.
    pub fn system(&self) -> &'a System {
        self.system
    }
    /// The full state (global DOF order).
    pub fn state(&self) -> &'a State {
        self.state
    }
    /// Contact force of each wheel (N).
    pub fn contact_forces(&self) -> &'a [f64] {
        &self.state.contact
    }
    /// Rail position of each wheel (m).
    pub fn wheel_positions(&self) -> &'a [f64] {
        self.wheel_position
    }
    /// Rail deflection under each wheel (m).
    pub fn rail_under_wheels(&self) -> &'a [f64] {
        self.rail_under_wheel
    }
    /// Irregularity under each wheel (m).
    pub fn irregularities(&self) -> &'a [f64] {
        self.irregularity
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
    pub every: usize,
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

//! From a checked scenario to a [`Simulation`]: the model built for the
//! planned operation, the run settings, and the words that title it; and the
//! fully resolved scenario that reproduces the run.

use super::Scenario;
use crate::error::Result;
use crate::model::excitation::fmt_g;
use crate::simulation::Simulation;

impl Scenario {
    /// Validate and build the model and the run.
    pub fn build(&self) -> Result<Simulation> {
        self.validate()?;
        let system = self.model.build(&self.operation())?;
        Ok(Simulation {
            title: self.title.clone(),
            subtitle: self.subtitle(),
            system,
            settings: self.settings(),
        })
    }

    /// The resolved operating values in words: speed and excitations.
    pub fn subtitle(&self) -> String {
        let mut parts = vec![format!("{} km/h", fmt_g(self.run.speed_kmh))];
        if self.model.excitations.is_empty() {
            parts.push("perfect surfaces".into());
        }
        let ctx = self.excitation_context();
        parts.extend(
            self.model
                .excitations
                .iter()
                .map(|e| e.resolved(&ctx).describe()),
        );
        parts.join(", ")
    }

    /// The same scenario with every default that depends on other values
    /// filled in (duration, start, rail modes, end margin, monitored sleeper,
    /// excitation positions): loading it again reproduces the run exactly.
    pub fn resolved(&self) -> Scenario {
        let mut r = self.clone();
        let ctx = self.excitation_context();
        r.run.duration_s = Some(self.duration_s());
        r.run.distance_m = None;
        r.run.start_position_m = Some(self.start_position_m());
        r.model.track.sleepers = Some(self.n_sleepers());
        r.model.track.rail_modes = Some(self.rail_modes());
        r.model.track.end_margin_m = Some(self.end_margin_m());
        r.output.monitor_sleeper = Some(self.monitor_sleeper() + 1);
        r.model.excitations = self
            .model
            .excitations
            .iter()
            .map(|e| e.resolved(&ctx))
            .collect();
        r
    }
}

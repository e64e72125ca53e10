//! Checks of a whole scenario: `[run]` and `[output]` here, the model's
//! sections by [`ModelSpec::validate`](crate::model::ModelSpec::validate),
//! and that the wagon stays on the modelled track for the whole run.

use super::Scenario;
use crate::error::{Error, Result};
use crate::model::rules::{non_negative, note, positive, MAX_SPEED_KMH};

/// Longest time step accepted (s): beyond it the model's dynamics are not
/// resolved at all.
pub const MAX_DT_S: f64 = 1e-2;

impl Scenario {
    /// Check every value against its rule, and the fit of the run on the
    /// track; the first violation is reported with its field, value and rule.
    pub fn validate(&self) -> Result<()> {
        self.validate_values()?;
        self.validate_placement()
    }

    /// Every value against its rule (what does not depend on the track's size).
    pub(super) fn validate_values(&self) -> Result<()> {
        let r = &self.run;
        non_negative("run.speed_kmh", r.speed_kmh, MAX_SPEED_KMH)?;
        if let Some(t) = r.duration_s {
            positive("run.duration_s", t, 1e6)?;
        }
        if let Some(x) = r.distance_m {
            positive("run.distance_m", x, 1e7)?;
            if r.duration_s.is_some() {
                return Err(Error::invalid(
                    "run.distance_m",
                    x,
                    "give run.duration_s or run.distance_m, not both",
                ));
            }
            if r.speed_kmh <= 0.0 {
                return Err(Error::invalid(
                    "run.distance_m",
                    x,
                    "needs a positive run.speed_kmh",
                ));
            }
        }
        positive("run.dt_s", r.dt_s, MAX_DT_S)?;
        if let Some(x) = r.start_position_m {
            crate::model::rules::finite("run.start_position_m", x)?;
            crate::model::rules::between(
                "run.start_position_m",
                x,
                -crate::model::rules::MAX_POSITION_M,
                crate::model::rules::MAX_POSITION_M,
            )?;
        }
        non_negative("run.gravity_m_per_s2", r.gravity_m_per_s2, 1e3)?;
        positive("run.newmark_gamma", r.newmark_gamma, 10.0)?;
        positive("run.newmark_beta", r.newmark_beta, 10.0)?;
        note("run.newmark_gamma", || ">= 0.5".into());
        note("run.newmark_beta", || {
            ">= (newmark_gamma + 0.5)^2 / 4 (unconditionally stable)".into()
        });
        // Each rule names the parameter that breaks it.
        if r.newmark_gamma < 0.5 {
            return Err(Error::invalid(
                "run.newmark_gamma",
                r.newmark_gamma,
                "must be at least 0.5 (below it Newmark's method amplifies every mode: \
                 negative numerical damping)",
            ));
        }
        let beta_min = 0.25 * (0.5 + r.newmark_gamma).powi(2);
        if r.newmark_beta < beta_min {
            return Err(Error::invalid(
                "run.newmark_beta",
                r.newmark_beta,
                format!(
                    "must be at least (newmark_gamma + 0.5)² / 4 = {beta_min} at newmark_gamma = {} \
                     for unconditional stability",
                    r.newmark_gamma
                ),
            ));
        }
        positive("run.contact_tolerance", r.contact_tolerance, 1e-2)?;
        self.model.validate()?;
        note("run.dt_s", || "<= run.duration_s".into());
        if r.dt_s > self.duration_s() {
            return Err(Error::invalid(
                "run.dt_s",
                r.dt_s,
                "must not exceed run.duration_s",
            ));
        }
        note("output.record_every", || "integer >= 1".into());
        if self.output.record_every == 0 {
            return Err(Error::invalid(
                "output.record_every",
                0,
                "must be at least 1",
            ));
        }
        if let Some(v) = self.output.cycle_threshold_n {
            crate::model::rules::between("output.cycle_threshold_n", v, 1.0, 1e8)?;
        }
        let im = &self.impact;
        if let Some(v) = im.p1_window_s {
            crate::model::rules::between("impact.p1_window_s", v, 1e-5, 1.0)?;
        }
        if let Some(v) = im.p2_window_s {
            crate::model::rules::between("impact.p2_window_s", v, 1e-5, 10.0)?;
        }
        if let Some(v) = im.cutoff_hz {
            // Below half the Nyquist frequency of the time step.
            crate::model::rules::between("impact.cutoff_hz", v, 1.0, 0.25 / r.dt_s)?;
        }
        Ok(())
    }

    /// The monitored sleeper on the track, and the wagon on the track for
    /// the whole run.
    pub(super) fn validate_placement(&self) -> Result<()> {
        let ns = self.n_sleepers();
        if let Some(s) = self.output.settle_s {
            let t = self.duration_s();
            note("output.settle_s", || "0 <= x < run.duration_s".into());
            if !(s.is_finite() && s >= 0.0 && s < t) {
                return Err(Error::invalid(
                    "output.settle_s",
                    s,
                    format!("must lie in the run, 0 <= settle_s < {t} s (run.duration_s)"),
                ));
            }
        }
        if let Some([a, b]) = self.output.impact_window_s {
            note("output.impact_window_s", || {
                "[before >= 0, after > 0] s around the impact".into()
            });
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > 0.0) {
                return Err(Error::invalid(
                    "output.impact_window_s",
                    format!("[{a}, {b}]"),
                    "is [before, after] the impact in seconds: before >= 0, after > 0",
                ));
            }
        }
        if let Some(m) = self.output.monitor_sleeper {
            note("output.monitor_sleeper", || "in 1..=track.sleepers".into());
            if m == 0 || (!self.is_window() && m > ns) {
                return Err(Error::invalid(
                    "output.monitor_sleeper",
                    m,
                    if self.is_window() {
                        "must be at least 1 (sleepers of the line, from x = 0)".to_string()
                    } else {
                        format!("must be in 1..={ns}")
                    },
                ));
            }
        }
        if self.is_window() {
            return Ok(());
        }
        self.validate_fit()
    }

    /// The wagon must stay on the modelled track, `track.end_margin_m` away
    /// from its ends, for the whole run.
    fn validate_fit(&self) -> Result<()> {
        let length = self.track_length_m();
        let margin = self.end_margin_m();
        let x0 = self.start_position_m();
        let offsets = self.wheel_offsets();
        let rear = x0 + offsets[0] - offsets[offsets.len() - 1];
        let lead_end = x0 + self.speed_m_per_s() * self.duration_s();
        note("run.start_position_m", || {
            "the rear wheel at least track.end_margin_m from the track start".into()
        });
        note("run.duration_s", || {
            "the leading wheel ends at least track.end_margin_m from the track end".into()
        });
        if !x0.is_finite() || rear < margin {
            return Err(Error::invalid(
                "run.start_position_m",
                format!("{x0:.3}"),
                format!("the rear wheel starts at {rear:.3} m, closer than {margin:.3} m (track.end_margin_m) to the track start"),
            ));
        }
        if lead_end > length - margin {
            let max_t = (length - margin - x0) / self.speed_m_per_s().max(1e-12);
            return Err(Error::invalid(
                "run.duration_s",
                format!("{:.4}", self.duration_s()),
                format!(
                    "the leading wheel would reach {lead_end:.3} m, beyond {:.3} m (track end minus track.end_margin_m); at most {max_t:.4} s fits: shorten the run, add track.sleepers or set track.window = true",
                    length - margin
                ),
            ));
        }
        Ok(())
    }
}

//! The supports along the stretch of line a moving window passes, for a
//! non-uniform track (`[[track.variation]]`, `[[track.field]]` with
//! `track.window = true`): the window carries the line's properties as it
//! moves. Line sleeper k (0-based from x = 0) has its rail seat at
//! `(k + ½) d`; the window whose origin is `k₀ d` models sleepers
//! `k₀ … k₀ + N_s − 1`.

use super::foundation::{SupportProperties, TrackBed};
use super::rail::ModalRail;
use super::track::{profile_of, Track, TrackProfile};

/// The line's supports, sleeper by sleeper.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Line sleeper of `supports[0]`.
    pub first: i64,
    /// Sleeper spacing d (m).
    pub spacing: f64,
    /// Support properties of each sleeper, in track order.
    pub supports: Vec<SupportProperties>,
    /// The nominal support (beyond the stretch, and the bed's reference).
    pub nominal: SupportProperties,
    /// Gravity on the track's own masses (m/s²).
    pub gravity: f64,
}

impl Line {
    /// The support of line sleeper `k` (the nominal one off the stretch).
    pub fn support(&self, k: i64) -> SupportProperties {
        usize::try_from(k - self.first)
            .ok()
            .and_then(|i| self.supports.get(i))
            .copied()
            .unwrap_or(self.nominal)
    }

    /// The line sleeper at a window origin (m, a whole number of bays).
    pub fn sleeper_at(&self, origin: f64) -> i64 {
        (origin / self.spacing).round() as i64
    }

    /// Whether the window at `origin` (m) and at `origin + d` hold the
    /// same supports (nothing to rebuild on that shift).
    pub fn same_after_shift(&self, origin: f64, ns: usize) -> bool {
        let k0 = self.sleeper_at(origin);
        (0..ns as i64 + 1)
            .map(|i| self.support(k0 + i))
            .collect::<Vec<_>>()
            .windows(2)
            .all(|w| w[0] == w[1])
    }

    /// The profile of the line's stretch, its sleepers numbered along the
    /// line; `None` if uniform.
    pub fn profile(&self) -> Option<TrackProfile> {
        let positions: Vec<f64> = (0..self.supports.len())
            .map(|i| ((self.first + i as i64) as f64 + 0.5) * self.spacing)
            .collect();
        profile_of(
            &positions,
            &self.supports,
            &self.nominal,
            self.first + 1,
            &[],
        )
    }

    /// The window's track at `origin` (m): `rail` on the line's supports
    /// from the sleeper there on.
    pub fn window(&self, rail: &ModalRail, origin: f64, ns: usize) -> Track {
        let k0 = self.sleeper_at(origin);
        let supports: Vec<SupportProperties> =
            (0..ns as i64).map(|i| self.support(k0 + i)).collect();
        let positions = (0..ns).map(|i| (i as f64 + 0.5) * self.spacing).collect();
        Track::new(
            rail.clone(),
            TrackBed::varied(&supports, &self.nominal),
            positions,
            self.nominal.pad_stiffness,
            self.nominal.pad_damping,
            self.gravity,
        )
        .with_pads(
            supports.iter().map(|s| s.pad_stiffness).collect(),
            supports.iter().map(|s| s.pad_damping).collect(),
        )
    }
}

//! The track window that moves with the wagon: the modelled track is N_s
//! sleepers around the wagon; whenever the leading wheel comes within the
//! front margin of the window's end, the window advances by one sleeper bay
//! d and the state is carried over.
//!
//! **Why whole bays.** The window after a shift is the same structure as
//! before (sleepers at `(i+½)d`, the same cells), so the factorised step
//! operator, the static gravity state and the modal basis are reused
//! unchanged; the physical sleepers stay where they are on the line.
//!
//! **Carrying the state over** (displacements, velocities, accelerations):
//! the static gravity state `x_g` of the window (the track alone, identical
//! before and after) is kept; the rest `x − x_g` — the response to the
//! wagon, which the margins make negligible at both ends — is moved back by
//! d:
//! * bed: cell i takes the values of cell i+1; the new front cell is at rest
//!   (dynamic part zero);
//! * rail: the deflection `w(x + d)` and rotation `φ(x + d)` on `[0, L − d]`
//!   (zero on the new last bay) are projected on the sine and cosine modes:
//!   `W'_h = (2/L) ∫₀^{L−d} w(ξ+d) sin(k_h ξ) dξ` and likewise with cosines
//!   for `U'_h`, in closed form ([`shift_matrix`]). The modal masses are
//!   equal for all modes (`ρA L/2`, `ρI L/2`), so this is the projection in
//!   the kinetic-energy norm: the kinetic energy carried over can only
//!   decrease, by what stood in the dropped bay and beyond the N_c modes
//!   (measured in the tests: relative changes of 1e-6 and below).
//!
//! The contact forces are kept; the wheels keep their line positions and
//! move back by d on the window (the track origin advances by d).

use std::f64::consts::PI;

use super::modal::{Combination, ModalOperator, ModalTrack, Scratch};
use crate::error::{Error, Result};

/// How a moving window is run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowSettings {
    /// Shift when the leading wheel comes closer than this (m) to the
    /// window's front end; the rear end keeps at least the same margin when
    /// the window holds `span + 2 margin` and one bay.
    pub front_margin_m: f64,
}

/// The precomputed shift of one bay.
#[derive(Debug, Clone)]
pub struct Window {
    settings: WindowSettings,
    length: f64,
    bay: f64,
    nc: usize,
    /// Rail projections (N_c × N_c, row-major): `W' = T_w W`, `U' = T_u U`.
    tw: Vec<f64>,
    tu: Vec<f64>,
    /// Static gravity state of the track in solver coordinates.
    gravity: Vec<f64>,
    /// Physical static gravity displacement of each layer of a sleeper at
    /// the window's centre (what a monitored sleeper outside the window shows).
    gravity_bed: [f64; 3],
    /// Static gravity deflection of the rail above a sleeper at the
    /// window's centre (m).
    gravity_rail: f64,
    shifts: usize,
}

/// `T[h][m] = (2/L) ∫₀^{L−D} f_m(ξ + D) g_h(ξ) dξ` for `f = g = sin`
/// (`cosine = false`) or `cos`, `k_h = hπ/L`, h, m = 1..=N_c.
pub fn shift_matrix(nc: usize, length: f64, shift: f64, cosine: bool) -> Vec<f64> {
    let a = length - shift;
    let mut t = vec![0.0; nc * nc];
    for h in 0..nc {
        let q = (h + 1) as f64 * PI / length;
        for m in 0..nc {
            let p = (m + 1) as f64 * PI / length;
            let pd = p * shift;
            // F(r) = ∫₀^a cos(r ξ + pD) dξ.
            let f = |r: f64| {
                if r.abs() < 1e-12 / length {
                    a * pd.cos()
                } else {
                    ((r * a + pd).sin() - pd.sin()) / r
                }
            };
            let (minus, plus) = (f(p - q), f(p + q));
            let v = if cosine { minus + plus } else { minus - plus };
            t[h * nc + m] = v / length;
        }
    }
    t
}

impl Window {
    /// The window of `track` under gravity `gravity` (solver coordinates are
    /// those of `track`).
    pub fn new(track: &ModalTrack, length: f64, settings: WindowSettings) -> Result<Self> {
        let b = &track.basis;
        let bay = length / b.ns as f64;
        if !(settings.front_margin_m >= 0.0 && settings.front_margin_m + bay < length) {
            return Err(Error::invalid(
                "track.end_margin_m",
                settings.front_margin_m,
                format!("must leave at least one bay ({bay:.3} m) of the {length:.3} m window"),
            ));
        }
        let op = ModalOperator::new(track, Combination::STIFFNESS)?;
        let mut gravity = track.gravity.clone();
        op.solve(&mut gravity, &mut Scratch::new(b));
        let mid = b.ns / 2;
        let mut gravity_bed = [0.0; 3];
        for (l, g) in gravity_bed.iter_mut().enumerate().take(b.layers.min(3)) {
            *g = b.bed_at(&gravity, mid, l);
        }
        let xs = (mid as f64 + 0.5) * length / b.ns as f64;
        let gravity_rail: f64 = (0..b.nc)
            .map(|h| ((h + 1) as f64 * PI * xs / length).sin() * gravity[h])
            .sum();
        Ok(Window {
            settings,
            length,
            bay,
            nc: b.nc,
            tw: shift_matrix(b.nc, length, bay, false),
            tu: shift_matrix(b.nc, length, bay, true),
            gravity,
            gravity_bed,
            gravity_rail,
            shifts: 0,
        })
    }

    /// The leading wheel (at `lead_local` m on the window) is due a shift.
    pub fn due(&self, lead_local: f64) -> bool {
        lead_local > self.length - self.settings.front_margin_m
    }

    /// Bay length d (m).
    pub fn bay(&self) -> f64 {
        self.bay
    }

    /// Shifts done.
    pub fn shifts(&self) -> usize {
        self.shifts
    }

    /// Static gravity deflection of the rail above a sleeper (m).
    pub fn gravity_rail(&self) -> f64 {
        self.gravity_rail
    }

    /// Static gravity displacement of bed layer `l` of a sleeper (m).
    pub fn gravity_bed(&self, l: usize) -> f64 {
        self.gravity_bed.get(l).copied().unwrap_or(0.0)
    }

    /// Move the track state (solver coordinates) back by one bay: `x` the
    /// displacements (the gravity state kept), `v`, `a` the rates.
    pub fn shift(&mut self, track: &ModalTrack, x: &mut [f64], v: &mut [f64], a: &mut [f64]) {
        for (k, vec) in [x, v, a].into_iter().enumerate() {
            let with_gravity = k == 0;
            if with_gravity {
                for (xi, g) in vec.iter_mut().zip(&self.gravity) {
                    *xi -= g;
                }
            }
            self.shift_dynamic(track, vec);
            if with_gravity {
                for (xi, g) in vec.iter_mut().zip(&self.gravity) {
                    *xi += g;
                }
            }
        }
        self.shifts += 1;
    }

    fn shift_dynamic(&self, track: &ModalTrack, t: &mut [f64]) {
        let nc = self.nc;
        let b = &track.basis;
        let (ns, nl) = (b.ns, b.layers);
        let apply = |m: &[f64], src: &[f64], dst: &mut [f64]| {
            for h in 0..nc {
                dst[h] = crate::numeric::dot(&m[h * nc..(h + 1) * nc], src);
            }
        };
        let (w, u) = (t[..nc].to_vec(), t[nc..2 * nc].to_vec());
        apply(&self.tw, &w, &mut t[..nc]);
        apply(&self.tu, &u, &mut t[nc..2 * nc]);
        let mut phys = b.to_physical(t);
        let off = b.bed_offset();
        for i in 0..ns {
            for l in 0..nl {
                phys[off + i * nl + l] = if i + 1 < ns {
                    phys[off + (i + 1) * nl + l]
                } else {
                    0.0
                };
            }
        }
        let back = b.to_solver(&phys);
        t[off..].copy_from_slice(&back[off..]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth bump well inside the window, shifted by one bay, is the same
    /// bump one bay earlier: the projection is near exact.
    #[test]
    fn a_localised_deflection_moves_back_one_bay() {
        let (nc, l, d) = (160usize, 24.0, 0.6);
        let bump = |x: f64| (-((x - 14.0) / 1.2).powi(2)).exp();
        let dbump = |x: f64| -2.0 * (x - 14.0) / 1.44 * bump(x);
        // Modal coefficients of the bump (W) and of its slope (U, a
        // cosine series).
        let n = 20000;
        let coef = |h: usize, f: &dyn Fn(f64) -> f64, cos: bool| {
            let k = (h + 1) as f64 * PI / l;
            (0..n)
                .map(|i| {
                    let x = (i as f64 + 0.5) * l / n as f64;
                    f(x) * if cos { (k * x).cos() } else { (k * x).sin() }
                })
                .sum::<f64>()
                * 2.0
                / n as f64
        };
        let w: Vec<f64> = (0..nc).map(|h| coef(h, &bump, false)).collect();
        let u: Vec<f64> = (0..nc).map(|h| coef(h, &dbump, true)).collect();
        let tw = shift_matrix(nc, l, d, false);
        let tu = shift_matrix(nc, l, d, true);
        let mv = |t: &[f64], v: &[f64]| -> Vec<f64> {
            (0..nc)
                .map(|h| (0..nc).map(|m| t[h * nc + m] * v[m]).sum())
                .collect()
        };
        let (w2, u2) = (mv(&tw, &w), mv(&tu, &u));
        let eval = |c: &[f64], x: f64, cos: bool| -> f64 {
            c.iter()
                .enumerate()
                .map(|(h, a)| {
                    let k = (h + 1) as f64 * PI / l;
                    a * if cos { (k * x).cos() } else { (k * x).sin() }
                })
                .sum()
        };
        let mut worst = 0.0f64;
        for i in 0..400 {
            let x = i as f64 * (l - d) / 400.0;
            worst = worst.max((eval(&w2, x, false) - bump(x + d)).abs());
            worst = worst.max((eval(&u2, x, true) - dbump(x + d)).abs() * 0.1);
        }
        assert!(worst < 1e-6, "largest error {worst:e}");
        // Kinetic-energy norm (equal modal masses): carried over to 1e-9.
        let e0: f64 = w.iter().map(|v| v * v).sum();
        let e1: f64 = w2.iter().map(|v| v * v).sum();
        assert!((e1 / e0 - 1.0).abs() < 1e-9, "{}", e1 / e0 - 1.0);
    }
}

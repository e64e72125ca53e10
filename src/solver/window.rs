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
//! **The quasi-static part** of the track state — the response
//! `K⁻¹ Σ p_k b(s_k)` to the current contact forces, and its rate — is
//! treated like the gravity state: taken out at the wheels' old places and
//! put back at the new ones, so the track is in the new window's
//! equilibrium after the shift.
//!
//! The contact forces are kept; the wheels keep their line positions and
//! move back by d on the window (the track origin advances by d). What the
//! window's ends do to the static state under the wheels (a drift over a
//! bay that the shift would turn into a sawtooth at V/d) is corrected by
//! [`EndCorrection`].

use std::f64::consts::PI;

use super::modal::{Combination, ModalOperator, ModalTrack, Scratch};
use crate::error::{Error, Result};
use crate::model::system::System;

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
    /// The static operator `K⁻¹` (the quasi-static response to the wheels).
    statics: ModalOperator,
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
        Ok(Window {
            settings,
            length,
            bay,
            nc: b.nc,
            tw: shift_matrix(b.nc, length, bay, false),
            tu: shift_matrix(b.nc, length, bay, true),
            gravity,
            statics: op,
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

    /// Move the track state (solver coordinates) back by one bay: `x` the
    /// displacements, `v`, `a` the rates. The static gravity state and the
    /// quasi-static response to the contact forces `p` (N) of wheels at
    /// local positions `s` (m, before the shift) moving at `speed` (m/s) —
    /// `K⁻¹ Σ p_k b(s_k)` and its rate `V K⁻¹ Σ p_k b'(s_k)` — are taken out
    /// at the old positions and put back at the new ones (`s_k − d`), so the
    /// track is in the new window's equilibrium; only the rest is moved by
    /// projection. (Carrying the old equilibrium over left the track out of
    /// equilibrium by what the window's ends change over one bay: about
    /// 2e-12 m/N, a 300 N step in the contact force at every shift.)
    ///
    /// `next`: on a non-uniform line, the window's track after the shift
    /// (its supports moved on by a sleeper); the static gravity state and
    /// the quasi-static response are then put back as the new track's
    /// ([`Window::rebase`]), so only the dynamic part is carried.
    #[allow(clippy::too_many_arguments)]
    pub fn shift(
        &mut self,
        track: &ModalTrack,
        rail: &crate::model::rail::ModalRail,
        p: &[f64],
        s: &[f64],
        speed: f64,
        x: &mut [f64],
        v: &mut [f64],
        a: &mut [f64],
        next: Option<&ModalTrack>,
    ) -> Result<()> {
        let nc = self.nc;
        let n = x.len();
        let (x_old, v_old) =
            quasi_static_of(&self.statics, &track.basis, rail, p, s, 0.0, speed, n, nc);
        for (xi, (g, q)) in x.iter_mut().zip(self.gravity.iter().zip(&x_old)) {
            *xi -= g + q;
        }
        for (vi, q) in v.iter_mut().zip(&v_old) {
            *vi -= q;
        }
        for vec in [&mut *x, &mut *v, &mut *a] {
            self.shift_dynamic(track, vec);
        }
        if let Some(next) = next {
            self.rebase(next)?;
        }
        let (x_new, v_new) = quasi_static_of(
            &self.statics,
            &track.basis,
            rail,
            p,
            s,
            -self.bay,
            speed,
            n,
            nc,
        );
        for (xi, (g, q)) in x.iter_mut().zip(self.gravity.iter().zip(&x_new)) {
            *xi += g + q;
        }
        for (vi, q) in v.iter_mut().zip(&v_new) {
            *vi += q;
        }
        self.shifts += 1;
        Ok(())
    }

    /// Take `track` as the window's track from now on: its static operator
    /// and gravity state (a non-uniform line's window after a shift).
    pub fn rebase(&mut self, track: &ModalTrack) -> Result<()> {
        let op = ModalOperator::new(track, Combination::STIFFNESS)?;
        let mut gravity = track.gravity.clone();
        op.solve(&mut gravity, &mut Scratch::new(&track.basis));
        self.statics = op;
        self.gravity = gravity;
        Ok(())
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

/// The quasi-static displacement and rate `K⁻¹ Σ p_k b(s_k + offset)`,
/// `V K⁻¹ Σ p_k b'(s_k + offset)` of wheels with forces `p` (N) at `s` (m)
/// moving at `speed` (m/s), by the static operator `statics`.
#[allow(clippy::too_many_arguments)]
fn quasi_static_of(
    statics: &ModalOperator,
    basis: &super::modal::TrackBasis,
    rail: &crate::model::rail::ModalRail,
    p: &[f64],
    s: &[f64],
    offset: f64,
    speed: f64,
    n: usize,
    nc: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (mut load, mut rate) = (vec![0.0; nc], vec![0.0; nc]);
    let (mut sh, mut sl) = (vec![0.0; nc], vec![0.0; nc]);
    for (pk, sk) in p.iter().zip(s) {
        rail.deflection_shapes(sk + offset, &mut sh);
        rail.deflection_slopes(sk + offset, &mut sl);
        for h in 0..nc {
            load[h] += pk * sh[h];
            rate[h] += speed * pk * sl[h];
        }
    }
    let mut sc = Scratch::new(basis);
    let (mut xq, mut vq) = (vec![0.0; n], vec![0.0; n]);
    statics.solve_rail_load(&load, &mut xq, &mut sc);
    statics.solve_rail_load(&rate, &mut vq, &mut sc);
    (xq, vq)
}

/// Points of the [`EndCorrection`] table per sleeper bay.
const END_NODES_PER_BAY: usize = 16;

/// Length added at each end of the long reference track (m), at least:
/// beyond it the static deflection of any railway track has decayed by
/// e^{-β·20 m} (β ≥ 0.5 /m: below 5e-5).
const END_REFERENCE_EXTRA_M: f64 = 20.0;

/// What the window's ends do to the static state under the wheels as the
/// wagon crosses a bay — and its correction.
///
/// **Why.** The window's rail is simply supported at its ends and its end
/// bed blocks have one shear neighbour. A static deflection near an end is
/// therefore not that of the line: the self-weight deflection of the track
/// (0.33 mm on the rough-track study) has a boundary layer decaying as
/// `e^{−βx}` (`β = (k/4EI)^{1/4}` ≈ 1 /m), and the wheels' own basins feel
/// the ends too. As the wagon crosses a bay the leading wheel approaches
/// the front end and the static rail level under it drifts (2.5e-7 m per
/// bay 10 bays from the end); the shift moves it a bay back and the drift
/// jumps back. On the Table 5 wagon with 10-bay margins this was a
/// sawtooth of about 340 N at V/d in the contact force (0.35 % of the wheel
/// load), whose harmonics stood up to 90 dB above a long fixed track's
/// force spectrum above 200 Hz; wider margins shrink it only slowly (8 N
/// at 14 m).
///
/// **Correction.** Against a reference track 20 m (`END_REFERENCE_EXTRA_M`)
/// longer at each end (the same support, spacing and modes per metre) with
/// the wheels at the same places, the differences of
/// * the static flexibility at the wheels, `E(s) = G_∞(s) − G_W(s)` (m/N;
///   `G_jk` the rail deflection under wheel j per newton at wheel k), and
/// * the gravity deflection of the rail under each wheel,
///   `γ_j(s) = g_∞ − g_W` (m),
///
/// are added to the rail under each wheel as a massless series term:
/// `u_j ← u_j + γ_j + Σ_k E_jk p_k`. The static wheel–rail coupling is then
/// that of the long track at every position, and it is d-periodic, so
/// continuous across a shift (the shift itself puts the track into the new
/// window's quasi-static equilibrium, see [`Window::shift`]). Both are
/// tabulated against the leading wheel's local position `s` at
/// `END_NODES_PER_BAY` (16) points per bay over the positions a run visits and
/// interpolated by cubic (Catmull–Rom) splines. Displacements of rail
/// sections and sleepers are reported with the long track's gravity state
/// in place of the window's ([`EndCorrection::rail_offset`],
/// [`EndCorrection::bed_offset`]). Left out: the dynamic part of the end
/// effect (waves reflected at the ends), which the margins and the track's
/// damping keep small.
#[derive(Debug, Clone)]
pub struct EndCorrection {
    nw: usize,
    lead: usize,
    /// Leading wheel's local position at the first node (m), node spacing.
    s0: f64,
    h: f64,
    /// Per node: `E` row-major (n_w²), then `γ` (n_w).
    nodes: Vec<f64>,
    /// `g_∞ − g_W` of the rail at `x = i h` on the window (m), i = 0..; its
    /// last node is at or beyond the window's end.
    rail_offsets: Vec<f64>,
    /// `g_∞ − g_W` of each bed DOF (cell-major), and the reference's
    /// interior value per layer (a sleeper outside the window).
    bed_offsets: Vec<f64>,
    layers: usize,
    far_bed: [f64; 3],
    far_rail: f64,
}

impl EndCorrection {
    /// The table for `sys` on a window run with `settings`: the leading
    /// wheel's local positions from its place at t = 0 (or one bay behind
    /// the shift limit, if that is lower) to the shift limit.
    pub fn new(sys: &System, settings: WindowSettings) -> Result<Self> {
        // On a non-uniform line: the nominal window's end effect (the
        // variations move through the window; its ends are what is
        // corrected).
        let nominal;
        let track = if sys.line.is_some() {
            nominal = sys.track.extended(0, sys.track_gravity);
            &nominal
        } else {
            &sys.track
        };
        let nw = sys.n_wheels();
        let xs: Vec<f64> = (0..nw).map(|j| sys.local_position(j, 0.0)).collect();
        let lead = (0..nw)
            .max_by(|&a, &b| xs[a].total_cmp(&xs[b]))
            .unwrap_or(0);
        let offsets: Vec<f64> = xs.iter().map(|x| x - xs[lead]).collect();
        let length = track.rail.length;
        let ns = track.n_sleepers();
        let d = length / ns as f64;
        let h = d / END_NODES_PER_BAY as f64;
        let limit = length - settings.front_margin_m;
        let lo = xs[lead].min(limit - d) - 2.0 * h;
        let hi = xs[lead].max(limit) + 2.0 * h;
        let n = ((hi - lo) / h).ceil() as usize + 1;
        let extra = (END_REFERENCE_EXTRA_M / d).ceil().max(2.0) as usize;
        let origin = extra as f64 * d;
        let long = track.extended(extra, sys.track_gravity);
        let window = StaticTrack::new(track)?;
        let reference = StaticTrack::new(&long)?;
        let per = nw * nw + nw;
        let mut nodes = vec![0.0; n * per];
        let (mut gw, mut gl) = (vec![0.0; nw * nw], vec![0.0; nw * nw]);
        for (i, e) in nodes.chunks_exact_mut(per).enumerate() {
            let s = lo + i as f64 * h;
            let local: Vec<f64> = offsets.iter().map(|o| (s + o).clamp(0.0, length)).collect();
            let shifted: Vec<f64> = local.iter().map(|x| x + origin).collect();
            window.flexibility(&local, &mut gw);
            reference.flexibility(&shifted, &mut gl);
            for ((ek, a), b) in e[..nw * nw].iter_mut().zip(&gl).zip(&gw) {
                *ek = a - b;
            }
            for j in 0..nw {
                e[nw * nw + j] = reference.rail_gravity(shifted[j]) - window.rail_gravity(local[j]);
            }
        }
        let nl = track.bed.layers;
        let mut bed_offsets = vec![0.0; ns * nl];
        for i in 0..ns {
            for l in 0..nl {
                bed_offsets[i * nl + l] =
                    reference.bed_gravity(i + extra, l) - window.bed_gravity(i, l);
            }
        }
        let mid = long.n_sleepers() / 2;
        let mut far_bed = [0.0; 3];
        for (l, f) in far_bed.iter_mut().enumerate().take(nl.min(3)) {
            *f = reference.bed_gravity(mid, l);
        }
        let far_rail = reference.rail_gravity((mid as f64 + 0.5) * d);
        // Padded by a node at each end for the 4-point interpolation.
        let rail_offsets: Vec<f64> = (0..((length / h).ceil() as usize + 3))
            .map(|i| {
                let x = ((i as f64 - 1.0) * h).clamp(0.0, length);
                reference.rail_gravity(x + origin) - window.rail_gravity(x)
            })
            .collect();
        let all = nodes
            .iter()
            .chain(&bed_offsets)
            .chain(&far_bed)
            .chain(&rail_offsets);
        if let Some(v) = all.chain([&far_rail]).find(|v| !v.is_finite()) {
            return Err(Error::Derived {
                quantity: "end correction of the track window".into(),
                value: format!("{v}"),
                inputs: "[track], [rail] and the support".into(),
                rule: "must be finite".into(),
            });
        }
        Ok(EndCorrection {
            nw,
            lead,
            s0: lo,
            h,
            nodes,
            rail_offsets,
            bed_offsets,
            layers: nl,
            far_bed,
            far_rail,
        })
    }

    /// The leading wheel (whose local position is the table's argument).
    pub fn lead(&self) -> usize {
        self.lead
    }

    /// With the leading wheel at local position `s` (m; clamped to the
    /// table): `E` (m/N) into `e[j n_w + k]` and `γ` (m) into `g[j]`, and, if
    /// asked, their derivatives in s into `slopes` (only the start of a
    /// window needs them; the time step does not).
    pub fn at(
        &self,
        s: f64,
        e: &mut [f64],
        g: &mut [f64],
        mut slopes: Option<(&mut [f64], &mut [f64])>,
    ) {
        let nw = self.nw;
        let per = nw * nw + nw;
        let n = self.nodes.len() / per;
        let u = ((s - self.s0) / self.h).clamp(1.0, (n - 3) as f64);
        let i = (u.floor() as usize).min(n - 3);
        let (w, dw) = catmull_rom(u - i as f64, self.h);
        let weigh = |idx: usize, w: &[f64; 4]| -> f64 {
            (0..4)
                .map(|q| w[q] * self.nodes[(i - 1 + q) * per + idx])
                .sum()
        };
        for j in 0..nw {
            for k in 0..nw {
                e[j * nw + k] = weigh(j * nw + k, &w);
            }
            g[j] = weigh(nw * nw + j, &w);
            if let Some((de, dg)) = slopes.as_mut() {
                for k in 0..nw {
                    de[j * nw + k] = weigh(j * nw + k, &dw);
                }
                dg[j] = weigh(nw * nw + j, &dw);
            }
        }
    }

    /// The series term under each wheel (m) with the leading wheel at `s`
    /// and contact forces `p` (N): `γ_j + Σ_k E_jk p_k`, and `e` = `E`.
    pub fn under_wheels(&self, s: f64, p: &[f64], e: &mut [f64], out: &mut [f64]) {
        let nw = self.nw;
        let mut g = vec![0.0; nw];
        self.at(s, e, &mut g, None);
        for j in 0..nw {
            out[j] = g[j] + crate::numeric::dot(&e[j * nw..(j + 1) * nw], &p[..nw]);
        }
    }

    /// `g_∞ − g_W` of the rail section at local position `x` (m; tabulated
    /// at the table's spacing, cubic interpolation).
    pub fn rail_offset(&self, x: f64) -> f64 {
        let n = self.rail_offsets.len();
        // Node k holds x = (k − 1) h.
        let u = (x / self.h + 1.0).clamp(1.0, (n - 3) as f64);
        let i = (u.floor() as usize).min(n - 3);
        let (w, _) = catmull_rom(u - i as f64, self.h);
        (0..4).map(|q| w[q] * self.rail_offsets[i - 1 + q]).sum()
    }

    /// `g_∞ − g_W` of bed layer `l` of window cell `i` (m).
    pub fn bed_offset(&self, i: usize, l: usize) -> f64 {
        self.bed_offsets
            .get(i * self.layers + l)
            .copied()
            .unwrap_or(0.0)
    }

    /// Static gravity deflection of a rail section and of bed layer `l` of a
    /// sleeper outside the window (the reference track's interior) (m).
    pub fn far_rail(&self) -> f64 {
        self.far_rail
    }
    /// Static gravity deflection of bed layer `l` (m).
    pub fn far_bed(&self, l: usize) -> f64 {
        self.far_bed.get(l).copied().unwrap_or(0.0)
    }
}

/// Catmull–Rom weights of nodes i−1..=i+2 at fraction `t` ∈ [0, 1] between
/// nodes i and i+1, and of the derivative for node spacing `h`.
fn catmull_rom(t: f64, h: f64) -> ([f64; 4], [f64; 4]) {
    let (t2, t3) = (t * t, t * t * t);
    (
        [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
        [
            0.5 * (-3.0 * t2 + 4.0 * t - 1.0) / h,
            0.5 * (9.0 * t2 - 10.0 * t) / h,
            0.5 * (-9.0 * t2 + 8.0 * t + 1.0) / h,
            0.5 * (3.0 * t2 - 2.0 * t) / h,
        ],
    )
}

/// Static responses of a track: flexibility at points, gravity state.
struct StaticTrack {
    rail: crate::model::rail::ModalRail,
    modal: ModalTrack,
    op: ModalOperator,
    /// Gravity state, solver coordinates (rail modes first).
    gravity: Vec<f64>,
}

impl StaticTrack {
    fn new(track: &crate::model::track::Track) -> Result<Self> {
        let modal = ModalTrack::new(track)?;
        let op = ModalOperator::new(&modal, Combination::STIFFNESS)?;
        let mut gravity = modal.gravity.clone();
        op.solve(&mut gravity, &mut Scratch::new(&modal.basis));
        Ok(StaticTrack {
            rail: track.rail.clone(),
            modal,
            op,
            gravity,
        })
    }

    /// `g[j n + k]` = rail deflection at `x[j]` per newton at `x[k]` (m/N).
    fn flexibility(&self, x: &[f64], g: &mut [f64]) {
        let n = x.len();
        let nc = self.rail.n_modes();
        let shapes: Vec<Vec<f64>> = x.iter().map(|&xi| self.rail.shapes_at(xi)).collect();
        let mut r = vec![0.0; self.modal.n_dofs()];
        let mut sc = Scratch::new(&self.modal.basis);
        for k in 0..n {
            self.op.solve_rail_load(&shapes[k], &mut r, &mut sc);
            for j in 0..n {
                g[j * n + k] = crate::numeric::dot(&shapes[j], &r[..nc]);
            }
        }
    }

    /// Gravity deflection of the rail at `x` (m).
    fn rail_gravity(&self, x: f64) -> f64 {
        let nc = self.rail.n_modes();
        crate::numeric::dot(&self.rail.shapes_at(x), &self.gravity[..nc])
    }

    /// Gravity displacement of bed layer `l` of cell `i` (m).
    fn bed_gravity(&self, i: usize, l: usize) -> f64 {
        self.modal.basis.bed_at(&self.gravity, i, l)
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

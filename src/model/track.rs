//! The linear track: its layout ([`TrackSpec`]) and the assembled modal rail
//! on discrete pads over the bed layers ([`Track`]), Eqs. (1)–(4), (12)–(14).
//!
//! Track state vector: `[rail W_1..W_Nc | rail U_1..U_Nc | bed]`, the bed
//! numbered sleeper by sleeper (see [`TrackBed`]). Sleepers sit at
//! `x_i = (i + ½) d` on the span `L = N_s d`.

use serde::{Deserialize, Serialize};

use super::defaults as d;
use super::foundation::{Layers, TrackBed};
use super::rail::ModalRail;
use super::rules::{between, count, field, non_negative, positive, MAX_LENGTH_M};
use crate::error::{Error, Result};
use crate::numeric::dot;

/// Largest number of sleepers of a modelled track.
pub const MAX_SLEEPERS: usize = 2_000;
/// Largest number of rail modes.
pub const MAX_RAIL_MODES: usize = 200_000;

/// Sleepers of a window holding a wheel span `span_m` with `margin_m` at
/// both ends and one bay to move in: `ceil((span + 2 margin)/d) + 1`.
pub fn window_sleepers(span_m: f64, margin_m: f64, spacing_m: f64) -> usize {
    ((span_m + 2.0 * margin_m) / spacing_m - 1e-9)
        .ceil()
        .max(1.0) as usize
        + 1
}

/// Layout of the modelled track.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TrackSpec {
    /// `"four"` (sleeper, ballast, subballast, subgrade) or `"two"` (sleeper
    /// on a spring-damper to ground, `[ballast_support]`). Default four.
    #[serde(default)]
    pub layers: Layers,
    /// Number of sleepers N_s. Default for a window:
    /// `ceil((wheel span + 2 × end margin) / d) + 1`. For a fixed track a
    /// scenario file sizes it from the run it plans (the shortest track on
    /// which every wheel keeps the end margin for the whole run); a model
    /// built in code without a run to plan takes [`d::SLEEPERS`] (the paper's
    /// 100).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sleepers: Option<usize>,
    /// Sleeper spacing d (m).
    pub sleeper_spacing_m: f64,
    /// Number of rail modes N_c; default `ceil(modes_per_bay × N_s)`.
    pub rail_modes: Option<usize>,
    /// Half-waves of the shortest rail mode per sleeper bay. Default [`d::MODES_PER_BAY`].
    #[serde(default = "d::modes_per_bay")]
    pub modes_per_bay: f64,
    /// Smallest distance a wheel may come to a rail end (m); default
    /// [`d::END_MARGIN_BAYS`] sleeper spacings.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_margin_m: Option<f64>,
    /// The modelled track is a window of `sleepers` that moves with the
    /// wagon by whole bays (the run's length is then free).
    #[serde(default)]
    pub window: bool,
    /// Changes of the support along the track (`[[track.variation]]`):
    /// soft spots, hanging sleepers, transitions ([`super::variation`]).
    #[serde(default, rename = "variation", skip_serializing_if = "Vec::is_empty")]
    pub variations: Vec<super::variation::VariationSpec>,
    /// Random factors on support keys along the track (`[[track.field]]`,
    /// [`super::field`]), applied after the variations.
    #[serde(default, rename = "field", skip_serializing_if = "Vec::is_empty")]
    pub fields: Vec<super::field::FieldSpec>,
}

impl TrackSpec {
    /// Number of sleepers for a wagon whose wheels span `span_m` (m): as
    /// given, or the default (see [`TrackSpec::sleepers`]).
    pub fn n_sleepers(&self, span_m: f64) -> usize {
        self.sleepers.unwrap_or_else(|| {
            if self.window {
                window_sleepers(span_m, self.end_margin_m(), self.sleeper_spacing_m)
            } else {
                d::SLEEPERS
            }
        })
    }

    /// Modelled span L = N_s d (m).
    pub fn length_m(&self, span_m: f64) -> f64 {
        self.n_sleepers(span_m) as f64 * self.sleeper_spacing_m
    }

    /// Number of rail modes: explicit, or `ceil(modes_per_bay × N_s)`.
    pub fn rail_modes(&self, span_m: f64) -> usize {
        self.rail_modes.unwrap_or_else(|| {
            (self.modes_per_bay * self.n_sleepers(span_m) as f64).ceil() as usize
        })
    }

    /// Smallest wheel distance from a rail end (m).
    pub fn end_margin_m(&self) -> f64 {
        self.end_margin_m
            .unwrap_or(d::END_MARGIN_BAYS * self.sleeper_spacing_m)
    }

    /// Rail-seat positions `(i + ½) d` (m, on the modelled track).
    pub fn sleeper_positions(&self, span_m: f64) -> Vec<f64> {
        (0..self.n_sleepers(span_m))
            .map(|i| (i as f64 + 0.5) * self.sleeper_spacing_m)
            .collect()
    }

    /// Check every value (fields named `prefix.<name>`), for a wagon whose
    /// wheels span `span_m`.
    pub fn validate(&self, prefix: &str, span_m: f64) -> Result<()> {
        let f = |n: &str| field(prefix, n);
        between(&f("sleeper_spacing_m"), self.sleeper_spacing_m, 0.01, 100.0)?;
        if let Some(m) = self.end_margin_m {
            non_negative(&f("end_margin_m"), m, MAX_LENGTH_M)?;
        }
        let n = self.n_sleepers(span_m);
        count(&f("sleepers"), n, 2, MAX_SLEEPERS)?;
        if self.window && self.end_margin_m() < self.sleeper_spacing_m {
            super::rules::note(&f("end_margin_m"), || {
                ">= sleeper_spacing_m with window = true".into()
            });
            return Err(Error::invalid(
                f("end_margin_m"),
                self.end_margin_m(),
                format!(
                    "must be at least one sleeper bay ({} m) on a moving window: the window moves \
                     by whole bays, so a wheel closer to its front end runs off it before it moves",
                    self.sleeper_spacing_m
                ),
            ));
        }
        if self.window {
            let need = window_sleepers(span_m, self.end_margin_m(), self.sleeper_spacing_m);
            if n < need {
                return Err(Error::invalid(
                    f("sleepers"),
                    n,
                    format!(
                        "a window must hold the wheel span ({span_m:.3} m) plus track.end_margin_m ({:.3} m) at both ends and one bay: at least {need}",
                        self.end_margin_m()
                    ),
                ));
            }
        }
        positive(&f("modes_per_bay"), self.modes_per_bay, 100.0)?;
        match self.rail_modes {
            Some(n) => count(&f("rail_modes"), n, 1, MAX_RAIL_MODES)?,
            None => count(
                &format!(
                    "{} (= ceil({} x {}))",
                    f("rail_modes"),
                    f("modes_per_bay"),
                    f("sleepers")
                ),
                self.rail_modes(span_m),
                1,
                MAX_RAIL_MODES,
            )?,
        }
        positive(
            &format!("{} x {}", f("sleepers"), f("sleeper_spacing_m")),
            self.length_m(span_m),
            MAX_LENGTH_M,
        )
    }
}

/// The linear track: modal rail on discrete pads over the bed layers.
#[derive(Debug, Clone)]
pub struct Track {
    /// The modal rail.
    pub rail: ModalRail,
    /// The bed under it.
    pub bed: TrackBed,
    /// Sleeper (rail seat) positions x_i (m).
    pub sleeper_positions: Vec<f64>,
    /// Pad + fastener stiffness per sleeper (N/m).
    pub pad_stiffness: Vec<f64>,
    /// Pad + fastener damping per sleeper (N·s/m).
    pub pad_damping: Vec<f64>,
    /// Mode shapes at the sleepers, column-major `N_c × N_s`: `S[h,i] = sin(k_h x_i)`.
    pub shapes_at_sleepers: Vec<f64>,
    /// Gravity load on the track DOFs (N): rail self-weight on W, bed weights.
    pub gravity_load: Vec<f64>,
    /// Sleepers hanging over a gap (`gap_m`): their element is absent from
    /// [`Track::bed`] (as for a hanging sleeper) and acts through
    /// [`Gap::force`], a unilateral spring-damper, in the time step and the
    /// statics. Empty for most tracks.
    pub gaps: Vec<Gap>,
}

/// Penetration (m) over which a closing gap's damper takes hold: the damper
/// force `C u̇` is scaled by `min(1, (u − g)/ε)`, so the force is continuous
/// at the closure (an instant `C u̇` jump would have no solution in the
/// step's Newton loop when the gap closes inside a step) and the damper
/// never pulls the sleeper down onto the ballast.
pub const GAP_DAMPING_ONSET_M: f64 = 1e-6;

/// A sleeper hanging over a gap `g` (a void under it): the element below
/// the sleeper (the sleeper element in series with the ballast block,
/// Eq. 12; or the two-layer support) carries nothing until its compression
/// `u = x_upper − x_lower` (m, downward positive) exceeds `g`, then
/// `f = max(0, K (u − g) + C u̇ min(1, (u − g)/ε))` (N, compressive
/// positive; [`GAP_DAMPING_ONSET_M`] = ε).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gap {
    /// The sleeper (0-based).
    pub sleeper: usize,
    /// The gap (m), ≥ 0.
    pub gap_m: f64,
    /// The element's stiffness K (N/m) and damping C (N·s/m) when closed.
    pub stiffness: f64,
    /// Damping when closed (N·s/m).
    pub damping: f64,
    /// Bed DOFs (in the bed) above and below the element; `None`: ground.
    pub upper: usize,
    /// Bed DOF below the element; `None`: ground.
    pub lower: Option<usize>,
    /// The sleeper's support with the gap closed (its bed entry hangs).
    #[serde(skip)]
    pub support: super::foundation::SupportProperties,
}

impl Gap {
    /// The element's compression `u` (m) from the bed part of a physical
    /// track vector.
    #[inline]
    pub fn compression(&self, bed: &[f64]) -> f64 {
        bed[self.upper] - self.lower.map_or(0.0, |l| bed[l])
    }

    /// The force (N) at compression `u` (m) and its rate `du` (m/s).
    #[inline]
    pub fn force(&self, u: f64, du: f64) -> f64 {
        self.force_tangent(u, du, 0.0).0
    }

    /// The force (N) and its derivative along `u` (N/m) when `du` varies
    /// with `u` at `rate` = d(du)/du (1/s; Newmark: γ/(βΔt)).
    #[inline]
    pub fn force_tangent(&self, u: f64, du: f64, rate: f64) -> (f64, f64) {
        let p = u - self.gap_m;
        if p <= 0.0 {
            return (0.0, 0.0);
        }
        let (r, dr) = if p < GAP_DAMPING_ONSET_M {
            (p / GAP_DAMPING_ONSET_M, 1.0 / GAP_DAMPING_ONSET_M)
        } else {
            (1.0, 0.0)
        };
        let f = self.stiffness * p + self.damping * du * r;
        if f <= 0.0 {
            return (0.0, 0.0);
        }
        (f, self.stiffness + self.damping * (rate * r + du * dr))
    }

    /// Elastic energy (J) at compression `u`: `½ K ((u − g)⁺)²`.
    pub fn energy(&self, u: f64) -> f64 {
        let p = (u - self.gap_m).max(0.0);
        0.5 * self.stiffness * p * p
    }
}

impl Track {
    /// The track of a rail and its supports.
    pub fn new(
        rail: ModalRail,
        bed: TrackBed,
        sleeper_positions: Vec<f64>,
        pad_stiffness: f64,
        pad_damping: f64,
        gravity: f64,
    ) -> Self {
        let nc = rail.n_modes();
        let ns = sleeper_positions.len();
        let mut shapes = vec![0.0; nc * ns];
        for (i, &x) in sleeper_positions.iter().enumerate() {
            rail.deflection_shapes(x, &mut shapes[i * nc..(i + 1) * nc]);
        }
        let mut gravity_load = vec![0.0; 2 * nc + bed.n_dofs()];
        let rail_weight = rail.uniform_load(rail.section.mass_per_length * gravity);
        gravity_load[..nc].copy_from_slice(&rail_weight);
        for (k, m) in bed.mass.iter().enumerate() {
            gravity_load[2 * nc + k] = m * gravity;
        }
        Track {
            rail,
            bed,
            pad_stiffness: vec![pad_stiffness; ns],
            pad_damping: vec![pad_damping; ns],
            sleeper_positions,
            shapes_at_sleepers: shapes,
            gravity_load,
            gaps: Vec::new(),
        }
    }

    /// The same track with sleepers hanging over `gaps` (their elements
    /// must be absent from the bed already).
    pub fn with_gaps(mut self, gaps: Vec<Gap>) -> Self {
        self.gaps = gaps;
        self
    }

    /// The linear track about a state with the gaps `closed[k]` closed
    /// (their normal element back in the bed) and the others open (their
    /// sleepers hanging): what the linear analyses (modes, receptance) of a
    /// track over gaps use, about its static state.
    pub fn with_gaps_fixed(&self, closed: &[bool]) -> Track {
        let mut t = self.clone();
        let mut supports = t.bed.supports.clone();
        for (g, &c) in self.gaps.iter().zip(closed) {
            if c {
                supports[g.sleeper] = g.support;
            }
        }
        t.bed = TrackBed::varied(&supports, &self.bed.properties);
        t.gaps.clear();
        t
    }

    /// Add the internal forces of the gap elements at physical state
    /// (`xt`, `vt`) to `out` (`+f` on the upper DOF, `−f` on the lower, as
    /// an element of [`Track::internal_force`]).
    pub fn add_gap_forces(&self, xt: &[f64], vt: &[f64], out: &mut [f64]) {
        let off = self.bed_offset();
        for g in &self.gaps {
            let f = g.force(g.compression(&xt[off..]), g.compression(&vt[off..]));
            out[off + g.upper] += f;
            if let Some(l) = g.lower {
                out[off + l] -= f;
            }
        }
    }

    /// The same track with the pad of sleeper i given by `stiffness[i]`
    /// (N/m) and `damping[i]` (N·s/m): a non-uniform track.
    pub fn with_pads(mut self, stiffness: Vec<f64>, damping: Vec<f64>) -> Self {
        assert_eq!(stiffness.len(), self.n_sleepers());
        assert_eq!(damping.len(), self.n_sleepers());
        self.pad_stiffness = stiffness;
        self.pad_damping = damping;
        self
    }

    /// The uniform track with `extra` more sleeper bays at each end: the
    /// same spacing and modes per unit length, every sleeper on the nominal
    /// support ([`TrackBed::properties`]), under `gravity` (m/s²). The long-track
    /// reference of what the simply supported ends of a finite track do to
    /// its static flexibility ([`crate::solver::window::EndCorrection`]);
    /// a point at x on this track is at `x + extra d` on the longer one.
    pub fn extended(&self, extra: usize, gravity: f64) -> Track {
        let ns = self.n_sleepers();
        let d = self.rail.length / ns as f64;
        let n = ns + 2 * extra;
        let modes = (self.n_modes() as f64 * n as f64 / ns as f64).round() as usize;
        let rail = ModalRail::new(self.rail.section, n as f64 * d, modes);
        let bed = TrackBed::new(n, &self.bed.properties);
        let positions = (0..n).map(|i| (i as f64 + 0.5) * d).collect();
        Track::new(
            rail,
            bed,
            positions,
            self.bed.properties.pad_stiffness,
            self.bed.properties.pad_damping,
            gravity,
        )
    }

    /// Number of rail modes.
    pub fn n_modes(&self) -> usize {
        self.rail.n_modes()
    }
    /// Number of sleepers.
    pub fn n_sleepers(&self) -> usize {
        self.sleeper_positions.len()
    }
    /// Number of DOFs (rail modes and bed).
    pub fn n_dofs(&self) -> usize {
        2 * self.n_modes() + self.bed.n_dofs()
    }
    /// Offset of the bed DOFs in the track vector.
    pub fn bed_offset(&self) -> usize {
        2 * self.n_modes()
    }
    /// Track-vector index of the sleeper DOF of sleeper i.
    pub fn sleeper_index(&self, i: usize) -> usize {
        self.bed_offset() + self.bed.sleeper_dof(i)
    }
    /// Mode shapes at sleeper i (length N_c).
    pub fn shapes_at(&self, i: usize) -> &[f64] {
        let nc = self.n_modes();
        &self.shapes_at_sleepers[i * nc..(i + 1) * nc]
    }

    /// Diagonal of the track mass matrix.
    pub fn mass_diagonal(&self) -> Vec<f64> {
        let nc = self.n_modes();
        let mut m = vec![self.rail.mass_w; nc];
        m.extend(std::iter::repeat_n(self.rail.mass_u, nc));
        m.extend_from_slice(&self.bed.mass);
        m
    }

    /// Rail deflection (m) at x for track state `xt`: `Σ sin(k_h x) W_h`,
    /// given precomputed shapes.
    pub fn rail_deflection(&self, shapes: &[f64], xt: &[f64]) -> f64 {
        dot(shapes, &xt[..self.n_modes()])
    }

    /// Pad compressions `Sᵀ W − w_s` (m) for track state `xt`, into `out`.
    pub fn pad_compressions(&self, xt: &[f64], out: &mut [f64]) {
        let nc = self.n_modes();
        for (i, o) in out.iter_mut().enumerate() {
            *o = dot(self.shapes_at(i), &xt[..nc]) - xt[self.sleeper_index(i)];
        }
    }

    /// Internal force `K x + C v` of the track (N), accumulated into `out`.
    pub fn internal_force(&self, xt: &[f64], vt: &[f64], out: &mut [f64]) {
        self.internal_force_without_pads(xt, vt, out);
        let mut dx = vec![0.0; self.n_sleepers()];
        let mut dv = vec![0.0; self.n_sleepers()];
        self.pad_compressions(xt, &mut dx);
        self.pad_compressions(vt, &mut dv);
        let f: Vec<f64> = (0..self.n_sleepers())
            .map(|i| self.pad_stiffness[i] * dx[i] + self.pad_damping[i] * dv[i])
            .collect();
        self.add_pad_forces(&f, out);
    }

    /// Add the track forces of pad forces `f` (N, compression positive):
    /// `+f_i sin(k_h x_i)` on W_h, `−f_i` on sleeper i.
    pub fn add_pad_forces(&self, f: &[f64], out: &mut [f64]) {
        let nc = self.n_modes();
        for (i, fi) in f.iter().enumerate() {
            for (o, s) in out[..nc].iter_mut().zip(self.shapes_at(i)) {
                *o += fi * s;
            }
            out[self.sleeper_index(i)] -= fi;
        }
    }

    /// `K₀ x + C₀ v` without the pads: rail mode blocks and bed elements.
    pub fn internal_force_without_pads(&self, xt: &[f64], vt: &[f64], out: &mut [f64]) {
        let nc = self.n_modes();
        let (w, rest) = xt.split_at(nc);
        let u = &rest[..nc];
        let (ow, orest) = out.split_at_mut(nc);
        let ou = &mut orest[..nc];
        for ((((s, w), u), ow), ou) in self
            .rail
            .stiffness
            .iter()
            .zip(w)
            .zip(u)
            .zip(ow.iter_mut())
            .zip(ou.iter_mut())
        {
            *ow += s.k_ww * w + s.k_wu * u;
            *ou += s.k_wu * w + s.k_uu * u;
        }
        let off = self.bed_offset();
        let (xb, vb, ob) = (&xt[off..], &vt[off..], &mut out[off..]);
        for e in &self.bed.elements {
            match e.b {
                Some(b) => {
                    let f = e.stiffness * (xb[e.a] - xb[b]) + e.damping * (vb[e.a] - vb[b]);
                    ob[e.a] += f;
                    ob[b] -= f;
                }
                None => ob[e.a] += e.stiffness * xb[e.a] + e.damping * vb[e.a],
            }
        }
    }

    /// Strain energy `½ xᵀ K x` of the track, and of its closed gaps (J).
    pub fn strain_energy(&self, xt: &[f64]) -> f64 {
        let mut f = vec![0.0; xt.len()];
        let zero = vec![0.0; xt.len()];
        self.internal_force(xt, &zero, &mut f);
        let off = self.bed_offset();
        0.5 * dot(&f, xt)
            + self
                .gaps
                .iter()
                .map(|g| g.energy(g.compression(&xt[off..])))
                .sum::<f64>()
    }
}

/// The support along a non-uniform track, sleeper by sleeper (the
/// `track_profile` of `summary.json` and the `track_properties` figure).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackProfile {
    /// Rail-seat positions (m): on the modelled track, or on the line for
    /// a moving window (the stretch the run covers).
    pub position_m: Vec<f64>,
    /// The sleeper number (1-based) of the first position.
    pub first_sleeper: i64,
    /// Pad and fastener stiffness of each sleeper (N/m).
    pub pad_stiffness_n_per_m: Vec<f64>,
    /// The support column below each rail seat, its springs in series
    /// (sleeper element, ballast, subballast, subgrade; N/m): 0 for a
    /// hanging sleeper. Shear coupling left out.
    pub foundation_stiffness_n_per_m: Vec<f64>,
    /// Sleeper mass of each sleeper (kg).
    pub sleeper_mass_kg: Vec<f64>,
    /// The same three of the nominal support.
    pub nominal_pad_stiffness_n_per_m: f64,
    /// Nominal foundation stiffness (N/m).
    pub nominal_foundation_stiffness_n_per_m: f64,
    /// Nominal sleeper mass (kg).
    pub nominal_sleeper_mass_kg: f64,
    /// Sleepers (1-based) whose support differs from the nominal, the
    /// hanging ones among them, and those over gaps with the gap (m; their
    /// support shown closed).
    pub varied_sleepers: Vec<i64>,
    /// Hanging sleepers (1-based).
    pub hanging_sleepers: Vec<i64>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    /// Sleepers over gaps (1-based) and the gap (m).
    pub gap_sleepers: Vec<(i64, f64)>,
}

/// The profile of `track`'s support; `None` on a uniform track.
pub fn profile(track: &Track) -> Option<TrackProfile> {
    let mut supports = track.bed.supports.clone();
    let mut gaps = Vec::new();
    for g in &track.gaps {
        supports[g.sleeper] = g.support;
        gaps.push((g.sleeper, g.gap_m));
    }
    for (i, s) in supports.iter_mut().enumerate() {
        (s.pad_stiffness, s.pad_damping) = (track.pad_stiffness[i], track.pad_damping[i]);
    }
    profile_of(
        &track.sleeper_positions,
        &supports,
        &track.bed.properties,
        1,
        &gaps,
    )
}

/// The profile of sleepers on `supports` at `positions` (m), the first
/// numbered `first` (1-based), `gaps` (index, gap m) over their closed
/// support; `None` if every support is the `nominal` one.
pub(crate) fn profile_of(
    positions: &[f64],
    supports: &[super::foundation::SupportProperties],
    nominal: &super::foundation::SupportProperties,
    first: i64,
    gaps: &[(usize, f64)],
) -> Option<TrackProfile> {
    let number = |i: usize| first + i as i64;
    let varied: Vec<usize> = (0..supports.len())
        .filter(|&i| supports[i] != *nominal || gaps.iter().any(|g| g.0 == i))
        .collect();
    if varied.is_empty() {
        return None;
    }
    Some(TrackProfile {
        position_m: positions.to_vec(),
        first_sleeper: first,
        pad_stiffness_n_per_m: supports.iter().map(|s| s.pad_stiffness).collect(),
        foundation_stiffness_n_per_m: supports.iter().map(TrackBed::series_stiffness).collect(),
        sleeper_mass_kg: supports.iter().map(|p| p.sleeper_mass).collect(),
        nominal_pad_stiffness_n_per_m: nominal.pad_stiffness,
        nominal_foundation_stiffness_n_per_m: TrackBed::series_stiffness(nominal),
        nominal_sleeper_mass_kg: nominal.sleeper_mass,
        hanging_sleepers: varied
            .iter()
            .filter(|&&i| supports[i].is_hanging())
            .map(|&i| number(i))
            .collect(),
        gap_sleepers: gaps.iter().map(|&(i, g)| (number(i), g)).collect(),
        varied_sleepers: varied.iter().map(|&i| number(i)).collect(),
    })
}

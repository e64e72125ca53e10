//! Newmark-β integration (default: average acceleration, β = 1/4, γ = 1/2)
//! with the Hertz contact resolved at every step.
//!
//! Acceleration form: with predictors `x̃ = x_n + Δt v_n + Δt²(½−β) a_n` and
//! `ṽ = v_n + Δt(1−γ) a_n`, the new accelerations solve
//! `A a = F − K x̃ − C ṽ + B p`, `A = M + γΔt C + βΔt² K` (constant, factored
//! once), then `x = x̃ + βΔt² a`, `v = ṽ + γΔt a`.
//!
//! Contact condensation: `a = a₀ + G p` with `a₀ = A⁻¹(F − K x̃ − C ṽ)` and the
//! columns of `G = A⁻¹ B` (one per wheel, B moving with the wheels). The
//! compressions are then `δ = c − F p` with the n_w × n_w flexibility
//! `F = −βΔt² Bᵀ G`, and `p_j = C_H max(δ_j, 0)^{3/2}` is solved by Newton
//! on δ to a force tolerance (`contact_tolerance` × largest static wheel
//! load). Vehicle and track are separate blocks of A.
//!
//! The track part works in the modal coordinates of [`crate::solver::modal`],
//! where A is block diagonal per DST class plus a rank-r end correction: the
//! internal force, `A⁻¹ r₀`, the flexibilities `b_jᵀ A⁻¹ b_k` and the final
//! `A⁻¹ (Σ p_k b_k)` all cost O(N_c + N_s). The state is held in these
//! coordinates; [`StepView`] gives physical values (one bed value costs a row
//! of the transform, the whole physical state a full transform, on demand).
//! Time is `t_n = t_0 + n Δt` (no accumulated round-off).

mod contact;
pub mod gaps;
mod step;

use step::advance;
pub(crate) use step::Work;

use std::cell::OnceCell;

use super::observe::{notify, Control, Observer, StepView};
use super::window::{EndCorrection, Window, WindowSettings};
use super::State;
use crate::error::{Error, Result};
use crate::model::system::System;
use crate::numeric::dot;

/// Largest lift of a wheel above the rail (m) the vertical model accepts:
/// beyond a flange height (about 30 mm) the wheel would derail.
pub const MAX_WHEEL_LIFT_M: f64 = 0.05;

/// Default time step (s): the cheapest that meets the accuracy criteria of
/// user guide, "Convergence and the defaults".
pub const DEFAULT_DT_S: f64 = 2e-5;

/// Integration parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParams {
    /// Time step Δt (s).
    pub dt: f64,
    /// β (1): ¼, the average-acceleration rule.
    pub beta: f64,
    /// γ (1): ½.
    pub gamma: f64,
    /// Contact force tolerance relative to the largest static wheel load.
    pub contact_tolerance: f64,
    /// Most Newton iterations on the contact per step.
    pub max_iterations: usize,
}

impl Default for NewmarkParams {
    fn default() -> Self {
        NewmarkParams {
            dt: DEFAULT_DT_S,
            beta: 0.25,
            gamma: 0.5,
            contact_tolerance: 1e-9,
            max_iterations: 50,
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outcome {
    /// Steps done by this call.
    pub steps: usize,
    /// An observer stopped the run before the requested number of steps.
    pub stopped: bool,
}

/// The state in solver coordinates (vehicle, rail modes, modal bed).
#[derive(Debug, Clone)]
pub(crate) struct SolverState {
    pub t0: f64,
    pub t: f64,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
    pub contact: Vec<f64>,
}

/// The integrator: the system, its state, and the factorisations and
/// scratch space for one Δt. The caller drives it with [`Newmark::step`] or
/// [`Newmark::run`]; [`Newmark::view`] shows the current solution.
pub struct Newmark {
    sys: System,
    p: NewmarkParams,
    pub(crate) s: SolverState,
    steps_done: usize,
    /// Rail position, rail deflection and irregularity under each wheel at
    /// the current time.
    wheel_position: Vec<f64>,
    rail_under_wheel: Vec<f64>,
    irregularity: Vec<f64>,
    /// The physical state, made when first asked for after a step.
    physical: OnceCell<State>,
    pub(crate) work: Work,
    /// The moving track window, if the track is one.
    window: Option<Window>,
}

/// Forces at every sleeper of the modelled track ([`Newmark::sleeper_forces`])
/// and the scratch that computes them (kept between steps: no allocation).
#[derive(Debug, Clone, Default)]
pub struct SleeperForces {
    /// Rail-seat force per sleeper (N, compression positive).
    pub pad_n: Vec<f64>,
    /// Force of the element below each sleeper (N, compression positive).
    pub support_n: Vec<f64>,
    rail_x: Vec<f64>,
    rail_v: Vec<f64>,
    sleeper_x: Vec<f64>,
    sleeper_v: Vec<f64>,
    below_x: Vec<f64>,
    below_v: Vec<f64>,
    coef: Vec<f64>,
}

impl Newmark {
    /// Factor the step operator of `sys` for `p` and start from `initial`
    /// (usually [`crate::solver::statics::static_equilibrium`]).
    pub fn new(sys: System, p: NewmarkParams, initial: State) -> Result<Self> {
        let n = sys.n_dofs();
        let nw = sys.n_wheels();
        check_state(&initial, n, nw)?;
        let mut work = Work::new(&sys, &p)?;
        if let Some(gw) = &mut work.gaps {
            let nv = sys.vehicle.n_dofs();
            let off = nv + sys.track.bed_offset();
            for (f, g) in gw.force.iter_mut().zip(&gw.gaps) {
                *f = g.force(
                    g.compression(&initial.x[off..]),
                    g.compression(&initial.v[off..]),
                );
            }
        }
        let s = work.to_solver(&initial, sys.vehicle.n_dofs());
        let mut nm = Newmark {
            wheel_position: vec![0.0; nw],
            rail_under_wheel: vec![0.0; nw],
            irregularity: vec![0.0; nw],
            sys,
            p,
            s,
            steps_done: 0,
            physical: OnceCell::new(),
            work,
            window: None,
        };
        nm.update_wheels();
        Ok(nm)
    }

    /// Make the modelled track a window that moves with the wagon (see
    /// [`crate::solver::window`]); the wagon must be on the window.
    ///
    /// The window's end correction ([`EndCorrection`]) adds a series term
    /// `γ + E p` to the rail under the wheels; the wheels (and with them the
    /// bogies and the body, as a rigid-body motion that leaves every
    /// suspension force unchanged) move down by it and take its rate
    /// `V d(γ + E p)/ds`, so a static equilibrium stays one.
    pub fn with_window(mut self, settings: WindowSettings) -> Result<Self> {
        let w = Window::new(&self.work.track, self.sys.track.rail.length, settings)?;
        let end = EndCorrection::new(&self.sys, settings)?;
        let nw = self.sys.n_wheels();
        let (mut e, mut g) = (vec![0.0; nw * nw], vec![0.0; nw]);
        let (mut de, mut dg) = (vec![0.0; nw * nw], vec![0.0; nw]);
        end.at(
            self.sys.local_position(end.lead(), self.s.t),
            &mut e,
            &mut g,
            Some((&mut de, &mut dg)),
        );
        let p = &self.s.contact;
        let dx: Vec<f64> = (0..nw)
            .map(|j| g[j] + dot(&e[j * nw..(j + 1) * nw], p))
            .collect();
        let dv: Vec<f64> = (0..nw)
            .map(|j| self.sys.speed * (dg[j] + dot(&de[j * nw..(j + 1) * nw], p)))
            .collect();
        let veh = &self.sys.vehicle;
        let mx = veh.assemble(&veh.sprung_static(&dx, false), &dx);
        let mv = veh.assemble(&veh.sprung_static(&dv, false), &dv);
        for i in 0..veh.n_dofs() {
            self.s.x[i] += mx[i];
            self.s.v[i] += mv[i];
        }
        self.work.end = Some(end);
        self.window = Some(w);
        self.shift_if_due()?;
        self.update_wheels();
        Ok(self)
    }

    /// The window, if the track moves with the wagon.
    pub fn window(&self) -> Option<&Window> {
        self.window.as_ref()
    }

    /// Advance the window while the leading wheel is past its front limit.
    /// On a non-uniform line (`System::line`) the window then takes the
    /// line's supports from its new origin on: its track and every
    /// factorisation of the step are rebuilt (skipped where the shift
    /// leaves the supports as they were).
    fn shift_if_due(&mut self) -> Result<()> {
        let Some(w) = self.window.as_mut() else {
            return Ok(());
        };
        let nv = self.sys.vehicle.n_dofs();
        let lead = self.sys.n_wheels() - 1;
        let ns = self.sys.track.n_sleepers();
        let mut moved = false;
        while w.due(self.sys.local_position(lead, self.s.t)) {
            let local: Vec<f64> = (0..self.sys.n_wheels())
                .map(|j| self.sys.local_position(j, self.s.t))
                .collect();
            let next = match &self.sys.line {
                Some(l) if !l.same_after_shift(self.sys.track_origin, ns) => {
                    Some(l.window(&self.sys.track.rail, self.sys.track_origin + w.bay(), ns))
                }
                _ => None,
            };
            let next_modal = next
                .as_ref()
                .map(crate::solver::modal::ModalTrack::new)
                .transpose()?;
            // The shift works in the reference coordinates (bed in the DST
            // basis); the pad-coupled form's bed is physical.
            let basis = &self.work.track.basis;
            let physical = self.work.physical_bed();
            for vec in [&mut self.s.x, &mut self.s.v, &mut self.s.a] {
                if physical {
                    let r = basis.to_solver(&vec[nv..]);
                    vec[nv..].copy_from_slice(&r);
                }
            }
            let (x, v, a) = (&mut self.s.x, &mut self.s.v, &mut self.s.a);
            w.shift(
                &self.work.track,
                &self.sys.track.rail,
                &self.s.contact,
                &local,
                self.sys.speed,
                &mut x[nv..],
                &mut v[nv..],
                &mut a[nv..],
                next_modal.as_ref(),
            )?;
            self.sys.track_origin += w.bay();
            if let (Some(t), Some(modal)) = (next, next_modal) {
                self.sys.track = t;
                self.work = self.work.rebuilt(&self.sys, &self.p, modal)?;
            }
            let basis = &self.work.track.basis;
            if self.work.physical_bed() {
                for vec in [&mut self.s.x, &mut self.s.v, &mut self.s.a] {
                    let p = basis.to_physical(&vec[nv..]);
                    vec[nv..].copy_from_slice(&p);
                }
            }
            moved = true;
        }
        if moved {
            self.update_wheels();
        }
        Ok(())
    }

    /// Wheel positions, rail under the wheels and irregularities of the
    /// current state.
    fn update_wheels(&mut self) {
        let sys = &self.sys;
        let nv = sys.vehicle.n_dofs();
        let nc = sys.track.n_modes();
        let mut shapes = vec![0.0; nc];
        for j in 0..sys.n_wheels() {
            let x = sys.wheel_position(j, self.s.t);
            self.wheel_position[j] = x;
            sys.track
                .rail
                .deflection_shapes(sys.local_position(j, self.s.t), &mut shapes);
            self.rail_under_wheel[j] = dot(&shapes, &self.s.x[nv..nv + nc]);
            self.irregularity[j] = sys.irregularity(j, self.s.t);
        }
        if let Some(end) = &self.work.end {
            let nw = sys.n_wheels();
            let mut e = vec![0.0; nw * nw];
            let mut term = vec![0.0; nw];
            let s = sys.local_position(end.lead(), self.s.t);
            end.under_wheels(s, &self.s.contact, &mut e, &mut term);
            for (r, t) in self.rail_under_wheel.iter_mut().zip(&term) {
                *r += t;
            }
        }
        self.physical = OnceCell::new();
    }

    /// The solution now.
    pub fn view(&self) -> StepView<'_> {
        StepView {
            step: self.steps_done,
            nm: self,
        }
    }

    /// One step of Δt.
    pub fn step(&mut self) -> Result<()> {
        let t1 = self.s.t0 + (self.steps_done + 1) as f64 * self.p.dt;
        advance(
            &self.sys,
            &self.p,
            &mut self.work,
            &mut self.s,
            t1,
            &mut self.wheel_position,
            &mut self.rail_under_wheel,
            &mut self.irregularity,
        )?;
        self.steps_done += 1;
        self.physical = OnceCell::new();
        self.shift_if_due()
    }

    /// Up to `steps` steps, showing every observer each new step; stops
    /// early when an observer says so. The current (initial) state is not
    /// shown: pass [`Newmark::view`] to the observers first if they want it.
    pub fn run(&mut self, steps: usize, observers: &mut [&mut dyn Observer]) -> Result<Outcome> {
        for k in 1..=steps {
            self.step()?;
            if notify(observers, &self.view()) == Control::Stop {
                return Ok(Outcome {
                    steps: k,
                    stopped: k < steps,
                });
            }
        }
        Ok(Outcome {
            steps,
            stopped: false,
        })
    }

    /// The current state, physical coordinates (made on first request after
    /// each step: a full transform of the bed).
    pub fn state(&self) -> &State {
        self.physical
            .get_or_init(|| self.work.to_physical(&self.s, self.sys.vehicle.n_dofs()))
    }
    /// Time now (s).
    pub fn time(&self) -> f64 {
        self.s.t
    }
    /// Contact force of each wheel (N).
    pub fn contact_forces(&self) -> &[f64] {
        &self.s.contact
    }
    /// Force of each gap element (N, compressive positive), in the order of
    /// [`crate::model::track::Track::gaps`]; empty without gaps.
    pub fn gap_forces(&self) -> &[f64] {
        self.work.gaps.as_ref().map_or(&[], |g| &g.force)
    }
    /// Vehicle displacements, velocities, accelerations (vehicle DOF order).
    pub fn vehicle_motion(&self) -> (&[f64], &[f64], &[f64]) {
        let nv = self.sys.vehicle.n_dofs();
        (&self.s.x[..nv], &self.s.v[..nv], &self.s.a[..nv])
    }
    /// Rail modal displacements `W_h` (m).
    pub fn rail_modes(&self) -> &[f64] {
        let nv = self.sys.vehicle.n_dofs();
        &self.s.x[nv..nv + self.sys.track.n_modes()]
    }
    /// Rail deflection, velocity and acceleration (m, m/s, m/s²) of the rail
    /// section at `x` on the line (a material section, not a moving point):
    /// `Σ sin(k_h x) (W_h, Ẇ_h, Ẅ_h)`, O(N_c). On a moving window the
    /// displacement carries the long track's gravity deflection in place of
    /// the window's ([`EndCorrection::rail_offset`]); a section outside it
    /// is at rest in that deflection.
    pub fn rail_motion(&self, x: f64) -> [f64; 3] {
        self.rail_motion_at(x, &mut RailShapes::default())
    }
    /// [`Newmark::rail_motion`] with the mode shapes at `x` kept in
    /// `shapes` (recomputed only when the section moves on the track: a
    /// recorder of a fixed section pays them once).
    pub fn rail_motion_at(&self, x: f64, shapes: &mut RailShapes) -> [f64; 3] {
        let nv = self.sys.vehicle.n_dofs();
        let nc = self.sys.track.n_modes();
        let local = x - self.sys.track_origin;
        if !(0.0..=self.sys.track.rail.length).contains(&local) {
            let g = self.work.end.as_ref().map_or(0.0, |e| e.far_rail());
            return [g, 0.0, 0.0];
        }
        let shapes = shapes.at(&self.sys.track.rail, local, nc);
        let range = nv..nv + nc;
        // A window's gravity state replaced by the long track's.
        let offset = self.work.end.as_ref().map_or(0.0, |e| e.rail_offset(local));
        [
            crate::numeric::dot(shapes, &self.s.x[range.clone()]) + offset,
            crate::numeric::dot(shapes, &self.s.v[range.clone()]),
            crate::numeric::dot(shapes, &self.s.a[range]),
        ]
    }
    /// The acceleration of [`Newmark::rail_motion`] alone (m/s²): one dot
    /// product instead of three.
    pub fn rail_acceleration(&self, x: f64, shapes: &mut RailShapes) -> f64 {
        let nv = self.sys.vehicle.n_dofs();
        let nc = self.sys.track.n_modes();
        let local = x - self.sys.track_origin;
        if !(0.0..=self.sys.track.rail.length).contains(&local) {
            return 0.0;
        }
        let shapes = shapes.at(&self.sys.track.rail, local, nc);
        crate::numeric::dot(shapes, &self.s.a[nv..nv + nc])
    }
    /// Displacement, velocity and acceleration of bed layer `layer` of line
    /// sleeper `i` (the sleeper at `(i + ½) d` on the line; physical,
    /// O(N_s)). A sleeper outside a moving window is at rest in its static
    /// gravity position (the window's own far-field assumption).
    pub fn bed_motion(&self, i: usize, layer: usize) -> [f64; 3] {
        let nv = self.sys.vehicle.n_dofs();
        let Some(li) = self.sys.local_sleeper(i) else {
            let g = self.work.end.as_ref().map_or(0.0, |e| e.far_bed(layer));
            return [g, 0.0, 0.0];
        };
        let offset = self
            .work
            .end
            .as_ref()
            .map_or(0.0, |e| e.bed_offset(li, layer));
        [
            self.work.bed_at(&self.s.x[nv..], li, layer) + offset,
            self.work.bed_at(&self.s.v[nv..], li, layer),
            self.work.bed_at(&self.s.a[nv..], li, layer),
        ]
    }
    /// The rail-seat force (pads and fasteners, Eq. 4) and the force of
    /// the element below (sleeper element and ballast in series, Eq. 12;
    /// the gap force over a gap) at every sleeper of the modelled track,
    /// compression positive (N), in track order (line sleeper
    /// `i + round(origin/d)`), into `out`. The values of the channels
    /// `pad_force_n` and `sleeper_support_force_n` at each sleeper, all at
    /// once in O(N_c + N_s²) rather than O(N_c N_s).
    pub fn sleeper_forces(&self, out: &mut SleeperForces) {
        let nv = self.sys.vehicle.n_dofs();
        let nc = self.sys.track.n_modes();
        let ns = self.sys.track.n_sleepers();
        let w = &self.work;
        let sc = out;
        for v in [
            &mut sc.rail_x,
            &mut sc.rail_v,
            &mut sc.sleeper_x,
            &mut sc.sleeper_v,
            &mut sc.below_x,
            &mut sc.below_v,
            &mut sc.pad_n,
            &mut sc.support_n,
        ] {
            v.clear();
            v.resize(ns, 0.0);
        }
        w.rail_at_sleepers(&self.s.x[nv..nv + nc], &mut sc.rail_x, &mut sc.coef);
        w.rail_at_sleepers(&self.s.v[nv..nv + nc], &mut sc.rail_v, &mut sc.coef);
        w.bed_layer(&self.s.x[nv..], 0, &mut sc.sleeper_x, &mut sc.coef);
        w.bed_layer(&self.s.v[nv..], 0, &mut sc.sleeper_v, &mut sc.coef);
        let layered = self.sys.track.bed.layers > 1;
        if layered {
            w.bed_layer(&self.s.x[nv..], 1, &mut sc.below_x, &mut sc.coef);
            w.bed_layer(&self.s.v[nv..], 1, &mut sc.below_v, &mut sc.coef);
        }
        let d = self.sys.track.rail.length / ns as f64;
        let gaps = self.gap_forces();
        let t = &self.sys.track;
        for i in 0..ns {
            // A window's gravity state replaced by the long track's, as the
            // channels do.
            let (ro, so, bo) = w.end.as_ref().map_or((0.0, 0.0, 0.0), |e| {
                (
                    e.rail_offset((i as f64 + 0.5) * d),
                    e.bed_offset(i, 0),
                    if layered { e.bed_offset(i, 1) } else { 0.0 },
                )
            });
            let (k, c) = (t.pad_stiffness[i], t.pad_damping[i]);
            sc.pad_n[i] = k * (sc.rail_x[i] + ro - sc.sleeper_x[i] - so)
                + c * (sc.rail_v[i] - sc.sleeper_v[i]);
            let (ks, cs) = t.bed.supports[i].sleeper_element();
            sc.support_n[i] = ks * (sc.sleeper_x[i] + so - sc.below_x[i] - bo)
                + cs * (sc.sleeper_v[i] - sc.below_v[i]);
        }
        for (g, f) in t.gaps.iter().zip(gaps) {
            sc.support_n[g.sleeper] = *f;
        }
    }

    /// The system being integrated.
    pub fn system(&self) -> &System {
        &self.sys
    }
    /// Integration parameters.
    pub fn params(&self) -> &NewmarkParams {
        &self.p
    }
    /// Steps done since construction.
    pub fn steps_done(&self) -> usize {
        self.steps_done
    }
    /// Rail position of each wheel (m).
    pub fn wheel_positions(&self) -> &[f64] {
        &self.wheel_position
    }
    /// Rail deflection under each wheel (m).
    pub fn rail_under_wheels(&self) -> &[f64] {
        &self.rail_under_wheel
    }
    /// Irregularity under each wheel (m).
    pub fn irregularities(&self) -> &[f64] {
        &self.irregularity
    }
    /// Replace the state (e.g. to restart from a saved one): time restarts
    /// from `state.t`; the step counter is kept.
    pub fn set_state(&mut self, state: State) -> Result<()> {
        check_state(&state, self.sys.n_dofs(), self.sys.n_wheels())?;
        let mut s = self.work.to_solver(&state, self.sys.vehicle.n_dofs());
        s.t0 = state.t - self.steps_done as f64 * self.p.dt;
        self.s = s;
        self.update_wheels();
        Ok(())
    }
    /// Give back the system and the final (physical) state.
    pub fn into_parts(self) -> (System, State) {
        let state = self.work.to_physical(&self.s, self.sys.vehicle.n_dofs());
        (self.sys, state)
    }
}

fn check_state(s: &State, n: usize, nw: usize) -> Result<()> {
    for (name, len) in [("x", s.x.len()), ("v", s.v.len()), ("a", s.a.len())] {
        if len != n {
            return Err(Error::invalid(
                format!("state {name}"),
                len,
                format!("must have one entry per DOF ({n})"),
            ));
        }
    }
    if s.contact.len() != nw {
        return Err(Error::invalid(
            "state contact",
            s.contact.len(),
            format!("must have one entry per wheel ({nw})"),
        ));
    }
    if !s.t.is_finite() {
        return Err(Error::invalid("state t", s.t, "must be finite"));
    }
    Ok(())
}

/// The rail's mode shapes `sin(k_h x)` at one section, kept between calls
/// (see [`Newmark::rail_motion_at`]).
#[derive(Debug, Clone, Default)]
pub struct RailShapes {
    local: f64,
    shapes: Vec<f64>,
}

impl RailShapes {
    /// The shapes at `local` (m on the modelled rail), computed if the
    /// section or the number of modes changed.
    fn at(&mut self, rail: &crate::model::rail::ModalRail, local: f64, nc: usize) -> &[f64] {
        if self.shapes.len() != nc || self.local.to_bits() != local.to_bits() {
            self.shapes.resize(nc, 0.0);
            rail.deflection_shapes(local, &mut self.shapes);
            self.local = local;
        }
        &self.shapes
    }
}

/// Fewer time steps than this per period of the highest rail mode: the
/// average-acceleration rule lengthens that period by about
/// `(ωΔt)²/12` (5 % at 8 steps).
pub const MIN_STEPS_PER_PERIOD: f64 = 8.0;

/// The time-step warning: the highest rail mode `f_max` (Hz) with step
/// `dt` (s), if it has fewer than [`MIN_STEPS_PER_PERIOD`] steps per period.
pub fn time_step_warning(f_max: f64, dt: f64) -> Option<String> {
    let steps = 1.0 / (f_max * dt);
    let wdt = 2.0 * std::f64::consts::PI * f_max * dt;
    (steps < MIN_STEPS_PER_PERIOD).then(|| {
        format!(
            "run.dt_s = {dt:e} s gives the highest rail mode ({f_max:.0} Hz) {steps:.1} steps per period (fewer than {MIN_STEPS_PER_PERIOD}: its period is {:.0} % long); lower run.dt_s or track.rail_modes",
            100.0 * wdt * wdt / 12.0
        )
    })
}

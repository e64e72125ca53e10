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
//! compressions are then `δ = c − F p` with the 4×4 flexibility
//! `F = −βΔt² Bᵀ G`, and `p_j = C_H max(δ_j, 0)^{3/2}` is solved by Newton
//! on δ to a force tolerance (`contact_tolerance` × largest static wheel
//! load). Vehicle and track are separate blocks of A.
//!
//! Track block, by the Woodbury split of [`TrackOperator`]: a wheel load only
//! touches the rail modes, so `A₀⁻¹ b_j = D s_j` is diagonal work and
//! `Uᵀ A₀⁻¹ b_j = Sᵀ D s_j =: y_j`. With `z = A₀⁻¹ r₀`, `u = Cap⁻¹(Uᵀz + P⁻¹q)`:
//!
//! ```text
//! s_jᵀ a₀,W   = s_jᵀ z_W − y_jᵀ u
//! b_jᵀ A⁻¹ b_k = s_jᵀ D s_k − y_jᵀ Cap⁻¹ y_k
//! a_t = z + Σ p_k A₀⁻¹ b_k − A₀⁻¹ U (u + Σ p_k Cap⁻¹ y_k)
//! ```
//!
//! so a step costs one `Sᵀ` product with `3 + n_wheels` columns
//! (`[W̃, Ṽ, z_W, D s_j]`: pad compressions, `Uᵀz`, `y_j`), one `S u` product,
//! `1 + n_wheels` capacitance solves and two banded bed solves.

mod contact;

use faer::reborrow::Reborrow;
use faer::Mat;
use nalgebra::{DMatrix, DVector};

use super::observe::{notify, Control, Observer, StepView};
use super::track_operator::{Combination, TrackOperator};
use super::State;
use crate::error::{Error, Result};
use crate::model::system::System;
use crate::numeric::dot;

/// Largest lift of a wheel above the rail (m) the vertical model accepts:
/// beyond a flange height (about 30 mm) the wheel would derail.
pub const MAX_WHEEL_LIFT_M: f64 = 0.05;

/// Integration parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParams {
    /// Time step Δt (s).
    pub dt: f64,
    pub beta: f64,
    pub gamma: f64,
    /// Contact force tolerance relative to the largest static wheel load.
    pub contact_tolerance: f64,
    pub max_iterations: usize,
}

impl Default for NewmarkParams {
    fn default() -> Self {
        NewmarkParams {
            dt: 1e-5,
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

/// The integrator: the system, its state, and the factorisations and
/// scratch space for one Δt. The caller drives it with [`Newmark::step`] or
/// [`Newmark::run`]; [`Newmark::view`] shows the current solution.
pub struct Newmark {
    sys: System,
    p: NewmarkParams,
    state: State,
    steps_done: usize,
    /// Rail position, rail deflection and irregularity under each wheel at
    /// the current time.
    wheel_position: Vec<f64>,
    rail_under_wheel: Vec<f64>,
    irregularity: Vec<f64>,
    work: Work,
}

/// Factorisations and scratch space of one step.
struct Work {
    op: TrackOperator,
    /// `A_v⁻¹ (−e_wheel_j)`, constant.
    vehicle_g: Vec<DVector<f64>>,
    /// Track scratch: `z = A₀⁻¹ r₀`, then the accelerations.
    z: Vec<f64>,
    force: Vec<f64>,
    /// `[W̃, Ṽ, z_W, D s_1 .. D s_nw]` (N_c × (3 + n_w)) and its `Sᵀ` product.
    zcols: Mat<f64>,
    tcols: Mat<f64>,
    /// `u` and `Cap⁻¹ y_j`, side by side (N_s × (1 + n_w)).
    ucols: Mat<f64>,
    rhs_u: Mat<f64>,
    fold: Mat<f64>,
    su: Mat<f64>,
    bed: Vec<f64>,
    shapes: Vec<Vec<f64>>,
    force_scale: f64,
    tangent_ref: f64,
    pending_impulses: Vec<(usize, f64, f64)>,
    /// `A_v⁻¹ F`, `A_v⁻¹ K`, `A_v⁻¹ C` (row-major), for the vehicle predictor.
    vehicle_f: Vec<f64>,
    vehicle_k: Vec<f64>,
    vehicle_c: Vec<f64>,
    steps_done: u64,
}

impl Newmark {
    /// Factor the step operator of `sys` for `p` and start from `initial`
    /// (usually [`crate::solver::statics::static_equilibrium`]).
    pub fn new(sys: System, p: NewmarkParams, initial: State) -> Result<Self> {
        let n = sys.n_dofs();
        let nw = sys.n_wheels();
        for (name, len) in [
            ("x", initial.x.len()),
            ("v", initial.v.len()),
            ("a", initial.a.len()),
        ] {
            if len != n {
                return Err(Error::invalid(
                    format!("initial state {name}"),
                    len,
                    format!("must have one entry per DOF ({n})"),
                ));
            }
        }
        if initial.contact.len() != nw {
            return Err(Error::invalid(
                "initial state contact",
                initial.contact.len(),
                format!("must have one entry per wheel ({nw})"),
            ));
        }
        let work = Work::new(&sys, &p)?;
        let mut nm = Newmark {
            wheel_position: vec![0.0; nw],
            rail_under_wheel: vec![0.0; nw],
            irregularity: vec![0.0; nw],
            sys,
            p,
            state: initial,
            steps_done: 0,
            work,
        };
        nm.update_wheels();
        Ok(nm)
    }

    /// Wheel positions, rail under the wheels and irregularities of the
    /// current state.
    fn update_wheels(&mut self) {
        let sys = &self.sys;
        let nv = sys.vehicle.n_dofs();
        let nc = sys.track.n_modes();
        let mut shapes = vec![0.0; nc];
        for j in 0..sys.n_wheels() {
            let x = sys.wheel_position(j, self.state.t);
            self.wheel_position[j] = x;
            sys.track.rail.deflection_shapes(x, &mut shapes);
            self.rail_under_wheel[j] = dot(&shapes, &self.state.x[nv..nv + nc]);
            self.irregularity[j] = sys.irregularity(j, self.state.t);
        }
    }

    /// The solution now.
    pub fn view(&self) -> StepView<'_> {
        StepView {
            step: self.steps_done,
            dt: self.p.dt,
            system: &self.sys,
            state: &self.state,
            wheel_position: &self.wheel_position,
            rail_under_wheel: &self.rail_under_wheel,
            irregularity: &self.irregularity,
        }
    }

    /// One step of Δt.
    pub fn step(&mut self) -> Result<()> {
        advance(
            &self.sys,
            &self.p,
            &mut self.work,
            &mut self.state,
            &mut self.wheel_position,
            &mut self.rail_under_wheel,
            &mut self.irregularity,
        )?;
        self.steps_done += 1;
        Ok(())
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

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }
    /// The system being integrated.
    pub fn system(&self) -> &System {
        &self.sys
    }
    /// Largest lift of a wheel above the rail (m) the vertical model accepts:
    /// beyond a flange height (about 30 mm) the wheel would derail.
    pub const MAX_WHEEL_LIFT_M: f64 = 0.05;

    /// Integration parameters.
    pub fn params(&self) -> &NewmarkParams {
        &self.p
    }
    /// Steps done since construction.
    pub fn steps_done(&self) -> usize {
        self.steps_done
    }
    /// Replace the state (e.g. to restart from a saved one); the step
    /// counter is kept.
    pub fn set_state(&mut self, state: State) -> Result<()> {
        if state.x.len() != self.sys.n_dofs() || state.contact.len() != self.sys.n_wheels() {
            return Err(Error::invalid(
                "state",
                state.x.len(),
                format!(
                    "must have {} DOFs and {} contact forces",
                    self.sys.n_dofs(),
                    self.sys.n_wheels()
                ),
            ));
        }
        self.state = state;
        self.update_wheels();
        Ok(())
    }
    /// Give back the system and the final state.
    pub fn into_parts(self) -> (System, State) {
        (self.sys, self.state)
    }
}

impl Work {
    fn new(sys: &System, p: &NewmarkParams) -> Result<Self> {
        let p = *p;
        let c = Combination {
            mass: 1.0,
            damping: p.gamma * p.dt,
            stiffness: p.beta * p.dt * p.dt,
        };
        let op = TrackOperator::new(&sys.track, c)?;
        let veh = &sys.vehicle;
        let nv = veh.n_dofs();
        let nw = sys.n_wheels();
        if nv > 16 {
            return Err(Error::Capacity {
                what: "the vehicle".into(),
                requested: format!("{nv} DOFs"),
                limit: "16".into(),
                hint: String::new(),
            });
        }
        if nw > 8 {
            return Err(Error::Capacity {
                what: "the vehicle".into(),
                requested: format!("{nw} wheels"),
                limit: "8".into(),
                hint: String::new(),
            });
        }
        let mut av = &veh.damping * c.damping + &veh.stiffness * c.stiffness;
        for i in 0..nv {
            av[(i, i)] += veh.mass[i];
        }
        let vehicle_inv = av.try_inverse().ok_or_else(|| Error::Factorisation {
            matrix: "vehicle step matrix M + γΔt C + βΔt² K".into(),
            pivot: "a singular pivot".into(),
        })?;
        let vehicle_g = (0..nw)
            .map(|j| -vehicle_inv.column(veh.wheel_dofs[j]).into_owned())
            .collect();
        let vehicle_f: Vec<f64> = (&vehicle_inv * &veh.load).iter().copied().collect();
        let vehicle_k = row_major(&(&vehicle_inv * &veh.stiffness));
        let vehicle_c = row_major(&(&vehicle_inv * &veh.damping));
        let nt = sys.track.n_dofs();
        let ns = sys.track.n_sleepers();
        let nc = sys.track.n_modes();
        let loads = veh.static_wheel_loads();
        let pmax = loads.iter().cloned().fold(0.0, f64::max);
        let pending = sys
            .impulses()
            .iter()
            .flat_map(|imp| (0..nw).map(move |j| (j, imp.position, imp.velocity)))
            .collect();
        Ok(Work {
            op,
            vehicle_g,
            z: vec![0.0; nt],
            force: vec![0.0; nt],
            zcols: Mat::zeros(nc, 3 + nw),
            tcols: Mat::zeros(ns, 3 + nw),
            ucols: Mat::zeros(ns, 1 + nw),
            rhs_u: Mat::zeros(ns, 1 + nw),
            fold: Mat::zeros(ns, 3 + nw),
            su: Mat::zeros(nc, 1),
            bed: vec![0.0; sys.track.bed.n_dofs()],
            shapes: vec![vec![0.0; nc]; nw],
            force_scale: pmax.max(1.0),
            tangent_ref: sys.hertz.tangent_at_force(pmax.max(1.0)),
            pending_impulses: pending,
            vehicle_f,
            vehicle_k,
            vehicle_c,
            steps_done: 0,
        })
    }
}

/// One step from `s` (time t) to t + Δt; `xw`, `rail`, `depth` receive the
/// wheel positions, rails under the wheels and irregularities at t + Δt.
fn advance(
    sys: &System,
    prm: &NewmarkParams,
    w: &mut Work,
    s: &mut State,
    xw: &mut [f64],
    rail: &mut [f64],
    depth: &mut [f64],
) -> Result<()> {
    let veh = &sys.vehicle;
    let track = &sys.track;
    let nv = veh.n_dofs();
    let nc = track.n_modes();
    let ns = track.n_sleepers();
    let nw = sys.n_wheels();
    let off = track.bed_offset();
    let (dt, beta, gamma) = (prm.dt, prm.beta, prm.gamma);
    let t1 = s.t + dt;
    apply_impulses(sys, w, s, t1);

    // Predictors.
    let c1 = dt * dt * (0.5 - beta);
    let c2 = dt * (1.0 - gamma);
    for ((x, v), a) in s.x.iter_mut().zip(s.v.iter_mut()).zip(&s.a) {
        *x += dt * *v + c1 * a;
        *v += c2 * a;
    }
    let xt = &s.x[nv..];
    let vt = &s.v[nv..];

    // Wheel positions and mode shapes at t1.
    for j in 0..nw {
        xw[j] = sys.wheel_position(j, t1);
        if !(0.0..=track.rail.length).contains(&xw[j]) {
            return Err(Error::LeftTrack {
                time: t1,
                wheel: j + 1,
                position: xw[j],
                length: track.rail.length,
            });
        }
        track.rail.deflection_shapes(xw[j], &mut w.shapes[j]);
        depth[j] = sys.irregularity_at(j, xw[j]);
    }

    // r₀ = F − K₀x̃ − C₀ṽ (pads excluded), z = A₀⁻¹ r₀.
    w.force.iter_mut().for_each(|f| *f = 0.0);
    track.internal_force_without_pads(xt, vt, &mut w.force);
    for ((z, g), f) in w.z.iter_mut().zip(&track.gravity_load).zip(&w.force) {
        *z = g - f;
    }
    w.op.apply_a0_inverse(&mut w.z);

    // One Sᵀ product: [W̃, Ṽ, z_W, D s_j].
    let rinv = w.op.rail_inverse();
    for h in 0..nc {
        w.zcols[(h, 0)] = xt[h];
        w.zcols[(h, 1)] = vt[h];
        w.zcols[(h, 2)] = w.z[h];
    }
    for j in 0..nw {
        let col = w
            .zcols
            .as_mut()
            .col_mut(3 + j)
            .try_as_col_major_mut()
            .unwrap()
            .as_slice_mut();
        for ((c, sh), r) in col.iter_mut().zip(&w.shapes[j]).zip(rinv) {
            *c = r[0] * sh;
        }
    }
    w.op.shapes()
        .t_mul(w.zcols.as_ref(), w.tcols.as_mut(), &mut w.fold);

    // u = Cap⁻¹ (Uᵀz + P⁻¹ q), q = pad forces of the predictors; Cap⁻¹ y_j.
    let pinv = w.op.pad_inverse();
    let sdof = w.op.sleeper_dofs();
    {
        let t = w.tcols.as_ref();
        let (td, tv, tz) = (col(t, 0), col(t, 1), col(t, 2));
        let rhs0 = w
            .rhs_u
            .as_mut()
            .col_mut(0)
            .try_as_col_major_mut()
            .unwrap()
            .as_slice_mut();
        for i in 0..ns {
            let si = off + sdof[i];
            let q =
                track.pad_stiffness[i] * (td[i] - xt[si]) + track.pad_damping[i] * (tv[i] - vt[si]);
            rhs0[i] = tz[i] - w.z[si] + pinv[i] * q;
        }
        for j in 0..nw {
            w.rhs_u.as_mut().col_mut(1 + j).copy_from(t.col(3 + j));
        }
    }
    w.op.capacitance_apply(w.rhs_u.as_ref(), w.ucols.as_mut());

    // Vehicle: a_v0 = A_v⁻¹ (F − K x̃ − C ṽ).
    // a_v0 = A_v⁻¹F − (A_v⁻¹K) x̃ − (A_v⁻¹C) ṽ, precomputed row-major.
    let mut av0 = [0.0f64; 16];
    for i in 0..nv {
        let (rk, rc) = (
            &w.vehicle_k[i * nv..(i + 1) * nv],
            &w.vehicle_c[i * nv..(i + 1) * nv],
        );
        av0[i] = w.vehicle_f[i] - dot(rk, &s.x[..nv]) - dot(rc, &s.v[..nv]);
    }

    // Contact: δ = c − F p.
    let bdt2 = beta * dt * dt;
    let mut cvec = [0.0f64; 8];
    let mut fmat = [[0.0f64; 8]; 8];
    for j in 0..nw {
        let wd = veh.wheel_dofs[j];
        let sh = &w.shapes[j];
        let y_j = w.tcols.col(3 + j);
        rail[j] = dot(sh, &xt[..nc]);
        let rail_acc = dot(sh, &w.z[..nc]) - dot_col(y_j, w.ucols.col(0));
        cvec[j] = s.x[wd] - rail[j] - depth[j] + bdt2 * (av0[wd] - rail_acc);
        for k in j..nw {
            let dk = w.zcols.col(3 + k).try_as_col_major().unwrap().as_slice();
            // b_jᵀ A⁻¹ b_k (symmetric in j, k).
            let flex = dot(sh, dk) - dot_col(y_j, w.ucols.col(1 + k));
            fmat[j][k] = flex;
            fmat[k][j] = flex;
        }
    }
    for j in 0..nw {
        let wd = veh.wheel_dofs[j];
        for k in 0..nw {
            fmat[j][k] = -bdt2 * (w.vehicle_g[k][wd] - fmat[j][k]);
        }
    }
    for j in 0..nw {
        if !cvec[j].is_finite() || !fmat[j][..nw].iter().all(|v| v.is_finite()) {
            return Err(Error::Unstable {
                time: t1,
                quantity: format!("contact compression predictor of wheel {} (m)", j + 1),
                value: cvec[j],
            });
        }
    }
    let p = contact::solve(
        sys.hertz,
        prm,
        w.force_scale,
        w.tangent_ref,
        &cvec[..nw],
        &fmat,
        nw,
        t1,
    )?;

    // Track accelerations: z + Σ p_k D s_k (and its rotation part) − A₀⁻¹ U u'.
    {
        let (u0, rest) = w.ucols.as_mut().split_at_col_mut(1);
        let u0 = u0.col_mut(0).try_as_col_major_mut().unwrap().as_slice_mut();
        for (k, pk) in p.iter().enumerate() {
            let uk = rest.rb().col(k).try_as_col_major().unwrap().as_slice();
            for (a, b) in u0.iter_mut().zip(uk) {
                *a += pk * b;
            }
        }
    }
    w.op.shapes()
        .mul(w.ucols.as_ref().subcols(0, 1), w.su.as_mut(), &mut w.fold);
    {
        let su =
            w.su.as_mut()
                .col_mut(0)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
        for v in su.iter_mut() {
            *v = -*v;
        }
        for (k, pk) in p.iter().enumerate() {
            for (v, sh) in su.iter_mut().zip(&w.shapes[k]) {
                *v += pk * sh;
            }
        }
        let (zw, zrest) = w.z.split_at_mut(nc);
        for (((zw, zu), r), load) in zw
            .iter_mut()
            .zip(zrest[..nc].iter_mut())
            .zip(rinv)
            .zip(su.iter())
        {
            *zw += r[0] * load;
            *zu += r[1] * load;
        }
    }
    w.bed.iter_mut().for_each(|v| *v = 0.0);
    let u0 = col(w.ucols.as_ref(), 0);
    for i in 0..ns {
        w.bed[sdof[i]] = u0[i];
    }
    w.op.bed_solve(&mut w.bed);
    for (z, b) in w.z[off..].iter_mut().zip(&w.bed) {
        *z += b;
    }

    // Vehicle accelerations, then x, v.
    for i in 0..nv {
        let mut a = av0[i];
        for k in 0..nw {
            a += p[k] * w.vehicle_g[k][i];
        }
        s.a[i] = a;
    }
    s.a[nv..].copy_from_slice(&w.z);
    let c3 = gamma * dt;
    for ((x, v), a) in s.x.iter_mut().zip(s.v.iter_mut()).zip(&s.a) {
        *x += bdt2 * a;
        *v += c3 * a;
    }
    s.t = t1;
    for j in 0..nw {
        rail[j] = dot(&w.shapes[j], &s.x[nv..nv + nc]);
        s.contact[j] = p[j];
        let wx = s.x[veh.wheel_dofs[j]];
        if !wx.is_finite() || wx.abs() > 1.0 || !p[j].is_finite() {
            return Err(Error::Unstable {
                time: t1,
                quantity: format!("wheel {} displacement (m; bound ±1 m)", j + 1),
                value: wx,
            });
        }
        let lift = rail[j] + depth[j] - wx;
        if lift > MAX_WHEEL_LIFT_M {
            return Err(Error::Unphysical {
                time: t1,
                quantity: format!("lift of wheel {} above the rail (m)", j + 1),
                value: lift,
                rule: format!(
                    "more than {MAX_WHEEL_LIFT_M} m, beyond any flange height: a real wheel would derail, and the vertical model no longer applies"
                ),
            });
        }
    }
    // The wheels and contact forces are checked every step above; the
    // whole state every 64 steps.
    w.steps_done += 1;
    if !w.steps_done.is_multiple_of(64) {
        return Ok(());
    }
    if let Some(i) = s.x.iter().position(|v| !v.is_finite()) {
        return Err(Error::Unstable {
            time: t1,
            quantity: format!("displacement of DOF {i}"),
            value: s.x[i],
        });
    }
    Ok(())
}

/// Table 2 impulses: add the closing velocity to a wheel when it reaches
/// the impulse position during this step, and make its acceleration
/// consistent again.
fn apply_impulses(sys: &System, w: &mut Work, s: &mut State, t1: f64) {
    if w.pending_impulses.is_empty() {
        return;
    }
    let mut fired = false;
    w.pending_impulses.retain(|&(j, pos, vel)| {
        let (x0, x1) = (sys.wheel_position(j, s.t), sys.wheel_position(j, t1));
        if x0 < pos && pos <= x1 {
            s.v[sys.vehicle.wheel_dofs[j]] += vel;
            fired = true;
            false
        } else {
            true
        }
    });
    if fired {
        let veh = &sys.vehicle;
        let nv = veh.n_dofs();
        let xv = DVector::from_column_slice(&s.x[..nv]);
        let vv = DVector::from_column_slice(&s.v[..nv]);
        let mut f = &veh.load - &veh.stiffness * &xv - &veh.damping * &vv;
        for (j, p) in s.contact.iter().enumerate() {
            f[veh.wheel_dofs[j]] -= p;
        }
        for i in 0..nv {
            s.a[i] = f[i] / veh.mass[i];
        }
    }
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

fn col(m: faer::MatRef<'_, f64>, c: usize) -> &[f64] {
    m.col(c).try_as_col_major().unwrap().as_slice()
}

fn dot_col(a: faer::ColRef<'_, f64>, b: faer::ColRef<'_, f64>) -> f64 {
    dot(
        a.try_as_col_major().unwrap().as_slice(),
        b.try_as_col_major().unwrap().as_slice(),
    )
}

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

use faer::reborrow::Reborrow;
use faer::Mat;
use nalgebra::{DMatrix, DVector};

use super::track_operator::{Combination, TrackOperator};
use super::{SolverError, State};
use crate::model::system::{dot, System};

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

/// What a recorder sees after each step.
#[derive(Debug)]
pub struct StepView<'a> {
    pub step: usize,
    pub system: &'a System,
    pub state: &'a State,
    /// Position of each wheel (m).
    pub wheel_position: &'a [f64],
    /// Rail deflection under each wheel (m).
    pub rail_under_wheel: &'a [f64],
    /// Irregularity depth under each wheel (m).
    pub irregularity: &'a [f64],
    /// Time step (s).
    pub dt: f64,
}

/// Anything that samples the solution: histories, statistics, spectra.
pub trait Recorder {
    fn record(&mut self, view: &StepView<'_>);
}

/// The integrator: factorisations and scratch space for one system and Δt.
pub struct Newmark<'a> {
    sys: &'a System,
    p: NewmarkParams,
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

impl<'a> Newmark<'a> {
    pub fn new(sys: &'a System, p: NewmarkParams) -> Result<Self, SolverError> {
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
            return Err(SolverError::Factor(
                "at most 16 vehicle DOFs are supported".into(),
            ));
        }
        if nw > 8 {
            return Err(SolverError::Factor("at most 8 wheels are supported".into()));
        }
        let mut av = &veh.damping * c.damping + &veh.stiffness * c.stiffness;
        for i in 0..nv {
            av[(i, i)] += veh.mass[i];
        }
        let vehicle_inv = av
            .try_inverse()
            .ok_or_else(|| SolverError::Factor("vehicle matrix is singular".into()))?;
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
            .excitation
            .impulses()
            .iter()
            .flat_map(|imp| (0..nw).map(move |j| (j, imp.position, imp.velocity)))
            .collect();
        Ok(Newmark {
            sys,
            p,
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

    /// Show the initial state to the recorders (as step 0).
    pub fn record_initial(&mut self, state: &State, recorders: &mut [&mut dyn Recorder]) {
        let sys = self.sys;
        let nv = sys.vehicle.n_dofs();
        let nc = sys.track.n_modes();
        let nw = sys.n_wheels();
        let mut xw = vec![0.0; nw];
        let mut rail = vec![0.0; nw];
        let mut depth = vec![0.0; nw];
        for j in 0..nw {
            xw[j] = sys.wheel_position(j, state.t);
            sys.track.rail.deflection_shapes(xw[j], &mut self.shapes[j]);
            rail[j] = dot(&self.shapes[j], &state.x[nv..nv + nc]);
            depth[j] = sys.irregularity(j, state.t);
        }
        let view = StepView {
            step: 0,
            system: sys,
            state,
            wheel_position: &xw,
            rail_under_wheel: &rail,
            irregularity: &depth,
            dt: self.p.dt,
        };
        for r in recorders.iter_mut() {
            r.record(&view);
        }
    }

    /// Advance `state` by `steps` steps, calling every recorder after each
    /// step and `progress(done)` every 1000 steps.
    pub fn run(
        &mut self,
        state: &mut State,
        steps: usize,
        recorders: &mut [&mut dyn Recorder],
        progress: &mut dyn FnMut(usize),
    ) -> Result<(), SolverError> {
        let nw = self.sys.n_wheels();
        let mut xw = vec![0.0; nw];
        let mut rail = vec![0.0; nw];
        let mut depth = vec![0.0; nw];
        for step in 1..=steps {
            self.step(state, &mut xw, &mut rail, &mut depth)?;
            let view = StepView {
                step,
                system: self.sys,
                state,
                wheel_position: &xw,
                rail_under_wheel: &rail,
                irregularity: &depth,
                dt: self.p.dt,
            };
            for r in recorders.iter_mut() {
                r.record(&view);
            }
            if step % 1000 == 0 || step == steps {
                progress(step);
            }
        }
        Ok(())
    }

    /// One step from `state` (time t) to t + Δt.
    fn step(
        &mut self,
        s: &mut State,
        xw: &mut [f64],
        rail: &mut [f64],
        depth: &mut [f64],
    ) -> Result<(), SolverError> {
        let sys = self.sys;
        let veh = &sys.vehicle;
        let track = &sys.track;
        let nv = veh.n_dofs();
        let nc = track.n_modes();
        let ns = track.n_sleepers();
        let nw = sys.n_wheels();
        let off = track.bed_offset();
        let (dt, beta, gamma) = (self.p.dt, self.p.beta, self.p.gamma);
        let t1 = s.t + dt;
        self.apply_impulses(s, t1);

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
                return Err(SolverError::LeftTrack {
                    time: t1,
                    wheel: j + 1,
                    position: xw[j],
                    length: track.rail.length,
                });
            }
            track.rail.deflection_shapes(xw[j], &mut self.shapes[j]);
            depth[j] = sys.excitation.depth(j, xw[j], sys.speed * t1);
        }

        // r₀ = F − K₀x̃ − C₀ṽ (pads excluded), z = A₀⁻¹ r₀.
        self.force.iter_mut().for_each(|f| *f = 0.0);
        track.internal_force_without_pads(xt, vt, &mut self.force);
        for ((z, g), f) in self.z.iter_mut().zip(&track.gravity_load).zip(&self.force) {
            *z = g - f;
        }
        self.op.apply_a0_inverse(&mut self.z);

        // One Sᵀ product: [W̃, Ṽ, z_W, D s_j].
        let rinv = self.op.rail_inverse();
        for h in 0..nc {
            self.zcols[(h, 0)] = xt[h];
            self.zcols[(h, 1)] = vt[h];
            self.zcols[(h, 2)] = self.z[h];
        }
        for j in 0..nw {
            let col = self
                .zcols
                .as_mut()
                .col_mut(3 + j)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
            for ((c, sh), r) in col.iter_mut().zip(&self.shapes[j]).zip(rinv) {
                *c = r[0] * sh;
            }
        }
        self.op
            .shapes()
            .t_mul(self.zcols.as_ref(), self.tcols.as_mut(), &mut self.fold);

        // u = Cap⁻¹ (Uᵀz + P⁻¹ q), q = pad forces of the predictors; Cap⁻¹ y_j.
        let pinv = self.op.pad_inverse();
        let sdof = self.op.sleeper_dofs();
        {
            let t = self.tcols.as_ref();
            let (td, tv, tz) = (col(t, 0), col(t, 1), col(t, 2));
            let rhs0 = self
                .rhs_u
                .as_mut()
                .col_mut(0)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
            for i in 0..ns {
                let si = off + sdof[i];
                let q = track.pad_stiffness[i] * (td[i] - xt[si])
                    + track.pad_damping[i] * (tv[i] - vt[si]);
                rhs0[i] = tz[i] - self.z[si] + pinv[i] * q;
            }
            for j in 0..nw {
                self.rhs_u.as_mut().col_mut(1 + j).copy_from(t.col(3 + j));
            }
        }
        self.op
            .capacitance_apply(self.rhs_u.as_ref(), self.ucols.as_mut());

        // Vehicle: a_v0 = A_v⁻¹ (F − K x̃ − C ṽ).
        // a_v0 = A_v⁻¹F − (A_v⁻¹K) x̃ − (A_v⁻¹C) ṽ, precomputed row-major.
        let mut av0 = [0.0f64; 16];
        for i in 0..nv {
            let (rk, rc) = (
                &self.vehicle_k[i * nv..(i + 1) * nv],
                &self.vehicle_c[i * nv..(i + 1) * nv],
            );
            av0[i] = self.vehicle_f[i] - dot(rk, &s.x[..nv]) - dot(rc, &s.v[..nv]);
        }

        // Contact: δ = c − F p.
        let bdt2 = beta * dt * dt;
        let mut cvec = [0.0f64; 8];
        let mut fmat = [[0.0f64; 8]; 8];
        for j in 0..nw {
            let wd = veh.wheel_dofs[j];
            let sh = &self.shapes[j];
            let y_j = self.tcols.col(3 + j);
            rail[j] = dot(sh, &xt[..nc]);
            let rail_acc = dot(sh, &self.z[..nc]) - dot_col(y_j, self.ucols.col(0));
            cvec[j] = s.x[wd] - rail[j] - depth[j] + bdt2 * (av0[wd] - rail_acc);
            for k in j..nw {
                let dk = self.zcols.col(3 + k).try_as_col_major().unwrap().as_slice();
                // b_jᵀ A⁻¹ b_k (symmetric in j, k).
                let flex = dot(sh, dk) - dot_col(y_j, self.ucols.col(1 + k));
                fmat[j][k] = flex;
                fmat[k][j] = flex;
            }
        }
        for j in 0..nw {
            let wd = veh.wheel_dofs[j];
            for k in 0..nw {
                fmat[j][k] = -bdt2 * (self.vehicle_g[k][wd] - fmat[j][k]);
            }
        }
        for j in 0..nw {
            if !cvec[j].is_finite() || !fmat[j][..nw].iter().all(|v| v.is_finite()) {
                return Err(SolverError::Unstable {
                    time: t1,
                    quantity: format!("contact compression predictor of wheel {} (m)", j + 1),
                    value: cvec[j],
                });
            }
        }
        let p = self.solve_contact(&cvec[..nw], &fmat, nw, t1)?;

        // Track accelerations: z + Σ p_k D s_k (and its rotation part) − A₀⁻¹ U u'.
        {
            let (u0, rest) = self.ucols.as_mut().split_at_col_mut(1);
            let u0 = u0.col_mut(0).try_as_col_major_mut().unwrap().as_slice_mut();
            for (k, pk) in p.iter().enumerate() {
                let uk = rest.rb().col(k).try_as_col_major().unwrap().as_slice();
                for (a, b) in u0.iter_mut().zip(uk) {
                    *a += pk * b;
                }
            }
        }
        self.op.shapes().mul(
            self.ucols.as_ref().subcols(0, 1),
            self.su.as_mut(),
            &mut self.fold,
        );
        {
            let su = self
                .su
                .as_mut()
                .col_mut(0)
                .try_as_col_major_mut()
                .unwrap()
                .as_slice_mut();
            for v in su.iter_mut() {
                *v = -*v;
            }
            for (k, pk) in p.iter().enumerate() {
                for (v, sh) in su.iter_mut().zip(&self.shapes[k]) {
                    *v += pk * sh;
                }
            }
            let (zw, zrest) = self.z.split_at_mut(nc);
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
        self.bed.iter_mut().for_each(|v| *v = 0.0);
        let u0 = col(self.ucols.as_ref(), 0);
        for i in 0..ns {
            self.bed[sdof[i]] = u0[i];
        }
        self.op.bed_solve(&mut self.bed);
        for (z, b) in self.z[off..].iter_mut().zip(&self.bed) {
            *z += b;
        }

        // Vehicle accelerations, then x, v.
        for i in 0..nv {
            let mut a = av0[i];
            for k in 0..nw {
                a += p[k] * self.vehicle_g[k][i];
            }
            s.a[i] = a;
        }
        s.a[nv..].copy_from_slice(&self.z);
        let c3 = gamma * dt;
        for ((x, v), a) in s.x.iter_mut().zip(s.v.iter_mut()).zip(&s.a) {
            *x += bdt2 * a;
            *v += c3 * a;
        }
        s.t = t1;
        for j in 0..nw {
            rail[j] = dot(&self.shapes[j], &s.x[nv..nv + nc]);
            s.contact[j] = p[j];
            let wx = s.x[veh.wheel_dofs[j]];
            if !wx.is_finite() || wx.abs() > 1.0 || !p[j].is_finite() {
                return Err(SolverError::Unstable {
                    time: t1,
                    quantity: format!("wheel {} displacement (m; bound ±1 m)", j + 1),
                    value: wx,
                });
            }
        }
        // The wheels and contact forces are checked every step above; the
        // whole state every 64 steps.
        self.steps_done += 1;
        if !self.steps_done.is_multiple_of(64) {
            return Ok(());
        }
        if let Some(i) = s.x.iter().position(|v| !v.is_finite()) {
            return Err(SolverError::Unstable {
                time: t1,
                quantity: format!("displacement of DOF {i}"),
                value: s.x[i],
            });
        }
        Ok(())
    }

    /// Newton on the compressions: `f(δ) = δ − c + F H(δ) = 0`.
    fn solve_contact(
        &self,
        c: &[f64],
        f: &[[f64; 8]; 8],
        nw: usize,
        t: f64,
    ) -> Result<Vec<f64>, SolverError> {
        let h = self.sys.hertz;
        let mut d: Vec<f64> = c.to_vec();
        let tol = self.p.contact_tolerance * self.force_scale;
        for it in 0..self.p.max_iterations {
            let force: Vec<f64> = d.iter().map(|&x| h.force(x)).collect();
            let tang: Vec<f64> = d.iter().map(|&x| h.tangent(x)).collect();
            let mut jac = [[0.0f64; 8]; 8];
            let mut res = [0.0f64; 8];
            for j in 0..nw {
                res[j] = d[j] - c[j];
                for k in 0..nw {
                    res[j] += f[j][k] * force[k];
                    jac[j][k] = f[j][k] * tang[k];
                }
                jac[j][j] += 1.0;
            }
            let step = solve_small(&mut jac, &mut res, nw);
            let mut worst = 0.0f64;
            for j in 0..nw {
                d[j] -= step[j];
                worst = worst.max(step[j].abs() * tang[j].max(self.tangent_ref));
            }
            if worst <= tol {
                return Ok(d.iter().map(|&x| h.force(x)).collect());
            }
            if it + 1 == self.p.max_iterations {
                let w = (0..nw)
                    .max_by(|&a, &b| step[a].abs().total_cmp(&step[b].abs()))
                    .unwrap_or(0);
                return Err(SolverError::ContactNotConverged {
                    time: t,
                    wheel: w + 1,
                    iterations: it + 1,
                });
            }
        }
        unreachable!()
    }

    /// Table 2 impulses: add the closing velocity to a wheel when it reaches
    /// the impulse position during this step, and make its acceleration
    /// consistent again.
    fn apply_impulses(&mut self, s: &mut State, t1: f64) {
        if self.pending_impulses.is_empty() {
            return;
        }
        let sys = self.sys;
        let mut fired = false;
        self.pending_impulses.retain(|&(j, pos, vel)| {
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

/// Gaussian elimination with partial pivoting for the small contact systems.
fn solve_small(a: &mut [[f64; 8]; 8], b: &mut [f64; 8], n: usize) -> [f64; 8] {
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            for k in col..n {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 8];
    for row in (0..n).rev() {
        let mut s = b[row];
        for k in row + 1..n {
            s -= a[row][k] * x[k];
        }
        x[row] = s / a[row][row];
    }
    x
}

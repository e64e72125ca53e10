//! One Newmark step: the factorisations and scratch space ([`Work`]), the
//! predictor, the condensed contact solve and the corrector ([`advance`]),
//! and the Table 2 impulses.

use nalgebra::{DMatrix, DVector};

use super::gaps::GapWork;
use super::{contact, NewmarkParams, SolverState, MAX_WHEEL_LIFT_M};

/// Most wheels of the vehicles in one run (the contact solve is dense in
/// them).
pub const MAX_WHEELS: usize = 256;
use crate::error::{Error, Result};
use crate::model::system::System;
use crate::numeric::{dot, dot_many};
use crate::solver::modal::{Combination, ModalTrack, SolverForm, TrackSolver, WheelLoad};
use crate::solver::window::EndCorrection;
use crate::solver::State;

/// Factorisations and scratch space of one step.
pub(crate) struct Work {
    pub(crate) track: ModalTrack,
    op: TrackSolver,
    /// Gravity load in the operator's coordinates.
    gravity: Vec<f64>,
    /// `A_v⁻¹ (−e_wheel_j)`, constant.
    vehicle_g: Vec<DVector<f64>>,
    /// `A_v⁻¹ F`, `A_v⁻¹ K`, `A_v⁻¹ C` (row-major), for the vehicle predictor.
    vehicle_f: Vec<f64>,
    vehicle_k: Vec<f64>,
    vehicle_c: Vec<f64>,
    /// Track scratch: `z = A_d⁻¹ r₀`, the internal force.
    z: Vec<f64>,
    force: Vec<f64>,
    scratch: Vec<f64>,
    shapes: Vec<Vec<f64>>,
    loads: Vec<WheelLoad>,
    /// Correction weights and amplitudes (r each): of `z`, of the contact
    /// loads, their sum, and the two amplitude sets.
    wz: Vec<f64>,
    wp: Vec<f64>,
    wt: Vec<f64>,
    zc: Vec<f64>,
    zt: Vec<f64>,
    force_scale: f64,
    tangent_ref: f64,
    pending_impulses: Vec<(usize, f64, f64)>,
    steps_done: u64,
    /// Per-step scratch of the vehicle and the wheels (n_v; n_w; n_w × n_w
    /// row-major): `a_v0`, the compression predictors, the condensed
    /// flexibility and the rail's, the rail accelerations under the wheels,
    /// the end correction's `E` and `γ`, and the contact solve's.
    av0: Vec<f64>,
    cvec: Vec<f64>,
    fmat: Vec<f64>,
    flex: Vec<f64>,
    rail_acc: Vec<f64>,
    /// The products of one wheel's shapes in one pass (n_w + 2).
    direct: Vec<f64>,
    end_e: Vec<f64>,
    end_g: Vec<f64>,
    contact: contact::Scratch,
    /// The end correction of a moving window (see [`EndCorrection`]).
    pub(super) end: Option<EndCorrection>,
    /// Sleepers over gaps (see [`super::gaps`]).
    pub(super) gaps: Option<GapWork>,
    /// The step runs as compiled for AVX2 ([`avx2`]).
    avx2: bool,
}

impl Work {
    /// Whether the track part of the state has its bed in physical
    /// coordinates (the pad-coupled form) rather than in the DST basis.
    pub(super) fn physical_bed(&self) -> bool {
        self.op.physical_bed()
    }

    /// The work of the same run on `sys`'s (new) track, whose modal form
    /// `track` the caller has built already (the window's shift needs it
    /// first): the factorisations made again, the run's end correction,
    /// pending impulses and step count kept.
    pub(super) fn rebuilt(
        &mut self,
        sys: &System,
        p: &NewmarkParams,
        track: ModalTrack,
    ) -> Result<Work> {
        let mut w = Work::with_track(sys, p, track)?;
        w.end = self.end.take();
        w.pending_impulses = std::mem::take(&mut self.pending_impulses);
        w.steps_done = self.steps_done;
        Ok(w)
    }

    /// Physical value of bed layer `l` of sleeper `i` from a track vector
    /// in the operator's coordinates.
    pub(super) fn bed_at(&self, xt: &[f64], i: usize, l: usize) -> f64 {
        let b = &self.track.basis;
        if self.op.physical_bed() {
            xt[b.bed_offset() + i * b.layers + l]
        } else {
            b.bed_at(xt, i, l)
        }
    }
}

impl Work {
    /// Bed layer `l` at every sleeper of the modelled track (physical),
    /// from a track vector in the operator's coordinates, into `out`
    /// (N_s): O(N_s²) for the modal bed, O(N_s) for the physical one.
    pub(super) fn bed_layer(&self, xt: &[f64], l: usize, out: &mut [f64], coef: &mut Vec<f64>) {
        let b = &self.track.basis;
        let (ns, nl, off) = (b.ns, b.layers, b.bed_offset());
        if self.op.physical_bed() {
            for (i, o) in out.iter_mut().enumerate().take(ns) {
                *o = xt[off + i * nl + l];
            }
        } else {
            coef.clear();
            coef.extend((0..ns).map(|m| xt[off + m * nl + l]));
            for (i, o) in out.iter_mut().enumerate().take(ns) {
                *o = crate::numeric::dot(b.row(i), coef);
            }
        }
    }

    /// The rail above every sleeper from rail-mode values `w` (N_c), into
    /// `out` (N_s): `Σ_h sin(k_h x_i) w_h = Σ_m √c_m Ĉ[i,m] (fold w)_m`,
    /// O(N_c + N_s²) instead of O(N_c N_s).
    pub(super) fn rail_at_sleepers(&self, w: &[f64], out: &mut [f64], class: &mut Vec<f64>) {
        let b = &self.track.basis;
        let ns = b.ns;
        class.clear();
        class.resize(ns, 0.0);
        b.fold(w, class);
        for (c, s) in class.iter_mut().zip(&b.sqrt_c) {
            *c *= s;
        }
        for (i, o) in out.iter_mut().enumerate().take(ns) {
            *o = crate::numeric::dot(b.row(i), class);
        }
    }

    pub(super) fn new(sys: &System, p: &NewmarkParams) -> Result<Self> {
        Self::with_track(sys, p, ModalTrack::new(&sys.track)?)
    }

    /// [`Work::new`] with `sys.track`'s modal form given.
    fn with_track(sys: &System, p: &NewmarkParams, track: ModalTrack) -> Result<Self> {
        let c = Combination {
            mass: 1.0,
            damping: p.gamma * p.dt,
            stiffness: p.beta * p.dt * p.dt,
        };
        let mut op = TrackSolver::new(&sys.track, &track, c, SolverForm::from_env())?;
        let gaps = GapWork::new(&sys.track, &track.basis, &mut op)?;
        let veh = &sys.vehicle;
        let nv = veh.n_dofs();
        let nw = sys.n_wheels();
        if nw > MAX_WHEELS {
            return Err(Error::Capacity {
                what: "the vehicles".into(),
                requested: format!("{nw} wheels"),
                limit: MAX_WHEELS.to_string(),
                hint: "the contact solve is dense in the wheels".into(),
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
        let nt = track.n_dofs();
        let ns = track.basis.ns;
        let nc = track.basis.nc;
        let loads = veh.static_wheel_loads();
        let pmax = loads.iter().cloned().fold(0.0, f64::max);
        let pending = sys
            .impulses()
            .iter()
            .flat_map(|imp| (0..nw).map(move |j| (j, imp.position, imp.velocity)))
            .collect();
        let r = op.n_corrections();
        let op_physical = op.physical_bed();
        Ok(Work {
            op,
            wz: vec![0.0; r],
            wp: vec![0.0; r],
            wt: vec![0.0; r],
            zc: vec![0.0; r],
            zt: vec![0.0; r],
            vehicle_g,
            vehicle_f,
            vehicle_k,
            vehicle_c,
            z: vec![0.0; nt],
            force: vec![0.0; nt],
            scratch: vec![0.0; 3 * ns + nc],
            shapes: vec![vec![0.0; nc]; nw],
            loads: (0..nw).map(|_| WheelLoad::new(nc, ns)).collect(),
            force_scale: pmax.max(1.0),
            tangent_ref: sys.hertz.tangent_at_force(pmax.max(1.0)),
            pending_impulses: pending,
            steps_done: 0,
            av0: vec![0.0; nv],
            cvec: vec![0.0; nw],
            fmat: vec![0.0; nw * nw],
            flex: vec![0.0; nw * nw],
            rail_acc: vec![0.0; nw],
            direct: vec![0.0; nw + 2],
            end_e: vec![0.0; nw * nw],
            end_g: vec![0.0; nw],
            contact: contact::Scratch::new(nw),
            end: None,
            gaps,
            avx2: avx2(),
            gravity: if op_physical {
                sys.track.gravity_load.clone()
            } else {
                track.gravity.clone()
            },
            track,
        })
    }

    pub(super) fn to_solver(&self, s: &State, nv: usize) -> SolverState {
        let b = &self.track.basis;
        let conv = |v: &[f64]| {
            let mut out = v[..nv].to_vec();
            out.extend(self.op.to_solver(b, &v[nv..]));
            out
        };
        SolverState {
            t0: s.t,
            t: s.t,
            x: conv(&s.x),
            v: conv(&s.v),
            a: conv(&s.a),
            contact: s.contact.clone(),
        }
    }

    pub(super) fn to_physical(&self, s: &SolverState, nv: usize) -> State {
        let b = &self.track.basis;
        let conv = |v: &[f64]| {
            let mut out = v[..nv].to_vec();
            out.extend(self.op.to_physical(b, &v[nv..]));
            out
        };
        State {
            t: s.t,
            x: conv(&s.x),
            v: conv(&s.v),
            a: conv(&s.a),
            contact: s.contact.clone(),
        }
    }
}

/// One step from `s` (time t) to `t1` = t + Δt; `xw`, `rail`, `depth`
/// receive the wheel positions, rails under the wheels and irregularities
/// at t1.
///
/// On an x86-64 processor with AVX2 the step runs as compiled for it (the
/// kernels it calls are inlined into that copy): 1.05–1.2 × faster by the
/// processor, and the same bytes, since the compiler neither reassociates
/// floating-point sums nor fuses a multiply and an add unasked (user guide,
/// "Performance").
#[allow(clippy::too_many_arguments)]
pub(super) fn advance(
    sys: &System,
    prm: &NewmarkParams,
    w: &mut Work,
    s: &mut SolverState,
    t1: f64,
    xw: &mut [f64],
    rail: &mut [f64],
    depth: &mut [f64],
) -> Result<()> {
    #[cfg(target_arch = "x86_64")]
    if w.avx2 {
        // SAFETY: the processor has AVX2 (checked just above), the only
        // feature the copy is compiled for.
        return unsafe { advance_avx2(sys, prm, w, s, t1, xw, rail, depth) };
    }
    advance_any(sys, prm, w, s, t1, xw, rail, depth)
}

/// Whether the step runs as compiled for AVX2: the processor has it and
/// `TRACKDYN_NO_AVX2` is not set (that variable selects the baseline copy,
/// to compare the two: `tests/simd.rs`). Decided once per integrator.
fn avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2")
        && std::env::var_os("TRACKDYN_NO_AVX2").is_none();
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// [`advance`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn advance_avx2(
    sys: &System,
    prm: &NewmarkParams,
    w: &mut Work,
    s: &mut SolverState,
    t1: f64,
    xw: &mut [f64],
    rail: &mut [f64],
    depth: &mut [f64],
) -> Result<()> {
    advance_any(sys, prm, w, s, t1, xw, rail, depth)
}

/// The step itself, inlined into each copy of [`advance`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advance_any(
    sys: &System,
    prm: &NewmarkParams,
    w: &mut Work,
    s: &mut SolverState,
    t1: f64,
    xw: &mut [f64],
    rail: &mut [f64],
    depth: &mut [f64],
) -> Result<()> {
    let veh = &sys.vehicle;
    let track = &sys.track;
    let nv = veh.n_dofs();
    let nc = track.n_modes();
    let nw = sys.n_wheels();
    let (dt, beta, gamma) = (prm.dt, prm.beta, prm.gamma);
    apply_impulses(sys, w, s, t1);

    // Predictors.
    let c1 = dt * dt * (0.5 - beta);
    let c2 = dt * (1.0 - gamma);
    for ((x, v), a) in s.x.iter_mut().zip(s.v.iter_mut()).zip(&s.a) {
        *x += dt * *v + c1 * a;
        *v += c2 * a;
    }

    // Wheel positions (line and local) and mode shapes at t1.
    for j in 0..nw {
        xw[j] = sys.wheel_position(j, t1);
        let local = xw[j] - sys.track_origin;
        if !(0.0..=track.rail.length).contains(&local) {
            return Err(Error::LeftTrack {
                time: t1,
                wheel: veh.wheel_name(j),
                position: local,
                length: track.rail.length,
            });
        }
        track.rail.deflection_shapes(local, &mut w.shapes[j]);
        depth[j] = sys.irregularity_at(j, xw[j]);
    }

    // z = A_d⁻¹ (F − K x̃ − C ṽ) and its end-correction amplitudes: the
    // track accelerations without contact are z + Y zc.
    {
        let (xt, vt) = (&s.x[nv..], &s.v[nv..]);
        w.op.internal_force(&w.track, track, xt, vt, &mut w.force, &mut w.scratch);
        for ((z, g), f) in w.z.iter_mut().zip(&w.gravity).zip(&w.force) {
            *z = g - f;
        }
        if let Some(gw) = &mut w.gaps {
            gw.project_load(&w.z);
            gw.predict(xt, vt);
        }
        w.op.solve_diagonal(&mut w.z);
        w.op.correction_weights(&w.z, &mut w.wz);
        w.op.correction_amplitudes(&w.wz, &mut w.zc);
    }

    // Vehicle: a_v0 = A_v⁻¹F − (A_v⁻¹K) x̃ − (A_v⁻¹C) ṽ, precomputed row-major.
    let av0 = &mut w.av0;
    for i in 0..nv {
        let (rk, rc) = (
            &w.vehicle_k[i * nv..(i + 1) * nv],
            &w.vehicle_c[i * nv..(i + 1) * nv],
        );
        av0[i] = w.vehicle_f[i] - dot(rk, &s.x[..nv]) - dot(rc, &s.v[..nv]);
    }

    // Contact: δ = c − F p.
    for j in 0..nw {
        w.op.wheel_load(&w.shapes[j], &mut w.loads[j]);
    }
    let bdt2 = beta * dt * dt;
    let (cvec, fmat, flex, rail_acc) = (&mut w.cvec, &mut w.fmat, &mut w.flex, &mut w.rail_acc);
    for j in 0..nw {
        let wd = veh.wheel_dofs[j];
        let sh = &w.shapes[j];
        // One pass over s_j: the rail s_j·x_W, the rail response s_j·z_W
        // and the direct parts s_j·(a∘s_k) of b_jᵀ A⁻¹ b_k, k ≥ j.
        let (x_rail, z_rail, loads) = (&s.x[nv..nv + nc], &w.z[..nc], &w.loads);
        let direct = &mut w.direct[..2 + nw - j];
        dot_many(
            sh,
            |k| match k {
                0 => x_rail,
                1 => z_rail,
                _ => &loads[j + k - 2].as_,
            },
            direct,
        );
        rail[j] = direct[0];
        rail_acc[j] = w.op.rail_response_from(direct[1], &w.loads[j], &w.zc);
        cvec[j] = s.x[wd] - rail[j] - depth[j] + bdt2 * (av0[wd] - rail_acc[j]);
        // b_jᵀ A⁻¹ b_k (symmetric in j, k).
        let row = &mut flex[j * nw + j..(j + 1) * nw];
        w.op.flexibility_row(&direct[2..], &w.loads[j], &w.loads[j..], row);
        for k in j + 1..nw {
            flex[k * nw + j] = flex[j * nw + k];
        }
    }
    // The rail under each wheel moves by βΔt² s_j·a_W, and
    // s_j·a_W = s_j·a₀,W + Σ_k p_k b_jᵀA⁻¹b_k: `flex` kept to update `rail`
    // after the step.
    for j in 0..nw {
        let wd = veh.wheel_dofs[j];
        for k in 0..nw {
            fmat[j * nw + k] = -bdt2 * (w.vehicle_g[k][wd] - flex[j * nw + k]);
        }
    }
    // The window's end correction: u_j + γ_j + Σ_k E_jk p_k under the
    // wheels (δ = c − γ − (F + E) p).
    let (end_e, end_g) = (&mut w.end_e, &mut w.end_g);
    if let Some(end) = &w.end {
        let s_lead = xw[end.lead()] - sys.track_origin;
        end.at(s_lead, end_e, end_g, None);
        for j in 0..nw {
            cvec[j] -= end_g[j];
            for k in 0..nw {
                fmat[j * nw + k] += end_e[j * nw + k];
            }
        }
    }
    for j in 0..nw {
        if !cvec[j].is_finite() || !fmat[j * nw..(j + 1) * nw].iter().all(|v| v.is_finite()) {
            return Err(Error::Unstable {
                time: t1,
                quantity: format!(
                    "contact compression predictor of wheel {} (m)",
                    veh.wheel_name(j)
                ),
                value: cvec[j],
            });
        }
    }
    let p = match &mut w.gaps {
        None => contact::solve(
            sys.hertz,
            prm,
            w.force_scale,
            w.tangent_ref,
            cvec,
            fmat,
            t1,
            &mut w.contact,
            veh,
        )?,
        Some(gw) => gw.solve(
            sys.hertz,
            prm,
            w.force_scale,
            w.tangent_ref,
            cvec,
            fmat,
            &w.shapes,
            t1,
            veh,
        )?,
    };

    // Track accelerations: A⁻¹ (r₀ + Σ p_k b_k) = z + A_d⁻¹ Σ p_k b_k + Y H (w_z + w_p).
    s.a[nv..].copy_from_slice(&w.z);
    w.op.rail_loads_response(&p, &w.shapes, &w.loads, &mut s.a[nv..], &mut w.wp);
    for ((t, z), p) in w.wt.iter_mut().zip(&w.wz).zip(&w.wp) {
        *t = z + p;
    }
    w.op.correction_amplitudes(&w.wt, &mut w.zt);

    // Vehicle accelerations, then x, v.
    for i in 0..nv {
        let mut a = av0[i];
        for k in 0..nw {
            a += p[k] * w.vehicle_g[k][i];
        }
        s.a[i] = a;
    }
    w.op.add_correction(&w.zt, &mut s.a[nv..]);
    if let Some(gw) = &w.gaps {
        gw.apply(&mut s.a[nv..]);
    }
    let c3 = gamma * dt;
    for ((x, v), a) in s.x.iter_mut().zip(s.v.iter_mut()).zip(&s.a) {
        *x += bdt2 * a;
        *v += c3 * a;
    }
    s.t = t1;
    for j in 0..nw {
        let mut acc_j = rail_acc[j];
        for k in 0..nw {
            acc_j += p[k] * flex[j * nw + k];
        }
        if let Some(gw) = &w.gaps {
            acc_j += gw.rail_acceleration(j);
        }
        rail[j] += bdt2 * acc_j + end_g[j] + dot(&end_e[j * nw..(j + 1) * nw], &p[..nw]);
        s.contact[j] = p[j];
        let wx = s.x[veh.wheel_dofs[j]];
        if !wx.is_finite() || wx.abs() > 1.0 || !p[j].is_finite() {
            return Err(Error::Unstable {
                time: t1,
                quantity: format!("wheel {} displacement (m; bound ±1 m)", veh.wheel_name(j)),
                value: wx,
            });
        }
        let lift = rail[j] + depth[j] - wx;
        if lift > MAX_WHEEL_LIFT_M {
            return Err(Error::Unphysical {
                time: t1,
                quantity: format!("lift of wheel {} above the rail (m)", veh.wheel_name(j)),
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
fn apply_impulses(sys: &System, w: &mut Work, s: &mut SolverState, t1: f64) {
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

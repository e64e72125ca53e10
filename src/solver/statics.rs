//! Static equilibrium of the coupled nonlinear system: the initial state.
//!
//! The wagon is statically determinate, so its wheel loads `P_j` follow from
//! equilibrium alone; the Hertz law then gives the compression
//! `δ_j = (P_j/C_H)^{2/3}` exactly, and the track is linear:
//! `K_t x_t = F_g + Σ_j P_j b_j` with `b_j = sin(k_h x_j)` on the rail modes.
//! The body and bogies follow from the wheel displacements. No iteration is
//! needed, so the equilibrium is exact to round-off.
//!
//! The state moves with the wagon: its velocity is `V ∂x/∂x_0`, obtained from
//! one more track solve with the load slopes `P_j k_h cos(k_h x_j)`, so a run
//! started from it has no start-up transient (to the extent the moving state
//! is quasi-static: inertia of the moving load is what the dynamics adds).

use super::modal::{Combination, ModalTrack, SolverForm, TrackSolver};
use super::State;
use crate::error::{Error, Result};
use crate::model::system::System;
use crate::numeric::dot;

/// Static equilibrium of `sys` at t = 0, with the velocities of the moving
/// quasi-static state and the consistent accelerations.
pub fn static_equilibrium(sys: &System) -> Result<State> {
    let track = &sys.track;
    let veh = &sys.vehicle;
    let mt = ModalTrack::new(track)?;
    let mut op = TrackSolver::new(track, &mt, Combination::STIFFNESS, SolverForm::from_env())?;
    let mut loads = veh.static_wheel_loads();
    if let Some((j, p)) = loads.iter().enumerate().find(|(_, p)| **p <= 0.0) {
        return Err(Error::NonPositiveLoad {
            wheel: j + 1,
            load_n: *p,
        });
    }
    // A train with couplers between bodies is statically indeterminate:
    // its wheel loads depend on how far each wheel sinks into the track.
    // Fixed point: loads → track and wheels → the vehicle's sprung static
    // state on those wheels → loads, until they change by less than 1e-12
    // of the largest (a wagon alone is determinate: one pass, as before).
    let coupled = veh
        .suspensions
        .iter()
        .any(|s| crate::model::train::untagged(s.name).starts_with("coupler"));
    let scale = loads.iter().fold(0.0f64, |m, p| m.max(p.abs()));
    let mut pass = 0;
    let (xt, vt, shapes, wheel_x, wheel_v) = loop {
        let solved = track_under(sys, &mt, &mut op, &loads)?;
        pass += 1;
        if !coupled {
            break solved;
        }
        let wheel_x = &solved.3;
        let xs = veh.sprung_static(wheel_x, true);
        let xv = veh.assemble(&xs, wheel_x);
        let kx = &veh.stiffness * &xv;
        let next: Vec<f64> = veh
            .wheel_dofs
            .iter()
            .map(|&d| veh.load[d] - kx[d])
            .collect();
        let change = next
            .iter()
            .zip(&loads)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        if let Some((j, p)) = next.iter().enumerate().find(|(_, p)| **p <= 0.0) {
            return Err(Error::NonPositiveLoad {
                wheel: j + 1,
                load_n: *p,
            });
        }
        loads = next;
        if change <= 1e-12 * scale || pass >= MAX_COUPLED_PASSES {
            if change > 1e-9 * scale {
                return Err(Error::Derived {
                    quantity: "the static wheel loads of the coupled train".into(),
                    value: format!("a change of {change:.3e} N after {pass} passes"),
                    inputs: "the couplers' stiffness and the track's".into(),
                    rule: "must settle (a coupler far stiffer than the track: lower its stiffness)"
                        .into(),
                });
            }
            break track_under(sys, &mt, &mut op, &loads)?;
        }
    };
    let xv = veh.assemble(&veh.sprung_static(&wheel_x, true), &wheel_x);
    let vv = veh.assemble(&veh.sprung_static(&wheel_v, false), &wheel_v);
    let mut x = xv.as_slice().to_vec();
    x.extend_from_slice(&xt);
    let mut v = vv.as_slice().to_vec();
    v.extend_from_slice(&vt);
    let a = accelerations(sys, &x, &v, &loads, &shapes);
    Ok(State {
        t: 0.0,
        x,
        v,
        a,
        contact: loads,
    })
}

/// Most passes of the coupled train's static fixed point.
const MAX_COUPLED_PASSES: usize = 200;

/// The track (physical coordinates) and its rate of the moving
/// quasi-static state under the wheel loads `loads`, the wheels' mode
/// shapes, and the wheels' displacements and velocities (rail under the
/// wheel + Hertz compression + defect depth).
#[allow(clippy::type_complexity)]
fn track_under(
    sys: &System,
    mt: &ModalTrack,
    op: &mut TrackSolver,
    loads: &[f64],
) -> Result<(Vec<f64>, Vec<f64>, Vec<Vec<f64>>, Vec<f64>, Vec<f64>)> {
    let track = &sys.track;
    let nc = track.n_modes();
    let nw = sys.n_wheels();
    // Solved in the operator's coordinates (gravity transformed), then back.
    let mut xt = op.to_solver(&mt.basis, &track.gravity_load);
    let mut vt = vec![0.0; track.n_dofs()];
    let mut shapes = vec![vec![0.0; nc]; nw];
    let mut slopes = vec![0.0; nc];
    for j in 0..nw {
        let xj = sys.local_position(j, 0.0);
        track.rail.deflection_shapes(xj, &mut shapes[j]);
        track.rail.deflection_slopes(xj, &mut slopes);
        for h in 0..nc {
            xt[h] += loads[j] * shapes[j][h];
            vt[h] += sys.speed * loads[j] * slopes[h];
        }
    }
    op.solve(&mut xt);
    op.solve(&mut vt);
    settle_gaps(track, &mt.basis, op, &mut xt, &mut vt)?;
    let xt = op.to_physical(&mt.basis, &xt);
    let vt = op.to_physical(&mt.basis, &vt);
    check_static_deflection(&xt, nc, &sys.track.bed.properties)?;
    let mut wheel_x = vec![0.0; nw];
    let mut wheel_v = vec![0.0; nw];
    for j in 0..nw {
        let (xj, xa) = (sys.local_position(j, 0.0), sys.wheel_position(j, 0.0));
        track.rail.deflection_slopes(xj, &mut slopes);
        let depth = sys.irregularity_at(j, xa);
        let rate = sys.speed * sys.irregularity_slope(j, xa);
        wheel_x[j] = dot(&shapes[j], &xt[..nc]) + sys.hertz.compression(loads[j]) + depth;
        wheel_v[j] = sys.speed * dot(&slopes, &xt[..nc]) + dot(&shapes[j], &vt[..nc]) + rate;
    }
    Ok((xt, vt, shapes, wheel_x, wheel_v))
}

/// The static state over gaps: with `y_i = K⁻¹ ĝ_i` (the stiffness without
/// the gap elements) the compressions are `u = u₀ − G q`, `G_il = ĝ_i·y_l`,
/// and each gap carries `q_i = K_i (u_i − g_i)⁺`: a monotone linear
/// complementarity problem (G is a flexibility, symmetric positive
/// definite), solved by active sets: the closed gaps' forces from
/// `(K⁻¹ + G)_AA q_A = u₀,A − g_A`, then a gap closes where its compression
/// passes the gap and opens where its force would pull, until no gap
/// changes. `xt` and `vt` (operator coordinates) are corrected in place;
/// the moving state's rate `v` takes the closed gaps' rate of force
/// `K_A ĝ_A·v` the same way.
fn settle_gaps(
    track: &crate::model::track::Track,
    basis: &super::modal::TrackBasis,
    op: &mut TrackSolver,
    xt: &mut [f64],
    vt: &mut [f64],
) -> Result<()> {
    let n = track.gaps.len();
    if n == 0 {
        return Ok(());
    }
    let (g, y) = super::newmark::gaps::gap_responses(track, basis, op);
    let gm: Vec<f64> = (0..n * n).map(|k| dot(&g[k / n], &y[k % n])).collect();
    let u0: Vec<f64> = g.iter().map(|gi| dot(gi, xt)).collect();
    let v0: Vec<f64> = g.iter().map(|gi| dot(gi, vt)).collect();
    let gaps = &track.gaps;
    // Solve the closed set `closed` for its forces (rhs `b`, gap offsets
    // subtracted when `with_gap`).
    let solve_closed = |closed: &[bool], b: &[f64], with_gap: bool| -> Vec<f64> {
        let idx: Vec<usize> = (0..n).filter(|&i| closed[i]).collect();
        let m = idx.len();
        let mut a = nalgebra::DMatrix::<f64>::zeros(m, m);
        let mut r = nalgebra::DVector::<f64>::zeros(m);
        for (p, &i) in idx.iter().enumerate() {
            for (q, &l) in idx.iter().enumerate() {
                a[(p, q)] = gm[i * n + l];
            }
            a[(p, p)] += 1.0 / gaps[i].stiffness;
            r[p] = b[i] - if with_gap { gaps[i].gap_m } else { 0.0 };
        }
        let mut q = vec![0.0; n];
        if m > 0 {
            if let Some(sol) = a.cholesky().map(|c| c.solve(&r)) {
                for (p, &i) in idx.iter().enumerate() {
                    q[i] = sol[p];
                }
            }
        }
        q
    };
    let mut closed: Vec<bool> = (0..n)
        .map(|i| u0[i] > gaps[i].gap_m && gaps[i].stiffness > 0.0)
        .collect();
    let mut q = vec![0.0; n];
    let mut settled = false;
    for _ in 0..4 * n + 10 {
        q = solve_closed(&closed, &u0, true);
        let next: Vec<bool> = (0..n)
            .map(|i| {
                if gaps[i].stiffness <= 0.0 {
                    return false;
                }
                if closed[i] {
                    q[i] > 0.0
                } else {
                    let u = u0[i] - (0..n).map(|l| gm[i * n + l] * q[l]).sum::<f64>();
                    u > gaps[i].gap_m
                }
            })
            .collect();
        if next == closed {
            settled = true;
            break;
        }
        closed = next;
    }
    if !settled {
        return Err(Error::Derived {
            quantity: "static state over the gaps under sleepers".into(),
            value: format!("{n} gaps"),
            inputs: "track.variation gap_m and the supports".into(),
            rule: "the closed gaps did not settle (please report the scenario)".into(),
        });
    }
    let qv = solve_closed(&closed, &v0, false);
    for i in 0..n {
        for (x, yi) in xt.iter_mut().zip(&y[i]) {
            *x -= q[i] * yi;
        }
        for (v, yi) in vt.iter_mut().zip(&y[i]) {
            *v -= qv[i] * yi;
        }
    }
    Ok(())
}

/// Largest static rail deflection (m) accepted: a track that sags more
/// under the wagon's weight is not a railway track (a typo in a stiffness).
pub const MAX_STATIC_DEFLECTION_M: f64 = 0.1;

fn check_static_deflection(
    xt: &[f64],
    nc: usize,
    support: &crate::model::foundation::SupportProperties,
) -> Result<()> {
    let worst = xt[..nc].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    // Modal amplitudes bound the deflection: |w(x)| ≤ Σ |W_h|.
    let bound: f64 = xt[..nc].iter().map(|v| v.abs()).sum();
    if !(bound.is_finite() && worst.is_finite()) || bound > MAX_STATIC_DEFLECTION_M {
        let (name, k, keys) = support.softest_spring();
        return Err(Error::Derived {
            quantity: "static rail deflection under the wagon".into(),
            value: format!("up to {bound:.3e} m"),
            inputs: format!(
                "the wheel loads on the support's springs in series, the softest of which is \
                 the {name} = {k:.3e} N/m, from {keys}"
            ),
            rule: format!(
                "must stay below {MAX_STATIC_DEFLECTION_M} m: a stiffness of the track is far too small"
            ),
        });
    }
    Ok(())
}

/// Accelerations from the equations of motion: `a = M⁻¹ (F − K x − C v + B p)`,
/// with contact forces `p` acting at wheels whose mode shapes are `shapes`.
pub fn accelerations(
    sys: &System,
    x: &[f64],
    v: &[f64],
    contact: &[f64],
    shapes: &[Vec<f64>],
) -> Vec<f64> {
    let veh = &sys.vehicle;
    let track = &sys.track;
    let nv = veh.n_dofs();
    let nc = track.n_modes();
    let xv = nalgebra::DVector::from_column_slice(&x[..nv]);
    let vv = nalgebra::DVector::from_column_slice(&v[..nv]);
    let fv = &veh.load - &veh.stiffness * &xv - &veh.damping * &vv;
    let mut a: Vec<f64> = fv.iter().copied().collect();
    let mut ft = vec![0.0; track.n_dofs()];
    track.internal_force(&x[nv..], &v[nv..], &mut ft);
    track.add_gap_forces(&x[nv..], &v[nv..], &mut ft);
    let mut at: Vec<f64> = track
        .gravity_load
        .iter()
        .zip(&ft)
        .map(|(g, f)| g - f)
        .collect();
    for (j, p) in contact.iter().enumerate() {
        a[veh.wheel_dofs[j]] -= p;
        for h in 0..nc {
            at[h] += p * shapes[j][h];
        }
    }
    a.extend(at);
    let mt = track.mass_diagonal();
    for (i, ai) in a.iter_mut().enumerate() {
        let m = if i < nv { veh.mass[i] } else { mt[i - nv] };
        *ai /= m;
    }
    a
}

/// Static stiffness of the track alone (N/m) at rail position `x`: a load P
/// (N) divided by the rail deflection it causes (gravity excluded; over
/// gaps under sleepers, the secant from the track under its own weight).
pub fn track_static_stiffness(sys: &System, x: f64, load: f64) -> Result<f64> {
    let track = &sys.track;
    let nc = track.n_modes();
    let mt = ModalTrack::new(track)?;
    let mut op = TrackSolver::new(track, &mt, Combination::STIFFNESS, SolverForm::from_env())?;
    let mut shapes = vec![0.0; nc];
    track.rail.deflection_shapes(x, &mut shapes);
    // A rail-mode load: the same in either form's coordinates.
    let mut r = vec![0.0; track.n_dofs()];
    for (rh, s) in r.iter_mut().zip(&shapes) {
        *rh = load * s;
    }
    op.solve(&mut r);
    if track.gaps.is_empty() {
        return Ok(load / dot(&shapes, &r[..nc]));
    }
    // Over gaps the track is nonlinear: the secant stiffness between the
    // track under its own weight and under its weight and the load, the
    // gaps settled in both.
    let mut zero = vec![0.0; track.n_dofs()];
    let mut xg = op.to_solver(&mt.basis, &track.gravity_load);
    op.solve(&mut xg);
    let mut xl: Vec<f64> = xg.iter().zip(&r).map(|(a, b)| a + b).collect();
    settle_gaps(track, &mt.basis, &mut op, &mut xg, &mut zero)?;
    settle_gaps(track, &mt.basis, &mut op, &mut xl, &mut zero)?;
    Ok(load / (dot(&shapes, &xl[..nc]) - dot(&shapes, &xg[..nc])))
}

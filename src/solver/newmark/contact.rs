//! The contact condensed to the wheels: Newton on the compressions
//! `f(δ) = δ − c + F H(δ) = 0` with the n_w × n_w flexibility F of the step
//! (see the module above), and the small dense solve it needs.

use super::NewmarkParams;
use crate::error::{Error, Result};
use crate::model::contact::Hertz;
use crate::model::wagon::Vehicle;

/// Scratch of the contact solve for n_w wheels: the Jacobian (row-major),
/// the residual, the Newton step, the compressions and their forces and
/// tangents (no allocation per iteration).
pub(super) struct Scratch {
    jac: Vec<f64>,
    res: Vec<f64>,
    step: Vec<f64>,
    d: Vec<f64>,
    force: Vec<f64>,
    tang: Vec<f64>,
}

impl Scratch {
    pub(super) fn new(nw: usize) -> Self {
        Scratch {
            jac: vec![0.0; nw * nw],
            res: vec![0.0; nw],
            step: vec![0.0; nw],
            d: vec![0.0; nw],
            force: vec![0.0; nw],
            tang: vec![0.0; nw],
        }
    }
}

/// Newton on the compressions: `f(δ) = δ − c + F H(δ) = 0`, `F` n_w × n_w
/// row-major.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn solve(
    h: Hertz,
    p: &NewmarkParams,
    force_scale: f64,
    tangent_ref: f64,
    c: &[f64],
    f: &[f64],
    t: f64,
    sc: &mut Scratch,
    veh: &Vehicle,
) -> Result<Vec<f64>> {
    let nw = c.len();
    let tol = p.contact_tolerance * force_scale;
    let iterations = p.max_iterations.max(1);
    let Scratch {
        jac,
        res,
        step,
        d,
        force,
        tang,
    } = sc;
    d.copy_from_slice(c);
    for it in 0..iterations {
        for ((fo, ta), &x) in force.iter_mut().zip(tang.iter_mut()).zip(d.iter()) {
            *fo = h.force(x);
            *ta = h.tangent(x);
        }
        for j in 0..nw {
            res[j] = d[j] - c[j];
            for k in 0..nw {
                res[j] += f[j * nw + k] * force[k];
                jac[j * nw + k] = f[j * nw + k] * tang[k];
            }
            jac[j * nw + j] += 1.0;
        }
        solve_small(jac, res, step, nw);
        // A NaN must never count as converged (f64::max would drop it).
        let mut worst = 0.0f64;
        for j in 0..nw {
            d[j] -= step[j];
            let e = step[j].abs() * tang[j].max(tangent_ref);
            if !(e.is_finite() && d[j].is_finite()) {
                return Err(Error::Unstable {
                    time: t,
                    quantity: format!("contact compression of wheel {} (m)", veh.wheel_name(j)),
                    value: d[j],
                });
            }
            worst = worst.max(e);
        }
        if worst <= tol {
            return Ok(d.iter().map(|&x| h.force(x)).collect());
        }
        if it + 1 == iterations {
            let w = (0..nw)
                .max_by(|&a, &b| step[a].abs().total_cmp(&step[b].abs()))
                .unwrap_or(0);
            return Err(Error::ContactNotConverged {
                time: t,
                wheel: w + 1,
                iterations: it + 1,
            });
        }
    }
    // The loop always returns (at the latest at its last iteration).
    Err(Error::ContactNotConverged {
        time: t,
        wheel: 1,
        iterations,
    })
}

/// Gaussian elimination with partial pivoting for the small contact
/// systems: `a` (n × n row-major) and `b` overwritten, the solution in `x`.
#[inline(always)]
pub(super) fn solve_small(a: &mut [f64], b: &mut [f64], x: &mut [f64], n: usize) {
    for col in 0..n {
        // The largest |a| in the column, the last of equals (as `max_by`).
        let mut piv = col;
        let mut best = a[col * n + col].abs();
        for i in col + 1..n {
            let v = a[i * n + col].abs();
            if v.total_cmp(&best) != std::cmp::Ordering::Less {
                piv = i;
                best = v;
            }
        }
        if piv != col {
            for k in 0..n {
                a.swap(col * n + k, piv * n + k);
            }
            b.swap(col, piv);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            for k in col..n {
                a[row * n + k] -= f * a[col * n + k];
            }
            b[row] -= f * b[col];
        }
    }
    for row in (0..n).rev() {
        let mut s = b[row];
        for k in row + 1..n {
            s -= a[row * n + k] * x[k];
        }
        x[row] = s / a[row * n + row];
    }
}

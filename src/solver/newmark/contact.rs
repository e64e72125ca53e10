//! The contact condensed to the wheels: Newton on the compressions
//! `f(δ) = δ − c + F H(δ) = 0` with the n_w × n_w flexibility F of the step
//! (see the module above), and the small dense solve it needs.

use super::NewmarkParams;
use crate::error::{Error, Result};
use crate::model::contact::Hertz;

/// Newton on the compressions: `f(δ) = δ − c + F H(δ) = 0`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn solve(
    h: Hertz,
    p: &NewmarkParams,
    force_scale: f64,
    tangent_ref: f64,
    c: &[f64],
    f: &[[f64; 8]; 8],
    nw: usize,
    t: f64,
) -> Result<Vec<f64>> {
    let mut d: Vec<f64> = c.to_vec();
    let tol = p.contact_tolerance * force_scale;
    let iterations = p.max_iterations.max(1);
    for it in 0..iterations {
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
        // A NaN must never count as converged (f64::max would drop it).
        let mut worst = 0.0f64;
        for j in 0..nw {
            d[j] -= step[j];
            let e = step[j].abs() * tang[j].max(tangent_ref);
            if !(e.is_finite() && d[j].is_finite()) {
                return Err(Error::Unstable {
                    time: t,
                    quantity: format!("contact compression of wheel {} (m)", j + 1),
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

/// Gaussian elimination with partial pivoting for the small contact systems.
#[inline(always)]
fn solve_small(a: &mut [[f64; 8]; 8], b: &mut [f64; 8], n: usize) -> [f64; 8] {
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap_or(col);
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

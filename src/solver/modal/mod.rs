//! The track in modal coordinates, where the step operator is block
//! diagonal: the solver's core.
//!
//! **Coordinates.** The rail keeps its modal coordinates `W_h`, `U_h`
//! (Eq. 2). The bed, numbered sleeper `i` by layer `l` in the physical
//! state, is written per layer in the orthonormal DST-II basis
//!
//! ```text
//! b_{i,l} = Σ_m Ĉ[i,m] β_{m,l},   Ĉ[i,m] = sin((m+1)π(i+½)/N) / √c_m,
//! c_m = N/2 (m < N−1),  c_{N−1} = N,          i, m = 0..N−1,  N = N_s,
//! ```
//!
//! an orthogonal change of basis (`ĈᵀĈ = I`): kinetic and strain energies are
//! unchanged and Newmark, being linear and DOF-wise, commutes with it.
//!
//! **Why it diagonalises.** With the sleepers at `x_i = (i+½)d` on
//! `L = N d`, the rail mode shapes at the sleepers alias exactly
//! (`sin(hπx_i/L) = σ_h C[i,m(h)]`, σ = ±1 or 0; see [`TrackBasis`]), so the
//! pad compression at sleeper i is `(Ĉ q)_i` with `q_m = √c_m Ŵ_m − β_{m,0}`,
//! `Ŵ_m = Σ_{h→m} σ_h W_h`: the pads couple only the rail modes of one class
//! m with the bed coordinates of the same m. The bed cells are identical, so
//! every element inside a cell stays the same element for each m; the shear
//! springs between neighbouring blocks form a chain Laplacian which the
//! DST-II diagonalises (`λ_m = 4 sin²((m+1)π/2N)`) when the end blocks are
//! tied to antisymmetric mirror images (the odd extension that the rail's
//! sine modes imply). The model's end blocks have real neighbours only, so
//! the difference — a spring `2K_j` (and damper `2C_j`) to ground at the two
//! end blocks of each sheared layer — is subtracted as a rank-r correction
//! (r ≤ 4), exactly.
//!
//! **Solving.** For `A = c_m M + c_c C + c_k K`: per class m, the rail 2×2
//! blocks and the bed's L×L block plus one rank-one pad term (Sherman–Morrison,
//! scalar per m); then the end correction by Woodbury with an r×r matrix. A
//! solve costs O(N_c + N_s), no dense N_s × N_s work, no transform per step.

mod basis;
mod choice;
mod operator;
mod pads;
mod track;

pub use basis::TrackBasis;
pub(crate) use basis::{alias, fold_into, unfold_from};
pub use choice::{SolverForm, TrackSolver};
pub use operator::{ModalOperator, Scratch, WheelLoad, MAX_CORRECTIONS};
pub use pads::{PadOperator, PadScratch};
pub use track::{Correction, CorrectionKind, Local, ModalTrack};

/// Coefficients of `A = c_m M + c_c C + c_k K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Combination {
    /// Mass coefficient (1/s²) of the effective matrix.
    pub mass: f64,
    /// Damping coefficient (1/s).
    pub damping: f64,
    /// Stiffness coefficient (1).
    pub stiffness: f64,
}

impl Combination {
    /// K alone (statics).
    pub const STIFFNESS: Combination = Combination {
        mass: 0.0,
        damping: 0.0,
        stiffness: 1.0,
    };
}

#[cfg(test)]
mod tests;

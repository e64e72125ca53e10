//! The step operator a track gets: the reference form ([`ModalOperator`]:
//! a uniform track, or a few varied sleepers as corrections) or the
//! pad-coupled form ([`PadOperator`]: many varied sleepers), with their
//! scratch space, behind one set of calls.

use super::{Combination, ModalOperator, ModalTrack, PadOperator, PadScratch, Scratch, WheelLoad};
use crate::error::Result;
use crate::model::track::Track;

/// Which form [`TrackSolver::new`] takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverForm {
    /// The cheaper for the track: the pad-coupled form once the varied
    /// corrections reach a quarter of the sleepers (measured: it is then
    /// faster; user guide, "A non-uniform track").
    Auto,
    /// The general operator (any number of corrections).
    Reference,
    /// The operator specialised to pads only.
    Pads,
}

impl SolverForm {
    /// `TRACKDYN_TRACK_SOLVER` = `reference` or `pads` forces a form (to
    /// compare the two: `tests/variation.rs`); otherwise [`SolverForm::Auto`].
    pub fn from_env() -> Self {
        match std::env::var("TRACKDYN_TRACK_SOLVER").as_deref() {
            Ok("reference") => SolverForm::Reference,
            Ok("pads") => SolverForm::Pads,
            _ => SolverForm::Auto,
        }
    }
}

/// A factorised step operator and its scratch.
#[derive(Debug, Clone)]
pub enum TrackSolver {
    /// The general operator (any number of corrections).
    Reference {
        /// The operator.
        op: ModalOperator,
        /// Its scratch.
        sc: Scratch,
    },
    /// The operator specialised to pads only.
    Pads {
        /// The operator.
        op: PadOperator,
        /// Its scratch.
        sc: PadScratch,
    },
}

impl TrackSolver {
    /// The operator of `c` for `track` (its modal form `modal`), in `form`.
    /// The pad-coupled form needs a bed held by masses or springs at every
    /// DOF; where it cannot be factorised the reference form is used.
    pub fn new(
        track: &Track,
        modal: &ModalTrack,
        c: Combination,
        form: SolverForm,
    ) -> Result<Self> {
        let varied = modal.n_corrections(super::CorrectionKind::Variation);
        let pads = match form {
            SolverForm::Reference => false,
            SolverForm::Pads => true,
            SolverForm::Auto => 4 * varied >= modal.basis.ns,
        };
        if pads {
            if let Ok(op) = PadOperator::new(track, c) {
                let sc = PadScratch::new(&modal.basis);
                return Ok(TrackSolver::Pads { op, sc });
            }
        }
        let op = ModalOperator::new(modal, c)?;
        let sc = Scratch::new(&modal.basis);
        Ok(TrackSolver::Reference { op, sc })
    }

    /// Whether the bed coordinates are physical (the pad-coupled form) or
    /// in the DST basis (the reference form).
    pub fn physical_bed(&self) -> bool {
        matches!(self, TrackSolver::Pads { .. })
    }

    /// A physical track vector (bed sleeper by sleeper) in this form's
    /// coordinates.
    pub fn to_solver(&self, basis: &super::TrackBasis, physical: &[f64]) -> Vec<f64> {
        if self.physical_bed() {
            physical.to_vec()
        } else {
            basis.to_solver(physical)
        }
    }

    /// A track vector of this form back in physical coordinates.
    pub fn to_physical(&self, basis: &super::TrackBasis, solver: &[f64]) -> Vec<f64> {
        if self.physical_bed() {
            solver.to_vec()
        } else {
            basis.to_physical(solver)
        }
    }

    /// `x ← A⁻¹ x`.
    pub fn solve(&mut self, x: &mut [f64]) {
        match self {
            TrackSolver::Reference { op, sc } => op.solve(x, sc),
            TrackSolver::Pads { op, sc } => op.solve(x, sc),
        }
    }

    /// Number of correction terms.
    pub fn n_corrections(&self) -> usize {
        match self {
            TrackSolver::Reference { op, .. } => op.n_corrections(),
            TrackSolver::Pads { op, .. } => op.n_corrections(),
        }
    }

    /// `out = K x + C v` in this form's coordinates.
    #[inline(always)]
    pub fn internal_force(
        &mut self,
        modal: &ModalTrack,
        track: &Track,
        x: &[f64],
        v: &[f64],
        out: &mut [f64],
        scratch: &mut [f64],
    ) {
        match self {
            TrackSolver::Reference { .. } => modal.internal_force(x, v, out, scratch),
            TrackSolver::Pads { op, sc } => op.internal_force(track, x, v, out, sc),
        }
    }

    /// `x ← A_d⁻¹ x`.
    #[inline(always)]
    pub fn solve_diagonal(&mut self, x: &mut [f64]) {
        match self {
            TrackSolver::Reference { op, sc } => op.solve_diagonal(x, sc),
            TrackSolver::Pads { op, sc } => op.solve_diagonal(x, sc),
        }
    }

    /// `w = Vᵀ x`.
    #[inline(always)]
    pub fn correction_weights(&mut self, x: &[f64], w: &mut [f64]) {
        match self {
            TrackSolver::Reference { op, sc } => op.correction_weights(x, w, sc),
            TrackSolver::Pads { op, sc } => op.correction_weights(x, w, sc),
        }
    }

    /// `z = H w`.
    #[inline(always)]
    pub fn correction_amplitudes(&self, w: &[f64], z: &mut [f64]) {
        match self {
            TrackSolver::Reference { op, .. } => op.correction_amplitudes(w, z),
            TrackSolver::Pads { op, .. } => op.correction_amplitudes(w, z),
        }
    }

    /// `x += Y z`.
    #[inline(always)]
    pub fn add_correction(&mut self, z: &[f64], x: &mut [f64]) {
        match self {
            TrackSolver::Reference { op, sc } => op.add_correction(z, x, sc),
            TrackSolver::Pads { op, sc } => op.add_correction(z, x, sc),
        }
    }

    /// The summary of `A_d⁻¹` of a rail-mode load `s`.
    #[inline(always)]
    pub fn wheel_load(&mut self, s: &[f64], out: &mut WheelLoad) {
        match self {
            TrackSolver::Reference { op, .. } => op.wheel_load(s, out),
            TrackSolver::Pads { op, sc } => op.wheel_load(s, out, sc),
        }
    }

    /// `bᵀ A⁻¹ b'` of `a` with each of `rest`, from the direct parts.
    #[inline(always)]
    pub fn flexibility_row(
        &self,
        direct: &[f64],
        a: &WheelLoad,
        rest: &[WheelLoad],
        out: &mut [f64],
    ) {
        match self {
            TrackSolver::Reference { op, .. } => op.flexibility_row(direct, a, rest, out),
            TrackSolver::Pads { op, .. } => op.flexibility_row(direct, a, rest, out),
        }
    }

    /// `s·(A⁻¹ r)_W` from its direct part `s·z_d`.
    #[inline(always)]
    pub fn rail_response_from(&self, direct: f64, load: &WheelLoad, zc: &[f64]) -> f64 {
        match self {
            TrackSolver::Reference { op, .. } => op.rail_response_from(direct, load, zc),
            TrackSolver::Pads { op, .. } => op.rail_response_from(direct, load, zc),
        }
    }

    /// `out += A_d⁻¹ Σ p_k b_k`, its weights into `w`.
    #[inline(always)]
    pub fn rail_loads_response(
        &mut self,
        p: &[f64],
        shapes: &[Vec<f64>],
        loads: &[WheelLoad],
        out: &mut [f64],
        w: &mut [f64],
    ) {
        match self {
            TrackSolver::Reference { op, sc } => {
                op.rail_loads_response(p, shapes, loads, out, w, sc)
            }
            TrackSolver::Pads { op, sc } => op.rail_loads_response(p, shapes, loads, out, w, sc),
        }
    }
}

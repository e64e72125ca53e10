//! Excitation of the wheel–rail contact: everything that makes the running
//! surfaces uneven or kicks a wheel. One concept, one trait: the integrator
//! asks an [`Excitation`] for the irregularity `w_d` under each wheel (the
//! depth in Eq. (5), m, positive = the surface is lower) and for impulses
//! (Table 2), and knows nothing else. Discrete defects (Tables 1–2) are in
//! [`defects`]; sampled (measured or generated) profiles in [`profile`].
//!
//! A scenario describes excitations with [`ExcitationSpec`]; a library user
//! can also implement [`Excitation`] and add it to a
//! [`System`](crate::model::system::System).

pub mod defects;
pub mod profile;
pub mod roughness;
mod spec;

pub use spec::{ExcitationSpec, SpectrumNames};

use std::fmt::Debug;
use std::sync::Arc;

use serde::{Deserialize, Serialize};

/// Largest depth or height of a discrete defect (m): ten times the worst
/// rail or wheel defect in service; beyond it the input is not a defect.
pub const MAX_DEFECT_DEPTH_M: f64 = 0.1;

/// One source of wheel–rail excitation.
pub trait Excitation: Debug + Send + Sync {
    /// Irregularity (m) seen by wheel `wheel` (0-based) at rail position `x` (m).
    fn irregularity(&self, wheel: usize, x: f64) -> f64;
    /// An impact velocity (Table 2) imposed on every wheel that reaches a
    /// rail position, if this excitation is one.
    fn impulse(&self) -> Option<Impulse> {
        None
    }
    /// Where wheel `wheel` meets and leaves this defect (m on the line),
    /// for every meeting within `[from, to]` of its path: the spans the
    /// P1/P2 extraction reads impacts from. None for a distributed
    /// excitation (roughness).
    fn impact_spans(&self, _wheel: usize, _from: f64, _to: f64) -> Vec<(f64, f64)> {
        Vec::new()
    }
    /// A dipped joint's position (m) and total angle 2α (rad), for the
    /// Jenkins P2 reference.
    fn dipped_joint(&self) -> Option<(f64, f64)> {
        None
    }
}

/// The span `[a, b]` if it meets `[from, to]`.
fn span_within(a: f64, b: f64, from: f64, to: f64) -> Vec<(f64, f64)> {
    if b >= from && a <= to {
        vec![(a, b)]
    } else {
        Vec::new()
    }
}

/// Impact velocity applied at a rail position.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Impulse {
    /// Rail position (m).
    #[serde(rename = "position_m")]
    pub position: f64,
    /// Downward (closing) velocity added to the wheel (m/s).
    #[serde(rename = "velocity_m_per_s")]
    pub velocity: f64,
}

/// What a discrete defect's `position_m` (or its default) marks.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Anchor {
    /// Where the defect starts (a dipped joint: the joint itself).
    #[default]
    Start,
    /// The middle of the defect's extent.
    Centre,
}

impl Anchor {
    /// True when the anchor is the start of the defect.
    pub fn is_start(&self) -> bool {
        *self == Anchor::Start
    }
}

/// How a joint defect enters the model.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum DefectModel {
    /// Table 2: an impact velocity at the instant the wheel meets the defect.
    #[default]
    Impulse,
    /// The surface shape itself.
    Geometry,
}

impl DefectModel {
    /// Name of the model as the scenario writes it.
    pub fn name(self) -> &'static str {
        match self {
            DefectModel::Impulse => "impulse",
            DefectModel::Geometry => "geometry",
        }
    }
}

/// A number with up to 4 significant digits and no trailing zeros.
pub fn fmt_g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// What an excitation needs to know about the model and the run it acts in.
#[derive(Debug, Clone, PartialEq)]
pub struct Context {
    /// Where discrete excitations go by default (m on the line): the centre
    /// of a fixed track, a mid-span point.
    pub default_position_m: f64,
    /// The stretch of the line (m) where excitations may lie and the wheels
    /// run: the modelled track for a fixed one, the run's path for a window.
    pub path_m: (f64, f64),
    /// Number of wheels.
    pub wheels: usize,
    /// Wheel rolling radius (m).
    pub wheel_radius_m: f64,
    /// Running speed (m/s).
    pub speed_m_per_s: f64,
    /// Each wheel's position on the line at t = 0 (m), rear first (empty
    /// before the run is planned).
    pub wheel_starts_m: Vec<f64>,
}

/// Sum of the irregularities of `items` under wheel `wheel` at `x` (m).
pub fn irregularity(items: &[Arc<dyn Excitation>], wheel: usize, x: f64) -> f64 {
    items.iter().map(|e| e.irregularity(wheel, x)).sum()
}

/// The rows of a two-column numeric CSV table after its header, as
/// `(first, second)`; at most `max_rows` rows. `err` makes the parse error
/// (see [`csv_input`]); a cell that is not a number names its row (the
/// header is row 1) and column.
pub(crate) fn two_column_rows(
    rdr: &mut csv::Reader<&[u8]>,
    err: &impl Fn(String) -> crate::error::Error,
    max_rows: usize,
) -> crate::error::Result<Vec<(f64, f64)>> {
    let mut pts = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| err(e.to_string()))?;
        let num = |i: usize| -> crate::error::Result<f64> {
            rec.get(i)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or_else(|| err(format!("row {}: column {} is not a number", k + 2, i + 1)))
        };
        pts.push((num(0)?, num(1)?));
        if pts.len() > max_rows {
            return Err(err(format!("more than {max_rows} rows")));
        }
    }
    Ok(pts)
}

/// A CSV reader of scenario input text (fields trimmed, `#` comments) and
/// the parse error naming `origin`, for profiles and spectrum tables.
pub(crate) fn csv_input<'a>(
    text: &'a str,
    origin: &str,
) -> (
    csv::Reader<&'a [u8]>,
    impl Fn(String) -> crate::error::Error + use<>,
) {
    let rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let origin = origin.to_string();
    (rdr, move |m: String| crate::error::Error::Parse {
        origin: origin.clone(),
        message: m,
    })
}

//! A non-uniform track: the support properties of chosen sleepers changed
//! by factors or to absolute values, over a range of sleepers or a stretch
//! of line, at once or along a ramp (a transition), and hanging sleepers.
//!
//! ```toml
//! [[track.variation]]                  # a soft spot
//! sleepers = [56, 61]                  # 1-based, inclusive
//! scale = { subgrade.modulus_n_per_m3 = 0.3, sleeper.stiffness_n_per_m = 0.5 }
//!
//! [[track.variation]]                  # a hanging (voided) sleeper
//! sleepers = [50, 50]
//! support = "none"
//!
//! [[track.variation]]                  # a 2 mm void: support once it closes
//! sleepers = [52, 52]
//! gap_m = 0.002
//!
//! [[track.variation]]                  # a transition: 5 × stiffer pads at 20 m,
//! position_m = [20.0, 30.0]            # the nominal ones at 30 m
//! scale = { pad.stiffness_n_per_m = 5.0 }
//! ramp = "cosine"
//! full_at = "start"
//! ```
//!
//! **How values combine.** The variations apply in file order to each
//! sleeper's copy of the scenario's support tables: a `set` value replaces
//! the key's current value, a `scale` factor multiplies it (`set` first,
//! then `scale`, within one variation). Along a ramp the new value is
//! `v + w (target − v)`, `w` rising from 0 at one end of the stretch to 1
//! at `full_at` (linear, or `(1 − cos πt)/2`); without a ramp `w = 1` and
//! the value is the target exactly. Every sleeper's tables are then
//! validated and turned into its support by Eqs. (7)–(12), as a uniform
//! track's are: a derived value out of range names the variation and the
//! sleeper. A hanging sleeper (`support = "none"`) keeps its mass and its
//! pad; the element below it (sleeper element and ballast in series,
//! Eq. 12, or the two-layer support) carries nothing. Over a gap
//! (`gap_m`) that element becomes a unilateral spring-damper
//! ([`crate::model::track::Gap`]) closing at the gap ([`gaps`]).
//!
//! Positions (`position_m`) are on the line; a sleeper belongs to the
//! stretch when its rail seat `(i + ½) d` does.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::foundation::{Layers, SupportProperties, SupportSpec};
use super::rules::{finite, note, num, MAX_POSITION_M};
use crate::error::{Error, Result};

mod table;
pub use table::FactorTable;

/// What holds a sleeper up.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Support {
    /// The bed below it, as the tables give.
    #[default]
    Normal,
    /// Nothing: a hanging (voided) sleeper, held by its pad alone.
    None,
}

/// How the values change along the stretch.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Ramp {
    /// The full values over the whole stretch (a step at its ends).
    #[default]
    None,
    /// From the values before the variation to the full ones, linearly.
    Linear,
    /// The same along `(1 − cos πt)/2`: no kink at either end.
    Cosine,
}

/// Which end of a ramped stretch has the full values.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum RampEnd {
    /// The first sleeper (the smallest position).
    Start,
    /// The last sleeper.
    #[default]
    End,
}

/// One change of the track's support over a range of sleepers or a
/// stretch of line (`[[track.variation]]`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VariationSpec {
    /// First and last sleeper, 1-based and inclusive (give this or
    /// `position_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sleepers: Option<[usize; 2]>,
    /// A stretch of line `[from, to]` (m): the sleepers whose rail seat
    /// lies in it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_m: Option<[f64; 2]>,
    /// Factors on support keys, e.g. `{ "subgrade.modulus_n_per_m3" = 0.3 }`
    /// (keys as `trackdyn schema` lists them under the support tables).
    #[serde(default, skip_serializing_if = "SupportValues::is_empty")]
    pub scale: SupportValues,
    /// Absolute values of support keys, in the keys' units.
    #[serde(default, skip_serializing_if = "SupportValues::is_empty")]
    pub set: SupportValues,
    /// `"normal"` (default) or `"none"`: hanging sleepers, nothing below them.
    #[serde(default)]
    pub support: Support,
    /// A void under the sleepers (m, 0 to 0.05): the element below each
    /// sleeper (Eq. 12's sleeper element and ballast block in series, or the
    /// two-layer support) carries nothing until its compression exceeds the
    /// gap, then its normal (scaled or set) stiffness and damping, a
    /// unilateral spring-damper solved in the step's Newton loop with the
    /// contact. 0 is the normal support that cannot pull; a gap larger than
    /// any deflection is `support = "none"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gap_m: Option<f64>,
    /// `"none"` (default: the full values over the stretch), `"linear"` or
    /// `"cosine"`: a transition from the values before this variation.
    #[serde(default)]
    pub ramp: Ramp,
    /// With a ramp, the end with the full values: `"start"` or `"end"`
    /// (default); the other end keeps the values before this variation.
    #[serde(default)]
    pub full_at: RampEnd,
    /// A CSV table of factors, one row per sleeper (give it instead of
    /// `sleepers`/`position_m`): a `sleeper` (1-based) or `position_m`
    /// column, then one column per support key, e.g.
    /// `sleeper,pad.stiffness_n_per_m` / `12,0.5`. A path relative to the
    /// scenario file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
    /// The table as the scenario loader read it.
    #[serde(skip)]
    #[schemars(skip)]
    pub table_data: Option<FactorTable>,
}

/// Values of support keys: `{ "pad.stiffness_n_per_m" = 0.5 }` or, the
/// same in TOML's dotted form, `{ pad.stiffness_n_per_m = 0.5 }` (a table
/// per support table; its keys then take `--set` and `sweep` paths such as
/// `track.variation.0.scale.pad.stiffness_n_per_m`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SupportValues(pub BTreeMap<String, SupportValue>);

/// A value, or a support table's values by key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(untagged)]
pub enum SupportValue {
    /// One value for every sleeper.
    Value(f64),
    /// Values by support table key.
    Table(BTreeMap<String, f64>),
}

impl SupportValues {
    /// Whether no value is given.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// Every value with its full key (`table.key`), in key order.
    pub fn entries(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for (k, v) in &self.0 {
            match v {
                SupportValue::Value(x) => out.push((k.clone(), *x)),
                SupportValue::Table(t) => {
                    out.extend(t.iter().map(|(name, x)| (format!("{k}.{name}"), *x)))
                }
            }
        }
        out
    }
}

/// Check the variations' keys and values and the fields' parameters
/// without a track (a moving window's stretch of line is known only when
/// the run is built).
pub fn check(
    base: &SupportSpec,
    variations: &[VariationSpec],
    fields: &[super::field::FieldSpec],
) -> Result<()> {
    for (k, v) in variations.iter().enumerate() {
        v.check_keys(&format!("track.variation[{k}]"), base)?;
    }
    for (k, f) in fields.iter().enumerate() {
        let prefix = format!("track.field[{k}]");
        check_key(&format!("{prefix}.key"), &f.key, base)?;
        f.validate(&prefix)?;
    }
    Ok(())
}

/// The line sleeper (0-based from x = 0) of the first of `positions`
/// (rail seats at `(k + ½) d`): 0 for a fixed track; a moving window's line
/// stretch may start anywhere.
fn first_sleeper(positions: &[f64]) -> i64 {
    match positions {
        [a, b, ..] => (a / (b - a) - 0.5).round() as i64,
        _ => 0,
    }
}

/// Largest gap under a sleeper (m).
pub const MAX_GAP_M: f64 = 0.05;

/// The gap of every sleeper of a track of `positions` (m): the last
/// variation with a `gap_m` over a sleeper sets it (`None`: no gap). A
/// later `support = "none"` over the sleeper removes its gap.
pub fn gaps(
    variations: &[VariationSpec],
    positions: &[f64],
    line: bool,
) -> Result<Vec<Option<f64>>> {
    let mut out = vec![None; positions.len()];
    for (k, v) in variations.iter().enumerate() {
        if v.table_data.is_some() || (v.gap_m.is_none() && v.support == Support::Normal) {
            continue;
        }
        for (i, _) in v.weights(&format!("track.variation[{k}]"), positions, line)? {
            out[i] = if v.support == Support::None {
                None
            } else {
                v.gap_m
            };
        }
    }
    Ok(out)
}

/// The support keys a variation may change, and the rule of each.
pub const KEYS: [&str; 20] = [
    "pad.stiffness_n_per_m",
    "pad.damping_n_s_per_m",
    "fastener.stiffness_n_per_m",
    "fastener.damping_n_s_per_m",
    "sleeper.mass_kg",
    "sleeper.stiffness_n_per_m",
    "sleeper.damping_n_s_per_m",
    "ballast.youngs_modulus_pa",
    "ballast.density_kg_per_m3",
    "ballast.damping_ratio",
    "ballast.shear_factor",
    "subballast.youngs_modulus_pa",
    "subballast.density_kg_per_m3",
    "subballast.damping_ratio",
    "subballast.shear_factor",
    "subgrade.modulus_n_per_m3",
    "subgrade.damping_n_s_per_m",
    "ballast_support.stiffness_n_per_m",
    "ballast_support.damping_n_s_per_m",
    "ballast.height_m",
];

/// The value of support key `key` in `s`, to read or change; `None` for a
/// key that is not one of [`KEYS`] or whose table the layers leave out.
fn slot<'a>(s: &'a mut SupportSpec, key: &str) -> Option<&'a mut f64> {
    Some(match key {
        "pad.stiffness_n_per_m" => &mut s.pad.stiffness_n_per_m,
        "pad.damping_n_s_per_m" => &mut s.pad.damping_n_s_per_m,
        "fastener.stiffness_n_per_m" => &mut s.fastener.stiffness_n_per_m,
        "fastener.damping_n_s_per_m" => &mut s.fastener.damping_n_s_per_m,
        "sleeper.mass_kg" => &mut s.sleeper.mass_kg,
        "sleeper.stiffness_n_per_m" => s.sleeper.stiffness_n_per_m.as_mut()?,
        "sleeper.damping_n_s_per_m" => s.sleeper.damping_n_s_per_m.as_mut()?,
        "ballast.youngs_modulus_pa" => &mut s.ballast.as_mut()?.youngs_modulus_pa,
        "ballast.density_kg_per_m3" => &mut s.ballast.as_mut()?.density_kg_per_m3,
        "ballast.damping_ratio" => &mut s.ballast.as_mut()?.damping_ratio,
        "ballast.shear_factor" => &mut s.ballast.as_mut()?.shear_factor,
        "ballast.height_m" => &mut s.ballast.as_mut()?.height_m,
        "subballast.youngs_modulus_pa" => &mut s.subballast.as_mut()?.youngs_modulus_pa,
        "subballast.density_kg_per_m3" => &mut s.subballast.as_mut()?.density_kg_per_m3,
        "subballast.damping_ratio" => &mut s.subballast.as_mut()?.damping_ratio,
        "subballast.shear_factor" => &mut s.subballast.as_mut()?.shear_factor,
        "subgrade.modulus_n_per_m3" => &mut s.subgrade.as_mut()?.modulus_n_per_m3,
        "subgrade.damping_n_s_per_m" => &mut s.subgrade.as_mut()?.damping_n_s_per_m,
        "ballast_support.stiffness_n_per_m" => &mut s.ballast_support.as_mut()?.stiffness_n_per_m,
        "ballast_support.damping_n_s_per_m" => &mut s.ballast_support.as_mut()?.damping_n_s_per_m,
        _ => return None,
    })
}

impl VariationSpec {
    /// The sleepers (0-based) of a track of `positions` (m, rail seats on
    /// the line) that this variation touches, each with its ramp weight
    /// `w ∈ [0, 1]`. Checks the stretch (`prefix` names the variation).
    pub fn weights(
        &self,
        prefix: &str,
        positions: &[f64],
        line: bool,
    ) -> Result<Vec<(usize, f64)>> {
        let ns = positions.len();
        let f = |n: &str| format!("{prefix}.{n}");
        note(&f("sleepers"), || {
            "[first, last], 1-based, first <= last <= the track's sleepers (or give position_m)"
                .to_string()
        });
        note(&f("position_m"), || {
            "[from, to] on the line (m), from <= to".into()
        });
        let (touched, t): (Vec<usize>, Vec<f64>) = match (self.sleepers, self.position_m) {
            (Some([a, b]), None) => {
                let first = first_sleeper(positions);
                if a < 1 || a > b || (!line && b > ns) {
                    return Err(Error::invalid(
                        f("sleepers"),
                        format!("[{a}, {b}]"),
                        format!("must be [first, last] with 1 <= first <= last <= {ns} (the modelled track's sleepers)"),
                    ));
                }
                // A moving window's positions are a stretch of the line:
                // sleeper n (1-based from x = 0) is entry n − 1 − first.
                let (lo, hi) = (first + 1, first + ns as i64);
                if (b as i64) < lo || (a as i64) > hi {
                    return Err(Error::invalid(
                        f("sleepers"),
                        format!("[{a}, {b}]"),
                        format!("lies outside the line's sleepers {lo} to {hi} that the moving window passes in this run"),
                    ));
                }
                let span = (b - a) as f64;
                (a.max(lo.max(1) as usize)..=b.min(hi as usize))
                    .map(|n| {
                        (
                            (n as i64 - 1 - first) as usize,
                            if span > 0.0 {
                                (n - a) as f64 / span
                            } else {
                                1.0
                            },
                        )
                    })
                    .unzip()
            }
            (None, Some([a, b])) => {
                for v in [a, b] {
                    finite(&f("position_m"), v)?;
                    if v.abs() > MAX_POSITION_M {
                        return Err(Error::invalid(
                            f("position_m"),
                            v,
                            format!("must be within ±{} m", num(MAX_POSITION_M)),
                        ));
                    }
                }
                if a > b {
                    return Err(Error::invalid(
                        f("position_m"),
                        format!("[{a}, {b}]"),
                        "must be [from, to] with from <= to",
                    ));
                }
                let inside: Vec<usize> = (0..ns)
                    .filter(|&i| positions[i] >= a && positions[i] <= b)
                    .collect();
                if inside.is_empty() {
                    return Err(Error::invalid(
                        f("position_m"),
                        format!("[{a}, {b}]"),
                        format!(
                            "holds no rail seat of the modelled track (seats from {:.3} to {:.3} m)",
                            positions.first().copied().unwrap_or(0.0),
                            positions.last().copied().unwrap_or(0.0)
                        ),
                    ));
                }
                inside
                    .into_iter()
                    .map(|i| {
                        (
                            i,
                            if b > a {
                                (positions[i] - a) / (b - a)
                            } else {
                                1.0
                            },
                        )
                    })
                    .unzip()
            }
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    prefix,
                    "sleepers and position_m",
                    "give one of sleepers and position_m",
                ))
            }
            (None, None) => {
                return Err(Error::invalid(
                    prefix,
                    "no stretch",
                    "give sleepers = [first, last] or position_m = [from, to]",
                ))
            }
        };
        Ok(touched
            .into_iter()
            .zip(t)
            .map(|(i, t)| {
                let t = match self.full_at {
                    RampEnd::End => t,
                    RampEnd::Start => 1.0 - t,
                };
                let w = match self.ramp {
                    Ramp::None => 1.0,
                    Ramp::Linear => t,
                    Ramp::Cosine => 0.5 * (1.0 - (std::f64::consts::PI * t).cos()),
                };
                (i, w)
            })
            .collect())
    }

    /// Check the keys and values (not the stretch, which needs the track).
    fn check_keys(&self, prefix: &str, base: &SupportSpec) -> Result<()> {
        note(&format!("{prefix}.scale"), || {
            "factors > 0 on support keys (trackdyn schema: the support tables)".into()
        });
        note(&format!("{prefix}.set"), || {
            "values of support keys, in their units".into()
        });
        for (table, values) in [("scale", &self.scale), ("set", &self.set)] {
            let entries = values.entries();
            for (n, (key, v)) in entries.iter().enumerate() {
                let (key, v) = (key, *v);
                if entries[..n].iter().any(|(k, _)| k == key) {
                    return Err(Error::invalid(
                        format!("{prefix}.{table}"),
                        key,
                        "is given twice (quoted and as a dotted table): give each key once",
                    ));
                }
                let field = format!("{prefix}.{table}.\"{key}\"");
                check_key(&field, key, base)?;
                finite(&field, v)?;
                if table == "scale" && !(v > 0.0 && v <= 1e6) {
                    return Err(Error::invalid(
                        field,
                        v,
                        "a factor must be > 0 and <= 1e6 (support = \"none\" removes a support)",
                    ));
                }
            }
        }
        if let Some(t) = &self.table_data {
            for key in &t.keys {
                check_key(&format!("{prefix}.table column \"{key}\""), key, base)?;
            }
            for (_, f) in &t.rows {
                if let Some(v) = f.iter().find(|v| !(**v > 0.0 && **v <= 1e6)) {
                    return Err(Error::invalid(
                        format!("{prefix}.table"),
                        v,
                        "a factor must be > 0 and <= 1e6 (support = \"none\" removes a support)",
                    ));
                }
            }
            if self.sleepers.is_some() || self.position_m.is_some() {
                return Err(Error::invalid(
                    prefix,
                    "table and a stretch",
                    "give a table or sleepers/position_m, not both (the table's rows say where)",
                ));
            }
        } else if let Some(t) = &self.table {
            return Err(Error::invalid(
                format!("{prefix}.table"),
                t,
                "not read: a table is read by the scenario loader (from Rust, fill table_data)",
            ));
        }
        if let Some(g) = self.gap_m {
            note(&format!("{prefix}.gap_m"), || {
                format!("0 <= gap <= {MAX_GAP_M} m, without support = \"none\", a ramp or a table")
            });
            let field = format!("{prefix}.gap_m");
            finite(&field, g)?;
            if !(0.0..=MAX_GAP_M).contains(&g) {
                return Err(Error::invalid(
                    field,
                    g,
                    format!(
                        "must be >= 0 and <= {MAX_GAP_M} m (a void under a sleeper is millimetres)"
                    ),
                ));
            }
            let clash = if self.support == Support::None {
                Some("support = \"none\" (a sleeper that never touches: leave the gap out)")
            } else if self.ramp != Ramp::None {
                Some("a ramp (the gap is one value over the stretch)")
            } else if self.table.is_some() || self.table_data.is_some() {
                Some("a table (give the gap's sleepers with sleepers or position_m)")
            } else {
                None
            };
            if let Some(c) = clash {
                return Err(Error::invalid(field, g, format!("cannot go with {c}")));
            }
        }
        if self.scale.is_empty()
            && self.set.is_empty()
            && self.support == Support::Normal
            && self.gap_m.is_none()
            && self.table_data.is_none()
        {
            return Err(Error::invalid(
                prefix,
                "no change",
                "give scale, set, gap_m or support = \"none\"",
            ));
        }
        if self.support == Support::None && self.ramp != Ramp::None {
            return Err(Error::invalid(
                format!("{prefix}.ramp"),
                format!("{:?}", self.ramp).to_lowercase(),
                "a hanging sleeper (support = \"none\") has no ramp",
            ));
        }
        Ok(())
    }
}

/// Check that `key` (given in `field`) is a support key a variation or a
/// field may change, present in `base`.
fn check_key(field: &str, key: &str, base: &SupportSpec) -> Result<()> {
    if !KEYS.contains(&key) {
        return Err(Error::invalid(
            field,
            key,
            format!(
                "is not a support key a variation may change; one of: {}",
                KEYS.join(", ")
            ),
        ));
    }
    if slot(&mut base.clone(), key).is_none() {
        return Err(Error::invalid(
            field,
            key,
            "names a table (or an optional value) this scenario's track.layers does not give",
        ));
    }
    Ok(())
}

/// The support of every sleeper of a track of `positions` (m, rail seats
/// on the line) under `variations` and then the random `fields`, from the
/// scenario's `base` tables, and the base's own support (the nominal one).
/// `line`: the positions are the stretch of line a moving window passes
/// (sleeper numbers count from x = 0, and what lies beyond the stretch is
/// left out) rather than a fixed track. Validates the variations and fields.
pub fn supports(
    base: &SupportSpec,
    layers: Layers,
    variations: &[VariationSpec],
    fields: &[super::field::FieldSpec],
    positions: &[f64],
    line: bool,
) -> Result<(Vec<SupportProperties>, SupportProperties)> {
    let (nominal, _) = base.build(layers)?;
    if variations.is_empty() && fields.is_empty() {
        return Ok((vec![nominal; positions.len()], nominal));
    }
    let mut specs = vec![base.clone(); positions.len()];
    let mut hanging = vec![false; positions.len()];
    let mut origin = vec![None::<String>; positions.len()];
    for (k, v) in variations.iter().enumerate() {
        let prefix = format!("track.variation[{k}]");
        v.check_keys(&prefix, base)?;
        if let Some(t) = &v.table_data {
            for (i, factors) in t.sleepers(&prefix, positions, line)? {
                for (key, f) in t.keys.iter().zip(factors) {
                    if let Some(value) = slot(&mut specs[i], key) {
                        *value *= f;
                    }
                }
                origin[i] = Some(prefix.clone());
            }
            continue;
        }
        for (i, w) in v.weights(&prefix, positions, line)? {
            origin[i] = Some(prefix.clone());
            if v.support == Support::None {
                hanging[i] = true;
            }
            let spec = &mut specs[i];
            let changes = v
                .set
                .entries()
                .into_iter()
                .map(|(key, t)| (key, Some(t), 1.0))
                .chain(v.scale.entries().into_iter().map(|(key, f)| (key, None, f)));
            for (key, set, factor) in changes {
                // Present: check_keys found the key in the base tables.
                let Some(value) = slot(spec, &key) else {
                    continue;
                };
                let target = set.unwrap_or(factor * *value);
                *value = if w == 1.0 {
                    target
                } else {
                    *value + w * (target - *value)
                };
            }
        }
    }
    for (k, f) in fields.iter().enumerate() {
        let prefix = format!("track.field[{k}]");
        check_key(&format!("{prefix}.key"), &f.key, base)?;
        f.validate(&prefix)?;
        for (i, factor) in f.factors(positions)?.into_iter().enumerate() {
            if let Some(value) = slot(&mut specs[i], &f.key) {
                *value *= factor;
                origin[i] = Some(prefix.clone());
            }
        }
    }
    let mut out = Vec::with_capacity(positions.len());
    for (i, spec) in specs.iter().enumerate() {
        let (mut p, _) = match &origin[i] {
            None => (nominal, Default::default()),
            Some(o) => spec.build(layers).map_err(|e| {
                Error::invalid(
                    format!("{o} at sleeper {}", i + 1),
                    "the varied support",
                    e.to_string(),
                )
            })?,
        };
        if hanging[i] {
            p.hang();
        }
        out.push(p);
    }
    Ok((out, nominal))
}

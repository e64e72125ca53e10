//! A CSV table of support factors along the track (`[[track.variation]]`
//! `table`): one row per sleeper, by sleeper number or position.

use super::*;

/// A table of factors by sleeper (`[[track.variation]] table`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FactorTable {
    /// Rows located by position on the line (m) instead of by sleeper.
    pub by_position: bool,
    /// The support key of each factor column.
    pub keys: Vec<String>,
    /// Per row: the sleeper (1-based) or position, and its factors.
    pub rows: Vec<(f64, Vec<f64>)>,
}

impl FactorTable {
    /// Parse `text` (CSV; `#` comments and blank lines skipped), `origin`
    /// naming it in messages.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(n, l)| (n + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((_, header)) = lines.next() else {
            return Err(Error::invalid(
                origin,
                "empty",
                "a header and at least one row",
            ));
        };
        let cols: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        let by_position = match cols[0].as_str() {
            "sleeper" => false,
            "position_m" => true,
            other => {
                return Err(Error::invalid(
                    format!("{origin}: first column"),
                    other,
                    "must be `sleeper` (1-based) or `position_m`",
                ))
            }
        };
        if cols.len() < 2 {
            return Err(Error::invalid(
                format!("{origin}: header"),
                header,
                "needs a support key column after the first",
            ));
        }
        let mut rows = Vec::new();
        for (n, line) in lines {
            let values: Vec<&str> = line.split(',').map(|v| v.trim()).collect();
            if values.len() != cols.len() {
                return Err(Error::invalid(
                    format!("{origin}:{n}"),
                    line,
                    format!("must have {} values, as the header", cols.len()),
                ));
            }
            let mut nums = Vec::with_capacity(values.len());
            for v in values {
                let x: f64 = v
                    .parse()
                    .map_err(|_| Error::invalid(format!("{origin}:{n}"), v, "must be a number"))?;
                nums.push(x);
            }
            let loc = nums.remove(0);
            rows.push((loc, nums));
        }
        if rows.is_empty() {
            return Err(Error::invalid(
                origin,
                "no rows",
                "a header and at least one row",
            ));
        }
        Ok(FactorTable {
            by_position,
            keys: cols[1..].to_vec(),
            rows,
        })
    }

    /// The sleeper (0-based) and factors of each row on a track of
    /// `positions` (a position takes the rail seat within half a bay).
    pub(super) fn sleepers(
        &self,
        prefix: &str,
        positions: &[f64],
        line: bool,
    ) -> Result<Vec<(usize, &[f64])>> {
        let ns = positions.len();
        let bay = if ns > 1 {
            positions[1] - positions[0]
        } else {
            1.0
        };
        let field = format!("{prefix}.table");
        let first = first_sleeper(positions);
        let outside = |loc: f64| {
            let n = if self.by_position {
                (loc / bay - 0.5).round()
            } else {
                loc - 1.0
            };
            n < first as f64 || n >= (first + ns as i64) as f64
        };
        self.rows
            .iter()
            .filter(|(loc, _)| !(line && outside(*loc)))
            .map(|(loc, f)| {
                let i = if self.by_position {
                    let i = ((loc - positions[0]) / bay).round();
                    let ok = loc.is_finite()
                        && i >= 0.0
                        && (i as usize) < ns
                        && (positions[i as usize] - loc).abs() <= 0.5 * bay;
                    if !ok {
                        return Err(Error::invalid(
                            &field,
                            format!("position_m {loc}"),
                            "must lie within half a bay of a rail seat of the modelled track",
                        ));
                    }
                    i as usize
                } else {
                    let (lo, hi) = ((first + 1) as f64, (first + ns as i64) as f64);
                    if !(loc.fract() == 0.0 && *loc >= lo.max(1.0) && *loc <= hi) {
                        return Err(Error::invalid(
                            &field,
                            format!("sleeper {loc}"),
                            format!("must be an integer from {} to {hi}", lo.max(1.0)),
                        ));
                    }
                    (*loc as i64 - 1 - first) as usize
                };
                Ok((i, f.as_slice()))
            })
            .collect()
    }
}

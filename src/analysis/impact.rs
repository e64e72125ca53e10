//! Impact-force extraction from contact-force histories.

/// First positive peak after the first unloading: the largest force of the
/// first excursion above `static_load` that follows the first drop below
/// `(1 − drop) × static_load`. Returns (time, force), or None.
pub fn first_positive_peak(
    t: &[f64],
    force: &[f64],
    static_load: f64,
    drop: f64,
) -> Option<(f64, f64)> {
    let start = force.iter().position(|&p| p < (1.0 - drop) * static_load)?;
    let rise = start + force[start..].iter().position(|&p| p > static_load)?;
    let end = rise
        + force[rise..]
            .iter()
            .position(|&p| p < static_load)
            .unwrap_or(force.len() - rise);
    let k = (rise..end).max_by(|&a, &b| force[a].total_cmp(&force[b]))?;
    Some((t[k], force[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_first_excursion_not_the_largest() {
        let t: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let f = [1.0, 1.0, 0.2, 0.8, 1.4, 1.5, 0.9, 2.5, 1.0, 1.0];
        assert_eq!(first_positive_peak(&t, &f, 1.0, 0.05), Some((5.0, 1.5)));
        assert_eq!(first_positive_peak(&t, &[1.0; 10], 1.0, 0.05), None);
    }
}

//! The fully resolved scenario with each value's unit and whether the file
//! (or a `--set`) gave it or the default filled it in: `trackdyn config`.

use super::Scenario;
use crate::Result;

/// The unit of a key, from its name's suffix (the scenario's convention:
/// SI units spelled in the name).
pub fn unit_of(key: &str) -> Option<&'static str> {
    // A variation's scale is a factor, whatever the key it scales.
    if key.contains(".scale.") {
        return Some("-");
    }
    unit_suffix(key).map(|(_, u)| u)
}

/// A key's unit suffix and the unit it spells (`"_n_per_m"`, `"N/m"`).
pub fn unit_suffix(key: &str) -> Option<(&'static str, &'static str)> {
    const SUFFIXES: [(&str, &str); 26] = [
        ("_n_s_per_m", "N·s/m"),
        ("_kg_per_m3", "kg/m³"),
        ("_n_per_m3", "N/m³"),
        ("_n_per_m1_5", "N/m^1.5"),
        ("_n_per_m", "N/m"),
        ("_kg_per_m", "kg/m"),
        ("_kg_m2", "kg·m²"),
        ("_m_per_s2", "m/s²"),
        ("_m_per_s", "m/s"),
        ("_per_m", "1/m"),
        ("_kmh", "km/h"),
        ("_hz", "Hz"),
        ("_rad", "rad"),
        ("_pa", "Pa"),
        ("_m4", "m⁴"),
        ("_m3", "m³"),
        ("_m2", "m²"),
        ("_kg", "kg"),
        ("_mm", "mm"),
        ("_m", "m"),
        ("_s", "s"),
        ("_n", "N"),
        ("_deg", "°"),
        ("_kn", "kN"),
        ("_db", "dB"),
        ("_j", "J"),
    ];
    SUFFIXES.iter().find(|(s, _)| key.ends_with(s)).copied()
}

/// The scale and unit to show a key's `values` in: an SI prefix (k, M, G)
/// on a unit in newtons or pascals such that the largest magnitude lies in
/// [1, 1000) (`pad.stiffness_n_per_m` over 5e7–5e8 → (1e-6, "MN/m")),
/// otherwise the key's own unit (scale 1).
pub fn display_unit(key: &str, values: &[f64]) -> (f64, Option<String>) {
    let Some(unit) = unit_of(key) else {
        return (1.0, None);
    };
    let big = values
        .iter()
        .map(|v| v.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    // Lengths of millimetres (a dip's depth, a gap) in mm.
    if unit == "m" && big > 0.0 && big < 0.1 {
        return (1e3, Some("mm".to_string()));
    }
    if !(unit.starts_with('N') || unit == "Pa") || big < 1e3 {
        return (1.0, Some(unit.to_string()));
    }
    let (scale, prefix) = if big >= 1e9 {
        (1e-9, "G")
    } else if big >= 1e6 {
        (1e-6, "M")
    } else {
        (1e-3, "k")
    };
    (scale, Some(format!("{prefix}{unit}")))
}

/// [`axis_label`] in the unit of [`display_unit`], and its scale.
pub fn axis_label_in(key: &str, values: &[f64]) -> (f64, String) {
    let (scale, unit) = display_unit(key, values);
    (scale, labelled(key, unit.as_deref()))
}

/// [`key_words`] capitalised, with `unit` in parentheses.
fn labelled(key: &str, unit: Option<&str>) -> String {
    let words = key_words(key);
    let mut c = words.chars();
    let text: String = c
        .next()
        .map(|f| f.to_uppercase().chain(c).collect())
        .unwrap_or_default();
    match unit {
        Some(u) => format!("{text} ({u})"),
        None => text,
    }
}

/// The quantity a dotted key names, in words: its path without the unit
/// suffix and without the `run` section, an excitation counted from 1 (as
/// in the impacts' causes) (`pad.stiffness_n_per_m` → "pad stiffness",
/// `excitation.0.depth_m` → "excitation 1 depth").
pub fn key_words(key: &str) -> String {
    // A vehicle type's key and a train vehicle's override name the vehicle
    // first: `vehicle_types.wagon.secondary_stiffness_n_per_m` → "wagon:
    // secondary stiffness", `train.1.set.…` → "vehicle 2: …".
    if let Some((name, rest)) = key
        .strip_prefix("vehicle_types.")
        .and_then(|r| r.split_once('.'))
    {
        return format!("{}: {}", name.replace('_', " "), key_words(rest));
    }
    if let Some((i, rest)) = key
        .strip_prefix("train.")
        .and_then(|r| r.split_once(".set."))
        .and_then(|(i, rest)| Some((i.parse::<usize>().ok()?, rest)))
    {
        return format!("vehicle {}: {}", i + 1, key_words(rest));
    }
    let stem = unit_suffix(key).map_or(key, |(suffix, _)| &key[..key.len() - suffix.len()]);
    let words = stem
        .split('.')
        .filter(|p| *p != "run")
        .map(|p| match p.parse::<usize>() {
            Ok(i) => (i + 1).to_string(),
            Err(_) => p.replace('_', " "),
        })
        .collect::<Vec<_>>()
        .join(" ");
    // `track.variation.0.scale.pad.stiffness_n_per_m` → "track variation 1:
    // pad stiffness factor".
    match words.split_once(" scale ") {
        Some((head, tail)) if key.contains(".scale.") => format!("{head}: {tail} factor"),
        _ => words,
    }
}

#[cfg(test)]
mod display_tests {
    use super::*;

    #[test]
    fn a_vehicle_s_key_names_the_vehicle_first() {
        assert_eq!(
            axis_label_in(
                "vehicle_types.wagon.secondary_stiffness_n_per_m",
                &[1e6, 4e6]
            ),
            (1e-6, "Wagon: secondary stiffness (MN/m)".to_string())
        );
        assert_eq!(
            key_words("train.1.set.static_wheel_load_n"),
            "vehicle 2: static wheel load"
        );
    }

    #[test]
    fn forces_and_stiffnesses_take_an_si_prefix() {
        assert_eq!(
            axis_label_in("pad.stiffness_n_per_m", &[5e7, 5e8]),
            (1e-6, "Pad stiffness (MN/m)".to_string())
        );
        assert_eq!(
            axis_label_in("run.speed_kmh", &[20.0, 150.0]),
            (1.0, "Speed (km/h)".to_string())
        );
        assert_eq!(display_unit("subgrade.modulus_n_per_m3", &[2e9]).0, 1e-9);
        // A variation's scale is a factor of the key it scales.
        assert_eq!(
            axis_label_in(
                "track.variation.0.scale.subgrade.modulus_n_per_m3",
                &[0.2, 1.0]
            ),
            (
                1.0,
                "Track variation 1: subgrade modulus factor (-)".to_string()
            )
        );
        assert_eq!(
            display_unit("wagon.body_mass_kg", &[8e4]),
            (1.0, Some("kg".into()))
        );
        // Millimetres: a gap, a dip's depth; metres beyond 0.1 m.
        assert_eq!(
            axis_label_in("track.variation.0.gap_m", &[0.0, 0.004]),
            (1e3, "Track variation 1 gap (mm)".to_string())
        );
        assert_eq!(display_unit("excitation.0.length_m", &[0.3]).0, 1.0);
    }
}

/// An axis label from a dotted key: [`key_words`] capitalised, the unit in
/// parentheses (`run.speed_kmh` → "Speed (km/h)", `pad.stiffness_n_per_m`
/// → "Pad stiffness (N/m)").
pub fn axis_label(key: &str) -> String {
    labelled(key, unit_of(key))
}

/// Whether the dotted `path` is given in `given` (the file's table after
/// the overrides). Array-of-tables entries are addressed by index.
fn given_in(given: &toml::Table, path: &[String]) -> bool {
    let mut v: Option<&toml::Value> = None;
    for (k, p) in path.iter().enumerate() {
        let next = match (k, v) {
            (0, _) => given.get(p),
            (_, Some(toml::Value::Table(t))) => t.get(p),
            (_, Some(toml::Value::Array(a))) => p.parse::<usize>().ok().and_then(|i| a.get(i)),
            _ => None,
        };
        match next {
            Some(x) => v = Some(x),
            None => return false,
        }
    }
    true
}

impl Scenario {
    /// The resolved scenario as TOML, each value followed by a comment with
    /// its unit and `default` where the file and the overrides left it out.
    /// `given` is the file's text; `overrides` the `--set` arguments.
    pub fn annotated(&self, given: &str, overrides: &[String]) -> Result<String> {
        let mut table: toml::Table = given.parse().unwrap_or_default();
        for arg in overrides {
            let _ = super::overrides::apply_override(&mut table, arg);
        }
        let text = self.resolved().to_toml()?;
        // The rules as the validation applies them (recorded by the checks
        // themselves), keyed by the dotted path.
        let resolved = self.resolved();
        let (_, rules) = crate::model::rules::collect_rules(|| {
            resolved.validate()?;
            // On a moving window the excitations are checked against the
            // run's path when the model is built: check them so here too.
            let ctx = resolved
                .model
                .excitation_context(Some(&resolved.operation()))?;
            for (k, e) in resolved.model.excitations.iter().enumerate() {
                e.validate(&format!("excitation[{k}]"), &ctx)?;
            }
            Ok::<(), crate::Error>(())
        });
        let rules: std::collections::HashMap<String, String> = rules
            .into_iter()
            .map(|(f, r)| (f.replace('[', ".").replace(']', ""), r))
            .collect();
        let derived = self.derived_notes();
        let mut section: Vec<String> = Vec::new();
        let mut counts: std::collections::HashMap<String, usize> = Default::default();
        let mut out = String::new();
        // The array of tables met last, and its index: a `[a.b.c]` under
        // `[[a.b]]` is a table of that element (`[track.variation.scale]`).
        let mut array: Option<(String, usize)> = None;
        for line in text.lines() {
            let t = line.trim();
            if let Some(name) = t.strip_prefix("[[").and_then(|s| s.strip_suffix("]]")) {
                let n = counts.entry(name.to_string()).or_insert(0);
                section = name.split('.').map(String::from).collect();
                section.push(n.to_string());
                array = Some((name.to_string(), *n));
                *n += 1;
                out.push_str(line);
            } else if let Some(name) = t.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
                section = match &array {
                    Some((a, n)) if name.starts_with(&format!("{a}.")) => {
                        let mut p: Vec<String> = a.split('.').map(String::from).collect();
                        p.push(n.to_string());
                        p.extend(name[a.len() + 1..].split('.').map(String::from));
                        p
                    }
                    _ => name.split('.').map(String::from).collect(),
                };
                out.push_str(line);
            } else if let Some((key, _)) = t.split_once(" = ") {
                let mut path = section.clone();
                path.push(key.trim().trim_matches('"').to_string());
                let mut notes = Vec::new();
                if let Some(u) = unit_of(key.trim()) {
                    notes.push(u.to_string());
                }
                let dotted = path.join(".");
                if dotted == "run.duration_s"
                    && given_in(&table, &["run".into(), "distance_m".into()])
                {
                    notes.push("from run.distance_m / run.speed_kmh".into());
                } else if !given_in(&table, &path) {
                    notes.push("default".into());
                }
                if let Some(d) = derived.get(dotted.as_str()) {
                    notes.push(d.clone());
                }
                let mut comment = notes.join(", ");
                if let Some(r) = rules.get(&dotted) {
                    if !comment.is_empty() {
                        comment.push_str(" — ");
                    }
                    comment.push_str("rule: ");
                    comment.push_str(r);
                }
                out.push_str(line);
                if !comment.is_empty() {
                    out.push_str(&format!("  # {comment}"));
                }
            } else {
                out.push_str(line);
            }
            out.push('\n');
        }
        Ok(out)
    }
}

impl Scenario {
    /// Values the model derives from a given one, by dotted key: the body
    /// mass and pitch inertia that `wagon.static_wheel_load_n` sets.
    fn derived_notes(&self) -> std::collections::HashMap<&'static str, String> {
        let mut out = std::collections::HashMap::new();
        if let Some(w) = &self.model.wagon {
            if w.static_wheel_load_n.is_some() {
                if let Ok(m) = w.body_mass_for(self.run.gravity_m_per_s2) {
                    out.insert(
                        "wagon.body_mass_kg",
                        format!("the model uses {m:.1} kg (from static_wheel_load_n)"),
                    );
                    out.insert(
                        "wagon.body_pitch_inertia_kg_m2",
                        format!(
                            "the model uses {:.1} kg·m² (scaled with the body mass)",
                            w.body_pitch_inertia_kg_m2 * m / w.body_mass_kg
                        ),
                    );
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_labels_from_keys() {
        assert_eq!(axis_label("run.speed_kmh"), "Speed (km/h)");
        assert_eq!(axis_label("pad.stiffness_n_per_m"), "Pad stiffness (N/m)");
        assert_eq!(axis_label("excitation.0.depth_m"), "Excitation 1 depth (m)");
        assert_eq!(axis_label("rail.modes_per_bay"), "Rail modes per bay");
    }

    #[test]
    fn units_from_suffixes() {
        assert_eq!(unit_of("stiffness_n_per_m"), Some("N/m"));
        assert_eq!(unit_of("damping_n_s_per_m"), Some("N·s/m"));
        assert_eq!(unit_of("body_pitch_inertia_kg_m2"), Some("kg·m²"));
        assert_eq!(unit_of("speed_kmh"), Some("km/h"));
        assert_eq!(unit_of("dt_s"), Some("s"));
        assert_eq!(unit_of("gravity_m_per_s2"), Some("m/s²"));
        assert_eq!(unit_of("sleepers"), None);
        assert_eq!(unit_of("density_kg_per_m3"), Some("kg/m³"));
        assert_eq!(unit_of("modulus_n_per_m3"), Some("N/m³"));
    }
}

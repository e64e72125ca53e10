//! `--set key.path=value`: overrides of single scenario values by their
//! dotted TOML path, applied to the parsed file before it is checked.

use crate::error::{Error, Result};

/// The dotted key of an override argument (`run.speed_kmh` of
/// `run.speed_kmh=80`), trimmed.
pub fn override_key(arg: &str) -> &str {
    arg.split_once('=').map_or(arg, |(k, _)| k).trim()
}

/// Segments a dotted key may have (the deepest scenario key has three,
/// `excitation.0.depth_m`): a key of thousands of segments is refused
/// rather than walked.
pub const MAX_KEY_SEGMENTS: usize = 16;

/// Apply one `key.path=value` override to a TOML table. The value is parsed
/// as TOML (number, boolean, string, array), else taken as a bare string.
/// Array elements are addressed by index: `defect.0.depth_m=1e-3`. An
/// empty value (`track.sleepers=`) removes the key, so that its default
/// applies (nothing happens where the file does not give it).
pub fn apply_override(root: &mut toml::Table, arg: &str) -> Result<()> {
    let err = |m: String| Error::Override {
        arg: shown(arg),
        message: m,
    };
    let (key, raw) = arg
        .split_once('=')
        .ok_or_else(|| err("expected key.path=value".into()))?;
    let key = key.trim();
    if key.is_empty() {
        return Err(err("empty key".into()));
    }
    if key == "defect" || key.starts_with("defect.") {
        return Err(err(
            "`defect` is now called `excitation` (e.g. excitation.0.depth_m=1e-3, 'excitation=[]')"
                .into(),
        ));
    }
    let parts: Vec<&str> = key.split('.').collect();
    if parts.len() > MAX_KEY_SEGMENTS {
        return Err(err(format!(
            "a key has at most {MAX_KEY_SEGMENTS} dotted segments, this one {}",
            parts.len()
        )));
    }
    if let Some(bad) = parts.iter().find(|p| !is_bare_key(p)) {
        return Err(err(format!(
            "key segment {bad:?} is not a bare TOML key (letters, digits, `_` and `-`, not empty): \
             every scenario key is one"
        )));
    }
    if raw.trim().is_empty() {
        return remove_in(root, &parts).map_err(err);
    }
    let value: toml::Value = match format!("v = {}", raw.trim()).parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(raw.trim().to_string())),
        Err(_) => toml::Value::String(raw.trim().to_string()),
    };
    let mut node = root;
    for (depth, part) in parts[..parts.len() - 1].iter().enumerate() {
        let next = node
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = match next {
            toml::Value::Table(t) => t,
            toml::Value::Array(a) => {
                let idx: usize = parts[depth + 1].parse().map_err(|_| {
                    err(format!(
                        "`{part}` is an array: address an element by index, e.g. {part}.0.…"
                    ))
                })?;
                let len = a.len();
                let el = a
                    .get_mut(idx)
                    .ok_or_else(|| err(format!("`{part}` has {len} elements, no index {idx}")))?;
                if depth + 2 == parts.len() {
                    return Err(err("cannot replace a whole array element".into()));
                }
                // Skip the index part.
                return set_in(
                    el.as_table_mut()
                        .ok_or_else(|| err(format!("`{part}.{idx}` is not a table")))?,
                    &parts[depth + 2..],
                    value,
                )
                .map_err(err);
            }
            _ => return Err(err(format!("`{part}` is not a table"))),
        };
    }
    let last = parts[parts.len() - 1];
    // The run's length is given one way: an override of one form replaces
    // the other form the file gives (validation refuses both).
    if let Some((_, other)) = ALTERNATIVES.iter().find(|(k, _)| *k == key) {
        node.remove(*other);
    }
    node.insert(last.to_string(), value);
    Ok(())
}

/// A TOML bare key (`A-Za-z0-9_-`, at least one character): every key of
/// the schema is one, so a segment holding a newline, a quote or a space
/// (which would write a `scenario.toml` that TOML cannot read back) is
/// refused.
pub fn is_bare_key(segment: &str) -> bool {
    !segment.is_empty()
        && segment
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
}

/// The argument as an error message shows it: at most 80 characters, the
/// rest elided (a key of 20 000 segments is not echoed whole), control
/// characters escaped.
fn shown(arg: &str) -> String {
    const MAX: usize = 80;
    let escaped: String = arg.chars().flat_map(char::escape_debug).collect();
    if escaped.chars().count() <= MAX {
        escaped
    } else {
        let head: String = escaped.chars().take(MAX).collect();
        format!("{head}… ({} characters)", arg.chars().count())
    }
}

/// Keys of which a scenario gives one: setting the first drops the second
/// (`--set run.duration_s=0.1` on a file with `run.distance_m`).
const ALTERNATIVES: [(&str, &str); 2] = [
    ("run.duration_s", "distance_m"),
    ("run.distance_m", "duration_s"),
];

/// Remove the value at `parts` (tables by name, arrays by index); a path
/// the table does not hold is left as it is.
fn remove_in(root: &mut toml::Table, parts: &[&str]) -> Result<(), String> {
    let (last, path) = parts.split_last().ok_or("empty key")?;
    let node = root;
    let mut parent: Option<&mut toml::Value> = None;
    for part in path {
        let here = match parent.take() {
            None => node.get_mut(*part),
            Some(v) => child(v, part)?,
        };
        match here {
            Some(v) => parent = Some(v),
            None => return Ok(()),
        }
    }
    match parent {
        None => {
            node.remove(*last);
        }
        Some(toml::Value::Table(t)) => {
            t.remove(*last);
        }
        Some(toml::Value::Array(a)) => {
            let idx = index_of(last)?;
            if idx < a.len() {
                a.remove(idx);
            }
        }
        Some(_) => return Err(format!("`{last}`: its parent is not a table")),
    }
    Ok(())
}

/// The element `part` of a table (by name) or an array (by index).
fn child<'a>(v: &'a mut toml::Value, part: &str) -> Result<Option<&'a mut toml::Value>, String> {
    match v {
        toml::Value::Table(t) => Ok(t.get_mut(part)),
        toml::Value::Array(a) => Ok(a.get_mut(index_of(part)?)),
        _ => Err(format!("`{part}`: its parent is not a table")),
    }
}

fn index_of(part: &str) -> Result<usize, String> {
    part.parse()
        .map_err(|_| format!("`{part}`: an array element is addressed by index"))
}

fn set_in(table: &mut toml::Table, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let mut node = table;
    for part in &parts[..parts.len() - 1] {
        node = node
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .ok_or_else(|| format!("`{part}` is not a table"))?;
    }
    node.insert(parts[parts.len() - 1].to_string(), value);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> toml::Table {
        "[run]\nspeed_kmh = 1.0\n[[excitation]]\nkind = \"rail_indentation\"\ndepth_m = 1.0\n"
            .parse()
            .unwrap()
    }

    #[test]
    fn values_are_toml_or_bare_strings() {
        let mut t = table();
        apply_override(&mut t, "run.speed_kmh=80").unwrap();
        assert_eq!(t["run"]["speed_kmh"].as_integer(), Some(80));
        apply_override(&mut t, "track.layers=two").unwrap();
        assert_eq!(t["track"]["layers"].as_str(), Some("two"));
        apply_override(&mut t, "excitation.0.depth_m=2e-3").unwrap();
        assert_eq!(t["excitation"][0]["depth_m"].as_float(), Some(2e-3));
        apply_override(&mut t, "excitation=[]").unwrap();
        assert_eq!(t["excitation"].as_array().map(|a| a.len()), Some(0));
    }

    /// `key=` removes the key (the default applies); a missing one is left
    /// alone; an array element goes by index.
    #[test]
    fn an_empty_value_removes_the_key() {
        let mut t = table();
        apply_override(&mut t, "run.speed_kmh=").unwrap();
        assert!(t["run"].get("speed_kmh").is_none());
        apply_override(&mut t, "track.sleepers=").unwrap();
        assert!(t.get("track").is_none());
        apply_override(&mut t, "excitation.0.depth_m=").unwrap();
        assert!(t["excitation"][0].get("depth_m").is_none());
        assert_eq!(
            t["excitation"][0]["kind"].as_str(),
            Some("rail_indentation")
        );
        apply_override(&mut t, "excitation.0=").unwrap();
        assert_eq!(t["excitation"].as_array().map(|a| a.len()), Some(0));
    }

    /// A key of thousands of segments is refused by its length, not walked
    /// (it overflowed the stack).
    #[test]
    fn a_deep_key_is_refused() {
        let mut t = table();
        let key = vec!["a"; 5000].join(".");
        let e = apply_override(&mut t, &format!("{key}=1"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("at most 16 dotted segments, this one 5000"),
            "{e}"
        );
        assert!(apply_override(&mut t, &format!("{}=1", vec!["a"; 16].join("."))).is_ok());
    }

    #[test]
    fn the_run_length_is_given_one_way() {
        let mut t = table();
        apply_override(&mut t, "run.distance_m=12").unwrap();
        apply_override(&mut t, "run.duration_s=0.1").unwrap();
        assert_eq!(t["run"]["duration_s"].as_float(), Some(0.1));
        assert!(t["run"].get("distance_m").is_none());
        apply_override(&mut t, "run.distance_m=5").unwrap();
        assert!(t["run"].get("duration_s").is_none());
        assert_eq!(t["run"]["speed_kmh"].as_float(), Some(1.0));
    }

    #[test]
    fn malformed_arguments_are_named() {
        let mut t = table();
        for (arg, needle) in [
            ("run.speed_kmh", "key.path=value"),
            ("=3", "empty key"),
            ("excitation.5.depth_m=1", "no index 5"),
            ("run.speed_kmh.x=1", "not a table"),
            ("defect=[]", "now called `excitation`"),
        ] {
            let e = apply_override(&mut t, arg).unwrap_err().to_string();
            assert!(e.contains(arg) && e.contains(needle), "{arg}: {e}");
        }
        assert_eq!(override_key(" run.dt_s = 1"), "run.dt_s");
    }
}

//! Every key a scenario file may hold, from the scenario types themselves:
//! the JSON Schema that `schemars` derives from them (doc comments as
//! descriptions, serde defaults as defaults, unknown keys refused), and a
//! listing of it by section for `trackdyn schema`.
//!
//! The schema is the types' own: a key added to a `*Spec` struct appears
//! here without a second list to keep. Editors that read a JSON Schema for
//! TOML (taplo, "Even Better TOML") complete and check scenario files
//! with `trackdyn schema --json`.

use serde_json::{Map, Value};

use super::annotate::unit_of;
use super::Scenario;

/// The JSON Schema (draft 2020-12) of a scenario file.
pub fn json_schema() -> Value {
    let mut s = serde_json::to_value(schemars::schema_for!(Scenario)).unwrap_or_default();
    if let Some(o) = s.as_object_mut() {
        o.insert("title".into(), "trackdyn scenario".into());
    }
    s
}

/// One key of the listing.
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// Dotted path (`run.dt_s`, `excitation[kind = "wheel_flat"].depth_m`).
    pub path: String,
    /// `number`, `integer`, `boolean`, `string`, `"four" | "two"`, …
    pub kind: String,
    /// Unit of the value, where it has one.
    pub unit: Option<&'static str>,
    /// The default as TOML would write it; `None` for a required key or
    /// one whose default depends on the run (the description says which).
    pub default: Option<String>,
    /// Whether the key must be given.
    pub required: bool,
    /// What the key means.
    pub description: String,
}

/// Every key of [`json_schema`], section by section (top-level keys
/// first, then each section's keys, then each excitation kind's).
pub fn keys() -> Vec<Key> {
    let schema = json_schema();
    let defs = schema["$defs"].as_object().cloned().unwrap_or_default();
    let mut out = Vec::new();
    let required = names(&schema["required"]);
    let props = schema["properties"]
        .as_object()
        .cloned()
        .unwrap_or_default();
    // Plain top-level values first, then the sections.
    let mut sections = Vec::new();
    for (name, p) in &props {
        match section_of(p, &defs) {
            Some(def) => sections.push((name.clone(), def)),
            None => out.push(key(name, p, &defs, required.contains(name))),
        }
    }
    // Sections in the order a scenario file gives them.
    let rank = |n: &str| super::schema::TOP_LEVEL_KEYS.iter().position(|k| *k == n);
    sections.sort_by_key(|(n, _)| rank(n));
    for (name, def) in sections {
        if let Some(variants) = def["oneOf"].as_array().filter(|_| name == "excitation") {
            for v in variants {
                let kind = v["properties"]["kind"]["const"].as_str().unwrap_or("?");
                let prefix = format!("{name}[kind = \"{kind}\"]");
                fields(&prefix, v, &defs, &mut out);
            }
        } else {
            fields(&name, &def, &defs, &mut out);
        }
    }
    out
}

fn fields(prefix: &str, def: &Value, defs: &Map<String, Value>, out: &mut Vec<Key>) {
    let required = names(&def["required"]);
    if let Some(props) = def["properties"].as_object() {
        for (name, p) in props {
            let path = format!("{prefix}.{name}");
            let mut k = key(&path, p, defs, required.contains(name));
            // An excitation's `kind` is described by its variant.
            if name == "kind" && k.description.is_empty() {
                k.description = def["description"].as_str().map(clean).unwrap_or_default();
            }
            out.push(k);
            // An array of tables in a section (`[[track.variation]]`): its keys too.
            if let Some(item) = referenced(&p["items"], defs).filter(|d| d["type"] == "object") {
                fields(&format!("{path}[]"), item, defs, out);
            }
        }
    }
}

fn names(v: &Value) -> Vec<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default()
}

/// The definition `p`'s `$ref` names, if it has one.
fn referenced<'a>(p: &Value, defs: &'a Map<String, Value>) -> Option<&'a Value> {
    p["$ref"]
        .as_str()
        .and_then(|s| s.strip_prefix("#/$defs/"))
        .and_then(|n| defs.get(n))
}

/// The definition a property refers to, if it is a table (a section):
/// `$ref`, an optional `$ref` (`anyOf` with null) or an array of them.
fn section_of(p: &Value, defs: &Map<String, Value>) -> Option<Value> {
    let target = |r: &Value| referenced(r, defs).cloned();
    let direct = target(p)
        .or_else(|| {
            p["anyOf"]
                .as_array()
                .and_then(|a| a.iter().find_map(target))
        })
        .or_else(|| target(&p["items"]))?;
    let table = direct["type"] == "object" || direct["oneOf"][0]["type"] == "object";
    table.then_some(direct)
}

fn key(path: &str, p: &Value, defs: &Map<String, Value>, required: bool) -> Key {
    let name = path.rsplit('.').next().unwrap_or(path);
    let mut description = p["description"].as_str().map(clean).unwrap_or_default();
    let resolved = referenced(p, defs);
    if description.is_empty() {
        if let Some(r) = resolved {
            description = r["description"].as_str().map(clean).unwrap_or_default();
        }
    }
    let kind = match resolved {
        Some(r) => kind_of(r),
        None => kind_of(p),
    };
    let default = p.get("default").filter(|v| !v.is_null()).map(toml_text);
    Key {
        path: path.to_string(),
        kind,
        unit: unit_of(name),
        default,
        required,
        description,
    }
}

/// The type as a reader wants it: enumerations by their values.
fn kind_of(p: &Value) -> String {
    if let Some(c) = p["const"].as_str() {
        return format!("\"{c}\"");
    }
    if let Some(alts) = p["oneOf"].as_array().or_else(|| p["anyOf"].as_array()) {
        let parts: Vec<String> = alts.iter().map(kind_of).filter(|k| k != "null").collect();
        return parts.join(" | ");
    }
    let one = |t: &str| {
        if t != "array" {
            return t.to_string();
        }
        let item = kind_of(&p["items"]);
        match (p["minItems"].as_u64(), p["maxItems"].as_u64()) {
            (Some(a), Some(b)) if a == b => {
                format!("[{}]", vec![item; a as usize].join(", "))
            }
            _ => format!("[{item}, …]"),
        }
    };
    match &p["type"] {
        Value::String(t) => one(t),
        Value::Array(ts) => ts
            .iter()
            .filter_map(|t| t.as_str())
            .filter(|t| *t != "null")
            .map(one)
            .collect::<Vec<_>>()
            .join(" | "),
        _ => "table".into(),
    }
}

fn toml_text(v: &Value) -> String {
    match v {
        Value::String(s) => format!("\"{s}\""),
        Value::Array(a) => format!(
            "[{}]",
            a.iter().map(toml_text).collect::<Vec<_>>().join(", ")
        ),
        Value::Object(_) => "{…}".into(),
        other => other.to_string(),
    }
}

/// A doc comment as a user reads it: on one line, rustdoc links reduced
/// to their text, and "Default [`d::X`]." dropped (the default is shown).
fn clean(doc: &str) -> String {
    let one = doc.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut out = String::with_capacity(one.len());
    let mut rest = one.as_str();
    while let Some(i) = rest.find("[`") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 2..];
        let Some(j) = after.find("`]") else {
            out.push_str(&rest[i..]);
            rest = "";
            break;
        };
        let inner = &after[..j];
        let mut tail = &after[j + 2..];
        // A link target `(...)` after the text goes too.
        if tail.starts_with('(') {
            if let Some(k) = tail.find(')') {
                tail = &tail[k + 1..];
            }
        }
        let shown = inner.rsplit("::").next().unwrap_or(inner);
        out.push('`');
        out.push_str(shown);
        out.push('`');
        rest = tail;
    }
    out.push_str(rest);
    // "Default `DT_S`." names a constant: the value is in the default column.
    let mut kept: Vec<&str> = Vec::new();
    for sentence in out.split_inclusive(". ") {
        let s = sentence.trim();
        let constant = s.starts_with("Default `")
            && s.trim_end_matches('.').ends_with('`')
            && s[9..]
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_uppercase());
        if !constant {
            kept.push(sentence);
        }
    }
    kept.concat().trim().to_string()
}

/// The listing `trackdyn schema` prints: one line per key with its type,
/// unit, default (or `required`) and description.
pub fn listing() -> String {
    let keys = keys();
    let w = keys.iter().map(|k| k.path.len()).max().unwrap_or(0);
    let mut out = String::from(
        "# Every key of a trackdyn scenario file (TOML). Units are in the key names.\n# key, type, unit, default (or required), description.\n",
    );
    let mut section = String::new();
    for k in &keys {
        let s = k.path.split('.').next().unwrap_or("").to_string();
        if s != section && k.path.contains('.') {
            out.push('\n');
            section = s;
        }
        let default = match (&k.default, k.required) {
            (_, true) => "required".to_string(),
            (Some(d), _) => format!("default {d}"),
            (None, _) => "optional".to_string(),
        };
        out.push_str(&format!(
            "{:w$}  {}{}  {}",
            k.path,
            k.kind,
            k.unit.map_or(String::new(), |u| format!(" ({u})")),
            default,
        ));
        if !k.description.is_empty() {
            out.push_str(&format!(" — {}", k.description));
        }
        out.push('\n');
    }
    out
}

/// The user guide's chapter of scenario keys (`trackdyn schema
/// --markdown`, `docs/scenarios/keys.md`): one table per section with
/// each key's type, unit, default and description, from the same listing
/// as [`listing`], so that the chapter cannot drift from the code.
pub fn markdown() -> String {
    let mut out = String::from(
        "# Scenario keys\n\n\
         Every key a scenario file may hold, section by section, generated by \
         `trackdyn schema --markdown` from the scenario types themselves (a test \
         keeps this page equal to that output). Units are in the key names; \
         *required* keys must be given, the others take the default shown or \
         the rule in the description. `trackdyn config SCENARIO` prints a \
         scenario with every value resolved, and `trackdyn schema --json` the \
         JSON Schema for editors.\n",
    );
    let cell = |t: &str| t.replace('|', "\\|");
    let mut section: Option<String> = None;
    for k in keys() {
        let s = match k.path.split_once('.') {
            Some((s, _)) => s.to_string(),
            None => "top level".to_string(),
        };
        if section.as_deref() != Some(s.as_str()) {
            out.push_str(&format!(
                "\n## {}\n\n| key | type | unit | default | description |\n|---|---|---|---|---|\n",
                if s == "top level" {
                    s.clone()
                } else {
                    format!("`{s}`")
                }
            ));
            section = Some(s);
        }
        let default = match (&k.default, k.required) {
            (_, true) => "*required*".to_string(),
            (Some(d), _) => format!("`{d}`"),
            (None, _) => "—".to_string(),
        };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            cell(&k.path),
            cell(&k.kind),
            k.unit.unwrap_or("—"),
            cell(&default),
            cell(&k.description)
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doc_comments_read_as_text() {
        assert_eq!(
            clean("Time step Δt (s). Default [`d::DT_S`]."),
            "Time step Δt (s)."
        );
        assert_eq!(
            clean("See [`crate::analysis::impact`] and\n[`ModelSpec::validate`](crate::model::ModelSpec::validate)."),
            "See `impact` and `validate`."
        );
        assert_eq!(
            clean("Default true; false loads"),
            "Default true; false loads"
        );
    }
}

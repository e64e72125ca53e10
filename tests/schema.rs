//! `trackdyn schema`: every key a scenario may hold, from the scenario
//! types. Checked against the loader: the keys of every example are listed,
//! a listed required key left out is an error naming it, and a listed
//! default is what the resolved scenario takes.
mod common;

use std::collections::BTreeMap;

use trackdyn::scenario::keys::{keys, Key};

use common::EXAMPLES;

/// Dotted paths of a TOML table's values; an excitation as
/// `excitation[kind = "…"].key`, as the listing names it.
fn paths(t: &toml::Table, prefix: &str, out: &mut BTreeMap<String, toml::Value>) {
    for (k, v) in t {
        let p = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(inner) => paths(inner, &p, out),
            toml::Value::Array(a) if k == "excitation" => {
                for e in a {
                    let e = e.as_table().unwrap();
                    let kind = e["kind"].as_str().unwrap();
                    paths(e, &format!("excitation[kind = \"{kind}\"]"), out);
                }
            }
            _ => {
                out.insert(p, v.clone());
            }
        }
    }
}

fn listed() -> BTreeMap<String, Key> {
    keys().into_iter().map(|k| (k.path.clone(), k)).collect()
}

#[test]
fn every_key_of_every_example_is_listed_and_described() {
    let all = listed();
    assert!(all.len() > 120, "{}", all.len());
    for k in all.values() {
        assert!(!k.description.is_empty(), "{} has no description", k.path);
    }
    for name in EXAMPLES {
        let sc = common::load(name, &[]);
        let text = sc.resolved().to_toml().unwrap();
        let mut found = BTreeMap::new();
        paths(&text.parse().unwrap(), "", &mut found);
        for p in found.keys() {
            assert!(all.contains_key(p), "{name}: {p} is not listed");
        }
    }
    // The listing's top level is the loader's list of sections.
    let mut top: Vec<&str> = all
        .keys()
        .map(|p| p.split(['.', '[']).next().unwrap())
        .collect();
    top.dedup();
    let mut want = trackdyn::scenario::schema::TOP_LEVEL_KEYS.to_vec();
    want.sort();
    top.sort();
    top.dedup();
    assert_eq!(top, want);
}

/// Each required key of the sections Example 2 gives, left out, makes the
/// loader fail naming that key.
#[test]
fn a_listed_required_key_left_out_is_an_error() {
    let text = std::fs::read_to_string(common::analysis("newton-clark-1979")).unwrap();
    let file: toml::Table = text.parse().unwrap();
    let mut tried = 0;
    for k in listed().values().filter(|k| k.required) {
        let Some((section, key)) = k.path.split_once('.') else {
            continue;
        };
        let Some(toml::Value::Table(t)) = file.get(section) else {
            continue;
        };
        if !t.contains_key(key) {
            continue;
        }
        let mut cut = file.clone();
        cut[section].as_table_mut().unwrap().remove(key);
        let e = trackdyn::scenario::Scenario::from_toml_str(&cut.to_string(), &[], "cut.toml")
            .and_then(|s| s.build().map(|_| ()))
            .expect_err(&k.path)
            .to_string();
        assert!(e.contains(key), "{}: {e}", k.path);
        tried += 1;
    }
    eprintln!("{tried} required keys left out, each refused by name");
    assert!(tried >= 25, "{tried}");
}

/// A key the file leaves out takes the listed default: the resolved
/// scenario holds that value.
#[test]
fn listed_defaults_are_the_loaders() {
    let all = listed();
    let mut checked = 0;
    for name in EXAMPLES {
        let text = std::fs::read_to_string(common::analysis(name)).unwrap();
        let mut given = BTreeMap::new();
        paths(&text.parse().unwrap(), "", &mut given);
        let resolved = common::load(name, &[]).resolved().to_toml().unwrap();
        let mut got = BTreeMap::new();
        paths(&resolved.parse().unwrap(), "", &mut got);
        for (p, v) in &got {
            let Some(d) = all.get(p).and_then(|k| k.default.clone()) else {
                continue;
            };
            if given.contains_key(p) {
                continue;
            }
            let same = match v {
                toml::Value::Float(x) => d.parse::<f64>().is_ok_and(|y| y == *x),
                toml::Value::Integer(x) => d.parse::<i64>() == Ok(*x),
                other => other.to_string() == d,
            };
            assert!(same, "{name}: {p} resolved to {v}, listed default {d}");
            checked += 1;
        }
    }
    eprintln!("{checked} defaults compared with the resolved scenarios");
    assert!(checked >= 20, "{checked}");
}

/// `--json` is the JSON Schema itself; the listing is the default.
#[test]
fn the_command_prints_both() {
    let json = common::trackdyn(&["schema", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["title"], "trackdyn scenario");
    assert_eq!(v["$defs"]["RunSpec"]["additionalProperties"], false);
    let text = String::from_utf8(common::trackdyn(&["schema"]).stdout).unwrap();
    assert!(
        text.contains("run.dt_s") && text.contains("default 0.00002"),
        "{text}"
    );
}

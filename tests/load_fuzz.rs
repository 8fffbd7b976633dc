//! The study loader never panics: the bundled studies with keys deleted, numbers, units
//! and types changed, their text cut or spliced, and arbitrary bytes all load or are
//! rejected with an error. `BENTOFRAC_PROPTEST_CASES` sets the cases per property
//! (default 256, under a second in release). Run: `cargo test --release --test load_fuzz`.

use bentofrac::run;
use proptest::prelude::*;
use serde_yaml::{Mapping, Value};
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

/// The bundled studies, as text.
fn seeds() -> Vec<String> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/studies");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    paths.sort();
    paths.iter().map(|p| std::fs::read_to_string(p).unwrap()).collect()
}

/// Loads `bytes` as a study file under each profile it may have; any outcome but a panic
/// passes (proptest reports a panic as a failure, with the shrunk input).
fn load_bytes(bytes: &[u8], profile: Option<&str>) {
    static N: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir().join(format!("bentofrac-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("s{}.yaml", N.fetch_add(1, Ordering::Relaxed)));
    std::fs::write(&path, bytes).unwrap();
    let _ = run::load(&path, profile);
    let _ = run::load(&path, None);
    std::fs::remove_file(&path).unwrap();
}

/// Every node of a YAML tree, as the path of indices leading to it (the root is `[]`).
fn node_paths(v: &Value, at: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
    out.push(at.clone());
    let children: Vec<&Value> = match v {
        Value::Mapping(m) => m.values().collect(),
        Value::Sequence(s) => s.iter().collect(),
        Value::Tagged(t) => vec![&t.value],
        _ => vec![],
    };
    for (i, c) in children.into_iter().enumerate() {
        at.push(i);
        node_paths(c, at, out);
        at.pop();
    }
}

fn child(v: &mut Value, i: usize) -> Option<&mut Value> {
    match v {
        Value::Mapping(m) => m.values_mut().nth(i),
        Value::Sequence(s) => s.get_mut(i),
        Value::Tagged(t) => Some(&mut t.value),
        _ => None,
    }
}

/// One edit of a study's tree.
#[derive(Clone, Debug)]
enum Edit {
    /// Removes the node (a key with its value, or a list element).
    Delete,
    /// Puts this value in the node's place.
    Replace(Value),
    /// Keeps the number of a quantity and writes another unit (or none).
    Unit(String),
    /// Multiplies a number (bare or in a quantity) by this factor.
    Scale(f64),
}

fn apply(root: &mut Value, path: &[usize], edit: &Edit) {
    let Some((&last, parent_path)) = path.split_last() else {
        if let Edit::Replace(v) = edit {
            *root = v.clone();
        }
        return;
    };
    let mut parent = root;
    for &i in parent_path {
        match child(parent, i) {
            Some(c) => parent = c,
            None => return,
        }
    }
    if let Edit::Delete = edit {
        match parent {
            Value::Mapping(m) => {
                if let Some(k) = m.keys().nth(last).cloned() {
                    m.remove(&k);
                }
            }
            Value::Sequence(s) if last < s.len() => {
                s.remove(last);
            }
            _ => {}
        }
        return;
    }
    let Some(node) = child(parent, last) else { return };
    match edit {
        Edit::Replace(v) => *node = v.clone(),
        Edit::Unit(unit) => {
            if let Value::String(s) = node {
                let number = s.split_whitespace().next().unwrap_or("").to_string();
                *s = format!("{number} {unit}").trim().to_string();
            } else if let Value::Number(n) = node {
                *node = Value::String(format!("{n} {unit}"));
            }
        }
        Edit::Scale(f) => match node {
            Value::Number(n) => *node = Value::from(n.as_f64().unwrap_or(0.0) * f),
            Value::String(s) => {
                let mut parts = s.splitn(2, ' ');
                if let Some(x) = parts.next().and_then(|x| x.parse::<f64>().ok()) {
                    *s = format!("{} {}", x * f, parts.next().unwrap_or(""));
                }
            }
            _ => {}
        },
        Edit::Delete => unreachable!(),
    }
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        Just(0.0),
        Just(-1.0),
        Just(f64::MIN_POSITIVE),
        Just(1e300),
        Just(f64::NAN),
        Just(f64::INFINITY),
        -1e3..1e3_f64,
    ]
}

fn unit() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("MPa"),
        Just("mm"),
        Just("m"),
        Just("s"),
        Just("kg/(m^3 s)"),
        Just("m^2"),
        Just("GPa/m"),
        Just("Pa s"),
        Just("kg"),
        Just(""),
        Just("MPa MPa"),
        Just("m^"),
        Just("(m"),
        Just("/s"),
        Just("infinite"),
        Just("µm"),
    ]
    .prop_map(str::to_string)
}

fn value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        number().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<bool>().prop_map(Value::Bool),
        Just(Value::Null),
        (number(), unit()).prop_map(|(x, u)| Value::String(format!("{x} {u}"))),
        "[a-z_.\\[\\]0-9 ]{0,12}".prop_map(Value::String),
    ];
    leaf.prop_recursive(2, 8, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..3).prop_map(Value::Sequence),
            prop::collection::vec(("[a-z_.]{1,8}", inner), 0..3).prop_map(|kv| {
                Value::Mapping(kv.into_iter().map(|(k, v)| (Value::String(k), v)).collect::<Mapping>())
            }),
        ]
    })
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        2 => Just(Edit::Delete),
        3 => value().prop_map(Edit::Replace),
        2 => unit().prop_map(Edit::Unit),
        2 => prop_oneof![Just(0.0), Just(-1.0), Just(1e-9), Just(1e9), Just(f64::NAN), 0.1..10.0_f64]
            .prop_map(Edit::Scale),
    ]
}

fn config() -> ProptestConfig {
    let cases = std::env::var("BENTOFRAC_PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(256);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    /// Up to four edits of a bundled study's tree (each at a node chosen by the selector).
    #[test]
    fn an_edited_study_loads_or_is_rejected(
        seed in any::<prop::sample::Index>(),
        edits in prop::collection::vec((any::<prop::sample::Index>(), edit()), 1..5),
    ) {
        let seeds = seeds();
        let text = &seeds[seed.index(seeds.len())];
        let mut tree: Value = serde_yaml::from_str(text).unwrap();
        let profile = tree
            .get("profiles")
            .and_then(Value::as_mapping)
            .and_then(|m| m.keys().next())
            .and_then(Value::as_str)
            .map(str::to_string);
        for (at, e) in &edits {
            let mut paths = Vec::new();
            node_paths(&tree, &mut Vec::new(), &mut paths);
            apply(&mut tree, &paths[at.index(paths.len())], e);
        }
        let yaml = serde_yaml::to_string(&tree).unwrap();
        load_bytes(yaml.as_bytes(), profile.as_deref());
    }

    /// A bundled study's text cut short or with bytes spliced in.
    #[test]
    fn a_damaged_study_file_loads_or_is_rejected(
        seed in any::<prop::sample::Index>(),
        at in any::<prop::sample::Index>(),
        cut in any::<bool>(),
        insert in prop::collection::vec(any::<u8>(), 0..16),
    ) {
        let seeds = seeds();
        let mut bytes = seeds[seed.index(seeds.len())].clone().into_bytes();
        let at = at.index(bytes.len() + 1);
        if cut {
            bytes.truncate(at);
        }
        bytes.splice(at.min(bytes.len())..at.min(bytes.len()), insert);
        load_bytes(&bytes, Some("ci"));
    }

    /// Arbitrary bytes.
    #[test]
    fn arbitrary_bytes_load_or_are_rejected(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        load_bytes(&bytes, None);
    }
}

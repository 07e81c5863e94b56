//! Fuzzing the scene parser (proptest): random bytes, random TOML documents made
//! of the real scene keys (`sdpd_cli::keys`) with random values of random types,
//! mutations of valid scenes, and random `--set` strings. `scenefile::parse` and
//! `setup::resolve` must return a scene or a bad-input failure (exit code 2) whose
//! one-line message names a key; never panic. Sizes stay bounded: `resolve` runs
//! with a 16 MiB memory limit, so no case allocates more.
//!
//! 256 cases per property by default; `SDPD_FUZZ_CASES=N` raises it
//! (`tests/ci/suite-stability.sh` runs a larger budget; docs/stability.md).

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use sdpd_cli::error::{Code, Failure};
use sdpd_cli::keys::KEYS;
use sdpd_cli::render::to_toml;
use sdpd_cli::scenefile::{self, Spec, parse_set};
use toml::Value;

/// Memory limit of `resolve` in the fuzzing.
const LIMIT: u64 = 16 << 20;

fn cases() -> u32 {
    std::env::var("SDPD_FUZZ_CASES")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or(256)
}

fn config() -> Config {
    Config {
        cases: cases(),
        failure_persistence: Some(Box::new(FileFailurePersistence::SourceParallel(
            "proptest-regressions",
        ))),
        ..Config::default()
    }
}

/// Small built-in scenes to mutate (2D and 3D, chains, body forces).
const BASES: [&str; 5] = ["golden", "default", "rpf-2d", "melt-2d", "chain-3d"];

fn base_text(i: usize) -> String {
    to_toml(&Spec::from_preset(
        sdpd::preset::find(BASES[i % BASES.len()]).unwrap(),
    ))
}

/// Whether `msg` has `key` as a whole word (not inside a longer word or path).
fn names(msg: &str, key: &str) -> bool {
    if key.is_empty() {
        return false;
    }
    let word = |c: char| c.is_alphanumeric() || c == '_' || c == '-';
    msg.match_indices(key).any(|(i, _)| {
        let before = msg[..i].chars().next_back();
        let after = msg[i + key.len()..].chars().next();
        !before.is_some_and(|c| word(c) || c == '.') && !after.is_some_and(|c| word(c) || c == '.')
    })
}

/// What a failure must look like: exit code 2, one line, starting with the
/// scene's origin, and (unless the text is not TOML at all) naming a key of the
/// scene file or the unknown one at fault.
fn check_failure(
    f: &Failure,
    origin: &str,
    toml_ok: bool,
    extra: &[String],
) -> Result<(), TestCaseError> {
    prop_assert_eq!(f.code, Code::Input, "{}", f.msg);
    prop_assert!(!f.msg.contains('\n'), "{}", f.msg);
    prop_assert!(f.msg.starts_with(origin), "{}", f.msg);
    if toml_ok {
        let named =
            KEYS.iter().any(|k| names(&f.msg, k.path)) || extra.iter().any(|e| names(&f.msg, e));
        prop_assert!(named, "names no key: {}", f.msg);
    }
    Ok(())
}

/// Parse and resolve; check the outcome.
fn outcome(
    origin: &str,
    text: &str,
    sets: &[(String, Value)],
    extra: &[String],
) -> Result<(), TestCaseError> {
    let toml_ok = text.parse::<toml::Table>().is_ok();
    match scenefile::parse(origin, text, sets) {
        Ok((mut spec, src)) => match sdpd_cli::setup::resolve_within(&mut spec, &src, LIMIT) {
            Ok(sizes) => {
                prop_assert!(sdpd_cli::setup::memory_needed(&sizes) <= LIMIT as u128);
                // A scene that resolves prints and parses back.
                let printed = to_toml(&spec);
                let back = scenefile::parse(origin, &printed, &[]);
                prop_assert!(back.is_ok(), "{:?}\n{}", back.err(), printed);
            }
            Err(f) => check_failure(&f, origin, true, extra)?,
        },
        Err(f) => check_failure(&f, origin, toml_ok, extra)?,
    }
    Ok(())
}

fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            0.0,
            1e-300,
            1e300,
            f64::MIN_POSITIVE,
            f64::MAX,
            0.5,
            1.0,
            2.7,
            3.0,
            0.49,
            1e-3,
        ]),
        -10.0f64..100.0,
    ]
}

fn int() -> impl Strategy<Value = i64> {
    prop_oneof![
        any::<i64>(),
        prop::sample::select(vec![
            i64::MAX,
            i64::MIN,
            u32::MAX as i64,
            u32::MAX as i64 + 1,
            u8::MAX as i64 + 1,
            0,
            1,
            2,
            3,
            -1,
        ]),
        -3i64..40,
    ]
}

/// Names the scene keys take, and others.
fn word() -> impl Strategy<Value = String> {
    prop_oneof![
        prop::sample::select(vec![
            "lucy",
            "quintic",
            "wendland-c2",
            "paper",
            "full",
            "espanol-revenga",
            "central",
            "ziggurat",
            "box-muller",
            "uniform",
            "none",
            "constant",
            "reverse-poiseuille",
            "spread",
            "packed",
            "si",
            "reduced",
            "fast",
            "balanced",
            "accurate",
            "",
            ".hidden",
            "a\nb",
        ])
        .prop_map(String::from),
        "[a-z.\\-_]{0,12}",
        any::<String>().prop_map(|s| s.chars().take(80).collect()),
    ]
}

fn scalar() -> impl Strategy<Value = Value> {
    prop_oneof![
        int().prop_map(Value::Integer),
        float().prop_map(Value::Float),
        word().prop_map(Value::String),
        any::<bool>().prop_map(Value::Boolean),
    ]
}

/// A value of a random type: scalars, arrays, tables, nested (bounded).
fn value() -> impl Strategy<Value = Value> {
    scalar().prop_recursive(3, 24, 5, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..5).prop_map(Value::Array),
            prop::collection::vec(("[a-z0-9_]{1,6}", inner), 0..4)
                .prop_map(|kv| Value::Table(kv.into_iter().collect())),
        ]
    })
}

/// A key path: a real one (sometimes with a bogus last part or prefix) or random.
fn path() -> impl Strategy<Value = String> {
    let real = prop::sample::select(KEYS.iter().map(|k| k.path).collect::<Vec<_>>());
    prop_oneof![
        6 => real.clone().prop_map(String::from),
        1 => (real.clone(), "[a-z]{1,5}").prop_map(|(p, x)| format!("{p}.{x}")),
        1 => (real, "[a-z]{1,5}").prop_map(|(p, x)| match p.split_once('.') {
            Some((t, _)) => format!("{t}.{x}"),
            None => x,
        }),
    ]
}

fn insert(t: &mut toml::Table, path: &str, v: Option<Value>) {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts.pop().unwrap_or(path);
    let mut cur = t;
    for p in parts {
        let e = cur
            .entry(p.to_string())
            .or_insert_with(|| Value::Table(toml::Table::new()));
        if !e.is_table() {
            *e = Value::Table(toml::Table::new());
        }
        cur = match e {
            Value::Table(t) => t,
            _ => return,
        };
    }
    match v {
        Some(v) => {
            cur.insert(last.to_string(), v);
        }
        None => {
            cur.remove(last);
        }
    }
}

/// The last part of each path (what an unknown-field error names).
fn names_of(paths: &[String]) -> Vec<String> {
    paths
        .iter()
        .map(|p| p.rsplit('.').next().unwrap_or(p).to_string())
        .collect()
}

/// A value of the type the key takes (so that the value checks behind the type
/// checks are reached): an integer, a float, a name, three integers for `box.n`,
/// floats for the masses, a float or three for `body.g`.
fn typed(path: &'static str) -> BoxedStrategy<Value> {
    let ty = sdpd_cli::keys::find(path).map_or("", |k| k.ty);
    match (path, ty) {
        ("box.n", _) => prop::collection::vec(prop_oneof![int(), 1i64..40], 3)
            .prop_map(|v| Value::Array(v.into_iter().map(Value::Integer).collect()))
            .boxed(),
        ("particles.masses", _) => prop::collection::vec(float(), 0..6)
            .prop_map(|v| Value::Array(v.into_iter().map(Value::Float).collect()))
            .boxed(),
        ("body.g", _) => prop_oneof![
            float().prop_map(Value::Float),
            prop::collection::vec(float(), 3)
                .prop_map(|v| Value::Array(v.into_iter().map(Value::Float).collect())),
        ]
        .boxed(),
        (_, "integer") => int().prop_map(Value::Integer).boxed(),
        (_, "float") => float().prop_map(Value::Float).boxed(),
        _ => word().prop_map(Value::String).boxed(),
    }
}

fn typed_edit() -> impl Strategy<Value = (String, Value)> {
    prop::sample::select(KEYS.iter().map(|k| k.path).collect::<Vec<_>>())
        .prop_flat_map(|p| typed(p).prop_map(move |v| (p.to_string(), v)))
}

proptest! {
    #![proptest_config(config())]

    /// Random bytes (as text, lossily): a TOML or bad-input error, never a panic.
    #[test]
    fn random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..2000)) {
        let text = String::from_utf8_lossy(&bytes);
        outcome("f.toml", &text, &[], &[])?;
    }

    /// Documents of the real keys, each present or not, with random values of
    /// random types.
    #[test]
    fn random_documents(entries in prop::collection::vec((path(), value()), 0..40)) {
        let mut t = toml::Table::new();
        for (p, v) in &entries {
            insert(&mut t, p, Some(v.clone()));
        }
        let Ok(text) = toml::to_string(&t) else { return Ok(()); };
        let paths: Vec<String> = entries.iter().map(|e| e.0.clone()).collect();
        outcome("f.toml", &text, &[], &names_of(&paths))?;
    }

    /// Valid scenes with one to four keys replaced by random values or removed.
    #[test]
    fn mutated_scenes(
        base in 0..BASES.len(),
        edits in prop::collection::vec((path(), prop::option::weighted(0.85, value())), 1..5),
    ) {
        let mut t: toml::Table = base_text(base).parse().unwrap();
        for (p, v) in &edits {
            insert(&mut t, p, v.clone());
        }
        let Ok(text) = toml::to_string(&t) else { return Ok(()); };
        let paths: Vec<String> = edits.iter().map(|e| e.0.clone()).collect();
        outcome("f.toml", &text, &[], &names_of(&paths))?;
    }

    /// Valid scenes with one to four keys set to random values of their own type.
    #[test]
    fn typed_mutations(base in 0..BASES.len(), edits in prop::collection::vec(typed_edit(), 1..5)) {
        let mut t: toml::Table = base_text(base).parse().unwrap();
        for (p, v) in &edits {
            insert(&mut t, p, Some(v.clone()));
        }
        let Ok(text) = toml::to_string(&t) else { return Ok(()); };
        outcome("f.toml", &text, &[], &[])?;
    }

    /// `--set` strings: a real key with random value text, or anything at all.
    #[test]
    fn random_sets(
        base in 0..BASES.len(),
        raw in prop::collection::vec(prop_oneof![
            3 => (path(), value()).prop_map(|(k, v)| format!("{k}={v}")),
            1 => (path(), any::<String>()).prop_map(|(k, v)| format!("{k}={}", v.chars().take(40).collect::<String>())),
            1 => any::<String>().prop_map(|s| s.chars().take(60).collect()),
        ], 1..4),
    ) {
        let mut sets = Vec::new();
        for s in &raw {
            match parse_set(s) {
                Ok(kv) => sets.push(kv),
                Err(f) => {
                    prop_assert_eq!(f.code, Code::Input);
                    prop_assert!(f.msg.starts_with("--set "), "{}", f.msg);
                    prop_assert!(!f.msg.contains('\n'), "{}", f.msg);
                }
            }
        }
        let origin = format!("preset {}", BASES[base]);
        let keys: Vec<String> = sets.iter().map(|s| s.0.clone()).collect();
        outcome(&origin, &base_text(base), &sets, &keys)?;
    }
}

//! Every key of the table of `sdpd_cli::keys` refuses a value just outside its
//! rule: exit code 2 and one line naming the key and its allowed values.

mod common;
use common::*;
use sdpd_cli::keys::KEYS;

/// The overrides that give golden a valid optional section, for its keys' tests.
fn section_base(section: &str) -> &'static [&'static str] {
    match section {
        "walls" => &[
            "particles.kinds=3",
            "particles.masses=[1.0, 1.5, 1.0]",
            "chains.count=0",
            "walls.kind=2",
            "walls.lo=3.0",
            "walls.hi=7.0",
        ],
        "shear" => &["box.n=[12, 10, 11]", "shear.gamma_dot=0.05"],
        _ => &[],
    }
}

#[test]
fn every_key_refuses_a_value_outside_its_rule() {
    let d = scratch();
    for k in KEYS {
        let bad = k.rule.bad_value().expect("a bad value");
        let set = format!("{}={bad}", k.path);
        let mut args = vec!["check", "golden", "--trial-steps", "0"];
        for base in section_base(k.section()) {
            args.extend(["--set", base]);
        }
        args.extend(["--set", &set]);
        let o = sdpd(d.path(), &args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "--set {set}: {e}");
        assert!(e.contains(k.path), "--set {set} does not name the key: {e}");
        assert!(e.contains("allowed"), "--set {set} gives no range: {e}");
        assert_eq!(e.trim().lines().count(), 1, "--set {set}: {e}");
    }
}

/// The messages of the rules of reals and integers quote the table's words.
#[test]
fn a_range_refusal_quotes_the_table() {
    let d = scratch();
    for (set, words) in [
        (
            "eos.gamma=17.0",
            "eos.gamma = 17 is out of range: allowed 1 to 16",
        ),
        ("box.jitter=0.5", "allowed 0 <= jitter < 0.5"),
        ("output.profile_slabs=100001", "allowed 1 to 100000"),
        ("dim=4", "dim = 4 is out of range: allowed 2 or 3"),
    ] {
        let o = sdpd(
            d.path(),
            &["check", "golden", "--set", set, "--trial-steps", "0"],
        );
        assert_eq!(o.status.code(), Some(2));
        assert!(stderr(&o).contains(words), "{set}: {}", stderr(&o));
    }
}

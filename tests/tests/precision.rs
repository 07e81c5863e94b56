//! The build's precision is the one its features ask for.

#[test]
fn precision_matches_features() {
    let single = cfg!(feature = "f32") || cfg!(feature = "micromath");
    assert_eq!(
        sdpd_tests::SINGLE,
        single,
        "run with --features f32 or micromath on both sdpd and sdpd-tests"
    );
}

//! The streaming block average against exact answers: exact means and block
//! bookkeeping, the standard error of independent samples, and of an AR(1) series
//! whose correlations a naive error bar would miss by a factor sqrt((1+phi)/(1-phi)).

use sdpd::noise::{NormalMethod, Stream};
use sdpd::stats::BlockAverage;

#[test]
fn the_mean_is_exact_and_blocks_stay_within_capacity() {
    let mut a = BlockAverage::<8>::new();
    assert_eq!(a.mean(), None);
    assert_eq!(a.error(), None);
    for k in 1..=1000u64 {
        a.push(k as f64);
        assert!(a.blocks() <= 8);
        assert!(a.block_len().is_power_of_two());
    }
    assert_eq!(a.count(), 1000);
    assert_eq!(a.mean(), Some(500.5));
    // 1000 samples in at most 8 full blocks: blocks of 64 or 128 samples.
    assert!(a.block_len() * a.blocks() as u64 <= 1000);
    assert!(a.block_len() * (a.blocks() as u64 + 1) > 1000 - a.block_len());
    // A linear ramp's block means step by block_len: their standard error is
    // exactly len * sqrt(nb (nb + 1) / 12) / sqrt(nb).
    let (nb, len) = (a.blocks() as f64, a.block_len() as f64);
    let want = len * (nb * (nb + 1.0) / 12.0).sqrt() / nb.sqrt();
    let got = a.error().expect("error bar");
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
}

/// Mean over `runs` seeds of the block error bar of `n` samples from `gen`.
fn mean_error(runs: u64, n: u64, mut draw: impl FnMut(&mut Stream) -> f64) -> f64 {
    let mut sum = 0.0;
    for seed in 0..runs {
        let mut s = Stream::new(seed, 7, 0, 0, 0, NormalMethod::Ziggurat);
        let mut a = BlockAverage::<64>::new();
        for _ in 0..n {
            a.push(draw(&mut s));
        }
        sum += a.error().expect("error bar");
    }
    sum / runs as f64
}

#[test]
fn independent_samples_give_sigma_over_sqrt_n() {
    let n = 1u64 << 16;
    let got = mean_error(24, n, |s| s.normal() as f64);
    let want = 1.0 / (n as f64).sqrt();
    assert!((got / want - 1.0).abs() < 0.08, "{got} vs {want}");
}

#[test]
fn an_ar1_series_gets_its_correlated_error_bar() {
    let (n, phi) = (1u64 << 17, 0.9f64);
    let mut x = 0.0f64;
    let got = mean_error(24, n, |s| {
        x = phi * x + s.normal() as f64;
        x
    });
    // Var(x) = 1/(1 - phi^2); integrated correlation (1 + phi)/(1 - phi).
    let var = 1.0 / (1.0 - phi * phi);
    let want = (var * (1.0 + phi) / (1.0 - phi) / n as f64).sqrt();
    assert!((got / want - 1.0).abs() < 0.10, "{got} vs {want}");
    // The naive error bar is sqrt(19) = 4.4 times smaller.
    assert!(got > 3.0 * (var / n as f64).sqrt());
}

//! Statistical errors of estimates that are no averages (a relaxation time
//! fitted to a correlation function, an exponent fitted to `S(k)`, a profile
//! fit): the scatter of the same estimate over independent groups of chains, or
//! over consecutive blocks in time.

use super::series::{GROUPS, scatter};
use super::{Est, Method, mean};
use std::ops::Range;

/// Consecutive blocks in time of [`split_error`] with fewer than
/// [`MIN_GROUPS`] chains.
pub const TIME_BLOCKS: usize = 4;

/// Fewest chains [`split_error`] splits into groups (with fewer, blocks in
/// time).
pub const MIN_GROUPS: usize = 4;

/// The statistical error of `value`, an estimate from `units` independent
/// tracers (chains) observed at `samples` times, with `estimate(tracers, times)`
/// the same estimate on a part of the data:
/// - with at least [`MIN_GROUPS`] tracers, tracer `i` goes to group `i % G`,
///   `G = min(GROUPS, units)`, each group is estimated over every time, and
///   `err = sd / sqrt(G)` ([`Method::Groups`]);
/// - with fewer, every tracer over [`TIME_BLOCKS`] consecutive blocks of the
///   times, `err = sd / sqrt(nb)` ([`Method::Blocks`]).
///
/// When a part gives no estimate (too short a block for the fit, say) there is
/// no error: `value` with [`Method::None`], never a fit residual.
pub fn split_error(
    value: f64,
    units: usize,
    samples: usize,
    estimate: impl Fn(&[usize], Range<usize>) -> Option<f64>,
) -> Est {
    let parts: Option<Vec<f64>> = if units >= MIN_GROUPS {
        let g = GROUPS.min(units);
        (0..g)
            .map(|k| {
                let group: Vec<usize> = (k..units).step_by(g).collect();
                estimate(&group, 0..samples)
            })
            .collect()
    } else if samples >= 2 * TIME_BLOCKS && units > 0 {
        let all: Vec<usize> = (0..units).collect();
        let len = samples / TIME_BLOCKS;
        (0..TIME_BLOCKS)
            .map(|b| estimate(&all, b * len..(b + 1) * len))
            .collect()
    } else {
        None
    };
    match parts {
        Some(p) if p.iter().all(|v| v.is_finite()) => {
            let method = if units >= MIN_GROUPS {
                Method::Groups(p.len())
            } else {
                Method::Blocks(p.len())
            };
            Est::new(value, scatter(&p), method)
        }
        _ => Est::bare(value),
    }
}

/// The mean profile of `rows[t][slab]` over the rows `r` (slabs of the first
/// row; a shorter row leaves the slabs it lacks).
pub fn mean_profile(rows: &[Vec<f64>], r: Range<usize>) -> Vec<f64> {
    let rows = &rows[r];
    let n = rows.first().map_or(0, |x| x.len());
    (0..n)
        .map(|s| {
            mean(
                &rows
                    .iter()
                    .filter_map(|x| x.get(s).copied())
                    .collect::<Vec<_>>(),
            )
        })
        .collect()
}

/// `K` numbers fitted to the time-averaged profile of `rows[t][slab]`, each
/// with its error from block averaging in time: the fit `fit` of the mean
/// profile of each of `blocks` consecutive blocks, `err = sd / sqrt(nb)`
/// ([`Method::Blocks`]). The slabs of one profile are correlated in time and
/// with each other (a slow mode of the flow moves them together), so the
/// residuals of one fit are no error. With fewer than [`TIME_BLOCKS`] rows per
/// block count, or a block whose fit fails, the values have no error
/// ([`Method::None`]). `None` when the fit of the whole fails.
pub fn block_fit<const K: usize>(
    rows: &[Vec<f64>],
    blocks: usize,
    fit: impl Fn(&[f64]) -> Option<[f64; K]>,
) -> Option<[Est; K]> {
    let whole = fit(&mean_profile(rows, 0..rows.len()))?;
    let nb = blocks.min(rows.len());
    let parts: Option<Vec<[f64; K]>> = if nb >= TIME_BLOCKS {
        let len = rows.len() / nb;
        (0..nb)
            .map(|b| fit(&mean_profile(rows, b * len..(b + 1) * len)))
            .collect()
    } else {
        None
    };
    Some(std::array::from_fn(|i| match &parts {
        Some(p) if p.iter().all(|v| v[i].is_finite()) => {
            let x: Vec<f64> = p.iter().map(|v| v[i]).collect();
            Est::new(whole[i], scatter(&x), Method::Blocks(nb))
        }
        _ => Est::bare(whole[i]),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::fit::nu_from_sk;
    use super::super::rng::Rng;
    use super::super::series::{autocorr, relaxation_time};
    use super::*;

    /// AR(1) series `x_{i+1} = a x_i + noise`, one per chain.
    fn ar1(r: &mut Rng, a: f64, chains: usize, samples: usize) -> Vec<Vec<f64>> {
        (0..chains)
            .map(|_| {
                let mut x = r.normal() / (1.0 - a * a).sqrt();
                (0..samples)
                    .map(|_| {
                        x = a * x + r.normal();
                        x
                    })
                    .collect()
            })
            .collect()
    }

    /// tau of the chains `c` over the times `t`, lags up to `lag`.
    fn tau(s: &[Vec<f64>], c: &[usize], t: Range<usize>, lag: usize) -> Option<f64> {
        let part: Vec<Vec<f64>> = c.iter().map(|&i| s[i][t.clone()].to_vec()).collect();
        relaxation_time(&autocorr(&part, lag), 1.0).map(|e| e.value)
    }

    /// Repeats of a synthetic run with a known relaxation time: the mean reported
    /// error of `tau` against the true scatter of `tau` over the repeats, and
    /// the mean of the (correlated) fit residual, over the repeats with an
    /// error; and how many had one.
    fn repeats(
        chains: usize,
        samples: usize,
        n: usize,
        seed: u64,
    ) -> (f64, f64, f64, Method, usize) {
        let (a, lag) = (0.9f64, 60);
        let mut r = Rng::new(seed);
        let (mut values, mut errs, mut fit_errs) = (Vec::new(), Vec::new(), Vec::new());
        let mut method = Method::None;
        for _ in 0..n {
            let s = ar1(&mut r, a, chains, samples);
            let whole = relaxation_time(&autocorr(&s, lag), 1.0).unwrap();
            let e = split_error(whole.value, chains, samples, |c, t| tau(&s, c, t, lag));
            values.push(e.value);
            if e.method == Method::None {
                // A part whose C never fell below 0.1: no error, never a fake one.
                continue;
            }
            errs.push(e.err);
            fit_errs.push(whole.err);
            method = e.method;
        }
        let sd = scatter(&values) * (n as f64).sqrt();
        (sd, mean(&errs), mean(&fit_errs), method, errs.len())
    }

    /// The error of a relaxation time is its statistical error: over 100
    /// repeats of AR(1) chains (`tau = -1/ln 0.9 = 9.5` samples), the error from
    /// 8 chain groups (16 chains) and from 4 time blocks (one chain) is within
    /// a factor 1.6 of the true scatter; the fit residual is far below it. At
    /// most 5 repeats have a part without a fit (and so no error).
    #[test]
    fn the_error_of_tau_is_the_scatter_over_repeats() {
        for (chains, samples, seed, want) in [
            (16, 3000, 11, Method::Groups(8)),
            (1, 8000, 12, Method::Blocks(TIME_BLOCKS)),
        ] {
            let (sd, err, fit, method, with) = repeats(chains, samples, 100, seed);
            assert_eq!(method, want);
            assert!(with >= 95, "{with} of 100 with an error");
            println!(
                "{chains} chains: {with} of 100 with an error; sd {sd:.3e}, reported {err:.3e} ({:.2}x), fit residual {fit:.3e} ({:.3}x)",
                err / sd,
                fit / sd
            );
            assert!((0.6..1.6).contains(&(err / sd)), "{err} vs {sd}");
            assert!(fit / sd < 0.5, "{fit} vs {sd}");
        }
    }

    #[test]
    fn a_part_without_an_estimate_leaves_no_error() {
        let e = split_error(2.0, 8, 100, |c, _| (c[0] != 3).then_some(2.0));
        assert_eq!(e.method, Method::None);
        assert!(e.err.is_nan() && e.value == 2.0);
        let e = split_error(2.0, 1, 5, |_, _| Some(2.0));
        assert_eq!(e.method, Method::None);
        let e = split_error(2.0, 2, 100, |_, t| Some(t.start as f64));
        assert_eq!(e.method, Method::Blocks(TIME_BLOCKS));
        assert!(e.err > 0.0);
    }

    /// `nu` from a synthetic `S(k) = k^(-1/nu)`, each chain's `S(k)` off by a
    /// factor `exp(0.3 x)` per wave number with `x` an AR(1) series in time
    /// (correlated frames): the error from chain groups is within a factor 1.6
    /// of the true scatter of `nu` over 200 repeats.
    #[test]
    fn the_error_of_nu_from_sk_is_the_scatter_over_repeats() {
        let (nu, chains, frames, a) = (0.6f64, 16, 200, 0.95f64);
        let k: Vec<f64> = (0..24)
            .map(|i| 0.1 * (0.139_762 * i as f64).exp())
            .collect();
        let (rg, b) = (8.0, 1.0);
        let mut r = Rng::new(13);
        let (mut values, mut errs) = (Vec::new(), Vec::new());
        for _ in 0..200 {
            // sk[frame][chain][k]
            let noise: Vec<Vec<Vec<f64>>> = (0..k.len())
                .map(|_| ar1(&mut r, a, chains, frames))
                .collect();
            let sk: Vec<Vec<Vec<f64>>> = (0..frames)
                .map(|f| {
                    (0..chains)
                        .map(|c| {
                            k.iter()
                                .enumerate()
                                .map(|(i, q)| {
                                    q.powf(-1.0 / nu)
                                        * (0.3 * noise[i][c][f] * (1.0 - a * a).sqrt()).exp()
                                })
                                .collect()
                        })
                        .collect()
                })
                .collect();
            let mean_sk = |c: &[usize], t: Range<usize>| -> Vec<f64> {
                (0..k.len())
                    .map(|i| {
                        let v: Vec<f64> = sk[t.clone()]
                            .iter()
                            .flat_map(|f| c.iter().map(move |&j| f[j][i]))
                            .collect();
                        mean(&v)
                    })
                    .collect()
            };
            let all: Vec<usize> = (0..chains).collect();
            let (whole, _) = nu_from_sk(&k, &mean_sk(&all, 0..frames), rg, b).unwrap();
            let e = split_error(whole.value, chains, frames, |c, t| {
                nu_from_sk(&k, &mean_sk(c, t), rg, b).map(|x| x.0.value)
            });
            assert_eq!(e.method, Method::Groups(8));
            values.push(e.value);
            errs.push(e.err);
        }
        let sd = scatter(&values) * (values.len() as f64).sqrt();
        let err = mean(&errs);
        println!(
            "nu(S(k)): sd {sd:.3e}, reported {err:.3e} ({:.2}x)",
            err / sd
        );
        assert!((mean(&values) - nu).abs() < 0.01, "{}", mean(&values));
        assert!((0.6..1.6).contains(&(err / sd)), "{err} vs {sd}");
    }
}

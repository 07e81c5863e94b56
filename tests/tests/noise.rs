//! Sample covariance of each noise variant's pair draw in the frame of `e`, against
//! the model reference (section 3), and against the matrix definitions
//! (`dW e`, `S e`, `T e`) the exact sampler replaces.

use sdpd::noise::{NoiseVariant, NormalMethod, Shape, StepKey, Stream};
use sdpd::{Real, Vec3};

const DRAWS: u32 = 1_000_000;

/// The normal methods whose deviates are exact in this build: micromath's
/// approximate `ln`, `sin` and `cos` bias Box-Muller's variance by about 8%, so
/// micromath builds must use the ziggurat (the default) or uniform deviates.
fn methods() -> Vec<NormalMethod> {
    NormalMethod::ALL
        .into_iter()
        .filter(|&m| !(sdpd::BACKEND == "micromath" && m == NormalMethod::BoxMuller))
        .collect()
}

/// An orthonormal frame whose first vector is `e`.
fn frame(e: Vec3, dim: u8) -> [Vec3; 3] {
    if dim == 2 {
        return [e, Vec3::new(-e.y, e.x, 0.0), Vec3::new(0.0, 0.0, 1.0)];
    }
    let t = if e.x.abs() < 0.9 {
        Vec3::new(1.0, 0.0, 0.0)
    } else {
        Vec3::new(0.0, 1.0, 0.0)
    };
    let u = (t - e * e.dot(&t)).normalize();
    [e, u, e.cross(&u)]
}

/// Covariance matrix in the frame of `e` of `draw(k, e)` over many keys `k`, with
/// `e` changing from draw to draw.
fn covariance(dim: u8, mut draw: impl FnMut(u32, &Vec3) -> Vec3) -> [[f64; 3]; 3] {
    let mut c = [[0.0f64; 3]; 3];
    for k in 0..DRAWS {
        let phi = 0.37 * k as Real;
        let th = 0.11 * k as Real;
        let e = if dim == 3 {
            Vec3::new(th.sin() * phi.cos(), th.sin() * phi.sin(), th.cos())
        } else {
            Vec3::new(phi.cos(), phi.sin(), 0.0)
        };
        let f = frame(e, dim);
        let x = draw(k, &e);
        let p = [
            x.dot(&f[0]) as f64,
            x.dot(&f[1]) as f64,
            x.dot(&f[2]) as f64,
        ];
        for a in 0..3 {
            for b in 0..3 {
                c[a][b] += p[a] * p[b];
            }
        }
    }
    for row in &mut c {
        for v in row.iter_mut() {
            *v /= DRAWS as f64;
        }
    }
    c
}

/// The expected diagonal in the frame of `e`, per unit `2 kT gamma dt` of each
/// variant's own friction coefficient (model reference, section 3: paper
/// `(2/3, 1/2, 1/2)` and espanol-revenga `(1, 1/2, 1/2)` per unit `A^2 = 4 kT gamma`,
/// full `(1, 1, 1)`, central one normal along `e`).
fn expected(v: NoiseVariant, dim: u8) -> [f64; 3] {
    let z = if dim == 3 { 1.0 } else { 0.0 };
    match v {
        NoiseVariant::Paper if dim == 3 => [4.0 / 3.0, 1.0, 1.0],
        NoiseVariant::Paper | NoiseVariant::Full => [1.0, 1.0, z],
        NoiseVariant::EspanolRevenga => [2.0, 1.0, z],
        NoiseVariant::Central => [1.0, 0.0, 0.0],
    }
}

fn assert_cov(c: [[f64; 3]; 3], want: [f64; 3], what: &str) {
    for a in 0..3 {
        let ok = if want[a] == 0.0 {
            c[a][a].abs() < 1e-9
        } else {
            (c[a][a] / want[a] - 1.0).abs() < 0.01
        };
        assert!(
            ok,
            "{what}: variance {a} is {}, expected {}",
            c[a][a], want[a]
        );
        for b in 0..3 {
            if a != b {
                assert!(
                    c[a][b].abs() < 0.006,
                    "{what}: covariance {a}{b} is {}",
                    c[a][b]
                );
            }
        }
    }
}

#[test]
fn pair_draws_have_the_reference_covariance() {
    for method in methods() {
        for dim in [2u8, 3] {
            for v in NoiseVariant::ALL {
                let shape = Shape::new(v, dim);
                let c = covariance(dim, |k, e| {
                    let mut s = Stream::new(11, 0, 5, k, k + 1, method);
                    shape.sample(&mut s, e)
                });
                assert_cov(c, expected(v, dim), &format!("{v:?} {dim}D {method:?}"));
            }
        }
    }
}

/// A `dim x dim` matrix of iid deviates as rows of 3-vectors (zeros beyond `dim`).
fn dw(s: &mut Stream, dim: u8) -> [Vec3; 3] {
    let mut m = [Vec3::zeros(); 3];
    for row in m.iter_mut().take(dim as usize) {
        *row = s.normal_vec(dim);
    }
    m
}

fn mat_vec(m: &[Vec3; 3], e: &Vec3) -> Vec3 {
    Vec3::new(m[0].dot(e), m[1].dot(e), m[2].dot(e))
}

#[test]
fn exact_sampler_matches_the_matrix_definitions() {
    for dim in [2u8, 3] {
        let d = dim as Real;
        // Full: dW e, covariance I (units of 2 kT gamma).
        let full = covariance(dim, |k, e| {
            let m = dw(&mut Stream::new(3, 0, 1, k, 0, NormalMethod::Ziggurat), dim);
            mat_vec(&m, e)
        });
        assert_cov(full, expected(NoiseVariant::Full, dim), "dW e");
        // S = (dW + dW^T)/2, amplitude^2 4 kT gamma: sqrt(2) S e in units of 2 kT gamma.
        let sym = |k: u32, e: &Vec3, traceless: bool| {
            let m = dw(&mut Stream::new(3, 0, 2, k, 0, NormalMethod::Ziggurat), dim);
            let mut s = [Vec3::zeros(); 3];
            for a in 0..dim as usize {
                for b in 0..dim as usize {
                    s[a][b] = 0.5 * (m[a][b] + m[b][a]);
                }
            }
            if traceless {
                let tr = (0..dim as usize).map(|a| m[a][a]).sum::<Real>() / d;
                for a in 0..dim as usize {
                    s[a][a] -= tr;
                }
            }
            mat_vec(&s, e) * (2.0 as Real).sqrt()
        };
        let er = covariance(dim, |k, e| sym(k, e, false));
        assert_cov(er, expected(NoiseVariant::EspanolRevenga, dim), "S e");
        let paper = covariance(dim, |k, e| sym(k, e, true));
        assert_cov(paper, expected(NoiseVariant::Paper, dim), "T e");
    }
}

#[test]
fn normal_methods_have_their_documented_moments() {
    // Exact normals: kurtosis 3, P(|x| > 2) = 0.04550, P(|x| > 3.5) = 4.65e-4 (the
    // ziggurat's tail path starts at 3.44). Variance-matched uniform: kurtosis 9/5,
    // nothing beyond sqrt 3.
    let n = 2_000_000u32;
    for method in methods() {
        let (mut m2, mut m4, mut over2, mut over35, mut m1) = (0.0f64, 0.0f64, 0u32, 0u32, 0.0f64);
        for k in 0..n / 2 {
            let mut s = Stream::new(99, 0, 1, k, 0, method);
            for _ in 0..2 {
                let x = s.normal() as f64;
                m1 += x;
                m2 += x * x;
                m4 += x * x * x * x;
                over2 += (x.abs() > 2.0) as u32;
                over35 += (x.abs() > 3.5) as u32;
            }
        }
        let nf = n as f64;
        let (mean, var, kurt) = (m1 / nf, m2 / nf, (m4 / nf) / (m2 / nf).powi(2));
        let (p2, p35) = (over2 as f64 / nf, over35 as f64 / nf);
        println!(
            "{method:?}: mean {mean:.4} var {var:.4} kurtosis {kurt:.3} P(>2) {p2:.5} P(>3.5) {p35:.2e}"
        );
        assert!(
            mean.abs() < 0.003 && (var - 1.0).abs() < 0.005,
            "{method:?}: mean {mean}, variance {var}"
        );
        match method {
            NormalMethod::Uniform => {
                assert!(
                    (kurt - 1.8).abs() < 0.01 && p2 == 0.0,
                    "{method:?}: kurtosis {kurt}"
                )
            }
            _ => {
                assert!((kurt - 3.0).abs() < 0.03, "{method:?}: kurtosis {kurt}");
                assert!(
                    (p2 / 0.0455 - 1.0).abs() < 0.02,
                    "{method:?}: P(|x| > 2) = {p2}"
                );
                assert!(
                    (p35 / 4.65e-4 - 1.0).abs() < 0.1,
                    "{method:?}: P(|x| > 3.5) = {p35}"
                );
            }
        }
    }
}

#[test]
fn a_vector_of_deviates_is_the_deviates_one_at_a_time() {
    // `normal_vec` tests a pair's first words together (the ziggurat's usual case);
    // it must give what drawing the deviates one by one gives and leave the stream at
    // the same place. 20,000 streams of three deviates include a few hundred words
    // that miss their ziggurat rectangle (about 1.2% of words), so both paths run.
    for m in methods() {
        for dim in [2u8, 3] {
            for b in 1..20_000u32 {
                let mut v = Stream::new(5, 0, 9, 0, b, m);
                let mut s = Stream::new(5, 0, 9, 0, b, m);
                let got = v.normal_vec(dim);
                let want = [
                    s.normal(),
                    s.normal(),
                    if dim == 3 { s.normal() } else { 0.0 },
                ];
                for a in 0..3 {
                    assert_eq!(got[a].to_bits(), want[a].to_bits(), "{m:?} {dim}D b={b}");
                }
                assert_eq!(
                    v.normal().to_bits(),
                    s.normal().to_bits(),
                    "{m:?} {dim}D b={b}: next"
                );
                // The pair loop's shortcut, which builds no stream in the usual case.
                let key = StepKey::new(5, 0, 9);
                let quick = key.normal_vec(0, b, m, dim);
                for a in 0..3 {
                    assert_eq!(quick[a].to_bits(), got[a].to_bits(), "{m:?} {dim}D b={b}");
                }
            }
        }
    }
}

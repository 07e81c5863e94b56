//! Kernel normalisation by quadrature, `W'` against a finite difference, and the
//! lattice density of Lucy `h = 2.7 dx`.

use sdpd::kernel::{Kernel, KernelKind};
use sdpd::{Real, math};

/// `∫ W dV` by composite Simpson on `[0, h]` in polar (2D) or spherical (3D)
/// coordinates, on each smooth piece separately.
fn integral(k: &Kernel, dim: u8) -> f64 {
    let h = k.support() as f64;
    // Piece boundaries: the quintic has knots at h/3 and 2h/3.
    let knots: &[f64] = match k.kind() {
        KernelKind::Quintic => &[0.0, h / 3.0, 2.0 * h / 3.0, h],
        _ => &[0.0, h],
    };
    let mut total = 0.0;
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        let n = 2000;
        let dr = (b - a) / n as f64;
        let f = |r: f64| {
            let shell = if dim == 2 {
                2.0 * std::f64::consts::PI * r
            } else {
                4.0 * std::f64::consts::PI * r * r
            };
            k.w(r as Real) as f64 * shell
        };
        let mut s = f(a) + f(b - 1e-15 * h);
        for i in 1..n {
            s += f(a + i as f64 * dr) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        total += s * dr / 3.0;
    }
    total
}

#[test]
fn every_kernel_integrates_to_one() {
    let tol = if sdpd_tests::SINGLE { 1e-5 } else { 1e-8 };
    for kind in KernelKind::ALL {
        for dim in [2u8, 3] {
            for h in [1.0, 2.7] {
                let k = Kernel::new(kind, h, dim);
                let i = integral(&k, dim);
                assert!((i - 1.0).abs() < tol, "{kind:?} {dim}D h={h}: integral {i}");
            }
        }
    }
}

#[test]
fn sqrt_f_squares_to_f() {
    // The noise amplitude uses sqrt(F) (closed form for Lucy): its square is F to
    // rounding, inside the support and at its edge, and it vanishes outside.
    let tol = if sdpd_tests::SINGLE { 1e-5 } else { 1e-13 };
    for kind in KernelKind::ALL {
        for dim in [2u8, 3] {
            let k = Kernel::new(kind, 2.7, dim);
            for i in 0..=60 {
                let r = i as Real * 0.05;
                let (s, f) = (k.sqrt_f(r), k.f(r));
                assert!(s >= 0.0, "{kind:?} {dim}D r={r}: sqrt F = {s}");
                assert!(
                    (s * s - f).abs() <= tol * k.f(0.0),
                    "{kind:?} {dim}D r={r}: sqrt(F)^2 = {}, F = {f}",
                    s * s
                );
                if r > 2.71 {
                    assert_eq!(s, 0.0);
                }
                // The pair loop takes both from one call: the same numbers, bit for bit.
                let (f2, s2) = k.f_and_sqrt_f(r);
                assert_eq!(
                    (f2.to_bits(), s2.to_bits()),
                    (f.to_bits(), s.to_bits()),
                    "{kind:?} {dim}D r={r}"
                );
            }
        }
    }
}

#[test]
fn derivative_matches_finite_difference() {
    let (step, tol) = if sdpd_tests::SINGLE {
        (1e-3, 2e-2)
    } else {
        (1e-6, 1e-6)
    };
    for kind in KernelKind::ALL {
        for dim in [2u8, 3] {
            let k = Kernel::new(kind, 2.7, dim);
            let scale = k.w(0.0) / 2.7;
            for i in 1..54 {
                let r = i as Real * 0.05;
                // Skip the quintic's knots where W''' jumps.
                if kind == KernelKind::Quintic && ((r - 0.9).abs() < 0.01 || (r - 1.8).abs() < 0.01)
                {
                    continue;
                }
                let fd = (k.w(r + step) - k.w(r - step)) / (2.0 * step);
                let dw = k.dw(r);
                assert!(
                    (fd - dw).abs() < tol * scale,
                    "{kind:?} {dim}D r={r}: W' = {dw}, finite difference {fd}"
                );
                assert!(dw <= 0.0, "{kind:?} W' must not be positive");
                assert!(k.f(r) >= 0.0);
            }
        }
    }
}

#[test]
fn lucy_lattice_density() {
    // Sum of W over a cubic lattice of spacing 1 within h = 2.7, self included.
    let k = Kernel::new(KernelKind::Lucy, 2.7, 3);
    let mut d: Real = 0.0;
    let mut neighbours = 0;
    for x in -3i32..=3 {
        for y in -3i32..=3 {
            for z in -3i32..=3 {
                let r = math::sqrt((x * x + y * y + z * z) as Real);
                if r < 2.7 {
                    d += k.w(r);
                    if r > 0.0 {
                        neighbours += 1;
                    }
                }
            }
        }
    }
    assert_eq!(
        neighbours, 80,
        "the paper's 80 neighbours on a cubic lattice"
    );
    assert!(
        (d - 0.99808).abs() < 1e-5,
        "lattice density {d}, reference 0.99808"
    );
}

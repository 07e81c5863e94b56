//! The accuracy presets of `docs/tradeoffs.md` (`fast`, `balanced`, `accurate`),
//! nameable in a scene file as `accuracy = "NAME"`. A preset fills the run-time
//! choices the scene leaves unset (normal method, time step as a fraction of the
//! binding limit, noise variant, kernel and support); keys the scene gives win. Its
//! precision and maths backend are build features, so they can only be checked
//! against this binary ([`Accuracy::build_warning`]).

use sdpd::kernel::KernelKind;
use sdpd::noise::{NoiseVariant, NormalMethod};
use sdpd::{BACKEND, Config, Real};

/// One accuracy preset (a row of the table in `docs/tradeoffs.md`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accuracy {
    /// Name in scene files.
    pub name: &'static str,
    /// `"f32"` or `"f64"` (a build feature).
    pub precision: &'static str,
    /// `"libm"` or `"micromath"` (a build feature).
    pub maths: &'static str,
    /// Normal deviates.
    pub normals: NormalMethod,
    /// Noise variant (used when the scene gives none).
    pub noise: NoiseVariant,
    /// Kernel (used when the scene gives none).
    pub kernel: KernelKind,
    /// Kernel support in lattice spacings (used with the preset's kernel when the
    /// scene gives no support).
    pub support_dx: Real,
    /// Time step as a fraction of the binding limit at the start.
    pub dt_fraction: Real,
}

/// The presets, from the fastest to the most accurate.
pub const PRESETS: [Accuracy; 3] = [
    Accuracy {
        name: "fast",
        precision: "f32",
        maths: "micromath",
        normals: NormalMethod::Uniform,
        noise: NoiseVariant::EspanolRevenga,
        kernel: KernelKind::Lucy,
        support_dx: 2.7,
        dt_fraction: 1.0,
    },
    Accuracy {
        name: "balanced",
        precision: "f32",
        maths: "libm",
        normals: NormalMethod::Ziggurat,
        noise: NoiseVariant::EspanolRevenga,
        kernel: KernelKind::Lucy,
        support_dx: 2.7,
        dt_fraction: 0.5,
    },
    Accuracy {
        name: "accurate",
        precision: "f64",
        maths: "libm",
        normals: NormalMethod::Ziggurat,
        noise: NoiseVariant::EspanolRevenga,
        kernel: KernelKind::Lucy,
        support_dx: 2.7,
        dt_fraction: 0.25,
    },
];

/// The preset of a name.
pub fn find(name: &str) -> Option<&'static Accuracy> {
    PRESETS.iter().find(|p| p.name == name)
}

/// The precision of this binary: `"f32"` or `"f64"`.
pub fn build_precision() -> &'static str {
    if core::mem::size_of::<Real>() == 4 {
        "f32"
    } else {
        "f64"
    }
}

/// The maths backend of this binary: `"micromath"` or `"libm"`.
pub fn build_maths() -> &'static str {
    if BACKEND == "micromath" {
        "micromath"
    } else {
        "libm"
    }
}

impl Accuracy {
    /// The cargo features that build this preset's precision and maths backend.
    pub fn features(&self) -> &'static str {
        match (self.precision, self.maths) {
            (_, "micromath") => "--features micromath",
            ("f32", _) => "--features f32",
            _ => "no precision features (neither f32 nor micromath)",
        }
    }

    /// Whether this binary has the preset's precision and maths backend.
    pub fn matches_build(&self) -> bool {
        self.precision == build_precision() && self.maths == build_maths()
    }

    /// A warning when this binary does not have the preset's precision and maths
    /// backend, naming the features to build with.
    pub fn build_warning(&self) -> Option<String> {
        if self.matches_build() {
            return None;
        }
        Some(format!(
            "accuracy = \"{}\" wants an {} + {} build but this binary is {} + {}: build it with `cargo build --release -p sdpd-cli {}`",
            self.name,
            self.precision,
            self.maths,
            build_precision(),
            build_maths(),
            self.features()
        ))
    }

    /// One line: `f32 + micromath, uniform normals, espanol-revenga, lucy 2.7 dx, dt
    /// 1 of the binding limit`.
    pub fn describe(&self) -> String {
        format!(
            "{} + {}, {} normals, {}, {} {} dx, dt {} of the binding limit",
            self.precision,
            self.maths,
            self.normals.name(),
            self.noise.name(),
            self.kernel.name(),
            self.support_dx,
            self.dt_fraction
        )
    }
}

/// Where a scene departs from its preset (keys given in the file win): one item per
/// choice, `noise.normals = "ziggurat" (preset "uniform")`. `dt_of_binding` is the
/// scene's `dt` over the binding limit at the start.
pub fn departures(a: &Accuracy, c: &Config, dt_of_binding: f64) -> Vec<String> {
    let mut v = Vec::new();
    if c.normals != a.normals {
        v.push(format!(
            "noise.normals = \"{}\" (preset \"{}\")",
            c.normals.name(),
            a.normals.name()
        ));
    }
    if c.noise != a.noise {
        v.push(format!(
            "noise.variant = \"{}\" (preset \"{}\")",
            c.noise.name(),
            a.noise.name()
        ));
    }
    if c.kernel != a.kernel {
        v.push(format!(
            "kernel.kind = \"{}\" (preset \"{}\")",
            c.kernel.name(),
            a.kernel.name()
        ));
    }
    let h = a.support_dx as f64 * c.dx as f64;
    if (c.support as f64 - h).abs() > 1e-6 * h {
        v.push(format!(
            "kernel.support = {} (preset {} dx = {})",
            crate::number::real(c.support),
            a.support_dx,
            crate::number::short(h)
        ));
    }
    let f = a.dt_fraction as f64;
    if (dt_of_binding - f).abs() > 1e-6 * f {
        v.push(format!(
            "dt = {dt_of_binding:.3} of the binding limit (preset {f})"
        ));
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found() {
        for p in &PRESETS {
            assert_eq!(find(p.name), Some(p));
        }
        assert_eq!(find("turbo"), None);
    }

    #[test]
    fn exactly_one_preset_matches_this_build() {
        let n = PRESETS.iter().filter(|p| p.matches_build()).count();
        assert_eq!(n, 1);
        for p in &PRESETS {
            assert_eq!(p.build_warning().is_none(), p.matches_build());
            if let Some(w) = p.build_warning() {
                assert!(w.contains(p.features()), "{w}");
            }
        }
    }
}

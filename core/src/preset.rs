//! Built-in scenes: the default scene, the scenes of the paper, and small scenes for
//! the browser. Every frontend (CLI, browser, Cortex-M) builds the same scene from
//! these definitions; the CLI prints each as an editable scene file.

use crate::Real;
use crate::eos::Eos;
use crate::fene::Fene;
use crate::kernel::KernelKind;
use crate::noise::{NoiseVariant, NormalMethod};
use crate::params::{BodyForce, Config, LeesEdwards, MAX_KINDS, Walls};
use crate::scene::{Lattice, Placement};

/// Physical units of a scene (informational: the core is unit-agnostic).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    /// SI: metres, kilograms, seconds.
    Si,
    /// Reduced: `dx = m = kT = rho0 = 1`.
    Reduced,
}

impl Units {
    /// Name used in scene files.
    pub const fn name(self) -> &'static str {
        match self {
            Units::Si => "si",
            Units::Reduced => "reduced",
        }
    }
}

/// A complete scene: model parameters, lattice, and run length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene {
    /// Short name (`sdpd run NAME`).
    pub name: &'static str,
    /// One line that says what the scene shows.
    pub about: &'static str,
    /// Units of every number.
    pub units: Units,
    /// Model parameters (box lengths are `lattice.n * dx`).
    pub config: Config,
    /// Particles and chains.
    pub lattice: Lattice,
    /// Steps of a run.
    pub steps: u64,
}

const fn lattice(n: [u32; 3], dx: Real, chains: u32, beads: u32, placement: Placement) -> Lattice {
    Lattice {
        n,
        dx,
        jitter: 0.05,
        solvent_kind: 0,
        bead_kind: 1,
        chains,
        beads,
        placement,
    }
}

impl Config {
    /// The reduced-unit single-chain set of the model reference (dx = m = kT = rho0
    /// = 1, `eta = 5`, `c = 10`, Lucy `h = 2.7`, `R0 = 1.4`, `k = 50 kT/R0^2`,
    /// `dt = 0.015`, below the sound limit with thermal speeds) in a 3D box of `n`
    /// lattice sites per side.
    pub fn reduced(n: u32) -> Self {
        reduced(3, [n, n, n], BodyForce::None, 2.7)
    }
}

/// Reduced-unit parameters (model reference, section 7) for a lattice `n` in `dim`
/// dimensions.
pub(crate) const fn reduced(dim: u8, n: [u32; 3], body: BodyForce, support: Real) -> Config {
    let gamma = 7.0;
    let p0 = 1.0 * 10.0 * 10.0 / gamma;
    Config {
        dim,
        box_len: [n[0] as Real, n[1] as Real, n[2] as Real],
        dx: 1.0,
        kernel: KernelKind::Lucy,
        support,
        eos: Eos {
            p0,
            rho0: 1.0,
            gamma,
            b: -p0,
        },
        eta: 5.0,
        kt: 1.0,
        noise: NoiseVariant::EspanolRevenga,
        normals: NormalMethod::Ziggurat,
        body,
        fene: Fene {
            k: 50.0 / (1.4 * 1.4),
            r0: 1.4,
        },
        kinds: 2,
        masses: [1.0; MAX_KINDS],
        // 0.25 dx / (c + |v|max) with thermal speeds up to ~4 sqrt(kT/m): 0.018.
        dt: 0.015,
        lambda: 0.5,
        seed: 1,
        walls: None,
        shear: None,
    }
}

/// The paper's Table 2 in SI units for a lattice `n`.
const fn table2(n: [u32; 3], body: BodyForce) -> Config {
    let dx = 2.5e-5;
    let rho0 = 1000.0;
    let c = 0.3;
    let gamma = 7.0;
    let p0 = rho0 * c * c / gamma;
    let m = rho0 * dx * dx * dx;
    Config {
        dim: 3,
        box_len: [n[0] as Real * dx, n[1] as Real * dx, n[2] as Real * dx],
        dx,
        kernel: KernelKind::Lucy,
        support: 2.7 * dx,
        eos: Eos {
            p0,
            rho0,
            gamma,
            b: -p0,
        },
        eta: 0.015,
        kt: 1.38e-14,
        noise: NoiseVariant::EspanolRevenga,
        normals: NormalMethod::Ziggurat,
        body,
        fene: Fene {
            k: 5.3e-4,
            r0: 1.4 * dx,
        },
        kinds: 2,
        masses: [m; MAX_KINDS],
        dt: 5.2e-6,
        lambda: 0.5,
        seed: 1,
        walls: None,
        shear: None,
    }
}

const RPF_BOX: [u32; 3] = [29, 73, 15];
const RPF_G: BodyForce = BodyForce::ReversePoiseuille { g: 6.12 };

/// Every built-in scene; the first is the default.
pub const PRESETS: [Scene; 15] = [
    Scene {
        name: "default",
        about: "2D polymer solution (24 chains of 12 beads) in reverse-Poiseuille flow, reduced units",
        units: Units::Reduced,
        config: reduced(
            2,
            [32, 64, 1],
            BodyForce::ReversePoiseuille { g: 0.03 },
            2.7,
        ),
        lattice: lattice([32, 64, 1], 1.0, 24, 12, Placement::Spread),
        steps: 4000,
    },
    Scene {
        name: "rpf-2d",
        about: "2D reverse-Poiseuille polymer solution for the browser (16 chains of 10 beads)",
        units: Units::Reduced,
        config: reduced(
            2,
            [24, 48, 1],
            BodyForce::ReversePoiseuille { g: 0.05 },
            2.7,
        ),
        lattice: lattice([24, 48, 1], 1.0, 16, 10, Placement::Spread),
        steps: 2000,
    },
    Scene {
        name: "chain-3d",
        about: "one 3D chain of 16 beads tumbling in solvent, 14^3 box, reduced units",
        units: Units::Reduced,
        config: reduced(3, [14, 14, 14], BodyForce::None, 2.7),
        lattice: lattice([14, 14, 14], 1.0, 1, 16, Placement::Spread),
        steps: 2000,
    },
    Scene {
        name: "melt-2d",
        about: "2D melt of 10-bead chains filling a 30 x 30 box, reduced units",
        units: Units::Reduced,
        config: reduced(2, [30, 30, 1], BodyForce::None, 2.7),
        lattice: lattice([30, 30, 1], 1.0, 90, 10, Placement::Packed),
        steps: 2000,
    },
    Scene {
        name: "single-chain",
        about: "paper section 3: one chain of 20 beads in a 44^3 box, FENE R0 = 3 dx, k = 20 kT/R0^2 (set chains.beads for N = 5..100)",
        units: Units::Reduced,
        config: {
            let mut c = reduced(3, [44, 44, 44], BodyForce::None, 2.7);
            // The reference set's 0.025 exceeds the sound limit once thermal speeds
            // count: the fastest of 85,184 Maxwell speeds is ~5.4 sqrt(kT/m), so
            // 0.25 dx / (c + |v|max) ~ 0.016; 0.015 as the other reduced presets.
            c.dt = 0.015;
            // The bond chosen by the measured criterion of docs/paper.md ("the chain
            // model"): safe at this dt over 10^5 steps (largest bond 0.86 R0) with the
            // mean bond closest to dx (1.055 dx) of the scan.
            c.fene = Fene {
                k: 20.0 / (3.0 * 3.0),
                r0: 3.0,
            };
            c
        },
        lattice: lattice([44, 44, 44], 1.0, 1, 20, Placement::Spread),
        steps: 100_000,
    },
    Scene {
        name: "rpf-solvent",
        about: "paper section 4: pure solvent in reverse-Poiseuille flow, Table 2, 29 x 73 x 15",
        units: Units::Si,
        config: table2(RPF_BOX, RPF_G),
        lattice: lattice(RPF_BOX, 2.5e-5, 0, 0, Placement::Packed),
        steps: 1_000_000,
    },
    Scene {
        name: "melt-n2",
        about: "paper section 4: melt of dimers (N = 2) in reverse-Poiseuille flow, Table 2",
        units: Units::Si,
        config: table2(RPF_BOX, RPF_G),
        // 31755 sites: 15877 dimers, one solvent particle left over.
        lattice: lattice(RPF_BOX, 2.5e-5, 15877, 2, Placement::Packed),
        steps: 1_000_000,
    },
    Scene {
        name: "melt-n5",
        about: "paper section 4: melt of 5-bead chains in reverse-Poiseuille flow, Table 2",
        units: Units::Si,
        config: table2(RPF_BOX, RPF_G),
        lattice: lattice(RPF_BOX, 2.5e-5, 6351, 5, Placement::Packed),
        steps: 1_000_000,
    },
    Scene {
        name: "melt-n25",
        about: "paper section 4: melt of 25-bead chains in reverse-Poiseuille flow, Table 2",
        units: Units::Si,
        config: table2(RPF_BOX, RPF_G),
        // 31755 = 25 * 1270 + 5: five solvent particles left over.
        lattice: lattice(RPF_BOX, 2.5e-5, 1270, 25, Placement::Packed),
        steps: 1_000_000,
    },
    Scene {
        name: "solution-50",
        about: "paper section 4: 50% solution of 25-bead chains in reverse-Poiseuille flow, Table 2",
        units: Units::Si,
        config: table2(RPF_BOX, RPF_G),
        lattice: lattice(RPF_BOX, 2.5e-5, 635, 25, Placement::Spread),
        steps: 1_000_000,
    },
    Scene {
        name: "golden",
        about: "small asymmetric 3D scene with noise, chains and body force: the determinism check",
        units: Units::Reduced,
        config: {
            let mut c = reduced(
                3,
                [9, 10, 11],
                BodyForce::ReversePoiseuille { g: 0.05 },
                2.7,
            );
            c.seed = 20161;
            c.masses = [1.0, 1.5, 1.0, 1.0];
            c
        },
        lattice: lattice([9, 10, 11], 1.0, 3, 7, Placement::Spread),
        steps: 200,
    },
    Scene {
        name: "channel-walls",
        about: "2D Poiseuille flow from rest between walls (32 fluid rows), body force, kT = 0, reduced units",
        units: Units::Reduced,
        config: walled(
            BodyForce::Constant(crate::Vec3::new(CHANNEL_G, 0.0, 0.0)),
            0.0,
        ),
        lattice: lattice(CHANNEL_BOX, 1.0, 0, 0, Placement::Packed),
        steps: CHANNEL_STEPS,
    },
    Scene {
        name: "couette-walls",
        about: "2D Couette flow from rest between walls (32 fluid rows), the top wall moving, kT = 0, reduced units",
        units: Units::Reduced,
        config: walled(BodyForce::None, COUETTE_U),
        lattice: lattice(CHANNEL_BOX, 1.0, 0, 0, Placement::Packed),
        steps: CHANNEL_STEPS,
    },
    Scene {
        name: "shear-solvent",
        about: "2D Lees-Edwards shear of the solvent from rest, 24 x 32, kT = 0, reduced units",
        units: Units::Reduced,
        config: {
            let mut c = reduced(2, SHEAR_BOX, BodyForce::None, 2.7);
            c.kt = 0.0;
            c.shear = Some(LeesEdwards {
                gamma_dot: SHEAR_RATE,
            });
            c
        },
        lattice: lattice(SHEAR_BOX, 1.0, 0, 0, Placement::Packed),
        steps: CHANNEL_STEPS,
    },
    Scene {
        name: "shear-solution",
        about: "Lees-Edwards shear of the 50% solution of 25-bead chains (solution-50's Table 2), 12 x 16 x 9, 34 chains",
        units: Units::Si,
        config: {
            let mut c = table2(SOLUTION_BOX, BodyForce::None);
            c.shear = Some(LeesEdwards {
                gamma_dot: SOLUTION_RATE,
            });
            c
        },
        // 1728 sites, 850 beads: 49% (spread: 50 sites per chain).
        lattice: lattice(SOLUTION_BOX, 2.5e-5, 34, 25, Placement::Spread),
        // About a minute on one core (79 steps/s measured with `sdpd check`).
        steps: 5_000,
    },
];

/// The channels of `channel-walls` and `couette-walls`: 16 x 38 sites, 3 wall rows
/// on each side (3 >= h = 2.7), 32 fluid rows.
const CHANNEL_BOX: [u32; 3] = [16, 38, 1];
/// Rows of each wall.
const WALL_ROWS: Real = 3.0;
/// The channels' body force: a peak `rho g H^2 / (8 eta) = 0.51` at `H = 32`, Mach 0.05.
const CHANNEL_G: Real = 0.02;
/// The top wall's speed of `couette-walls`: Mach 0.05.
const COUETTE_U: Real = 0.5;
/// Steps of the reduced walled and sheared presets: 120 time units, about 6 decay
/// times `H^2 / (pi^2 nu)` of the slowest mode (20.7 at H = 32, nu = 5); 2 to 4 s
/// on one core.
const CHANNEL_STEPS: u64 = 8000;
/// The box of `shear-solvent`: 24 >= 4 supports along x.
const SHEAR_BOX: [u32; 3] = [24, 32, 1];
/// The shear rate of `shear-solvent`: `+-gamma_dot Ly / 2 = +-0.32`, Mach 0.03.
const SHEAR_RATE: Real = 0.02;
/// The box of `shear-solution`: 12 >= 4 supports along x, 9 >= 3 along z.
const SOLUTION_BOX: [u32; 3] = [12, 16, 9];
/// The shear rate of `shear-solution` (1/s): `gamma_dot Ly / 2 = 0.02 m/s`, Mach
/// 0.07 of `c = 0.3 m/s`; a strain of 2.6 over the 5,000 steps.
const SOLUTION_RATE: Real = 100.0;

/// The reduced set at kT = 0 in [`CHANNEL_BOX`] between walls of kind 1 at
/// `y = 3` and `y = 35`, the top one moving at `u_hi`, with velocity extrapolation.
const fn walled(body: BodyForce, u_hi: Real) -> Config {
    let mut c = reduced(2, CHANNEL_BOX, body, 2.7);
    c.kt = 0.0;
    c.walls = Some(Walls {
        kind: 1,
        lo: WALL_ROWS,
        hi: CHANNEL_BOX[1] as Real - WALL_ROWS,
        u_lo: 0.0,
        u_hi,
        extrapolate: true,
        // 20 kT/dx for kT up to 1 (the demo's temperature control): no force at
        // kT = 0, where the fluid stays on its lattice rows at dx/2 from the walls.
        repulsion: 20.0,
    });
    c
}

/// The preset called `name`.
///
/// ```
/// assert_eq!(sdpd::preset::find("default").unwrap().name, "default");
/// assert!(sdpd::preset::find("nope").is_none());
/// ```
pub fn find(name: &str) -> Option<&'static Scene> {
    PRESETS.iter().find(|s| s.name == name)
}

/// The default scene.
pub fn default_scene() -> &'static Scene {
    &PRESETS[0]
}

pub use crate::scene::SetupError;

impl Scene {
    /// Validated parameters.
    pub fn params(&self) -> Result<crate::Params, SetupError> {
        crate::Params::new(&self.config).map_err(SetupError::Param)
    }

    /// The storage the scene needs.
    pub fn sizes(&self) -> Result<crate::Sizes, SetupError> {
        let p = self.params()?;
        self.lattice.validate().map_err(SetupError::Scene)?;
        Ok(self.lattice.sizes(p.cells()))
    }

    /// Build the scene in `store` (at least [`Scene::sizes`]): lattice, chains,
    /// Maxwell velocities at `config.kt`, initial forces.
    pub fn build<'a>(&self, store: crate::View<'a>) -> Result<crate::Sim<'a>, SetupError> {
        self.lattice.build(self.params()?, store, self.config.kt)
    }
}

//! Model parameters: a plain [`Config`] validated once into [`Params`], and the
//! time-step limits of the model.

use crate::eos::Eos;
use crate::error::ParamError;
use crate::fene::Fene;
use crate::kernel::{Kernel, KernelKind};
use crate::noise::{NoiseVariant, NormalMethod};
use crate::{Real, Vec3, math};

/// Most particle kinds a simulation can have (solvent, beads, and two spare).
pub const MAX_KINDS: usize = 4;

/// An external acceleration `g`; each particle feels the force `m g`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BodyForce {
    /// No body force (and no work spent on one).
    None,
    /// The same acceleration everywhere.
    Constant(Vec3),
    /// Reverse Poiseuille flow (paper Eq. 17): `+g x` for `y < Ly/2`, `-g x` above.
    ReversePoiseuille {
        /// Acceleration magnitude `g`.
        g: Real,
    },
}

/// Planar walls normal to y (x and z stay periodic): the particles of kind `kind`
/// are frozen wall particles. They feel no force (their `1/m` is zero), keep their
/// velocity and move with it; the fluid lies between the wall surfaces `lo <= y <
/// hi`, the bottom wall below `lo`, the top wall at and above `hi` (the two walls
/// touch across the periodic boundary of y). Fluid-wall pairs take the pressure,
/// friction and noise of any pair, with the wall particle's velocity; the wall
/// particles' summation densities include their neighbours, fluid and wall alike.
/// Fluid particles start between the surfaces and fluctuate across them; one that
/// passes the first row of wall particles (`lo - dx/2` or `hi + dx/2`) in a step is
/// reflected back (`v_y -> -v_y`) and counted ([`crate::Sim::wall_reflections`]):
/// a safety net a proper scene never uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walls {
    /// Kind of the wall particles, below [`Config::kinds`].
    pub kind: u8,
    /// The bottom wall's surface (`y`), at least one support above 0.
    pub lo: Real,
    /// The top wall's surface (`y`), at least one support below `Ly`.
    pub hi: Real,
    /// Velocity of the bottom wall along x (Couette flows).
    pub u_lo: Real,
    /// Velocity of the top wall along x.
    pub u_hi: Real,
    /// Extrapolate the fluid's velocity into the wall in fluid-wall friction
    /// (Morris, Fox & Zhu 1997), which moves the no-slip plane onto the surface;
    /// without it the plane lies about half a lattice spacing inside the wall.
    pub extrapolate: bool,
    /// Strength `A` (a force) of the walls' repulsion, 0 for none: a fluid
    /// particle closer than half a lattice spacing to a wall surface (`d < dx/2`)
    /// is pushed back along the wall's normal by `A (1 - 2 d/dx)`, the force of the
    /// potential `A dx/4 (1 - 2 d/dx)^2`, which keeps thermal particles from
    /// slipping between the wall particles. A fluid at rest on the lattice (its
    /// first row at `d = dx/2`) feels none.
    pub repulsion: Real,
}

/// Lees-Edwards shear: the periodic images above and below the box slide along x
/// at `+-gamma_dot Ly`, so the steady flow is `v_x = gamma_dot (y - y0)` with no wall.
/// The image above is displaced by `delta(t) = gamma_dot Ly t` (modulo `Lx`) and moves
/// at `+gamma_dot Ly`; a particle leaving through the top re-enters at the bottom
/// displaced by `-delta` with `v_x - gamma_dot Ly`, and pairs across the boundary see
/// the image's position and velocity ([`crate::cells::Shearing`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeesEdwards {
    /// Shear rate `gamma_dot` (velocity along x, gradient along y).
    pub gamma_dot: Real,
}

/// Everything that defines the model, as plain data. Validate with [`Params::new`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Dimension, 2 or 3.
    pub dim: u8,
    /// Periodic box lengths (z ignored in 2D).
    pub box_len: [Real; 3],
    /// Lattice spacing `dx`, which sets the time-step limits.
    pub dx: Real,
    /// Kernel.
    pub kernel: KernelKind,
    /// Kernel support radius `h` (for the quintic, `3 h_s`).
    pub support: Real,
    /// Equation of state.
    pub eos: Eos,
    /// Shear viscosity `eta`.
    pub eta: Real,
    /// Thermal energy `kT`; 0 switches the noise off entirely.
    pub kt: Real,
    /// Noise scheme (also selects its friction).
    pub noise: NoiseVariant,
    /// Normal deviates.
    pub normals: NormalMethod,
    /// Body force.
    pub body: BodyForce,
    /// FENE bonds.
    pub fene: Fene,
    /// Number of particle kinds in use, `1..=MAX_KINDS`.
    pub kinds: u8,
    /// Mass of each kind (entries at and beyond `kinds` are ignored).
    pub masses: [Real; MAX_KINDS],
    /// Time step.
    pub dt: Real,
    /// Groot-Warren `lambda` of the velocity predictor, `0..=1` (0.5: velocity Verlet).
    pub lambda: Real,
    /// Seed of every random stream.
    pub seed: u64,
    /// Planar walls, or none (a fully periodic box).
    pub walls: Option<Walls>,
    /// Lees-Edwards shear, or none.
    pub shear: Option<LeesEdwards>,
}

impl Config {
    /// Whether the scene drives a mean flow: a body force, a moving wall or
    /// Lees-Edwards shear (then the plain kinetic temperature includes the flow,
    /// and the peculiar one, [`crate::observe::peculiar_temperature`], is kT's).
    ///
    /// ```
    /// use sdpd::{BodyForce, Config, LeesEdwards};
    /// let mut c = Config::reduced(12);
    /// assert!(!c.drives_flow());
    /// c.body = BodyForce::ReversePoiseuille { g: 0.1 };
    /// assert!(c.drives_flow());
    /// c.body = BodyForce::None;
    /// c.shear = Some(LeesEdwards { gamma_dot: 0.1 });
    /// assert!(c.drives_flow());
    /// ```
    pub fn drives_flow(&self) -> bool {
        let walls_move = self.walls.is_some_and(|w| w.u_lo != 0.0 || w.u_hi != 0.0);
        !matches!(self.body, BodyForce::None) || walls_move || self.shear.is_some()
    }
}

/// Validated parameters with derived constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    cfg: Config,
    kernel: Kernel,
    inv_mass: [Real; MAX_KINDS],
}

fn check(
    ok: bool,
    field: &'static str,
    value: Real,
    allowed: &'static str,
) -> Result<(), ParamError> {
    if ok {
        Ok(())
    } else {
        Err(ParamError::range(field, value, allowed))
    }
}

fn positive(field: &'static str, v: Real) -> Result<(), ParamError> {
    check(v > 0.0 && v.is_finite(), field, v, "> 0 and finite")
}

fn non_negative(field: &'static str, v: Real) -> Result<(), ParamError> {
    check(v >= 0.0 && v.is_finite(), field, v, ">= 0 and finite")
}

/// The walls of `cfg` must be inside the box, each at least one support thick, and
/// of a kind in use.
fn check_walls(cfg: &Config, w: &Walls) -> Result<(), ParamError> {
    let ly = cfg.box_len[1];
    check(
        w.kind < cfg.kinds,
        "walls.kind",
        w.kind as Real,
        "a kind in use (below kinds)",
    )?;
    check(
        w.lo.is_finite() && w.lo >= cfg.support,
        "walls.lo",
        w.lo,
        "at least one support (the bottom wall's thickness) and finite",
    )?;
    check(
        w.hi.is_finite() && w.hi > w.lo && ly - w.hi >= cfg.support,
        "walls.hi",
        w.hi,
        "above walls.lo and at least one support below box.y",
    )?;
    check(w.u_lo.is_finite(), "walls.u_lo", w.u_lo, "finite")?;
    check(w.u_hi.is_finite(), "walls.u_hi", w.u_hi, "finite")?;
    check(
        w.repulsion.is_finite() && w.repulsion >= 0.0,
        "walls.repulsion",
        w.repulsion,
        "0 (none) or positive, finite",
    )
}

const BOX_FIELDS: [&str; 3] = ["box.x", "box.y", "box.z"];
const MASS_FIELDS: [&str; MAX_KINDS] = ["mass[0]", "mass[1]", "mass[2]", "mass[3]"];

impl Params {
    /// Validate a configuration. Each error names the field, its value and the
    /// allowed range.
    ///
    /// ```
    /// use sdpd::{Config, Params, ParamError};
    /// let mut c = Config::reduced(12);
    /// assert!(Params::new(&c).is_ok());
    /// c.eta = -1.0;
    /// assert!(matches!(Params::new(&c), Err(ParamError::OutOfRange { field: "eta", .. })));
    /// ```
    pub fn new(cfg: &Config) -> Result<Self, ParamError> {
        check(
            cfg.dim == 2 || cfg.dim == 3,
            "dim",
            cfg.dim as Real,
            "2 or 3",
        )?;
        positive("dx", cfg.dx)?;
        positive("support", cfg.support)?;
        for a in 0..cfg.dim as usize {
            positive(BOX_FIELDS[a], cfg.box_len[a])?;
            // The same count the cell grid makes: floor(L / h) cells of width >= h.
            if math::floor(cfg.box_len[a] / cfg.support) < 3.0 {
                return Err(ParamError::BoxTooSmall {
                    axis: a as u8,
                    length: cfg.box_len[a] as f64,
                    support: cfg.support as f64,
                });
            }
        }
        // Cell indices are u32: the grid must hold at most 2^32 - 1 cells.
        let mut cells: f64 = 1.0;
        for a in 0..cfg.dim as usize {
            cells *= math::floor(cfg.box_len[a] / cfg.support) as f64;
        }
        if cells >= u32::MAX as f64 {
            return Err(ParamError::range(
                "support",
                cfg.support,
                "large enough that the box holds fewer than 2^32 cells of the support",
            ));
        }
        positive("eos.p0", cfg.eos.p0)?;
        positive("eos.rho0", cfg.eos.rho0)?;
        check(
            cfg.eos.gamma >= 1.0 && cfg.eos.gamma <= 16.0,
            "eos.gamma",
            cfg.eos.gamma,
            "1 to 16",
        )?;
        check(cfg.eos.b.is_finite(), "eos.b", cfg.eos.b, "finite")?;
        non_negative("eta", cfg.eta)?;
        non_negative("kt", cfg.kt)?;
        non_negative("fene.k", cfg.fene.k)?;
        positive("fene.r0", cfg.fene.r0)?;
        check(
            cfg.kinds >= 1 && cfg.kinds as usize <= MAX_KINDS,
            "kinds",
            cfg.kinds as Real,
            "1 to 4",
        )?;
        let mut inv_mass = [0.0; MAX_KINDS];
        for k in 0..cfg.kinds as usize {
            positive(MASS_FIELDS[k], cfg.masses[k])?;
            inv_mass[k] = 1.0 / cfg.masses[k];
        }
        // micromath's approximate ln, sin and cos bias Box-Muller's variance by ~8%,
        // and so the temperature: the ziggurat and uniform deviates need only `sqrt`.
        if cfg!(feature = "micromath") && cfg.normals == NormalMethod::BoxMuller && cfg.kt > 0.0 {
            return Err(ParamError::Unsupported {
                field: "normals",
                value: "box-muller",
                allowed: "\"ziggurat\" or \"uniform\" in a micromath build (its approximate ln, sin and cos bias Box-Muller's variance by ~8%)",
            });
        }
        positive("dt", cfg.dt)?;
        check(
            cfg.lambda >= 0.0 && cfg.lambda <= 1.0,
            "lambda",
            cfg.lambda,
            "0 to 1",
        )?;
        match cfg.body {
            BodyForce::None => {}
            BodyForce::Constant(g) => {
                for (i, f) in ["body.gx", "body.gy", "body.gz"].into_iter().enumerate() {
                    check(g[i].is_finite(), f, g[i], "finite")?;
                }
            }
            BodyForce::ReversePoiseuille { g } => check(g.is_finite(), "body.g", g, "finite")?,
        }
        if let Some(w) = cfg.walls {
            check_walls(cfg, &w)?;
            inv_mass[w.kind as usize] = 0.0;
        }
        if let Some(le) = cfg.shear {
            check(
                le.gamma_dot.is_finite(),
                "shear.gamma_dot",
                le.gamma_dot,
                "finite",
            )?;
            check(
                cfg.walls.is_none(),
                "shear.gamma_dot",
                le.gamma_dot,
                "no shear in a scene with walls (drive it by the wall velocities)",
            )?;
            // The image row seen across the sliding boundary spans four cells along
            // x, which must be distinct.
            check(
                math::floor(cfg.box_len[0] / cfg.support) >= 4.0,
                "box.x",
                cfg.box_len[0],
                "at least 4 supports under Lees-Edwards shear",
            )?;
        }
        let mut cfg = *cfg;
        if cfg.dim == 2 {
            cfg.box_len[2] = 1.0;
        }
        let kernel = Kernel::new(cfg.kernel, cfg.support, cfg.dim);
        Ok(Params {
            cfg,
            kernel,
            inv_mass,
        })
    }

    /// The validated configuration.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// Whether fluid-wall friction extrapolates the fluid's velocity into the walls.
    pub fn extrapolates(&self) -> bool {
        matches!(self.cfg.walls, Some(w) if w.extrapolate)
    }

    /// The kernel.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// `1/m` of each kind.
    pub fn inv_mass(&self) -> &[Real; MAX_KINDS] {
        &self.inv_mass
    }

    /// The time-step limits at a largest particle speed `vmax` and a longest bond `rmax`.
    pub fn limits(&self, vmax: Real, rmax: Real) -> Limits {
        let c = &self.cfg;
        let dx = c.dx;
        let cs = c.eos.sound_speed();
        let mut mmin = c.masses[0];
        for k in 1..c.kinds as usize {
            mmin = math::min(mmin, c.masses[k]);
        }
        let g = match c.body {
            BodyForce::None => 0.0,
            BodyForce::Constant(g) => g.norm(),
            BodyForce::ReversePoiseuille { g } => math::abs(g),
        };
        let inf = Real::INFINITY;
        let fene = if c.fene.k > 0.0 && rmax > 0.0 && rmax < c.fene.r0 {
            0.1 * 2.0 * math::PI / math::sqrt(2.0 * c.fene.k_eff(rmax) / mmin)
        } else if c.fene.k > 0.0 && rmax >= c.fene.r0 {
            0.0
        } else {
            inf
        };
        Limits {
            sound: 0.25 * dx / (cs + vmax),
            viscous: if c.eta > 0.0 {
                0.125 * dx * dx * c.eos.rho0 / c.eta
            } else {
                inf
            },
            body: if g > 0.0 {
                0.25 * math::sqrt(dx / g)
            } else {
                inf
            },
            fene,
        }
    }
}

/// The stability limits of the time step (model reference, section 6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// `0.25 dx / (c + |v|max)`.
    pub sound: Real,
    /// `0.125 dx^2 rho0 / eta`.
    pub viscous: Real,
    /// `0.25 sqrt(dx / |g|)`.
    pub body: Real,
    /// `0.1 * 2 pi / sqrt(2 k_eff / m)`, `k_eff` at the longest bond.
    pub fene: Real,
}

impl Limits {
    /// Names of the limits, in the order of [`Limits::as_array`].
    pub const NAMES: [&'static str; 4] = ["sound", "viscous", "body-force", "fene"];

    /// The four limits in the order of [`Limits::NAMES`].
    pub fn as_array(&self) -> [Real; 4] {
        [self.sound, self.viscous, self.body, self.fene]
    }

    /// The smallest limit and its name.
    pub fn binding(&self) -> (&'static str, Real) {
        let a = self.as_array();
        let mut k = 0;
        for i in 1..4 {
            if a[i] < a[k] {
                k = i;
            }
        }
        (Self::NAMES[k], a[k])
    }
}

//! Observables, computed only when asked: kinetic energy, momentum and per-axis
//! kinetic temperature; density statistics; bond stretch; chain shape.
//!
//! The kinetic observables are the fluid's: wall particles ([`crate::Walls`]),
//! which move as their wall does, are left out of them.

use crate::sim::Sim;
use crate::{Real, Vec3, math};

/// Kinetic summary of the current state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinetic {
    /// `sum m v^2 / 2`.
    pub energy: Real,
    /// `sum m v`.
    pub momentum: Vec3,
    /// Per-axis kinetic temperature `sum m (v_a - u_a)^2 / (N - 1)` (energy units),
    /// `u` the centre-of-mass velocity; `N` in place of `N - 1` for one particle.
    pub temperature: [Real; 3],
    /// Total mass.
    pub mass: Real,
}

impl Kinetic {
    /// Mean of the per-axis temperatures over the `dim` axes.
    pub fn mean_temperature(&self, dim: u8) -> Real {
        let mut t = 0.0;
        for a in 0..dim as usize {
            t += self.temperature[a];
        }
        t / dim as Real
    }
}

/// Whether particle `i` belongs to the fluid (is not a wall particle).
#[inline]
fn fluid(sim: &Sim<'_>, i: usize) -> bool {
    match sim.params().config().walls {
        Some(w) => sim.kinds()[i] != w.kind,
        None => true,
    }
}

/// Kinetic energy, momentum and temperature of the fluid.
pub fn kinetic(sim: &Sim<'_>) -> Kinetic {
    let mut p = Vec3::zeros();
    let mut m = 0.0;
    let mut e = 0.0;
    let mut n = 0usize;
    for (i, v) in sim.velocities().iter().enumerate() {
        if !fluid(sim, i) {
            continue;
        }
        n += 1;
        let mi = sim.mass(i);
        p += v * mi;
        m += mi;
        e += 0.5 * mi * v.norm_squared();
    }
    let u = if m > 0.0 { p / m } else { Vec3::zeros() };
    let mut t = [0.0; 3];
    for (i, v) in sim.velocities().iter().enumerate() {
        if !fluid(sim, i) {
            continue;
        }
        let d = v - u;
        let mi = sim.mass(i);
        for a in 0..3 {
            t[a] += mi * d[a] * d[a];
        }
    }
    let dof = if n > 1 { (n - 1) as Real } else { 1.0 };
    for x in &mut t {
        *x /= dof;
    }
    Kinetic {
        energy: e,
        momentum: p,
        temperature: t,
        mass: m,
    }
}

/// Kinetic temperature of each particle kind,
/// `T_k = sum_{i of kind k} m_i |v_i - u|^2 / (dim n_k)` (energy units), `u` the
/// centre-of-mass velocity of the fluid; 0 for a kind with no particle and for
/// the walls' kind.
/// With the thermostat working near chains, the beads' `T` equals the solvent's.
///
/// ```
/// # use sdpd::{Builder, Config, Params, Particle, Store, Vec3, observe};
/// let mut cfg = Config::reduced(9); // a 9^3 box: 27 cells
/// cfg.masses[1] = 2.0;
/// let p = Params::new(&cfg).unwrap();
/// let mut store: Box<Store<2, 27, 0, 0>> = Box::new(Store::new());
/// let mut b = Builder::new(p, store.view()).unwrap();
/// let at = |id, kind, x, v| Particle { id, kind, pos: Vec3::new(x, 4.0, 4.0), vel: v };
/// // Momentum 1*(3) + 2*(-1.5) = 0: u = 0.
/// b.add_particle(at(0, 0, 1.0, Vec3::new(3.0, 0.0, 0.0))).unwrap();
/// b.add_particle(at(1, 1, 5.0, Vec3::new(-1.5, 0.0, 0.0))).unwrap();
/// let sim = b.build().unwrap();
/// let t = observe::kind_temperatures(&sim);
/// assert_eq!(t[0], 3.0); // 1 * 9 / 3
/// assert_eq!(t[1], 1.5); // 2 * 2.25 / 3
/// assert_eq!(t[2], 0.0);
/// ```
pub fn kind_temperatures(sim: &Sim<'_>) -> [Real; crate::MAX_KINDS] {
    let mut p = Vec3::zeros();
    let mut m = 0.0;
    for (i, v) in sim.velocities().iter().enumerate() {
        if !fluid(sim, i) {
            continue;
        }
        let mi = sim.mass(i);
        p += v * mi;
        m += mi;
    }
    let u = if m > 0.0 { p / m } else { Vec3::zeros() };
    let mut sum = [0.0; crate::MAX_KINDS];
    let mut count = [0u32; crate::MAX_KINDS];
    for (i, (v, &k)) in sim.velocities().iter().zip(sim.kinds()).enumerate() {
        if !fluid(sim, i) {
            continue;
        }
        let d = v - u;
        sum[k as usize] += sim.mass(i) * d.norm_squared();
        count[k as usize] += 1;
    }
    let dim = sim.params().config().dim as Real;
    let mut t = [0.0; crate::MAX_KINDS];
    for k in 0..crate::MAX_KINDS {
        if count[k] > 0 {
            t[k] = sum[k] / (dim * count[k] as Real);
        }
    }
    t
}

/// Kinetic energy and total energy `K + sum_i m_i u(m_i d_i)` with the equation of
/// state's internal energy ([`crate::eos::Eos::internal_energy`]): the total is
/// conserved at `kT = 0`, `eta = 0` up to the integrator's error.
pub fn energy(sim: &Sim<'_>) -> (Real, Real) {
    let eos = sim.params().config().eos;
    let mut k = 0.0;
    let mut u = 0.0;
    for (i, (v, &d)) in sim.velocities().iter().zip(sim.densities()).enumerate() {
        let m = sim.mass(i);
        k += 0.5 * m * v.norm_squared();
        u += m * eos.internal_energy(m * d);
    }
    (k, k + u)
}

/// Minimum, mean and maximum of the number density.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// Minimum.
    pub min: Real,
    /// Mean.
    pub mean: Real,
    /// Maximum.
    pub max: Real,
}

/// Density statistics (zeros for an empty simulation).
pub fn density(sim: &Sim<'_>) -> Spread {
    let d = sim.densities();
    if d.is_empty() {
        return Spread {
            min: 0.0,
            mean: 0.0,
            max: 0.0,
        };
    }
    let (mut lo, mut hi, mut sum) = (d[0], d[0], 0.0);
    for &x in d {
        lo = math::min(lo, x);
        hi = math::max(hi, x);
        sum += x;
    }
    Spread {
        min: lo,
        mean: sum / d.len() as Real,
        max: hi,
    }
}

/// Largest `r / R0` of any bond (0 without bonds).
pub fn max_stretch(sim: &Sim<'_>) -> Real {
    sim.max_bond_length() / sim.params().config().fene.r0
}

/// Shape of one chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainShape {
    /// Squared radius of gyration `(1/2N^2) sum_ij r_ij^2`.
    pub rg2: Real,
    /// Squared end-to-end distance `|r_N - r_1|^2`.
    pub re2: Real,
    /// Centre of mass of the chain unwrapped from its first bead (may lie outside
    /// the box; add the box shift of the first bead to follow it across periods).
    pub com: Vec3,
}

/// Visit the unwrapped bead positions of chain `c` in order: the first bead as
/// stored, each next one at its bond's minimum-image offset (across the sliding
/// boundary under shear, [`Sim::min_image`]).
pub fn for_each_unwrapped(sim: &Sim<'_>, c: usize, mut f: impl FnMut(usize, Vec3)) {
    let ch = sim.chains()[c];
    let pos = sim.positions();
    let first = ch.first as usize;
    let mut r = pos[first];
    f(0, r);
    for k in 1..ch.len as usize {
        let i = first + k;
        r += sim.min_image(pos[i] - pos[i - 1]);
        f(k, r);
    }
}

/// Visit the bead positions of chain `c` unwrapped as [`for_each_unwrapped`] does,
/// all shifted by whole box lengths so that the chain's centre of mass lies in the
/// box `[0, L)` on every axis: the chain in one piece, where it is (for drawing).
pub fn for_each_unwrapped_centred(sim: &Sim<'_>, c: usize, mut f: impl FnMut(usize, Vec3)) {
    let com = chain_shape(sim, c).com;
    let len = sim.params().config().box_len;
    let mut shift = Vec3::zeros();
    for a in 0..3 {
        shift[a] = -math::floor(com[a] / len[a]) * len[a];
    }
    for_each_unwrapped(sim, c, |k, r| f(k, r + shift));
}

/// `Rg^2`, `Re^2` and centre of mass of chain `c`.
pub fn chain_shape(sim: &Sim<'_>, c: usize) -> ChainShape {
    let n = sim.chains()[c].len as Real;
    let origin = sim.positions()[sim.chains()[c].first as usize];
    let mut sum = Vec3::zeros();
    let mut sum2 = 0.0;
    let mut last = Vec3::zeros();
    for_each_unwrapped(sim, c, |_, r| {
        let d = r - origin;
        sum += d;
        sum2 += d.norm_squared();
        last = d;
    });
    let mean = sum / n;
    ChainShape {
        rg2: math::max(sum2 / n - mean.norm_squared(), 0.0),
        re2: last.norm_squared(),
        com: origin + mean,
    }
}

/// One slab of a profile along `y`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Slab {
    /// Slab centre.
    pub y: Real,
    /// Mean `v_x` of the particles in the slab (0 when empty).
    pub vx: Real,
    /// Mean `v_y` of the particles in the slab (0 when empty).
    pub vy: Real,
    /// Mean `v_z` of the particles in the slab (0 when empty; 0 in 2D).
    pub vz: Real,
    /// Particles in the slab.
    pub count: u32,
    /// Number density of each kind (particles per unit volume; per unit area in 2D).
    pub density: [Real; crate::MAX_KINDS],
}

/// Fill `slabs` (equal widths across `[0, Ly)`) with the current profile of mean
/// velocity (`v_x`, `v_y`, `v_z`) and number density per kind.
pub fn profile(sim: &Sim<'_>, slabs: &mut [Slab]) {
    let ns = slabs.len();
    if ns == 0 {
        return;
    }
    let cfg = sim.params().config();
    let ly = cfg.box_len[1];
    let w = ly / ns as Real;
    let mut vol = cfg.box_len[0] * w;
    if cfg.dim == 3 {
        vol *= cfg.box_len[2];
    }
    for (k, s) in slabs.iter_mut().enumerate() {
        *s = Slab {
            y: (k as Real + 0.5) * w,
            ..Slab::default()
        };
    }
    for (i, (p, v)) in sim.positions().iter().zip(sim.velocities()).enumerate() {
        let mut k = (p.y / w) as usize;
        if k >= ns {
            k = ns - 1;
        }
        let s = &mut slabs[k];
        s.vx += v.x;
        s.vy += v.y;
        s.vz += v.z;
        s.count += 1;
        s.density[sim.kinds()[i] as usize] += 1.0;
    }
    for s in slabs.iter_mut() {
        if s.count > 0 {
            let n = s.count as Real;
            s.vx /= n;
            s.vy /= n;
            s.vz /= n;
        }
        for d in &mut s.density {
            *d /= vol;
        }
    }
}

/// The Irving-Kirkwood pressure tensor of one slab along `y`, in parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StressSlab {
    /// Slab centre.
    pub y: Real,
    /// Mean velocity of the particles in the slab.
    pub mean_v: Vec3,
    /// `sum m (v - u)(v - u)^T` with `u = mean_v` (kinetic part).
    pub kinetic: nalgebra::Matrix3<Real>,
    /// `sum r_ij f_ij^T` of every pair force (pressure, viscous, random, FENE), each
    /// pair shared among the slabs its segment crosses in proportion to the length
    /// of segment in each.
    pub virial: nalgebra::Matrix3<Real>,
    /// Slab volume (area in 2D).
    pub volume: Real,
    /// Particles in the slab.
    pub count: u32,
}

impl StressSlab {
    /// The stress tensor `sigma = -(kinetic + virial) / volume` (the pressure tensor
    /// with the opposite sign), so that a Newtonian shear flow has
    /// `sigma_xy = eta dv_x/dy`.
    pub fn stress(&self) -> nalgebra::Matrix3<Real> {
        -(self.kinetic + self.virial) / self.volume
    }

    /// Shear stress: the flux of x-momentum across a plane of constant y,
    /// `-(sum m u_y u_x + sum r_y f_x) / V`, which balances the body force
    /// (`d tau_xy / dy = -rho g_x`). The Morris and Español-Revenga frictions are
    /// not central, so the tensor is not symmetric and the other off-diagonal
    /// element is a different number.
    pub fn tau_xy(&self) -> Real {
        self.stress()[(1, 0)]
    }

    /// First normal-stress difference `N1 = sigma_xx - sigma_yy`.
    pub fn n1(&self) -> Real {
        let s = self.stress();
        s[(0, 0)] - s[(1, 1)]
    }

    /// Second normal-stress difference `N2 = sigma_yy - sigma_zz`.
    pub fn n2(&self) -> Real {
        let s = self.stress();
        s[(1, 1)] - s[(2, 2)]
    }
}

/// Fill `slabs` (equal widths across `[0, Ly)`) with the Irving-Kirkwood stress
/// of the current state. Pair forces are evaluated with the current velocities and
/// the current step's noise (the step itself used the predicted velocity).
pub fn stress_profile(sim: &Sim<'_>, slabs: &mut [StressSlab]) {
    let ns = slabs.len();
    if ns == 0 {
        return;
    }
    let cfg = sim.params().config();
    let w = cfg.box_len[1] / ns as Real;
    let mut vol = cfg.box_len[0] * w;
    if cfg.dim == 3 {
        vol *= cfg.box_len[2];
    }
    let slab_of = |y: Real| {
        let k = (y / w) as usize;
        if k >= ns { ns - 1 } else { k }
    };
    for (k, s) in slabs.iter_mut().enumerate() {
        *s = StressSlab {
            y: (k as Real + 0.5) * w,
            volume: vol,
            ..StressSlab::default()
        };
    }
    for (p, v) in sim.positions().iter().zip(sim.velocities()) {
        let s = &mut slabs[slab_of(p.y)];
        s.mean_v += v;
        s.count += 1;
    }
    for s in slabs.iter_mut() {
        if s.count > 0 {
            s.mean_v /= s.count as Real;
        }
    }
    for (i, (p, v)) in sim.positions().iter().zip(sim.velocities()).enumerate() {
        let s = &mut slabs[slab_of(p.y)];
        let d = v - s.mean_v;
        s.kinetic += d * d.transpose() * sim.mass(i);
    }
    let pos = sim.positions();
    let mut share = |j: usize, rij: &Vec3, fij: &Vec3| {
        let m = rij * fij.transpose();
        let y0 = pos[j].y;
        let y1 = y0 + rij.y;
        let (lo, hi) = if y0 <= y1 { (y0, y1) } else { (y1, y0) };
        if hi <= lo {
            slabs[slab_of(y0)].virial += m;
            return;
        }
        let k0 = math::floor(lo / w) as i64;
        let k1 = math::floor(hi / w) as i64;
        for k in k0..=k1 {
            let a = math::max(lo, k as Real * w);
            let b = math::min(hi, (k + 1) as Real * w);
            if b > a {
                let nsi = ns as i64;
                let idx = ((k % nsi) + nsi) % nsi;
                slabs[idx as usize].virial += m * ((b - a) / (hi - lo));
            }
        }
    };
    sim.for_each_pair_force(|_, j, rij, fij| share(j, rij, fij));
    sim.for_each_bond_force(|_, b, rab, fab| share(b, rab, fab));
}

/// Rouse modes `X_p = (1/N) sum_n cos(p pi (n - 1/2) / N) r_n` (`n = 1..N`,
/// unwrapped positions) of chain `c`, for `p = 1..=modes.len()`.
pub fn rouse_modes(sim: &Sim<'_>, c: usize, modes: &mut [Vec3]) {
    let n = sim.chains()[c].len as Real;
    modes.fill(Vec3::zeros());
    for_each_unwrapped(sim, c, |k, r| {
        for (p, x) in modes.iter_mut().enumerate() {
            let arg = (p + 1) as Real * math::PI * (k as Real + 0.5) / n;
            *x += r * (math::cos(arg) / n);
        }
    });
}

/// Single-chain structure factor `S(k) = (1/N) sum_ij sin(k r_ij)/(k r_ij)` (`i = j`
/// included) of chain `c` at each wave number in `ks`, into `out`. `scratch` must
/// hold the chain's beads; returns `false` (and leaves `out` alone) otherwise.
pub fn structure_factor(
    sim: &Sim<'_>,
    c: usize,
    ks: &[Real],
    scratch: &mut [Vec3],
    out: &mut [Real],
) -> bool {
    let n = sim.chains()[c].len as usize;
    if scratch.len() < n || out.len() < ks.len() {
        return false;
    }
    for_each_unwrapped(sim, c, |k, r| scratch[k] = r);
    for (q, o) in ks.iter().zip(out.iter_mut()) {
        let mut sum = 0.0;
        for i in 0..n {
            for j in i + 1..n {
                let x = *q * (scratch[i] - scratch[j]).norm();
                sum += if x > 0.0 { math::sin(x) / x } else { 1.0 };
            }
        }
        *o = 1.0 + 2.0 * sum / n as Real;
    }
    true
}

/// The mean flow of one slab, filled by [`peculiar_temperature`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlowSlab {
    /// Mass-weighted mean velocity of the particles in the slab (0 when empty).
    pub mean_v: Vec3,
    /// Their total mass.
    pub mass: Real,
}

/// Peculiar kinetic temperature per axis: the kinetic temperature of the
/// velocities less the local mean flow, the mean being taken over `slabs.len()`
/// equal slabs of `[0, L_axis)` along the gradient axis `axis` (1 for the
/// reverse-Poiseuille flow along `y`). On return `slabs` holds each slab's mean
/// flow, and
///
/// `T_a = sum_i m_i (v_ia - u_a(slab of i))^2 / (N - S)`
///
/// with `S` the number of non-empty slabs (each slab mean takes one degree of
/// freedom per axis; `N` when that leaves none). With one slab this is
/// [`Kinetic::temperature`]. Unlike that, a sheared or driven flow does not heat
/// it: a uniform shear `v_x = gamma y` plus thermal velocities gives back their
/// temperature (up to the shear across one slab width, `m (gamma w)^2 / 12`).
/// Zeros without particles or slabs, or for an axis above 2.
pub fn peculiar_temperature(sim: &Sim<'_>, axis: usize, slabs: &mut [FlowSlab]) -> [Real; 3] {
    let ns = slabs.len();
    if ns == 0 || sim.is_empty() || axis > 2 {
        return [0.0; 3];
    }
    let w = sim.params().config().box_len[axis] / ns as Real;
    let slab_of = |p: &Vec3| {
        let k = math::max(p[axis] / w, 0.0) as usize;
        if k >= ns { ns - 1 } else { k }
    };
    slabs.fill(FlowSlab::default());
    let mut n = 0usize;
    for (i, (x, v)) in sim.positions().iter().zip(sim.velocities()).enumerate() {
        if !fluid(sim, i) {
            continue;
        }
        n += 1;
        let s = &mut slabs[slab_of(x)];
        s.mean_v += v * sim.mass(i);
        s.mass += sim.mass(i);
    }
    let mut nonempty = 0usize;
    for s in slabs.iter_mut() {
        if s.mass > 0.0 {
            s.mean_v /= s.mass;
            nonempty += 1;
        }
    }
    let mut t = [0.0; 3];
    for (i, (x, v)) in sim.positions().iter().zip(sim.velocities()).enumerate() {
        if !fluid(sim, i) {
            continue;
        }
        let d = v - slabs[slab_of(x)].mean_v;
        for a in 0..3 {
            t[a] += sim.mass(i) * d[a] * d[a];
        }
    }
    if n == 0 {
        return [0.0; 3];
    }
    let dof = if n > nonempty { n - nonempty } else { n } as Real;
    for x in &mut t {
        *x /= dof;
    }
    t
}

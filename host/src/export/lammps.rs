//! A scene for LAMMPS (packages DPD-SMOOTH, SPH and MOLECULE): `data.lmp` (atoms,
//! kinds, masses, velocities, SPH densities, bonds), `in.lmp` (pair style
//! `sdpd/taitwater/isothermal`, FENE bonds, body force, `fix sph`, chunk-averaged
//! profiles) and `README.txt`. docs/lammps.md has the mapping table; [`check`]
//! refuses every scene whose model LAMMPS cannot express exactly.

use super::lammps_flow as flow;
use crate::error::{InputContext, Result};
use crate::scenefile::{Source, Spec};
use sdpd::kernel::KernelKind;
use sdpd::noise::NoiseVariant;
use sdpd::{BodyForce, Real, Sim};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Name of the profile file the exported run writes (read it with
/// [`crate::export::profiles::read`]).
pub const PROFILES: &str = "profiles.txt";

/// A number as LAMMPS reads it back to the same double (shortest round trip).
fn num(x: Real) -> String {
    format!("{:?}", x as f64)
}

fn quoted(s: &str) -> String {
    format!("\"{s}\"")
}

/// Refuse a scene LAMMPS cannot express exactly: one line naming the scene key, its
/// value and what LAMMPS supports.
pub fn check(spec: &Spec, src: &Source, sim: &Sim<'_>) -> Result<()> {
    let c = &spec.config;
    let pre = "cannot export to LAMMPS";
    if c.dim != 3 {
        return Err(src.bad(
            "dim",
            format!(
                "dim = {}: {pre}: sdpd/taitwater/isothermal keeps the 3D Espanol-Revenga friction 5 eta/3 and a 3D noise matrix in 2D (sdpd's 2D form is 8 eta/5): allowed dim = 3",
                c.dim
            ),
        ));
    }
    super::lammps_flow::check(c, src)?;
    if c.kernel != KernelKind::Lucy {
        return Err(src.bad(
            "kernel.kind",
            format!(
                "kernel.kind = {}: {pre}: sdpd/taitwater/isothermal has only the Lucy kernel: allowed kernel.kind = \"lucy\"",
                quoted(c.kernel.name())
            ),
        ));
    }
    if c.noise != NoiseVariant::EspanolRevenga {
        return Err(src.bad(
            "noise.variant",
            format!(
                "noise.variant = {}: {pre}: sdpd/taitwater/isothermal has only the Espanol-Revenga friction and noise: allowed noise.variant = \"espanol-revenga\"",
                quoted(c.noise.name())
            ),
        ));
    }
    if c.eos.gamma != 7.0 {
        return Err(src.bad(
            "eos.gamma",
            format!(
                "eos.gamma = {}: {pre}: the Tait equation of sdpd/taitwater/isothermal has gamma = 7: allowed eos.gamma = 7.0",
                num(c.eos.gamma)
            ),
        ));
    }
    if c.eos.b != -c.eos.p0 {
        return Err(src.bad(
            "eos.b",
            format!(
                "eos.b = {}: {pre}: sdpd/taitwater/isothermal has p = B ((rho/rho0)^7 - 1), no free background pressure: allowed eos.b = -eos.p0 = {}",
                num(c.eos.b),
                num(-c.eos.p0)
            ),
        ));
    }
    if c.kt <= 0.0 {
        return Err(src.bad(
            "fluid.kt",
            format!(
                "fluid.kt = {}: {pre}: sdpd/taitwater/isothermal requires a positive temperature (its noise cannot be switched off): allowed fluid.kt > 0",
                num(c.kt)
            ),
        ));
    }
    if c.eta <= 0.0 {
        return Err(src.bad(
            "fluid.eta",
            format!(
                "fluid.eta = {}: {pre}: sdpd/taitwater/isothermal requires a positive viscosity: allowed fluid.eta > 0",
                num(c.eta)
            ),
        ));
    }
    // Masses of the kinds actually present must be equal: LAMMPS weighs the pair
    // terms with m_i m_j / (rho_i rho_j) and sums rho_i over m_j, which equals
    // sdpd's 1/(d_i d_j) and m_i d_i only when all masses are the same.
    let mut present = [false; sdpd::MAX_KINDS];
    for &k in sim.kinds() {
        present[k as usize] = true;
    }
    let mut first: Option<(usize, Real)> = None;
    for (k, &p) in present.iter().enumerate() {
        if !p {
            continue;
        }
        let m = c.masses[k];
        match first {
            None => first = Some((k, m)),
            Some((k0, m0)) if m != m0 => {
                let masses: Vec<String> = c.masses[..c.kinds as usize]
                    .iter()
                    .map(|&x| num(x))
                    .collect();
                return Err(src.bad(
                    "particles.masses",
                    format!(
                        "particles.masses = [{}]: {pre}: kinds {k0} and {k} are both present with different masses; sdpd/taitwater/isothermal weighs pairs by m_i m_j/(rho_i rho_j), which is sdpd's model only for equal masses: allowed one mass for every kind in use",
                        masses.join(", ")
                    ),
                ));
            }
            Some(_) => {}
        }
    }
    Ok(())
}

/// The seed LAMMPS gets: positive, and small enough that LAMMPS's RanMars accepts
/// it after adding the rank count, the rank and the local atom count (<= 9e8).
fn lammps_seed(seed: u64) -> u64 {
    1 + seed % 800_000_000
}

/// Name of the dump the exported run writes (read by `sdpd import lammps`).
pub const DUMP: &str = "dump.lammpstrj";
/// Name of the thermo file the exported run writes.
pub const THERMO: &str = "thermo.txt";
/// Name of the resolved scene in the exported folder.
pub const SCENE: &str = "scene.toml";

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// Steps between the frames of the dump: every step at which the scene's trace
/// holds `/particles` (`output.frames_every`) or `/observables` (`observe_every`),
/// i.e. their greatest common divisor; the whole run when it writes neither.
pub fn dump_every(spec: &Spec) -> u64 {
    match gcd(spec.output.frames_every, spec.output.observe_every) {
        0 => spec.steps.max(1),
        k => k,
    }
}

/// Steps between profile blocks: the scene's `/profiles` cadence, or a 400th of the
/// run when the scene writes none.
fn profile_every(spec: &Spec) -> u64 {
    match spec.output.observe_every {
        0 => (spec.steps / 400).max(1),
        k => k,
    }
}

/// Write `scene.toml` (the resolved scene), `data.lmp`, `in.lmp` and `README.txt` into `dir`; returns their paths.
/// Call [`check`] first.
pub fn write(spec: &Spec, sim: &Sim<'_>, dir: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).input(format!("output folder {}", dir.display()))?;
    let files = [
        (SCENE, crate::render::to_toml(spec)),
        ("data.lmp", data_file(spec, sim)),
        ("in.lmp", input_file(spec, sim)),
        ("README.txt", super::lammps_readme::readme(spec, sim)),
    ];
    let mut out = Vec::new();
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::write(&p, text).input(format!("{}", p.display()))?;
        out.push(p);
    }
    Ok(out)
}

/// Name of the file [`write_forces`] writes.
pub const FORCES: &str = "forces.sdpd.txt";

/// Write sdpd's total force on each particle of the exported state (pair, bond and
/// body forces; `id fx fy fz` with LAMMPS atom ids, in id order) to `dir/forces.sdpd.txt`.
pub fn write_forces(sim: &Sim<'_>, dir: &Path) -> Result<PathBuf> {
    let mut rows: Vec<(u32, sdpd::Vec3)> = sim
        .ids()
        .iter()
        .zip(sim.forces())
        .map(|(&id, &f)| (id, f))
        .collect();
    rows.sort_by_key(|r| r.0);
    let mut s = String::from("# sdpd's total force on each particle at step 0: id fx fy fz\n");
    for (id, f) in rows {
        let _ = writeln!(
            s,
            "{} {} {} {}",
            id as u64 + 1,
            num(f.x),
            num(f.y),
            num(f.z)
        );
    }
    let p = dir.join(FORCES);
    std::fs::write(&p, s).input(format!("{}", p.display()))?;
    Ok(p)
}

/// Molecule id of each storage index: chain number + 1 for beads, 0 for solvent.
fn molecules(sim: &Sim<'_>) -> Vec<usize> {
    let mut mol = vec![0; sim.len()];
    for (c, ch) in sim.chains().iter().enumerate() {
        let a = ch.first as usize;
        for m in &mut mol[a..a + ch.len as usize] {
            *m = c + 1;
        }
    }
    mol
}

/// The LAMMPS data file (atom style `hybrid sph bond`).
pub fn data_file(spec: &Spec, sim: &Sim<'_>) -> String {
    let c = &spec.config;
    let mut s = String::new();
    let nb = sim.bonds().len();
    let _ = writeln!(
        s,
        "LAMMPS data file: scene {} written by sdpd {} export (units {})\n",
        spec.name,
        crate::VERSION,
        spec.units.name()
    );
    let _ = writeln!(s, "{} atoms", sim.len());
    let _ = writeln!(s, "{} atom types", c.kinds);
    if nb > 0 {
        let _ = writeln!(s, "{nb} bonds");
        let _ = writeln!(s, "1 bond types");
    }
    let _ = writeln!(s);
    for (a, name) in ["x", "y", "z"].iter().enumerate() {
        let _ = writeln!(s, "0.0 {} {name}lo {name}hi", num(c.box_len[a]));
    }
    if let Some(t) = flow::tilt_line(c) {
        let _ = writeln!(s, "{t}");
    }
    let _ = writeln!(s, "\nMasses\n");
    for k in 0..c.kinds as usize {
        let _ = writeln!(s, "{} {}", k + 1, num(c.masses[k]));
    }
    // hybrid sph bond: id type x y z | rho esph cv (sph) | molecule-ID (bond)
    let _ = writeln!(s, "\nAtoms # hybrid\n");
    let mol = molecules(sim);
    let (ids, kinds, pos, dens) = (sim.ids(), sim.kinds(), sim.positions(), sim.densities());
    for i in 0..sim.len() {
        let m = c.masses[kinds[i] as usize];
        let p = pos[i];
        let _ = writeln!(
            s,
            "{} {} {} {} {} {} 0.0 1.0 {}",
            ids[i] as u64 + 1,
            kinds[i] as u32 + 1,
            num(p.x),
            num(p.y),
            num(p.z),
            num(m * dens[i]),
            mol[i]
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for (i, v) in sim.velocities().iter().enumerate() {
        let _ = writeln!(
            s,
            "{} {} {} {}",
            ids[i] as u64 + 1,
            num(v.x),
            num(v.y),
            num(v.z)
        );
    }
    if nb > 0 {
        let _ = writeln!(s, "\nBonds\n");
        for (k, b) in sim.bonds().iter().enumerate() {
            let _ = writeln!(
                s,
                "{} 1 {} {}",
                k + 1,
                ids[b.a as usize] as u64 + 1,
                ids[b.b as usize] as u64 + 1
            );
        }
    }
    s
}

/// The mass every particle has (all present kinds have the same, see [`check`]).
fn common_mass(sim: &Sim<'_>) -> Real {
    sim.params().config().masses[sim.kinds().first().copied().unwrap_or(0) as usize]
}

/// The LAMMPS input script.
pub fn input_file(spec: &Spec, sim: &Sim<'_>) -> String {
    let c = &spec.config;
    let h = c.support;
    let rho0 = c.eos.rho0;
    let c0 = c.eos.sound_speed();
    let seed = lammps_seed(c.seed);
    let every = profile_every(spec);
    let slabs = spec.output.profile_slabs.max(1);
    let w = c.box_len[1] / slabs as Real;
    let skin = 0.3 * h;
    let m = common_mass(sim);
    let mut s = String::new();
    let mut l = |line: &str| {
        s.push_str(line);
        s.push('\n');
    };
    l(&format!(
        "# LAMMPS input: scene {} written by sdpd {} export (units {}).",
        spec.name,
        crate::VERSION,
        spec.units.name()
    ));
    l("#   mpirun -np N lmp -in in.lmp [-var steps S] [-var density cont|sum] [-var seed K]");
    l("# Needs the LAMMPS packages DPD-SMOOTH, SPH and MOLECULE (PyPI lammps has them).");
    l("# Every number is in the scene's own units: `units lj` only sets boltz = 1 (T is kT)");
    l("# and mass*velocity/force factors of 1; it does not rescale anything.");
    l("");
    l(&format!(
        "variable        steps   index {}     # the scene's steps",
        spec.steps
    ));
    l(
        "variable        density index cont   # cont: continuity drho/dt from sdpd's summation densities at t = 0",
    );
    l(
        "                                     # sum:  sph/rhosum overlay (LAMMPS sums with its quadric kernel, not Lucy)",
    );
    l(&format!(
        "variable        seed    index {seed}     # LAMMPS adds ranks, rank and local atoms"
    ));
    l(&format!(
        "variable        every   index {every}     # steps between profile blocks in {PROFILES}"
    ));
    l(&format!(
        "variable        dump    index {}     # steps between frames of {DUMP}",
        dump_every(spec)
    ));
    l("");
    l("units           lj");
    l("dimension       3");
    l("boundary        p p p");
    l("atom_style      hybrid sph bond");
    l("newton          on   # the pair noise is drawn once per pair only with newton on");
    l("read_data       data.lmp");
    flow::after_read(c, &mut l);
    l("");
    l(&format!("neighbor        {} bin", num(skin)));
    l("neigh_modify    every 1 delay 0 check yes");
    l("");
    l(&format!(
        "# sdpd: Lucy h = {}, p = p0 (rho/rho0)^7 - p0 with p0 = {}, eta = {}, kT = {},",
        num(h),
        num(c.eos.p0),
        num(c.eta),
        num(c.kt)
    ));
    l(&format!(
        "# espanol-revenga noise. LAMMPS: T eta seed; pair_coeff rho0 c0 h with B = c0^2 rho0 / 7 = p0 (c0 = {}).",
        num(c0)
    ));
    let ps = format!(
        "sdpd/taitwater/isothermal {} {} ${{seed}}",
        num(c.kt),
        num(c.eta)
    );
    let pc = format!("{} {} {}", num(rho0), num(c0), num(h));
    l("if \"${density} == sum\" then &");
    l(&format!(
        "  \"pair_style hybrid/overlay sph/rhosum 1 {ps}\" &"
    ));
    l(&format!("  \"pair_coeff * * sph/rhosum {}\" &", num(h)));
    l(&format!(
        "  \"pair_coeff * * sdpd/taitwater/isothermal {pc}\" &"
    ));
    l("else &");
    l(&format!("  \"pair_style {ps}\" &"));
    l(&format!("  \"pair_coeff * * {pc}\""));
    l("");
    if !sim.bonds().is_empty() {
        l(
            "# FENE: F = -k r / (1 - (r/R0)^2); the LJ part is off (epsilon = 0), and bonded pairs keep",
        );
        l(
            "# their SDPD pair forces (special_bonds 1 1 1: no exclusion). LAMMPS warns \"FENE bond too long\"",
        );
        l(
            "# and caps the force above sqrt(0.9) R0, where sdpd keeps the exact law and stops at R0.",
        );
        l("bond_style      fene");
        l(&format!(
            "bond_coeff      1 {} {} 0.0 {}",
            num(c.fene.k),
            num(c.fene.r0),
            num(c.fene.r0)
        ));
        l("special_bonds   lj 1.0 1.0 1.0");
        l("");
    }
    match c.body {
        BodyForce::None => {}
        BodyForce::Constant(g) => {
            l("# constant body force m g on every particle");
            l(&format!(
                "fix             sdpd_body {} addforce {} {} {}",
                flow::movers(c),
                num(g.x * m),
                num(g.y * m),
                num(g.z * m)
            ));
            l("");
        }
        BodyForce::ReversePoiseuille { g } => {
            let ly = c.box_len[1];
            let half = 0.5 * ly;
            l(
                "# reverse-Poiseuille force: +m g x for y < Ly/2, -m g x above (y wrapped into [0, Ly),",
            );
            l("# as LAMMPS wraps positions only when it rebuilds its neighbour lists)");
            l(&format!(
                "variable        sdpd_yw atom y-{}*floor(y/{})",
                num(ly),
                num(ly)
            ));
            l(&format!(
                "variable        sdpd_fx atom {}*(1-2*(v_sdpd_yw>={}))",
                num(g * m),
                num(half)
            ));
            l(&format!(
                "fix             sdpd_body {} addforce v_sdpd_fx 0.0 0.0",
                flow::movers(c)
            ));
            l("");
        }
    }
    flow::walls(c, &mut l);
    l("# velocity Verlet with the forces at v + dt a (fix sph also integrates drho/dt)");
    l("fix             sdpd_integrate all sph");
    flow::freeze(c, &mut l);
    l(&format!("timestep        {}", num(c.dt)));
    flow::shear(c, &mut l);
    l("");
    l(&format!(
        "# profiles along y: {slabs} slabs of width {} (the scene's output.profile_slabs), one block",
        num(w)
    ));
    l(
        "# of instantaneous slab averages every ${every} steps: Coord1 (slab centre), Ncount, vx (mean),",
    );
    l("# density/number (particles per volume), c_sdpd_rho (mean SPH mass density)");
    l(&flow::slabs(c, slabs));
    l("compute         sdpd_rho all property/atom rho");
    l(&format!(
        "fix             sdpd_profiles all ave/chunk 1 1 ${{every}} sdpd_slab vx density/number c_sdpd_rho file {PROFILES}"
    ));
    l("");
    outputs(&mut l);
    l("thermo_style    custom step time temp press");
    l("thermo          ${every}");
    l("run             ${steps}");
    s
}

/// The dump and the thermo file `sdpd import lammps` reads.
fn outputs(l: &mut impl FnMut(&str)) {
    l(
        "# every ${dump} steps, all atoms (unwrapped positions, velocities) for `sdpd import lammps`",
    );
    l(&format!(
        "dump            sdpd_dump all custom ${{dump}} {DUMP} id mol type xu yu zu vx vy vz"
    ));
    l("dump_modify     sdpd_dump sort id format float %.17g");
    l("");
    l("# every ${every} steps: per-axis temperature sum m (v_a - u_a)^2 / (N - 1), kinetic");
    l(&format!(
        "# energy and total momentum (sdpd's /observables formulas) into {THERMO}"
    ));
    for a in ["x", "y", "z"] {
        l(&format!("variable        sdpd_mv{a}2 atom mass*v{a}*v{a}"));
    }
    l("compute         sdpd_mv2 all reduce sum v_sdpd_mvx2 v_sdpd_mvy2 v_sdpd_mvz2");
    l("compute         sdpd_ke all ke");
    for (k, a) in ["x", "y", "z"].iter().enumerate() {
        l(&format!(
            "variable        sdpd_t{a} equal (c_sdpd_mv2[{}]-mass(all)*vcm(all,{a})^2)/(count(all)-1)",
            k + 1
        ));
        l(&format!(
            "variable        sdpd_p{a} equal mass(all)*vcm(all,{a})"
        ));
    }
    l(&format!(
        "fix             sdpd_thermo all ave/time ${{every}} 1 ${{every}} v_sdpd_tx v_sdpd_ty v_sdpd_tz c_sdpd_ke v_sdpd_px v_sdpd_py v_sdpd_pz file {THERMO} format \" %.17g\""
    ));
    l("");
}

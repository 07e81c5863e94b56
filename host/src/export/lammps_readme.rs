//! The README of a folder written by `sdpd export lammps`.

use crate::scenefile::Spec;
use sdpd::{Real, Sim};
use std::fmt::Write as _;

fn num(x: Real) -> String {
    format!("{:?}", x as f64)
}

/// The README of the exported folder.
pub fn readme(spec: &Spec, sim: &Sim<'_>) -> String {
    let c = &spec.config;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Scene {} exported for LAMMPS by sdpd {} ({} particles, {} bonds, units {}).\n",
        spec.name,
        crate::VERSION,
        sim.len(),
        sim.bonds().len(),
        spec.units.name()
    );
    s.push_str(
        "Files
  data.lmp     atoms (atom style hybrid sph bond: id type x y z rho esph cv molecule),
               masses, velocities and bonds of the state sdpd starts from; rho is
               sdpd's summation density m d_i (Lucy kernel, self term included)
  scene.toml   the resolved scene, for `sdpd import lammps`
  in.lmp       the input script
  profiles.txt written by the run: LAMMPS fix ave/chunk blocks, one per sample
               (`step chunks total`, then `chunk y count vx density rho` per slab)
  dump.lammpstrj  written by the run: every atom (id mol type xu yu zu vx vy vz)
               every ${dump} steps
  thermo.txt   written by the run: step T_x T_y T_z KE P_x P_y P_z every ${every} steps

Back to sdpd: `sdpd import lammps DIR -o TRACE.mcap` (after the run) writes the
trace `sdpd run` would, from the dump; `sdpd analyze TRACE.mcap` then reads it.

Run (LAMMPS with DPD-SMOOTH, SPH and MOLECULE; in a Python venv,
`pip install lammps==2025.7.22.4.0 mpich==5.0.2` provides lmp and mpirun, and lmp
then needs the venv's lib folder on LD_LIBRARY_PATH for libmpi.so.12):

  mpirun -np N lmp -in in.lmp
  mpirun -np N lmp -in in.lmp -var steps 100000 -var density cont -var seed 7

On a cluster, run the same line from a batch job (e.g. `srun lmp -in in.lmp` under
Slurm); LAMMPS decomposes the box over the ranks. Use OMP_NUM_THREADS=1 per rank.

Variables: steps (the scene's steps), density (cont: continuity equation from the
exported densities, the default; sum: sph/rhosum, which sums with LAMMPS's quadric
kernel, not Lucy), seed (LAMMPS's random stream), every (steps between profile
blocks and thermo rows), dump (steps between dump frames).

What differs from `sdpd run` (docs/lammps.md has the full table):
",
    );
    let _ = writeln!(
        s,
        "  - density: LAMMPS integrates drho/dt = sum_j m_j v_ij . grad W_ij (the exact time
    derivative of the summation density) from sdpd's densities at t = 0; sdpd sums
    every step. The two drift apart by the time-integration error."
    );
    let _ = writeln!(
        s,
        "  - integrator: fix sph evaluates the forces at v + dt a (Groot-Warren lambda = 1);
    this scene has time.lambda = {}.",
        num(c.lambda)
    );
    let _ = writeln!(
        s,
        "  - noise: the same Espanol-Revenga law from LAMMPS's own random numbers (per rank),
    so trajectories agree in statistics, not particle by particle."
    );
    if !sim.bonds().is_empty() {
        let _ = writeln!(
            s,
            "  - FENE: LAMMPS caps the force above sqrt(0.9) R0 with a warning; sdpd stops at R0."
        );
    }
    if c.walls.is_some() {
        let _ = writeln!(
            s,
            "  - walls: the wall particles (group sdpd_wall) keep their velocity and density law;
    LAMMPS has no safety net (sdpd reflects a fluid particle that passes the first wall
    row and counts it), so such a particle goes on into the wall in LAMMPS."
        );
    }
    if c.shear.is_some() {
        let _ = writeln!(
            s,
            "  - shear: profiles.txt bins in reduced units (Coord1 = y/Ly, a triclinic box);
    stress.txt has LAMMPS's virial pxy = sum x f_y / V, which for this pair style's
    non-central friction is about eta gamma_dot / 6, not the shear stress
    (sdpd's tau_xy = sum y f_x / V); sdpd import lammps refuses a sheared run."
        );
    }
    s
}

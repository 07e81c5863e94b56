//! `sdpd export lammps`: the files it writes, checked against the core's own build of
//! the same scene, and every refusal.

mod common;

use common::{ok, scratch, sdpd, section, stderr};
use sdpd::HeapStore;
use std::path::Path;

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).expect(name)
}

#[test]
fn chain_scene_round_trips_through_the_data_file() {
    let dir = scratch();
    let sets = [
        "--set",
        "body.kind=\"reverse-poiseuille\"",
        "--set",
        "body.g=0.05",
    ];
    let mut args = vec!["export", "lammps", "chain-3d", "-o", "lmp"];
    args.extend(sets);
    ok(dir.path(), &args);
    let out = dir.path().join("lmp");
    let data = read(&out, "data.lmp");
    let input = read(&out, "in.lmp");
    assert!(read(&out, "README.txt").contains("mpirun -np N lmp -in in.lmp"));

    // The same scene built by the core, as the CLI builds it.
    let set = |s: &str| sdpd_cli::scenefile::parse_set(s).unwrap();
    let (spec, src, sizes) =
        sdpd_cli::app::load("chain-3d", &[set(sets[1]), set(sets[3])]).unwrap();
    let mut store = HeapStore::new(sizes);
    let sim = sdpd_cli::setup::build(&spec, &src, &mut store).unwrap();
    let n = sim.len();
    let nb = sim.bonds().len();
    assert_eq!((n, nb), (14 * 14 * 14, 15));

    // Header counts, box, masses.
    assert!(data.contains(&format!("\n{n} atoms\n")), "{data:.300}");
    assert!(data.contains("\n2 atom types\n"));
    assert!(data.contains(&format!("\n{nb} bonds\n1 bond types\n")));
    for a in ["x", "y", "z"] {
        assert!(data.contains(&format!("\n0.0 14.0 {a}lo {a}hi\n")));
    }
    assert_eq!(section(&data, "Masses"), vec!["1 1.0", "2 1.0"]);

    // Atoms: id type x y z rho esph cv molecule, exactly the core's state.
    let atoms = section(&data, "Atoms");
    assert_eq!(atoms.len(), n);
    let c = sim.params().config();
    let mut beads = 0;
    for (i, line) in atoms.iter().enumerate() {
        let f: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(f.len(), 9, "{line}");
        assert_eq!(f[0].parse::<u32>().unwrap(), sim.ids()[i] + 1);
        assert_eq!(f[1].parse::<u8>().unwrap(), sim.kinds()[i] + 1);
        let p = sim.positions()[i];
        let x: Vec<f64> = f[2..5].iter().map(|s| s.parse().unwrap()).collect();
        assert_eq!(x, vec![p.x, p.y, p.z]);
        let rho: f64 = f[5].parse().unwrap();
        assert_eq!(rho, c.masses[sim.kinds()[i] as usize] * sim.densities()[i]);
        let mol: usize = f[8].parse().unwrap();
        if sim.kinds()[i] == spec.lattice.bead_kind {
            assert_eq!(mol, 1);
            beads += 1;
        } else {
            assert_eq!(mol, 0);
        }
    }
    assert_eq!(beads, 16);
    let vel = section(&data, "Velocities");
    assert_eq!(vel.len(), n);
    let v0: Vec<f64> = vel[0]
        .split_whitespace()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let v = sim.velocities()[0];
    assert_eq!(v0, vec![v.x, v.y, v.z]);
    let bonds = section(&data, "Bonds");
    assert_eq!(bonds.len(), nb);
    for (k, (line, b)) in bonds.iter().zip(sim.bonds()).enumerate() {
        let want = format!(
            "{} 1 {} {}",
            k + 1,
            sim.ids()[b.a as usize] + 1,
            sim.ids()[b.b as usize] + 1
        );
        assert_eq!(*line, want);
    }

    // Key lines of the input script.
    for line in [
        "atom_style      hybrid sph bond",
        "read_data       data.lmp",
        "  \"pair_style sdpd/taitwater/isothermal 1.0 5.0 ${seed}\" &",
        "  \"pair_coeff * * 1.0 10.0 2.7\"",
        "  \"pair_style hybrid/overlay sph/rhosum 1 sdpd/taitwater/isothermal 1.0 5.0 ${seed}\" &",
        "bond_style      fene",
        &format!("bond_coeff      1 {:?} 1.4 0.0 1.4", c.fene.k),
        "special_bonds   lj 1.0 1.0 1.0",
        "variable        sdpd_yw atom y-14.0*floor(y/14.0)",
        "variable        sdpd_fx atom 0.05*(1-2*(v_sdpd_yw>=7.0))",
        "fix             sdpd_body all addforce v_sdpd_fx 0.0 0.0",
        "fix             sdpd_integrate all sph",
        "timestep        0.015",
        "variable        steps   index 2000     # the scene's steps",
        &format!(
            "compute         sdpd_slab all chunk/atom bin/1d y 0.0 {:?} units box",
            14.0 / spec.output.profile_slabs as f64
        ),
    ] {
        assert!(
            input.lines().any(|l| l == line),
            "in.lmp lacks `{line}`:\n{input}"
        );
    }
    assert!(input.contains("ave/chunk 1 1 ${every} sdpd_slab vx density/number"));
}

#[test]
fn solvent_with_constant_force_has_no_bonds() {
    let dir = scratch();
    ok(
        dir.path(),
        &[
            "export",
            "lammps",
            "chain-3d",
            "-o",
            "lmp",
            "--set",
            "chains.count=0",
            "--set",
            "body.kind=\"constant\"",
            "--set",
            "body.g=[0.5, 0.0, -0.25]",
            "--steps",
            "77",
        ],
    );
    let out = dir.path().join("lmp");
    let data = read(&out, "data.lmp");
    let input = read(&out, "in.lmp");
    assert!(!data.contains("bonds") && !data.contains("Bonds"));
    assert!(!input.contains("bond_style") && !input.contains("special_bonds"));
    assert!(
        input
            .lines()
            .any(|l| l == "fix             sdpd_body all addforce 0.5 0.0 -0.25")
    );
    assert!(input.contains("variable        steps   index 77 "));
    assert!(section(&data, "Atoms").iter().all(|l| l.ends_with(" 0")));
}

/// Export must fail with exit 2 and one line containing every `want`.
fn refused(scene: &str, sets: &[&str], want: &[&str]) {
    let dir = scratch();
    let mut args = vec!["export", "lammps", scene, "-o", "lmp"];
    for s in sets {
        args.push("--set");
        args.push(s);
    }
    let o = sdpd(dir.path(), &args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for w in want {
        assert!(err.contains(w), "{args:?}: `{w}` not in {err}");
    }
    assert!(
        !dir.path().join("lmp").exists(),
        "files written despite the refusal"
    );
}

#[test]
fn refuses_what_lammps_cannot_express() {
    refused("default", &[], &["dim = 2", "allowed dim = 3"]);
    refused(
        "chain-3d",
        &["kernel.kind=\"quintic\""],
        &["kernel.kind = \"quintic\"", "only the Lucy kernel"],
    );
    refused(
        "chain-3d",
        &["kernel.kind=\"wendland-c2\""],
        &[
            "kernel.kind = \"wendland-c2\"",
            "allowed kernel.kind = \"lucy\"",
        ],
    );
    for v in ["paper", "full", "central"] {
        refused(
            "chain-3d",
            &[&format!("noise.variant=\"{v}\"")],
            &[
                &format!("noise.variant = \"{v}\""),
                "allowed noise.variant = \"espanol-revenga\"",
            ],
        );
    }
    refused(
        "chain-3d",
        &["eos.b=0.0"],
        &[
            "eos.b = 0.0",
            "no free background pressure",
            "allowed eos.b = -eos.p0",
        ],
    );
    refused(
        "chain-3d",
        &["eos.gamma=5.0", "eos.b=-14.285714285714286"],
        &["eos.gamma = 5.0", "allowed eos.gamma = 7.0"],
    );
    refused(
        "chain-3d",
        &["fluid.kt=0.0"],
        &["fluid.kt = 0.0", "allowed fluid.kt > 0"],
    );
    refused(
        "chain-3d",
        &["fluid.eta=0.0"],
        &["fluid.eta = 0.0", "allowed fluid.eta > 0"],
    );
    refused(
        "golden",
        &[],
        &[
            "particles.masses = [1.0, 1.5]",
            "allowed one mass for every kind in use",
        ],
    );
    // (The scene itself is checked first: its chain would sit on wall sites.)
    refused(
        "chain-3d",
        &[
            "particles.kinds=3",
            "particles.masses=[1.0,1.0,1.0]",
            "walls.kind=2",
            "walls.lo=3.0",
            "walls.hi=11.0",
        ],
        &[
            "chains.count = 1",
            "beads on wall sites",
            "allowed chains within the fluid",
        ],
    );
}

#[test]
fn unequal_masses_of_an_absent_kind_are_fine() {
    // Kind 1 (beads) is heavier but no chain is placed: every particle has mass 1.
    let dir = scratch();
    ok(
        dir.path(),
        &[
            "export",
            "lammps",
            "golden",
            "-o",
            "lmp",
            "--set",
            "chains.count=0",
        ],
    );
    let data = read(&dir.path().join("lmp"), "data.lmp");
    assert_eq!(section(&data, "Masses"), vec!["1 1.0", "2 1.5"]);
}

#[test]
fn refuses_an_unknown_engine() {
    let dir = scratch();
    let o = sdpd(dir.path(), &["export", "gromacs", "chain-3d", "-o", "x"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("export engine `gromacs`: allowed lammps"));
}

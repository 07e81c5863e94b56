//! `sdpd export lammps` of walls and Lees-Edwards shear: the lines of the script and
//! the data file, and the wall option it refuses.

mod common;

use common::{ok, scratch, sdpd, section, stderr};
use std::path::Path;

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).expect(name)
}

/// `chain-3d` without its chain, with walls of kind 2 below y = 3 and from y = 11 up.
const WALLS: [&str; 7] = [
    "particles.kinds=3",
    "particles.masses=[1.0,1.0,1.0]",
    "walls.kind=2",
    "walls.lo=3.0",
    "walls.hi=11.0",
    "chains.count=0",
    "walls.u_hi=0.25",
];

fn export(dir: &Path, scene: &str, sets: &[&str]) -> (String, String) {
    let mut args = vec!["export", "lammps", scene, "-o", "lmp"];
    for s in sets {
        args.push("--set");
        args.push(s);
    }
    ok(dir, &args);
    let out = dir.join("lmp");
    (read(&out, "in.lmp"), read(&out, "data.lmp"))
}

fn has(text: &str, line: &str) {
    assert!(
        text.lines().any(|l| l.starts_with(line)),
        "no line `{line}` in\n{text}"
    );
}

#[test]
fn shear_is_a_deforming_triclinic_box() {
    let dir = scratch();
    let (input, data) = export(dir.path(), "shear-solution", &[]);
    // Tilt 0 at t = 0, as sdpd's image offset.
    let box_lines: Vec<&str> = data
        .lines()
        .skip_while(|l| !l.ends_with("xlo xhi"))
        .take(4)
        .collect();
    assert_eq!(box_lines[3], "0.0 0.0 0.0 xy xz yz", "{box_lines:?}");
    has(&input, "comm_modify     vel yes");
    has(
        &input,
        "fix             sdpd_shear all deform 1 xy erate 100.0 remap v flip yes",
    );
    // comm_modify before the run's fixes, deform after fix sph.
    let at = |s: &str| input.find(s).unwrap_or_else(|| panic!("{s}"));
    assert!(at("comm_modify") < at("fix             sdpd_integrate all sph"));
    assert!(at("fix             sdpd_integrate") < at("fix             sdpd_shear"));
    // LAMMPS bins a triclinic box only in reduced units; 8 slabs.
    has(
        &input,
        "compute         sdpd_slab all chunk/atom bin/1d y 0.0 0.125 units reduced",
    );
    has(&input, "compute         sdpd_pw all pressure NULL virial");
    assert!(input.contains("file stress.txt"));
    assert!(!input.contains("sdpd_wall"));
}

#[test]
fn a_scene_without_shear_keeps_its_orthogonal_box() {
    let dir = scratch();
    let (input, data) = export(dir.path(), "chain-3d", &[]);
    assert!(!data.contains("xy xz yz"));
    assert!(!input.contains("deform") && !input.contains("comm_modify"));
    assert!(input.contains("units box"));
}

#[test]
fn walls_are_a_frozen_group_moving_at_their_velocity() {
    let dir = scratch();
    let mut sets = WALLS.to_vec();
    sets.extend([
        "body.kind=\"constant\"",
        "body.g=[0.01,0.0,0.0]",
        "walls.repulsion=2.0",
    ]);
    let (input, data) = export(dir.path(), "chain-3d", &sets);
    has(&input, "group           sdpd_wall type 3");
    has(&input, "group           sdpd_fluid subtract all sdpd_wall");
    has(
        &input,
        "fix             sdpd_frozen sdpd_wall setforce 0.0 0.0 0.0",
    );
    // The walls stay in fix sph (velocity estimate, position, density), frozen after
    // every force fix; the body force and the repulsion act on the fluid only.
    let at = |s: &str| input.find(s).unwrap_or_else(|| panic!("{s}"));
    assert!(at("fix             sdpd_body sdpd_fluid addforce") < at("sdpd_frozen"));
    assert!(
        at("fix             sdpd_repulsion sdpd_fluid addforce 0.0 v_sdpd_wall_fy")
            < at("sdpd_frozen")
    );
    assert!(at("fix             sdpd_integrate all sph") < at("sdpd_frozen"));
    has(
        &input,
        "variable        sdpd_wall_fy atom 2.0*(1-(y-3.0)/0.5)*((y-3.0)<0.5)-2.0*(1-(11.0-y)/0.5)*((11.0-y)<0.5)*((y-3.0)>=0.5)",
    );
    // Wall particles (type 3) carry their wall's velocity: 0 below, 0.25 above.
    let atoms = section(&data, "Atoms");
    let vel = section(&data, "Velocities");
    let (mut lo, mut hi) = (0, 0);
    for (a, v) in atoms.iter().zip(&vel) {
        let a: Vec<&str> = a.split_whitespace().collect();
        let v: Vec<f64> = v.split_whitespace().map(|x| x.parse().unwrap()).collect();
        assert_eq!(a[0], format!("{}", v[0] as u64));
        if a[1] != "3" {
            continue;
        }
        let y: f64 = a[3].parse().unwrap();
        let u = if y < 3.0 { 0.0 } else { 0.25 };
        assert_eq!((v[1], v[2], v[3]), (u, 0.0, 0.0), "atom {}", a[0]);
        if y < 3.0 { lo += 1 } else { hi += 1 }
    }
    assert!(lo > 0 && hi > 0);
}

#[test]
fn walls_without_repulsion_write_no_force() {
    let dir = scratch();
    let (input, _) = export(dir.path(), "chain-3d", &WALLS[..6]);
    assert!(!input.contains("sdpd_wall_fy"));
    has(
        &input,
        "fix             sdpd_frozen sdpd_wall setforce 0.0 0.0 0.0",
    );
}

#[test]
fn refuses_the_velocity_extrapolation() {
    let dir = scratch();
    let mut args = vec!["export", "lammps", "chain-3d", "-o", "lmp"];
    for s in WALLS.iter().chain(&["walls.extrapolate=true"]) {
        args.push("--set");
        args.push(s);
    }
    let o = sdpd(dir.path(), &args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    for w in [
        "walls.extrapolate = true",
        "no velocity extrapolation",
        "allowed walls.extrapolate = false",
    ] {
        assert!(err.contains(w), "`{w}` not in {err}");
    }
    assert!(!dir.path().join("lmp").exists());
}

#[test]
fn two_dimensional_wall_and_shear_presets_are_refused_for_dim() {
    for p in ["channel-walls", "couette-walls", "shear-solvent"] {
        let dir = scratch();
        let o = sdpd(dir.path(), &["export", "lammps", p, "-o", "lmp"]);
        assert_eq!(o.status.code(), Some(2), "{p}");
        assert!(stderr(&o).contains("dim = 2"), "{p}: {}", stderr(&o));
    }
}

#[test]
fn a_sheared_run_is_not_imported() {
    let dir = scratch();
    export(dir.path(), "shear-solution", &[]);
    let o = sdpd(dir.path(), &["import", "lammps", "lmp", "-o", "x.mcap"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("shear.gamma_dot = 100.0"), "{err}");
    assert!(err.contains("allowed a scene without [shear]"), "{err}");
    assert!(!dir.path().join("x.mcap").exists());
}

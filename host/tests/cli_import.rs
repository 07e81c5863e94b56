//! `sdpd import lammps`: a LAMMPS-shaped dump of the exported state becomes a trace
//! `inspect` and `analyze` read, and every broken input is exit 2 naming the file
//! and line.

mod common;

use common::{ok, repo, scratch, sdpd, section, stderr};
use std::path::Path;

/// A dump of the exported state as LAMMPS writes it, at steps 0 and 10.
fn dump_of(dir: &Path) -> String {
    let data = std::fs::read_to_string(dir.join("data.lmp")).unwrap();
    let atoms = section(&data, "Atoms");
    let vels = section(&data, "Velocities");
    let mut s = String::new();
    for step in [0, 10] {
        s.push_str(&format!(
            "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n0 10\nITEM: ATOMS id mol type xu yu zu vx vy vz\n",
            atoms.len()
        ));
        for (a, v) in atoms.iter().zip(&vels) {
            let a: Vec<&str> = a.split_whitespace().collect();
            let v: Vec<&str> = v.split_whitespace().collect();
            s.push_str(&format!(
                "{} {} {} {} {} {} {} {} {}\n",
                a[0], a[8], a[1], a[2], a[3], a[4], v[1], v[2], v[3]
            ));
        }
    }
    s
}

/// An exported folder of the chain round-trip scene (10 x 10 x 10) with a log and
/// a dump of its initial state at steps 0 and 10.
fn folder(root: &Path) -> std::path::PathBuf {
    let scene = repo().join("tests/ci/lammps/chain-roundtrip.toml");
    ok(
        root,
        &[
            "export",
            "lammps",
            scene.to_str().unwrap(),
            "-o",
            "lmp",
            "--steps",
            "10",
        ],
    );
    let dir = root.join("lmp");
    std::fs::write(
        dir.join("log.lammps"),
        "LAMMPS (22 Jul 2025 - Update 4)\nLoop time of 0.5 on 2 procs for 10 steps with 1000 atoms\n",
    )
    .unwrap();
    std::fs::write(dir.join("dump.lammpstrj"), dump_of(&dir)).unwrap();
    dir
}

/// Run the import and require exit 2 with `want` in the message.
fn refused(root: &Path, want: &[&str]) {
    let o = sdpd(root, &["import", "lammps", "lmp", "-o", "bad.mcap"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    for w in want {
        assert!(e.contains(w), "{w:?} not in {e}");
    }
    assert!(!root.join("bad.mcap").exists() && !root.join("bad.mcap.part").exists());
}

#[test]
fn dump_becomes_a_trace_and_bad_dumps_are_refused() {
    let root = scratch();
    let dir = folder(root.path());
    let out = ok(root.path(), &["import", "lammps", "lmp", "-o", "t.mcap"]);
    assert!(
        out.contains("2 frames") && out.contains("on 2 ranks"),
        "{out}"
    );
    let info = ok(root.path(), &["inspect", "t.mcap"]);
    assert!(
        info.contains("/observables") && info.contains("completed at step 10"),
        "{info}"
    );
    ok(root.path(), &["analyze", "t.mcap", "--json"]);

    let good = std::fs::read_to_string(dir.join("dump.lammpstrj")).unwrap();
    let put = |s: &str| std::fs::write(dir.join("dump.lammpstrj"), s).unwrap();
    // Truncated: the second frame loses its last atom line (line 2018 of 2018).
    let lines: Vec<&str> = good.lines().collect();
    put(&(lines[..lines.len() - 1].join("\n") + "\n"));
    refused(
        root.path(),
        &[
            "dump.lammpstrj line 2017:",
            "truncated",
            "1000 atom lines at step 10, read 999",
        ],
    );
    // An atom id of another scene.
    put(&good.replacen("\n1000 ", "\n1001 ", 1));
    refused(root.path(), &["dump.lammpstrj line 1009:", "atom id 1001"]);
    // A missing column.
    put(&good.replace(" vx vy vz", " vx vz"));
    refused(root.path(), &["dump.lammpstrj line 9:", "no column `vy`"]);
    // Another atom count.
    put(&good.replacen("ATOMS\n1000", "ATOMS\n999", 1));
    refused(root.path(), &["dump.lammpstrj line 4:", "999 atoms"]);
    // No log of a finished run.
    put(&good);
    std::fs::write(dir.join("log.lammps"), "LAMMPS (22 Jul 2025)\n").unwrap();
    refused(root.path(), &["log.lammps line 1:", "Loop time"]);
}

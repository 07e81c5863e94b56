//! Reader of the profile file written by an exported LAMMPS run (`profiles.txt`).
//!
//! The file is LAMMPS's own `fix ave/chunk` text format, one block per sample:
//!
//! ```text
//! # Chunk-averaged data for fix sdpd_profiles and group all
//! # Timestep Number-of-chunks Total-count
//! # Chunk Coord1 Ncount vx density/number c_sdpd_rho
//! 0 36 31755
//!   1 1.25e-05 882 0.0012 1.6e+13 1000.2
//!   ...
//! ```
//!
//! A block starts with `step chunks total`, followed by one row per chunk (a slab
//! along y) whose columns the third comment line names. This reader needs the columns
//! `Coord1` (slab centre), `Ncount` (particles), `vx` (mean x velocity) and
//! `density/number` (particles per unit volume); `c_sdpd_rho` (the mean SPH mass
//! density of the slab's particles) is read when present.

use crate::error::{Failure, InputContext, Result};
use std::path::Path;

/// One time block: the profile of one sample along y.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// LAMMPS time step of the sample.
    pub step: u64,
    /// Slab centres along y.
    pub y: Vec<f64>,
    /// Particles in each slab.
    pub count: Vec<f64>,
    /// Mean x velocity of each slab.
    pub vx: Vec<f64>,
    /// Number density of each slab (particles per unit volume).
    pub density: Vec<f64>,
    /// Mean SPH mass density of the slab's particles, when the file has it.
    pub rho: Option<Vec<f64>>,
}

fn bad(origin: &str, line: usize, msg: impl std::fmt::Display) -> Failure {
    Failure::input(format!("{origin}:{line}: {msg}"))
}

fn num(origin: &str, line: usize, s: &str) -> Result<f64> {
    s.parse::<f64>()
        .map_err(|_| bad(origin, line, format!("`{s}` is not a number")))
}

/// Parse the text of a `fix ave/chunk` file; `origin` names it in errors.
pub fn parse(origin: &str, text: &str) -> Result<Vec<Block>> {
    let mut names: Option<Vec<String>> = None;
    let mut blocks = Vec::new();
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    while let Some((ln, line)) = lines.next() {
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        if let Some(c) = t.strip_prefix('#') {
            let words: Vec<String> = c.split_whitespace().map(str::to_string).collect();
            if words.first().map(String::as_str) == Some("Chunk") {
                names = Some(words);
            }
            continue;
        }
        let cols = names.as_ref().ok_or_else(|| {
            bad(
                origin,
                ln,
                "data before the `# Chunk Coord1 Ncount ...` header: allowed a fix ave/chunk file",
            )
        })?;
        let col = |name: &str| cols.iter().position(|c| c == name);
        let need = |name: &str| {
            col(name).ok_or_else(|| {
                bad(
                    origin,
                    ln,
                    format!("no column `{name}` in the header: allowed files with Coord1, Ncount, vx and density/number"),
                )
            })
        };
        let (cy, cn, cv, cd) = (
            need("Coord1")?,
            need("Ncount")?,
            need("vx")?,
            need("density/number")?,
        );
        let cr = col("c_sdpd_rho");
        let head: Vec<&str> = t.split_whitespace().collect();
        if head.len() != 3 {
            return Err(bad(
                origin,
                ln,
                format!("block header `{t}`: allowed `timestep chunks total-count` (3 numbers)"),
            ));
        }
        let step = head[0].parse::<u64>().map_err(|_| {
            bad(
                origin,
                ln,
                format!("time step `{}` is not an integer", head[0]),
            )
        })?;
        let n = head[1].parse::<usize>().map_err(|_| {
            bad(
                origin,
                ln,
                format!("chunk count `{}` is not an integer", head[1]),
            )
        })?;
        let mut b = Block {
            step,
            y: Vec::with_capacity(n),
            count: Vec::with_capacity(n),
            vx: Vec::with_capacity(n),
            density: Vec::with_capacity(n),
            rho: cr.map(|_| Vec::with_capacity(n)),
        };
        for k in 0..n {
            let (rl, row) = lines.next().ok_or_else(|| {
                bad(
                    origin,
                    ln,
                    format!("block at step {step} ends after {k} of its {n} chunks"),
                )
            })?;
            let f: Vec<&str> = row.split_whitespace().collect();
            if f.len() != cols.len() {
                return Err(bad(
                    origin,
                    rl,
                    format!(
                        "{} columns: allowed {} ({})",
                        f.len(),
                        cols.len(),
                        cols.join(" ")
                    ),
                ));
            }
            b.y.push(num(origin, rl, f[cy])?);
            b.count.push(num(origin, rl, f[cn])?);
            b.vx.push(num(origin, rl, f[cv])?);
            b.density.push(num(origin, rl, f[cd])?);
            if let (Some(c), Some(r)) = (cr, b.rho.as_mut()) {
                r.push(num(origin, rl, f[c])?);
            }
        }
        blocks.push(b);
    }
    Ok(blocks)
}

/// Read a `fix ave/chunk` file written by an exported LAMMPS run.
pub fn read(path: &Path) -> Result<Vec<Block>> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).input(format!("profile file {name}"))?;
    parse(&name, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Two blocks as LAMMPS 2025.7.22 writes them (3 slabs).
    const SAMPLE: &str = "\
# Chunk-averaged data for fix sdpd_profiles and group all
# Timestep Number-of-chunks Total-count
# Chunk Coord1 Ncount vx density/number c_sdpd_rho
0 3 30
  1 1 10 0.5 1.25 0.998
  2 3 10 -0.25 1.25 0.999
  3 5 10 0 1.25 1.001
100 3 30
  1 1 9 1e-3 1.125 0.997
  2 3 11 -2.5e-2 1.375 1.002
  3 5 10 0 1.25 1
";

    // The first two blocks of a real run of tests/ci/lammps/rpf-small.toml.
    const RUN: &str = "\
# Chunk-averaged data for fix sdpd_profiles and group all
# Timestep Number-of-chunks Total-count
# Chunk Coord1 Ncount vx density/number c_sdpd_rho
0 10 1620
  1 1 162 0.00482375 1 0.994914
  2 3 162 0.0150121 1 1.00074
  3 5 162 -0.00593784 1 0.997363
  4 7 162 -0.0127377 1 0.999869
  5 9 162 -0.00382595 1 0.999416
  6 11 162 -0.0264273 1 0.998311
  7 13 162 0.00387856 1 0.997886
  8 15 162 0.00252033 1 0.996783
  9 17 162 -0.0154942 1 0.999242
  10 19 162 0.0381882 1 1.00089
20 10 1620
  1 1 162 0.116248 1 1.00178
  2 3 162 0.137728 1 1.00134
  3 5 162 0.0788275 1 0.996987
  4 7 162 0.159319 1 1.00155
  5 9 162 0.0669474 1 0.999011
  6 11 162 -0.0988735 1 1.00343
  7 13 162 -0.139309 1 0.998759
  8 15 162 -0.110002 1 1.00069
  9 17 162 -0.132387 1 0.99878
  10 19 162 -0.0784976 1 0.996402
";

    #[test]
    fn reads_a_lammps_run() {
        let b = parse("run", RUN).unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!((b[0].step, b[1].step), (0, 20));
        let y: Vec<f64> = (0..10).map(|k| (2 * k + 1) as f64).collect();
        assert_eq!(b[1].y, y);
        assert_eq!(b[1].count, vec![162.0; 10]);
        assert_eq!(b[1].density, vec![1.0; 10]);
        assert_eq!(b[1].vx[0], 0.116248);
        assert_eq!(b[1].vx[9], -0.0784976);
        assert_eq!(b[0].rho.as_ref().unwrap()[9], 1.00089);
    }

    #[test]
    fn reads_blocks() {
        let b = parse("sample", SAMPLE).unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(b[0].step, 0);
        assert_eq!(b[0].y, vec![1.0, 3.0, 5.0]);
        assert_eq!(b[0].vx, vec![0.5, -0.25, 0.0]);
        assert_eq!(b[0].density, vec![1.25; 3]);
        assert_eq!(b[1].step, 100);
        assert_eq!(b[1].count, vec![9.0, 11.0, 10.0]);
        assert_eq!(b[1].vx, vec![1e-3, -2.5e-2, 0.0]);
        assert_eq!(b[1].rho.as_deref(), Some(&[0.997, 1.002, 1.0][..]));
    }

    #[test]
    fn refuses_truncated_and_headerless() {
        let last = SAMPLE.trim_end().rfind('\n').unwrap();
        let e = parse("cut", &SAMPLE[..last]).unwrap_err();
        assert!(e.msg.contains("ends after 2 of its 3 chunks"), "{}", e.msg);
        let e = parse("short", &SAMPLE[..SAMPLE.len() - 15]).unwrap_err();
        assert!(
            e.msg.starts_with("short:11: 1 columns: allowed 6"),
            "{}",
            e.msg
        );
        let e = parse("raw", "0 3 30\n").unwrap_err();
        assert!(e.msg.starts_with("raw:1: data before"), "{}", e.msg);
        let no_vx = SAMPLE.replace(" vx ", " vy ");
        let e = parse("novx", &no_vx).unwrap_err();
        assert!(e.msg.contains("no column `vx`"), "{}", e.msg);
    }
}

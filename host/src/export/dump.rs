//! Readers of what an exported LAMMPS run leaves in its folder: `data.lmp` (the
//! atoms, types and bonds `sdpd export lammps` wrote), the custom dump (read frame
//! by frame, never whole) and `log.lammps` (version, ranks, steps). Every error
//! names the file and line, the value read and what was expected (exit 2).

use crate::error::{Failure, Result};
use sdpd::{Real, Vec3};
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// An error at `line` of `file`: `file line N: msg`.
pub fn at(file: &Path, line: usize, msg: impl std::fmt::Display) -> Failure {
    Failure::input(format!("{} line {line}: {msg}", file.display()))
}

/// The lines of a text file, numbered from 1, read as they are needed.
pub struct Lines {
    path: PathBuf,
    r: Box<dyn BufRead>,
    /// Number of the last line returned.
    pub line: usize,
    buf: String,
}

impl Lines {
    /// Open `path` (exit 2 when it cannot be read).
    pub fn open(path: &Path) -> Result<Lines> {
        let f = std::fs::File::open(path)
            .map_err(|e| Failure::input(format!("{}: cannot read: {e}", path.display())))?;
        Ok(Lines {
            path: path.to_path_buf(),
            r: Box::new(std::io::BufReader::new(f)),
            line: 0,
            buf: String::new(),
        })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The next line without its line end, or `None` at the end of the file.
    pub fn next_line(&mut self) -> Result<Option<&str>> {
        self.buf.clear();
        let n = self.r.read_line(&mut self.buf).map_err(|e| {
            Failure::input(format!(
                "{} line {}: cannot read: {e}",
                self.path.display(),
                self.line + 1
            ))
        })?;
        if n == 0 {
            return Ok(None);
        }
        self.line += 1;
        Ok(Some(self.buf.trim_end_matches(['\n', '\r'])))
    }

    /// An error at the current line.
    pub fn bad(&self, msg: impl std::fmt::Display) -> Failure {
        at(&self.path, self.line, msg)
    }
}

/// Parse one whitespace-separated field.
fn field<T: std::str::FromStr>(
    lines: &Lines,
    s: Option<&str>,
    what: &str,
    expected: &str,
) -> Result<T> {
    let s = s.ok_or_else(|| lines.bad(format!("no {what}: expected {expected}")))?;
    s.parse()
        .map_err(|_| lines.bad(format!("{what} `{s}`: expected {expected}")))
}

/// What `data.lmp` holds that a dump must match.
#[derive(Debug, Clone, PartialEq)]
pub struct Data {
    /// Atom ids (LAMMPS's, from 1), increasing, and their types.
    pub atoms: Vec<(u64, u32)>,
    /// Box lengths (the box is `[0, L)` per axis).
    pub box_len: [Real; 3],
    /// Bonds as pairs of atom ids.
    pub bonds: Vec<(u64, u64)>,
}

/// The section a `data.lmp` line belongs to.
#[derive(Clone, Copy, PartialEq)]
enum Section {
    Header,
    Atoms,
    Bonds,
    Other,
}

/// Read `data.lmp` as `sdpd export lammps` writes it.
pub fn read_data(path: &Path) -> Result<Data> {
    let mut l = Lines::open(path)?;
    let mut d = Data {
        atoms: Vec::new(),
        box_len: [0.0; 3],
        bonds: Vec::new(),
    };
    let mut sec = Section::Header;
    let mut first = true;
    while let Some(line) = l.next_line()? {
        if first {
            first = false;
            continue;
        }
        let text = line.split('#').next().unwrap_or("").trim().to_string();
        if text.is_empty() {
            continue;
        }
        let w: Vec<&str> = text.split_whitespace().collect();
        match w[0] {
            "Masses" | "Velocities" => {
                sec = Section::Other;
                continue;
            }
            "Atoms" => {
                sec = Section::Atoms;
                continue;
            }
            "Bonds" => {
                sec = Section::Bonds;
                continue;
            }
            _ => {}
        }
        match sec {
            Section::Header => header_line(&l, &w, &mut d)?,
            Section::Atoms => {
                let id = field(&l, w.first().copied(), "atom id", "a positive integer")?;
                let ty = field(&l, w.get(1).copied(), "atom type", "a positive integer")?;
                d.atoms.push((id, ty));
            }
            Section::Bonds => {
                let a = field(&l, w.get(2).copied(), "bond atom", "an atom id")?;
                let b = field(&l, w.get(3).copied(), "bond atom", "an atom id")?;
                d.bonds.push((a, b));
            }
            Section::Other => {}
        }
    }
    if d.atoms.is_empty() {
        return Err(at(
            path,
            l.line,
            "no Atoms section: expected the data file of `sdpd export lammps`",
        ));
    }
    d.atoms.sort_unstable();
    Ok(d)
}

/// A header line of `data.lmp`: only the box matters (counts are checked
/// against the sections).
fn header_line(l: &Lines, w: &[&str], d: &mut Data) -> Result<()> {
    for (a, name) in ["xlo", "ylo", "zlo"].iter().enumerate() {
        if w.get(2) == Some(name) {
            let lo: Real = field(l, w.first().copied(), "box low", "a number")?;
            let hi: Real = field(l, w.get(1).copied(), "box high", "a number")?;
            if lo != 0.0 {
                return Err(l.bad(format!("box low {lo}: expected 0 (sdpd's box is [0, L))")));
            }
            d.box_len[a] = hi;
        }
    }
    Ok(())
}

/// The columns of a dump's atoms that the import needs.
#[derive(Debug, Clone, Copy)]
struct Columns {
    id: usize,
    ty: usize,
    pos: [usize; 3],
    vel: [usize; 3],
    count: usize,
}

/// The column names the dump must have (any order, others allowed).
pub const NEEDED: [&str; 8] = ["id", "type", "xu", "yu", "zu", "vx", "vy", "vz"];

impl Columns {
    fn of(l: &Lines, names: &[&str]) -> Result<Columns> {
        let find = |n: &str| {
            names.iter().position(|&c| c == n).ok_or_else(|| {
                l.bad(format!(
                    "ITEM: ATOMS {}: no column `{n}`: expected the columns {}",
                    names.join(" "),
                    NEEDED.join(" ")
                ))
            })
        };
        Ok(Columns {
            id: find("id")?,
            ty: find("type")?,
            pos: [find("xu")?, find("yu")?, find("zu")?],
            vel: [find("vx")?, find("vy")?, find("vz")?],
            count: names.len(),
        })
    }
}

/// One frame of the dump.
#[derive(Debug, Clone, Default)]
pub struct Frame {
    /// Step.
    pub step: u64,
    /// Per atom, in the order of [`Data::atoms`]: position (unwrapped) and velocity.
    pub pos: Vec<Vec3>,
    /// Velocities.
    pub vel: Vec<Vec3>,
}

/// A LAMMPS custom dump read frame by frame and checked against `data.lmp`.
pub struct Dump<'a> {
    lines: Lines,
    data: &'a Data,
    last: Option<u64>,
}

impl<'a> Dump<'a> {
    /// Open the dump at `path` for the atoms of `data`.
    pub fn open(path: &Path, data: &'a Data) -> Result<Dump<'a>> {
        Ok(Dump {
            lines: Lines::open(path)?,
            data,
            last: None,
        })
    }

    /// The next line, or an error saying the file ends inside a frame.
    fn need(&mut self, what: &str) -> Result<String> {
        match self.lines.next_line()? {
            Some(s) => Ok(s.to_string()),
            None => Err(self.lines.bad(format!(
                "the file ends inside a frame (truncated): expected {what}"
            ))),
        }
    }

    /// An `ITEM:` line that must start with `item`.
    fn item(&mut self, item: &str) -> Result<String> {
        let s = self.need(&format!("ITEM: {item}"))?;
        match s.strip_prefix("ITEM: ").filter(|r| r.starts_with(item)) {
            Some(r) => Ok(r[item.len()..].trim().to_string()),
            None => Err(self.lines.bad(format!("`{s}`: expected ITEM: {item}"))),
        }
    }

    /// Read the next frame into `f`; `false` at the end of the file.
    pub fn next_frame(&mut self, f: &mut Frame) -> Result<bool> {
        let first = match self.lines.next_line()? {
            None => return Ok(false),
            Some(s) => s.to_string(),
        };
        if first != "ITEM: TIMESTEP" {
            return Err(self
                .lines
                .bad(format!("`{first}`: expected ITEM: TIMESTEP")));
        }
        let s = self.need("the step")?;
        let step: u64 = field(&self.lines, Some(s.trim()), "step", "a step number")?;
        if self.last.is_some_and(|p| step <= p) {
            return Err(self.lines.bad(format!(
                "step {step}: expected a step after {} (frames in increasing order)",
                self.last.unwrap_or(0)
            )));
        }
        self.last = Some(step);
        self.item("NUMBER OF ATOMS")?;
        let s = self.need("the number of atoms")?;
        let n: usize = field(&self.lines, Some(s.trim()), "number of atoms", "a count")?;
        if n != self.data.atoms.len() {
            return Err(self.lines.bad(format!(
                "{n} atoms at step {step}: expected {} (the atoms of data.lmp: a dump of another scene?)",
                self.data.atoms.len()
            )));
        }
        self.item("BOX BOUNDS")?;
        for a in 0..3 {
            self.box_line(a)?;
        }
        let names = self.item("ATOMS")?;
        let names: Vec<&str> = names.split_whitespace().collect();
        let cols = Columns::of(&self.lines, &names)?;
        f.step = step;
        f.pos.clear();
        f.pos.resize(n, Vec3::zeros());
        f.vel.clear();
        f.vel.resize(n, Vec3::zeros());
        let mut seen = vec![false; n];
        for k in 0..n {
            let s = self.need(&format!("{n} atom lines at step {step}, read {k}"))?;
            self.atom_line(&s, &cols, f, &mut seen)?;
        }
        Ok(true)
    }

    /// A `lo hi` line of the box bounds, checked against `data.lmp`.
    fn box_line(&mut self, a: usize) -> Result<()> {
        let s = self.need("the box bounds")?;
        let mut w = s.split_whitespace();
        let lo: Real = field(&self.lines, w.next(), "box low", "a number")?;
        let hi: Real = field(&self.lines, w.next(), "box high", "a number")?;
        let l = self.data.box_len[a];
        let tol = 1e-9 * if l.abs() > 1.0 { l.abs() } else { 1.0 };
        if lo.abs() > tol || (hi - l).abs() > tol {
            return Err(self.lines.bad(format!(
                "box {lo} {hi} along {}: expected 0 {l} (the box of data.lmp: a dump of another scene?)",
                ["x", "y", "z"][a]
            )));
        }
        Ok(())
    }

    /// One atom line: its id must be one of `data.lmp`, once, with its type.
    fn atom_line(&self, s: &str, c: &Columns, f: &mut Frame, seen: &mut [bool]) -> Result<()> {
        let w: Vec<&str> = s.split_whitespace().collect();
        if w.len() != c.count {
            return Err(self.lines.bad(format!(
                "{} values: expected {} (one per column of ITEM: ATOMS)",
                w.len(),
                c.count
            )));
        }
        let l = &self.lines;
        let id: u64 = field(l, Some(w[c.id]), "atom id", "an atom id of data.lmp")?;
        let ty: u32 = field(l, Some(w[c.ty]), "atom type", "a type")?;
        let k = self
            .data
            .atoms
            .binary_search_by_key(&id, |a| a.0)
            .map_err(|_| {
                l.bad(format!(
                    "atom id {id}: expected an atom id of data.lmp (a dump of another scene?)"
                ))
            })?;
        if seen[k] {
            return Err(l.bad(format!(
                "atom id {id} twice in one frame: expected each atom once"
            )));
        }
        seen[k] = true;
        if ty != self.data.atoms[k].1 {
            return Err(l.bad(format!(
                "atom {id} of type {ty}: expected type {} (data.lmp)",
                self.data.atoms[k].1
            )));
        }
        for a in 0..3 {
            f.pos[k][a] = field(l, Some(w[c.pos[a]]), "position", "a number")?;
            f.vel[k][a] = field(l, Some(w[c.vel[a]]), "velocity", "a number")?;
        }
        Ok(())
    }
}

/// What the LAMMPS log says about the run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Log {
    /// The version line, e.g. `22 Jul 2025 - Update 4`.
    pub version: String,
    /// MPI ranks (`Loop time of ... on P procs`).
    pub ranks: u64,
    /// Steps of the last run.
    pub steps: u64,
}

/// Read `log.lammps`: the version from its first line, ranks and steps from the
/// last `Loop time` line.
pub fn read_log(path: &Path) -> Result<Log> {
    let mut l = Lines::open(path)?;
    let mut log = Log::default();
    let mut looped = false;
    while let Some(s) = l.next_line()? {
        let s = s.to_string();
        if log.version.is_empty()
            && let Some(v) = s.strip_prefix("LAMMPS (")
        {
            log.version = v.trim_end_matches(')').to_string();
        }
        // Loop time of 1.23 on 2 procs for 2400 steps with 1620 atoms
        if let Some(r) = s.strip_prefix("Loop time of ") {
            let w: Vec<&str> = r.split_whitespace().collect();
            log.ranks = field(&l, w.get(2).copied(), "ranks", "`on P procs`")?;
            log.steps = field(&l, w.get(5).copied(), "steps", "`for N steps`")?;
            looped = true;
        }
    }
    if !looped {
        return Err(at(
            path,
            l.line,
            "no `Loop time of ... on P procs for N steps` line: expected the log of a finished run",
        ));
    }
    Ok(log)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data() -> Data {
        Data {
            atoms: vec![(1, 1), (2, 2)],
            box_len: [3.0, 3.0, 3.0],
            bonds: vec![(1, 2)],
        }
    }

    fn frame(step: u64, atoms: &str) -> String {
        format!(
            "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 3\n0 3\n0 3\nITEM: ATOMS id mol type xu yu zu vx vy vz\n{atoms}"
        )
    }

    const GOOD: &str = "1 0 1 0.5 0.5 0.5 0.1 0 0\n2 1 2 1.5 0.5 -0.5 0 0.2 0\n";

    fn read(name: &str, text: &str) -> Result<Vec<Frame>> {
        let dir = std::env::temp_dir().join(format!("sdpd-dump-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("dump.lammpstrj");
        std::fs::write(&p, text).unwrap();
        let d = data();
        let mut dump = Dump::open(&p, &d)?;
        let mut out = Vec::new();
        let mut f = Frame::default();
        let r = (|| {
            while dump.next_frame(&mut f)? {
                out.push(f.clone());
            }
            Ok(out)
        })();
        let _ = std::fs::remove_dir_all(&dir);
        r
    }

    fn err(name: &str, text: &str) -> String {
        let e = read(name, text).unwrap_err();
        assert_eq!(e.code, crate::error::Code::Input);
        e.msg
    }

    #[test]
    fn reads_frames_in_order() {
        let t = format!("{}{}", frame(0, GOOD), frame(10, GOOD));
        let fs = read("good", &t).unwrap();
        assert_eq!(fs.len(), 2);
        assert_eq!(fs[1].step, 10);
        assert_eq!(fs[0].pos[1], Vec3::new(1.5, 0.5, -0.5));
        assert_eq!(fs[0].vel[1].y, 0.2);
    }

    #[test]
    fn truncated_dump_names_the_line() {
        let t = format!(
            "{}{}",
            frame(0, GOOD),
            frame(10, "1 0 1 0.5 0.5 0.5 0.1 0 0\n")
        );
        let e = err("trunc", &t);
        assert!(e.contains("dump.lammpstrj line 21:"), "{e}");
        assert!(e.contains("truncated"), "{e}");
    }

    #[test]
    fn wrong_ids_and_counts_are_refused() {
        let e = err(
            "id",
            &frame(0, "1 0 1 0.5 0.5 0.5 0 0 0\n7 1 2 1 1 1 0 0 0\n"),
        );
        assert!(e.contains("line 11:") && e.contains("atom id 7"), "{e}");
        let t = frame(0, GOOD).replace("ATOMS\n2", "ATOMS\n3");
        let e = err("count", &t);
        assert!(e.contains("line 4:") && e.contains("3 atoms"), "{e}");
        let t = frame(0, GOOD).replace("0 3\n0 3\n0 3", "0 3\n0 4\n0 3");
        let e = err("box", &t);
        assert!(e.contains("line 7:") && e.contains("along y"), "{e}");
        let e = err("twice", &frame(0, "1 0 1 0 0 0 0 0 0\n1 0 1 0 0 0 0 0 0\n"));
        assert!(e.contains("line 11:") && e.contains("twice"), "{e}");
    }

    #[test]
    fn missing_column_is_refused() {
        let t = frame(0, GOOD).replace(" vy ", " ");
        let e = err("col", &t);
        assert!(e.contains("line 9:") && e.contains("no column `vy`"), "{e}");
        let t = frame(0, "1 0 1 0.5 0.5 0.5 0.1 0\n2 1 2 1 1 1 0 0 0\n");
        let e = err("short", &t);
        assert!(
            e.contains("line 10:") && e.contains("8 values: expected 9"),
            "{e}"
        );
        let e = err(
            "num",
            &frame(0, "1 0 1 0.5 x 0.5 0.1 0 0\n2 1 2 1 1 1 0 0 0\n"),
        );
        assert!(e.contains("line 10:") && e.contains("position `x`"), "{e}");
    }
}

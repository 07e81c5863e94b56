//! The stability map of the time step (docs/stability.md, docs/stability.csv).
//!
//! For each noise variant and kernel, the time step is scanned as a multiple (0.25
//! to 8) of one limit of the model reference (section 6) on a small scene where that
//! limit binds:
//!
//! | row | scene | binding at the start |
//! |---|---|---|
//! | sound | fluid, `eta = 1`, `c = 10` | sound `0.25 dx/(c + |v|max)` (viscous is 6x looser) |
//! | viscous | fluid, `eta = 50` | viscous `0.125 dx^2 rho/eta` (sound is 8x looser) |
//! | body | reverse-Poiseuille `g = 4 c^2/dx`, `eta = 1` | sound with the flow speed; body is `0.25 sqrt(dx/g)` |
//! | fene | melt of 8-bead (2D) or 9-bead (3D) chains, `k = 1000`, `R0 = 2` | FENE `0.1 * 2 pi/sqrt(2 k_eff/m)` at the longest bond |
//!
//! The limits are the ones `sdpd check` prints (`Sim::start_limits` of the core: the
//! fastest initial particle plus the flow speed for `|v|max`, the longest bond of the
//! built state). Every run is `kT = 1`, reduced units (`dx = m = rho0 = 1`), Lucy
//! `h = 2.7`, Wendland C2 `h = 2.7`, quintic support `3 h_s = 3`; 2D on a 16 x 16
//! lattice with every kernel, 3D on 9^3 with Lucy. Every run covers the same
//! simulated time, `--steps` (2D) or `--steps-3d` steps at 1 x and `steps / multiple`
//! at the others, twice that for the melt. In 2D the `paper` noise draws exactly what
//! `full` draws, so it runs once for both.
//!
//! A run is *bounded* when no step fails, the kinetic temperature (of the velocity
//! relative to the local flow) averaged over the second half is within a factor 2 of
//! `kT`, and every number density sampled over that half stays within `[0.5, 2]` of
//! the lattice density. Cells show `T/T_set` of a bounded run, or what went wrong.
//!
//! ```text
//! cargo run --release -p sdpd-examples --example stability -- [--steps N] [--steps-3d N]
//!     [--threads T] [--write] [--smoke]
//! ```
//!
//! `--write` replaces the generated part of docs/stability.md (between the
//! `map:begin` and `map:end` markers) and rewrites docs/stability.csv; without it the
//! markdown is printed only. `--smoke` runs a few steps per case (a check that the
//! generator works, not a map).

use sdpd::HeapStore;
use sdpd::kernel::KernelKind;
use sdpd::noise::NoiseVariant;
use sdpd::scene::{Lattice, Placement};
use sdpd::{BodyForce, Config, Params, Real, Sim, StepError, observe};
use std::fmt::Write as _;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Instant, SystemTime, UNIX_EPOCH};

/// Multiples of the limit that are scanned.
const MULTIPLES: [f64; 10] = [0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0];
/// Sound speed of every scene.
const C: Real = 10.0;
/// FENE spring constant and maximum extension of the `fene` rows (the reduced set
/// has `k = 50/1.4^2 = 25.5`, `R0 = 1.4`).
const FENE_K: Real = 1000.0;
const FENE_R0: Real = 2.0;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Limit {
    Sound,
    Viscous,
    Body,
    Fene,
}

impl Limit {
    const ALL: [Limit; 4] = [Limit::Sound, Limit::Viscous, Limit::Body, Limit::Fene];

    /// The name `Limits::NAMES` uses.
    fn name(self) -> &'static str {
        sdpd::Limits::NAMES[self as usize]
    }

    fn about(self) -> &'static str {
        match self {
            Limit::Sound => "fluid, eta = 1, c = 10",
            Limit::Viscous => "fluid, eta = 50, c = 10",
            Limit::Body => "reverse-Poiseuille g = 4 c^2/dx = 400, eta = 1",
            Limit::Fene => "melt of 8-bead (2D) or 9-bead (3D) chains, k = 1000, R0 = 2, eta = 1",
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Case {
    dim: u8,
    limit: Limit,
    noise: NoiseVariant,
    kernel: KernelKind,
    multiple: f64,
    steps: u64,
}

#[derive(Clone, Copy, Debug)]
enum Outcome {
    /// Bounded; the mean temperature ratio.
    Bounded(f64),
    /// No step failed but the temperature left `[0.5, 2] kT`.
    Temperature(f64),
    /// No step failed but a density left `[0.5, 2]` of the lattice density.
    Density(f64, f64),
    /// A step failed.
    Failed(StepError),
}

impl Outcome {
    fn bounded(&self) -> bool {
        matches!(self, Outcome::Bounded(_))
    }

    /// Short table cell.
    fn cell(&self) -> String {
        match *self {
            Outcome::Bounded(t) => format!("{t:.2}"),
            Outcome::Temperature(t) => format!("**T {t:.2}**"),
            Outcome::Density(lo, hi) => format!("**d {lo:.2}-{hi:.2}**"),
            Outcome::Failed(e) => format!("**{}@{}**", error_name(&e), e.step()),
        }
    }

    /// Machine-readable kind.
    fn kind(&self) -> String {
        match *self {
            Outcome::Bounded(_) => "bounded".into(),
            Outcome::Temperature(_) => "temperature".into(),
            Outcome::Density(..) => "density".into(),
            Outcome::Failed(e) => error_name(&e).into(),
        }
    }
}

fn fmin(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

fn fmax(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

fn error_name(e: &StepError) -> &'static str {
    match e {
        StepError::NonFinite { .. } => "non-finite",
        StepError::DensityNotPositive { .. } => "density-not-positive",
        StepError::BondBroken { .. } => "bond-broken",
        StepError::TooFast { .. } => "too-fast",
    }
}

#[derive(Clone, Copy, Debug)]
struct Result1 {
    case: Case,
    dt: Real,
    /// The binding limit at the start and dt as a multiple of it.
    binding: (&'static str, Real),
    outcome: Outcome,
    /// Run time of the case.
    secs: f64,
}

fn support(kernel: KernelKind) -> Real {
    match kernel {
        KernelKind::Quintic => 3.0,
        _ => 2.7,
    }
}

/// The scene of a case, with a provisional dt.
fn scene(case: &Case) -> (Config, Lattice) {
    let (dim, limit) = (case.dim, case.limit);
    let n = if dim == 2 { [16, 16, 1] } else { [9, 9, 9] };
    let mut cfg = Config::reduced(1);
    cfg.dim = dim;
    cfg.kernel = case.kernel;
    cfg.support = support(case.kernel);
    cfg.noise = case.noise;
    cfg.eos.p0 = sdpd::eos::Eos::p0_for_sound_speed(1.0, C, 7.0);
    cfg.eos.b = -cfg.eos.p0;
    cfg.eta = 1.0;
    cfg.kt = 1.0;
    cfg.dt = 1e-3;
    cfg.seed = 7;
    let mut lattice = Lattice {
        placement: Placement::Packed,
        ..Lattice::solvent(n, 1.0, 0.05)
    };
    match limit {
        Limit::Sound => {}
        Limit::Viscous => cfg.eta = 50.0,
        Limit::Body => cfg.body = BodyForce::ReversePoiseuille { g: 4.0 * C * C },
        Limit::Fene => {
            cfg.fene.k = FENE_K;
            cfg.fene.r0 = FENE_R0;
            lattice.beads = if dim == 2 { 8 } else { 9 };
            lattice.chains = (lattice.sites() / lattice.beads as u64) as u32;
        }
    }
    cfg.box_len = lattice.box_len();
    (cfg, lattice)
}

/// Kinetic temperature of the velocity relative to the mean `v_x` of 8 slabs along
/// `y` (the local flow of the reverse-Poiseuille rows), per degree of freedom.
fn peculiar_temperature(sim: &Sim<'_>, flow: bool) -> f64 {
    let dim = sim.params().config().dim;
    if !flow {
        return observe::kinetic(sim).mean_temperature(dim) as f64;
    }
    let mut slabs = [observe::Slab::default(); 8];
    observe::profile(sim, &mut slabs);
    let ly = sim.params().config().box_len[1];
    let mut sum = 0.0;
    for (i, (p, v)) in sim.positions().iter().zip(sim.velocities()).enumerate() {
        let k = ((p.y / ly * 8.0) as usize).min(7);
        let mut d = *v;
        d.x -= slabs[k].vx;
        sum += (sim.mass(i) * d.norm_squared()) as f64;
    }
    let dof = (sim.len() * dim as usize - 8) as f64;
    sum / dof
}

fn run(case: &Case) -> Result1 {
    let t0 = Instant::now();
    let (mut cfg, lattice) = scene(case);
    let params = Params::new(&cfg).expect("valid scene");
    let mut store = HeapStore::new(lattice.sizes(params.cells()));
    let mut sim = lattice.build(params, store.view(), cfg.kt).expect("scene");
    let limits = sim.start_limits();
    let base = limits.as_array()[case.limit as usize];
    cfg.dt = base * case.multiple as Real;
    let (bname, blim) = limits.binding();
    sim.set_params(Params::new(&cfg).expect("valid dt"))
        .expect("forces at the new dt");
    let flow = case.limit == Limit::Body;
    // Lattice number density (dx = 1).
    let n0 = 1.0;
    let (mut lo, mut hi) = (f64::INFINITY, 0.0);
    let (mut tsum, mut tn) = (0.0, 0u32);
    let mut outcome = None;
    let every = (case.steps / 200).max(1);
    for s in 1..=case.steps {
        if let Err(e) = sim.step() {
            outcome = Some(Outcome::Failed(e));
            break;
        }
        // Sampled over the second half: the start-up transient (chains contracting,
        // the jitter relaxing) is not an instability.
        if s % every == 0 && 2 * s > case.steps {
            let d = observe::density(&sim);
            lo = fmin(lo, d.min as f64 / n0);
            hi = fmax(hi, d.max as f64 / n0);
            tsum += peculiar_temperature(&sim, flow) / cfg.kt as f64;
            tn += 1;
        }
    }
    let outcome = outcome.unwrap_or_else(|| {
        let t = tsum / tn.max(1) as f64;
        if !(0.5..=2.0).contains(&t) {
            Outcome::Temperature(t)
        } else if lo < 0.5 || hi > 2.0 {
            Outcome::Density(lo, hi)
        } else {
            Outcome::Bounded(t)
        }
    });
    Result1 {
        case: *case,
        dt: cfg.dt,
        binding: (bname, cfg.dt / blim),
        outcome,
        secs: t0.elapsed().as_secs_f64(),
    }
}

/// Largest scanned multiple up to which every run is bounded (0 when the smallest
/// fails), and the first failing multiple with its outcome.
fn edge(rows: &[&Result1]) -> (f64, Option<(f64, Outcome)>) {
    let mut ok = 0.0;
    for r in rows {
        if r.outcome.bounded() {
            ok = r.case.multiple;
        } else {
            return (ok, Some((r.case.multiple, r.outcome)));
        }
    }
    (ok, None)
}

/// UTC date `YYYY-MM-DD` of a Unix time (H. Hinnant's civil-from-days).
fn date(unix: u64) -> String {
    let z = (unix / 86400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

fn main() {
    let mut steps = 2000u64;
    let mut steps3 = 600u64;
    let mut threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut write = false;
    let mut smoke = false;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        let val = |i: usize| -> u64 { sdpd_examples::flag_value(&args, i, "a positive integer") };
        match args[i].as_str() {
            "--steps" => steps = val(i),
            "--steps-3d" => steps3 = val(i),
            "--threads" => threads = val(i).max(1) as usize,
            "--write" => {
                write = true;
                i -= 1;
            }
            "--smoke" => {
                smoke = true;
                i -= 1;
            }
            other => sdpd_examples::unknown_argument(
                other,
                "--steps N, --steps-3d N, --threads N, --write, --smoke",
            ),
        }
        i += 2;
    }
    if smoke {
        steps = 40;
        steps3 = 10;
    }
    let mut cases = Vec::new();
    for (dim, n) in [(2u8, steps), (3, steps3)] {
        for limit in Limit::ALL {
            for noise in NoiseVariant::ALL {
                // In 2D the paper's traceless noise draws what the full one does (the
                // equipartition tests check the identical state hash): run it once.
                if dim == 2 && noise == NoiseVariant::Full {
                    continue;
                }
                let kernels: &[KernelKind] = if dim == 2 {
                    &KernelKind::ALL
                } else {
                    &[KernelKind::Lucy]
                };
                for &kernel in kernels {
                    for multiple in MULTIPLES {
                        cases.push(Case {
                            dim,
                            limit,
                            noise,
                            kernel,
                            multiple,
                            // The same simulated time at every multiple; twice as
                            // long for the melt, whose collapse heats it at first.
                            steps: (n as f64 * if limit == Limit::Fene { 2.0 } else { 1.0 }
                                / multiple)
                                .round() as u64,
                        });
                    }
                }
            }
        }
    }
    let t0 = Instant::now();
    let next = AtomicUsize::new(0);
    let out = Mutex::new(vec![None; cases.len()]);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    let Some(c) = cases.get(k) else { break };
                    let r = run(c);
                    out.lock().unwrap()[k] = Some(r);
                }
            });
        }
    });
    let secs = t0.elapsed().as_secs_f64();
    let results: Vec<Result1> = out.into_inner().unwrap().into_iter().flatten().collect();
    let unix = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    for dim in [2u8, 3] {
        for limit in Limit::ALL {
            let t: f64 = results
                .iter()
                .filter(|r| r.case.dim == dim && r.case.limit == limit)
                .map(|r| r.secs)
                .sum();
            eprintln!("{dim}D {:<10} {t:6.1} s (one thread)", limit.name());
        }
    }
    let md = markdown(&results, &args, secs, threads, steps, steps3, unix);
    let csv = csv(&results);
    print!("{md}");
    if write {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let doc = root.join("docs/stability.md");
        let text = std::fs::read_to_string(&doc).expect("docs/stability.md");
        let (begin, end) = ("<!-- map:begin -->\n", "<!-- map:end -->");
        let a = text.find(begin).expect("map:begin marker") + begin.len();
        let b = text.find(end).expect("map:end marker");
        let new = format!("{}{md}{}", &text[..a], &text[b..]);
        std::fs::write(&doc, new).expect("write docs/stability.md");
        std::fs::write(root.join("docs/stability.csv"), csv).expect("write docs/stability.csv");
        eprintln!("wrote docs/stability.md and docs/stability.csv");
    }
}

fn group(
    results: &[Result1],
    dim: u8,
    limit: Limit,
    noise: NoiseVariant,
    kernel: KernelKind,
) -> Vec<&Result1> {
    results
        .iter()
        .filter(|r| {
            r.case.dim == dim
                && r.case.limit == limit
                && r.case.noise == noise
                && r.case.kernel == kernel
        })
        .collect()
}

fn combos(results: &[Result1]) -> Vec<(u8, Limit, NoiseVariant, KernelKind)> {
    let mut v: Vec<(u8, Limit, NoiseVariant, KernelKind)> = Vec::new();
    for r in results {
        let k = (r.case.dim, r.case.limit, r.case.noise, r.case.kernel);
        if !v.contains(&k) {
            v.push(k);
        }
    }
    v
}

fn markdown(
    results: &[Result1],
    args: &[String],
    secs: f64,
    threads: usize,
    steps: u64,
    steps3: u64,
    unix: u64,
) -> String {
    let mut s = String::new();
    let prec = if std::mem::size_of::<Real>() == 4 {
        "f32"
    } else {
        "f64"
    };
    let mut cmd = String::from("cargo run --release -p sdpd-examples --example stability --");
    for a in args {
        cmd.push(' ');
        cmd.push_str(a);
    }
    let _ = writeln!(s, "Generated by `{cmd}`");
    let _ = writeln!(
        s,
        "on {} in {secs:.0} s ({threads} threads, precision {prec}); 2D: 16 x 16 lattice, {steps} steps at 1 x; \
         3D: 9^3 lattice, Lucy only, {steps3} steps at 1 x; every run covers the same simulated time \
         (steps / multiple; twice that for the melt).\n",
        date(unix)
    );
    let _ = writeln!(
        s,
        "### Edge per limit\n\nLargest scanned multiple of the limit up to which every run is bounded \
         (then the first multiple that is not, and why).\n"
    );
    let _ = writeln!(s, "| D | limit | noise | lucy | quintic | wendland-c2 |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let mut seen: Vec<(u8, Limit, NoiseVariant)> = Vec::new();
    for (dim, limit, noise, _) in combos(results) {
        if seen.contains(&(dim, limit, noise)) {
            continue;
        }
        seen.push((dim, limit, noise));
        let mut line = format!("| {dim} | {} | {} |", limit.name(), noise_label(dim, noise));
        for kernel in KernelKind::ALL {
            let g = group(results, dim, limit, noise, kernel);
            if g.is_empty() {
                line.push_str(" |");
                continue;
            }
            let cell = match edge(&g) {
                (ok, Some((m, o))) => format!("{ok} x ({m} x: {})", o.cell()),
                (ok, None) => format!("{ok} x (all)"),
            };
            let _ = write!(line, " {cell} |");
        }
        let _ = writeln!(s, "{line}");
    }
    for dim in [2u8, 3] {
        for limit in Limit::ALL {
            let rows: Vec<_> = combos(results)
                .into_iter()
                .filter(|c| c.0 == dim && c.1 == limit)
                .collect();
            if rows.is_empty() {
                continue;
            }
            let first = group(results, dim, limit, rows[0].2, rows[0].3);
            let _ = writeln!(
                s,
                "\n### {dim}D, dt as a multiple of the {} limit ({})\n",
                limit.name(),
                limit.about()
            );
            let _ = writeln!(
                s,
                "At 1 x: dt = {:.3e}; the binding limit at the start is {} (dt = {:.2} x it).\n",
                first[3].dt, first[3].binding.0, first[3].binding.1
            );
            let mut head = String::from("| noise | kernel |");
            let mut rule = String::from("|---|---|");
            for m in MULTIPLES {
                let _ = write!(head, " {m} x |");
                rule.push_str("---|");
            }
            let _ = writeln!(s, "{head}\n{rule}");
            for (_, _, noise, kernel) in rows {
                let mut line = format!("| {} | {} |", noise_label(dim, noise), kernel.name());
                for r in group(results, dim, limit, noise, kernel) {
                    let _ = write!(line, " {} |", r.outcome.cell());
                }
                let _ = writeln!(s, "{line}");
            }
        }
    }
    s
}

fn csv(results: &[Result1]) -> String {
    let mut s =
        String::from("dim,limit,noise,kernel,bounded_up_to,first_failure,failure,failure_step\n");
    for (dim, limit, noise, kernel) in combos(results) {
        let g = group(results, dim, limit, noise, kernel);
        let (ok, fail) = edge(&g);
        let (m, kind, step) = match fail {
            Some((m, o)) => {
                let step = match o {
                    Outcome::Failed(e) => e.step().to_string(),
                    _ => String::new(),
                };
                (m.to_string(), o.kind(), step)
            }
            None => (String::new(), String::new(), String::new()),
        };
        // The 2D paper rows stand for the full noise too.
        let names: &[NoiseVariant] = if dim == 2 && noise == NoiseVariant::Paper {
            &[NoiseVariant::Paper, NoiseVariant::Full]
        } else {
            core::slice::from_ref(&noise)
        };
        for n in names {
            let _ = writeln!(
                s,
                "{dim},{},{},{},{ok},{m},{kind},{step}",
                limit.name(),
                n.name(),
                kernel.name()
            );
        }
    }
    s
}

/// Row label of a noise variant (the 2D paper runs stand for the full variant too).
fn noise_label(dim: u8, noise: NoiseVariant) -> String {
    if dim == 2 && noise == NoiseVariant::Paper {
        "paper = full".into()
    } else {
        noise.name().into()
    }
}

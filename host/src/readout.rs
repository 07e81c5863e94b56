//! The temperatures of a run's summary: time averages over the run's observations
//! after an equilibration skip, with block-averaged errors, and, in a scene that
//! drives a mean flow, the peculiar temperature per axis beside the plain one
//! (which then includes the flow's kinetic energy). Every number comes from
//! `sdpd::observe`; this module only averages and words them.

use sdpd::observe::{self, FlowSlab};
use sdpd::stats::BlockAverage;
use sdpd::{Config, Sim};

/// Fraction of a run's steps whose observations the summary leaves out, as
/// `analyze --skip` does by default.
pub const SKIP: f64 = 0.1;

/// A time average with its block-averaged error.
type Average = BlockAverage<64>;

/// The peculiar temperature's slabs along y, about two lattice spacings wide.
fn slab_count(cfg: &Config) -> usize {
    let per = (cfg.box_len[1] / (2.0 * cfg.dx)) as f64;
    (per.round() as usize).clamp(1, 256)
}

/// The peculiar half of the read-out: slabs along y and one average per axis.
struct Peculiar {
    slabs: Vec<FlowSlab>,
    axes: [Average; 3],
}

/// The summary's temperature averages of one run.
pub struct Temperatures {
    /// First step whose observation enters the averages.
    from: u64,
    /// The set `kT`.
    kt: f64,
    dim: usize,
    mean: Average,
    peculiar: Option<Peculiar>,
}

impl Temperatures {
    /// The averages of a run from step `first` to `until` of `sim`'s scene.
    pub fn new(sim: &Sim<'_>, first: u64, until: u64) -> Self {
        let cfg = sim.params().config();
        let skip = (SKIP * until.saturating_sub(first) as f64).ceil() as u64;
        let peculiar = cfg.drives_flow().then(|| Peculiar {
            slabs: vec![FlowSlab::default(); slab_count(cfg)],
            axes: [Average::new(), Average::new(), Average::new()],
        });
        Temperatures {
            from: first + skip,
            kt: cfg.kt as f64,
            dim: cfg.dim as usize,
            mean: Average::new(),
            peculiar,
        }
    }

    /// Take the observation of `sim`'s current step, whose mean kinetic
    /// temperature is `t`; one before the skip's end is left out.
    pub fn observe(&mut self, sim: &Sim<'_>, t: f64) {
        if sim.step_count() < self.from {
            return;
        }
        self.mean.push(t);
        if let Some(p) = &mut self.peculiar {
            let tp = observe::peculiar_temperature(sim, 1, &mut p.slabs);
            for (a, avg) in p.axes.iter_mut().enumerate() {
                avg.push(tp[a] as f64);
            }
        }
    }

    /// The summary lines; none before two blocks of observations are in.
    pub fn summary(&self) -> Vec<String> {
        let (Some(mean), Some(err)) = (self.mean.mean(), self.mean.error()) else {
            return Vec::new();
        };
        let what = if self.peculiar.is_some() {
            "kinetic temperature, mean flow included,"
        } else {
            "kinetic temperature"
        };
        let mut lines = vec![format!(
            "{what} {}",
            value(mean, err, self.kt, &self.span())
        )];
        if let Some(p) = &self.peculiar {
            let axes: Vec<String> = p.axes[..self.dim]
                .iter()
                .zip(["x", "y", "z"])
                .filter_map(|(a, name)| {
                    let (m, e) = (a.mean()?, a.error()?);
                    Some(format!("{name} {}", ratio(m, e, self.kt)))
                })
                .collect();
            lines.push(format!(
                "peculiar temperature{} (the mean flow of {} slabs along y removed): {}",
                if self.kt > 0.0 { " T/kT" } else { " T" },
                p.slabs.len(),
                axes.join(", ")
            ));
        }
        lines
    }

    /// Which observations the averages hold.
    fn span(&self) -> String {
        format!(
            "mean of {} observations from step {} on, the first {:.0}% of the run skipped, block-averaged error; set kT = {}",
            self.mean.count(),
            self.from,
            100.0 * SKIP,
            crate::number::num(self.kt)
        )
    }
}

/// `T/kT = r +- e (T = ... +- ..., <span>)`, or the absolute value alone at `kt = 0`.
fn value(mean: f64, err: f64, kt: f64, span: &str) -> String {
    let absolute = format!("T = {mean:.4e} +- {err:.1e}, {span}");
    if kt > 0.0 {
        format!("T/kT = {:.4} +- {:.4} ({absolute})", mean / kt, err / kt)
    } else {
        absolute
    }
}

/// `r +- e` as the ratio to `kt`, or the absolute value at `kt = 0`.
fn ratio(mean: f64, err: f64, kt: f64) -> String {
    if kt > 0.0 {
        format!("{:.4} +- {:.4}", mean / kt, err / kt)
    } else {
        format!("{mean:.4e} +- {err:.1e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_temperature_reads_as_a_ratio() {
        let s = value(1.322553e-14, 7.4e-18, 1.38e-14, "span");
        assert_eq!(
            s,
            "T/kT = 0.9584 +- 0.0005 (T = 1.3226e-14 +- 7.4e-18, span)"
        );
        let z = value(2.0e-3, 1.0e-4, 0.0, "span");
        assert_eq!(z, "T = 2.0000e-3 +- 1.0e-4, span");
    }
}

//! Progress of a run on stderr: an indicatif bar (steps/s, ETA, temperature) on a
//! terminal, a plain status line every few seconds otherwise, nothing when quiet.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// A kinetic temperature `t` as the ratio to the set `kt` (`T/kT = 1.0021`), the
/// same in every unit system; in scientific notation (`T = 1.3e-14`) when `kt` is
/// zero.
pub fn temperature_text(t: f64, kt: f64) -> String {
    if kt > 0.0 {
        format!("T/kT = {:.4}", t / kt)
    } else {
        format!("T = {t:.4e}")
    }
}

/// Seconds between plain status lines.
pub const PLAIN_EVERY: Duration = Duration::from_secs(5);

enum Mode {
    Quiet,
    Bar(ProgressBar),
    Plain { last: Instant },
}

/// Progress reporter for a run from `first` to `last` step.
pub struct Progress {
    mode: Mode,
    first: u64,
    last: u64,
    start: Instant,
    temperature: Option<f64>,
    kt: f64,
}

impl Progress {
    /// A reporter: quiet, a bar when stderr is a terminal, plain lines otherwise.
    /// `kt` is the set temperature the reported one is shown relative to.
    pub fn new(quiet: bool, first: u64, last: u64, kt: f64) -> Self {
        let mode = if quiet {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(
                Some(last.saturating_sub(first)),
                ProgressDrawTarget::stderr_with_hz(4),
            );
            let style = ProgressStyle::with_template(
                "{elapsed_precise} [{wide_bar}] {pos}/{len} steps  {msg}  ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
            bar.set_style(style);
            Mode::Bar(bar)
        } else {
            Mode::Plain {
                last: Instant::now(),
            }
        };
        Progress {
            mode,
            first,
            last,
            start: Instant::now(),
            temperature: None,
            kt,
        }
    }

    /// Record the latest mean temperature.
    pub fn temperature(&mut self, t: f64) {
        self.temperature = Some(t);
    }

    /// The latest temperature for a status line, empty before the first.
    fn temperature_text(&self) -> String {
        self.temperature.map_or(String::new(), |t| {
            format!(", {}", temperature_text(t, self.kt))
        })
    }

    fn bar_message(&self, step: u64) -> String {
        format!("{:.1} steps/s{}", self.rate(step), self.temperature_text())
    }

    /// The run reached `step`.
    pub fn update(&mut self, step: u64) {
        let done = step.saturating_sub(self.first);
        if let Mode::Bar(b) = &self.mode {
            b.set_position(done);
            if done.is_multiple_of(32) {
                b.set_message(self.bar_message(step));
            }
            return;
        }
        match &mut self.mode {
            Mode::Quiet | Mode::Bar(_) => {}
            Mode::Plain { last } => {
                if last.elapsed() >= PLAIN_EVERY {
                    *last = Instant::now();
                    let total = self.last.saturating_sub(self.first).max(1);
                    let secs = crate::error::fmax(self.start.elapsed().as_secs_f64(), 1e-9);
                    let rate = done as f64 / secs;
                    let eta = if rate > 0.0 {
                        (total.saturating_sub(done)) as f64 / rate
                    } else {
                        f64::INFINITY
                    };
                    let t = self.temperature_text();
                    eprintln!(
                        "step {step}/{} ({:.1}%), {rate:.1} steps/s, ETA {eta:.0} s{t}",
                        self.last,
                        100.0 * done as f64 / total as f64
                    );
                }
            }
        }
    }

    /// Steps per second so far.
    pub fn rate(&self, step: u64) -> f64 {
        step.saturating_sub(self.first) as f64
            / crate::error::fmax(self.start.elapsed().as_secs_f64(), 1e-9)
    }

    /// Seconds since the start.
    pub fn elapsed(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Print a line without tearing the bar (nothing when quiet).
    pub fn note(&self, msg: &str) {
        match &self.mode {
            Mode::Quiet => {}
            Mode::Bar(b) => b.suspend(|| eprintln!("{msg}")),
            Mode::Plain { .. } => eprintln!("{msg}"),
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Mode::Bar(b) = &self.mode {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::temperature_text;

    #[test]
    fn temperature_is_a_ratio_in_si_units() {
        assert_eq!(temperature_text(1.382898e-14, 1.38e-14), "T/kT = 1.0021");
        assert_eq!(temperature_text(0.5, 1.0), "T/kT = 0.5000");
        assert_eq!(temperature_text(2.5e-3, 0.0), "T = 2.5000e-3");
    }
}

//! Progress of a run on stderr: an indicatif bar (steps/s, ETA, temperature) on a
//! terminal, a plain status line every few seconds otherwise, nothing when quiet.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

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
}

impl Progress {
    /// A reporter: quiet, a bar when stderr is a terminal, plain lines otherwise.
    pub fn new(quiet: bool, first: u64, last: u64) -> Self {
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
        }
    }

    /// Record the latest mean temperature.
    pub fn temperature(&mut self, t: f64) {
        self.temperature = Some(t);
    }

    fn bar_message(&self, step: u64) -> String {
        let t = self
            .temperature
            .map_or(String::new(), |t| format!(", T = {t:.4}"));
        format!("{:.1} steps/s{t}", self.rate(step))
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
                    let t = self
                        .temperature
                        .map_or(String::new(), |t| format!(", T = {t:.4}"));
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

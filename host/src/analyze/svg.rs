//! Hand-written SVG plots: axes with ticks, points with error bars, lines.

use std::fmt::Write as _;

/// One data set of a plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry.
    pub name: String,
    /// `(x, y, y error)`; a NaN error draws no bar.
    pub points: Vec<(f64, f64, f64)>,
    /// Draw as a line (a fit or a reference curve) instead of points.
    pub line: bool,
}

impl Series {
    /// Points with error bars.
    pub fn points(name: impl Into<String>, points: Vec<(f64, f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            line: false,
        }
    }

    /// A line through `(x, y)`.
    pub fn line(name: impl Into<String>, xy: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points: xy.into_iter().map(|(x, y)| (x, y, f64::NAN)).collect(),
            line: true,
        }
    }
}

/// A plot.
#[derive(Clone, Debug)]
pub struct Plot {
    /// Title.
    pub title: String,
    /// x axis label.
    pub xlabel: String,
    /// y axis label.
    pub ylabel: String,
    /// Logarithmic x axis.
    pub logx: bool,
    /// Logarithmic y axis.
    pub logy: bool,
    /// Data.
    pub series: Vec<Series>,
}

const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e4).contains(&a) {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 {
        return vec![lo];
    }
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 6.0)
        .unwrap_or(10.0 * mag);
    let mut t = (lo / step).ceil() * step;
    let mut v = Vec::new();
    while t <= hi + 1e-9 * step {
        v.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
        t += step;
    }
    v
}

impl Plot {
    /// The SVG document.
    pub fn svg(&self) -> String {
        let (w, h) = (640.0, 440.0);
        let (l, r, t, b) = (80.0, 20.0, 40.0, 60.0);
        let tx = |v: f64| if self.logx { v.log10() } else { v };
        let ty = |v: f64| if self.logy { v.log10() } else { v };
        let ok = |x: f64, y: f64| {
            x.is_finite() && y.is_finite() && (!self.logx || x > 0.0) && (!self.logy || y > 0.0)
        };
        let (mut x0, mut x1, mut y0, mut y1) =
            (f64::INFINITY, -f64::INFINITY, f64::INFINITY, -f64::INFINITY);
        for s in &self.series {
            for &(x, y, e) in &s.points {
                if !ok(x, y) {
                    continue;
                }
                let (a, c) = (tx(x), ty(y));
                x0 = x0.min_f(a);
                x1 = x1.max_f(a);
                let (lo, hi) = if e.is_finite() && (!self.logy || y - e > 0.0) {
                    (ty(y - e), ty(y + e))
                } else {
                    (c, c)
                };
                y0 = y0.min_f(lo.min_f(c));
                y1 = y1.max_f(hi.max_f(c));
            }
        }
        if !x0.is_finite() {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if x1 <= x0 {
            x0 -= 0.5;
            x1 += 0.5;
        }
        if y1 <= y0 {
            y0 -= 0.5;
            y1 += 0.5;
        }
        let pad = 0.05 * (y1 - y0);
        let (y0, y1) = (y0 - pad, y1 + pad);
        let padx = 0.03 * (x1 - x0);
        let (x0, x1) = (x0 - padx, x1 + padx);
        let px = |a: f64| l + (a - x0) / (x1 - x0) * (w - l - r);
        let py = |c: f64| h - b - (c - y0) / (y1 - y0) * (h - t - b);
        let mut o = String::new();
        let _ = writeln!(
            o,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
        );
        let _ = writeln!(o, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        let _ = writeln!(
            o,
            r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
            w / 2.0,
            esc(&self.title)
        );
        let _ = writeln!(
            o,
            r#"<rect x="{l}" y="{t}" width="{}" height="{}" fill="none" stroke="black"/>"#,
            w - l - r,
            h - t - b
        );
        let axis_ticks = |lo: f64, hi: f64, log: bool| -> Vec<(f64, String)> {
            if log {
                let (a, c) = (lo.ceil() as i64, hi.floor() as i64);
                if c - a >= 1 {
                    return (a..=c)
                        .map(|e| (e as f64, tick_label(10f64.powf(e as f64))))
                        .collect();
                }
                return nice_ticks(10f64.powf(lo), 10f64.powf(hi))
                    .into_iter()
                    .filter(|v| *v > 0.0)
                    .map(|v| (v.log10(), tick_label(v)))
                    .collect();
            }
            nice_ticks(lo, hi)
                .into_iter()
                .map(|v| (v, tick_label(v)))
                .collect()
        };
        for (a, s) in axis_ticks(x0, x1, self.logx) {
            let x = px(a);
            let _ = writeln!(
                o,
                r#"<line x1="{x:.1}" y1="{}" x2="{x:.1}" y2="{}" stroke="black"/><text x="{x:.1}" y="{}" text-anchor="middle">{}</text>"#,
                h - b,
                h - b + 5.0,
                h - b + 18.0,
                esc(&s)
            );
        }
        for (c, s) in axis_ticks(y0, y1, self.logy) {
            let y = py(c);
            let _ = writeln!(
                o,
                r#"<line x1="{}" y1="{y:.1}" x2="{l}" y2="{y:.1}" stroke="black"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
                l - 5.0,
                l - 8.0,
                y + 4.0,
                esc(&s)
            );
        }
        let _ = writeln!(
            o,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            l + (w - l - r) / 2.0,
            h - 15.0,
            esc(&self.xlabel)
        );
        let _ = writeln!(
            o,
            r#"<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{}</text>"#,
            t + (h - t - b) / 2.0,
            t + (h - t - b) / 2.0,
            esc(&self.ylabel)
        );
        for (i, s) in self.series.iter().enumerate() {
            let col = COLORS[i % COLORS.len()];
            let pts: Vec<(f64, f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|&(x, y, _)| ok(x, y))
                .collect();
            if s.line {
                let path: Vec<String> = pts
                    .iter()
                    .map(|&(x, y, _)| format!("{:.1},{:.1}", px(tx(x)), py(ty(y))))
                    .collect();
                let _ = writeln!(
                    o,
                    r#"<polyline points="{}" fill="none" stroke="{col}" stroke-width="1.5"/>"#,
                    path.join(" ")
                );
            } else {
                for &(x, y, e) in &pts {
                    let (cx, cy) = (px(tx(x)), py(ty(y)));
                    if e.is_finite() && e > 0.0 && (!self.logy || y - e > 0.0) {
                        let _ = writeln!(
                            o,
                            r#"<line x1="{cx:.1}" y1="{:.1}" x2="{cx:.1}" y2="{:.1}" stroke="{col}"/>"#,
                            py(ty(y - e)),
                            py(ty(y + e))
                        );
                    }
                    let _ = writeln!(
                        o,
                        r#"<circle cx="{cx:.1}" cy="{cy:.1}" r="3" fill="{col}"/>"#
                    );
                }
            }
            let ly = t + 16.0 + 16.0 * i as f64;
            let _ = writeln!(
                o,
                r#"<rect x="{}" y="{}" width="10" height="10" fill="{col}"/><text x="{}" y="{}">{}</text>"#,
                w - r - 200.0,
                ly - 9.0,
                w - r - 185.0,
                ly,
                esc(&s.name)
            );
        }
        o.push_str("</svg>\n");
        o
    }
}

trait MinMax {
    fn min_f(self, o: f64) -> f64;
    fn max_f(self, o: f64) -> f64;
}

impl MinMax for f64 {
    fn min_f(self, o: f64) -> f64 {
        if o < self { o } else { self }
    }
    fn max_f(self, o: f64) -> f64 {
        if o > self { o } else { self }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plot_is_a_well_formed_svg_with_every_point() {
        let p = Plot {
            title: "t <1>".into(),
            xlabel: "x".into(),
            ylabel: "y".into(),
            logx: true,
            logy: true,
            series: vec![
                Series::points(
                    "a",
                    vec![(1.0, 2.0, 0.1), (10.0, 20.0, 1.0), (-1.0, 1.0, 0.0)],
                ),
                Series::line("fit", vec![(1.0, 2.0), (10.0, 20.0)]),
            ],
        };
        let s = p.svg();
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert_eq!(
            s.matches("<circle").count(),
            2,
            "the x <= 0 point is dropped on a log axis"
        );
        assert!(s.contains("<polyline") && s.contains("t &lt;1&gt;"));
    }
}

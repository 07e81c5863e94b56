//! Every key of a scene file: its type, unit and allowed values as a typed
//! [`Rule`]. The words of error messages and of `docs/cli.md`, the checks of
//! [`crate::scenefile`] and the order of printed scene files all come from this
//! table, so they cannot drift apart. Adding a key is one entry of [`KEYS`] (and
//! its field in the file structs).

/// One end of a range of reals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// No bound on this side.
    Open,
    /// The value itself allowed.
    Incl(f64),
    /// Up to the value, not including it.
    Excl(f64),
}

/// The allowed values of a key, checked by [`Rule::check_int`],
/// [`Rule::check_real`], [`Rule::check_str`] and put in words by [`Rule::words`].
#[derive(Clone, Copy, Debug)]
pub enum Rule {
    /// An integer from `min` to `max`.
    Int {
        /// Smallest allowed.
        min: u64,
        /// Largest allowed.
        max: u64,
    },
    /// A finite real between the bounds.
    Real {
        /// Lower end.
        lo: Bound,
        /// Upper end.
        hi: Bound,
    },
    /// One of these strings.
    Choice(&'static [&'static str]),
    /// One of the names of a core enum (or of the accuracy presets), from the core's
    /// own lists, so that a variant added there shows up here.
    Named(fn() -> Vec<&'static str>),
    /// A scene name: 1 to 64 of `a-z A-Z 0-9 . _ -`, not starting with a dot.
    Name,
    /// Any one line of text.
    Line,
    /// `true` or `false`.
    Bool,
    /// A rule across keys, checked in [`crate::scenefile`]; in words, and a value
    /// (TOML) that breaks it in the default preset.
    Cross {
        /// The rule in words.
        words: &'static str,
        /// A TOML value that breaks the rule.
        bad: &'static str,
    },
}

/// An integer as the table writes it: `2^63 - 1` for `i64::MAX`.
fn int_words(x: u64) -> String {
    if x == i64::MAX as u64 {
        "2^63 - 1".into()
    } else {
        x.to_string()
    }
}

fn real_words(x: f64) -> String {
    crate::number::num(x)
}

impl Bound {
    fn admits_below(self, v: f64) -> bool {
        match self {
            Bound::Open => true,
            Bound::Incl(a) => v >= a,
            Bound::Excl(a) => v > a,
        }
    }

    fn admits_above(self, v: f64) -> bool {
        match self {
            Bound::Open => true,
            Bound::Incl(b) => v <= b,
            Bound::Excl(b) => v < b,
        }
    }
}

impl Rule {
    /// The allowed values in words; `name` is the last part of the key's path
    /// (`jitter` in `0 <= jitter < 0.5`).
    pub fn words(&self, name: &str) -> String {
        match *self {
            Rule::Int { min, max } if max == min + 1 => format!("{min} or {max}"),
            Rule::Int { min, max } => format!("{} to {}", int_words(min), int_words(max)),
            Rule::Real { lo, hi } => match (lo, hi) {
                (Bound::Open, Bound::Open) => "finite".into(),
                (Bound::Incl(a), Bound::Open) => format!(">= {} and finite", real_words(a)),
                (Bound::Excl(a), Bound::Open) => format!("> {} and finite", real_words(a)),
                (Bound::Open, Bound::Incl(b)) => format!("<= {}", real_words(b)),
                (Bound::Open, Bound::Excl(b)) => format!("< {}", real_words(b)),
                (Bound::Incl(a), Bound::Incl(b)) => {
                    format!("{} to {}", real_words(a), real_words(b))
                }
                (lo, hi) => {
                    let l = match lo {
                        Bound::Incl(a) => format!("{} <= ", real_words(a)),
                        Bound::Excl(a) => format!("{} < ", real_words(a)),
                        Bound::Open => String::new(),
                    };
                    let h = match hi {
                        Bound::Incl(b) => format!(" <= {}", real_words(b)),
                        Bound::Excl(b) => format!(" < {}", real_words(b)),
                        Bound::Open => String::new(),
                    };
                    format!("{l}{name}{h}")
                }
            },
            Rule::Choice(names) => quoted(names.iter().copied()),
            Rule::Named(names) => quoted(names().into_iter()),
            Rule::Name => "1 to 64 of a-z A-Z 0-9 . _ -".into(),
            Rule::Line => "any one line".into(),
            Rule::Bool => "true or false".into(),
            Rule::Cross { words, .. } => words.into(),
        }
    }

    /// Whether the integer `v` is allowed (true for a rule on other values).
    pub fn check_int(&self, v: u64) -> bool {
        match *self {
            Rule::Int { min, max } => (min..=max).contains(&v),
            _ => true,
        }
    }

    /// Whether the real `v` is allowed (every rule of reals wants it finite).
    pub fn check_real(&self, v: f64) -> bool {
        match *self {
            Rule::Real { lo, hi } => v.is_finite() && lo.admits_below(v) && hi.admits_above(v),
            _ => v.is_finite(),
        }
    }

    /// Whether the string `v` is allowed (true for a rule on other values).
    pub fn check_str(&self, v: &str) -> bool {
        match *self {
            Rule::Choice(names) => names.contains(&v),
            Rule::Named(names) => names().contains(&v),
            Rule::Name => {
                !v.is_empty()
                    && v.len() <= 64
                    && !v.starts_with('.')
                    && v.chars()
                        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
            }
            Rule::Line => !v.contains('\n'),
            _ => true,
        }
    }

    /// A TOML value just outside the rule (for the tests that every key refuses
    /// one), or `None` when the file's types leave no such value.
    pub fn bad_value(&self) -> Option<String> {
        let real = |x: f64| format!("{x:?}");
        match *self {
            Rule::Int { max, .. } if max < i64::MAX as u64 => Some((max + 1).to_string()),
            Rule::Int { min, .. } => Some(format!("{}", min as i128 - 1)),
            Rule::Real { lo, hi } => Some(match (lo, hi) {
                (Bound::Excl(a), _) => real(a),
                (Bound::Incl(a), _) => real(a - 1.0),
                (_, Bound::Excl(b)) => real(b),
                (_, Bound::Incl(b)) => real(b + 1.0),
                _ => "nan".into(),
            }),
            Rule::Choice(_) | Rule::Named(_) => Some("\"no-such-name\"".into()),
            Rule::Name => Some("\"no spaces\"".into()),
            Rule::Line => Some("\"two\\nlines\"".into()),
            Rule::Bool => Some("\"maybe\"".into()),
            Rule::Cross { bad, .. } => Some(bad.into()),
        }
    }
}

/// One key of a scene file.
#[derive(Clone, Copy, Debug)]
pub struct Key {
    /// Dotted path (`fluid.eta`).
    pub path: &'static str,
    /// TOML type.
    pub ty: &'static str,
    /// Unit (`-` for none; `L`, `M`, `T` for length, mass, time in the scene's units).
    pub unit: &'static str,
    /// Allowed values.
    pub rule: Rule,
    /// Words after the rule's (`; give p0 or c, not both`, ` (optional)`).
    pub note: &'static str,
    /// What it means.
    pub about: &'static str,
}

impl Key {
    /// The last part of the path (`eta` of `fluid.eta`).
    pub fn name(&self) -> &'static str {
        self.path.rsplit('.').next().unwrap_or(self.path)
    }

    /// The allowed values in words: the rule's, then the note.
    pub fn allowed(&self) -> String {
        format!("{}{}", self.rule.words(self.name()), self.note)
    }

    /// The section of the file the key is in (`fluid`), empty at the top.
    pub fn section(&self) -> &'static str {
        self.path.rsplit_once('.').map_or("", |(s, _)| s)
    }
}

const fn key(
    path: &'static str,
    ty: &'static str,
    unit: &'static str,
    rule: Rule,
    note: &'static str,
    about: &'static str,
) -> Key {
    Key {
        path,
        ty,
        unit,
        rule,
        note,
        about,
    }
}

/// The largest `u64` a key takes (TOML integers are `i64`).
mod table;
use table::FINITE;
pub use table::KEYS;

/// Most Rouse modes per chain in a trace (`output.rouse_modes`).
pub const MAX_ROUSE_MODES: u32 = 1000;
/// Most wave numbers of `S(k)` in a trace (`output.structure_factor`).
pub const MAX_WAVE_NUMBERS: u32 = 1000;

/// The entry for `path`, ignoring an array index (`particles.masses[1]`).
pub fn find(path: &str) -> Option<&'static Key> {
    let base = path.split('[').next().unwrap_or(path);
    KEYS.iter().find(|k| k.path == base)
}

fn quoted(names: impl Iterator<Item = &'static str>) -> String {
    let v: Vec<String> = names.map(|n| format!("\"{n}\"")).collect();
    match v.len() {
        0 => String::new(),
        1 => v[0].clone(),
        n => format!("{} or {}", v[..n - 1].join(", "), v[n - 1]),
    }
}

/// The names a key of strings takes (`"a", "b" or "c"`), `None` for a key of
/// other values.
pub fn choices(path: &str) -> Option<String> {
    let k = find(path)?;
    match k.rule {
        Rule::Choice(_) | Rule::Named(_) => Some(k.rule.words(k.name())),
        _ => None,
    }
}

/// The allowed values of `path` in words.
pub fn allowed_values(path: &str) -> Option<String> {
    find(path).map(Key::allowed)
}

/// `allowed <range>` for `path`, or an empty string for an unknown path.
pub fn allowed(path: &str) -> String {
    match allowed_values(path) {
        Some(a) => format!("allowed {a}"),
        None => String::new(),
    }
}

/// The rule of `path` (`particles.masses[1]`: the rule of each mass).
fn rule(path: &str) -> Rule {
    find(path).map_or(FINITE, |k| k.rule)
}

/// `path = v is out of range: allowed ...`, the message of a refused value.
fn refusal(path: &str, shown: impl std::fmt::Display) -> String {
    format!("{path} = {shown} is out of range: {}", allowed(path))
}

/// Check an integer against the rule of `path`: `Err` holds the message.
pub fn check_int(path: &str, v: u64) -> Result<u64, String> {
    if rule(path).check_int(v) {
        Ok(v)
    } else {
        Err(refusal(path, v))
    }
}

/// Check a real against the rule of `path` (finite, within its bounds): `Err`
/// holds the message.
pub fn check_real(path: &str, v: f64) -> Result<f64, String> {
    if rule(path).check_real(v) {
        Ok(v)
    } else {
        Err(refusal(path, crate::number::num(v)))
    }
}

/// Check a string against the rule of `path`: `Err` holds the message.
pub fn check_str<'s>(path: &str, v: &'s str) -> Result<&'s str, String> {
    if rule(path).check_str(v) {
        Ok(v)
    } else {
        let shown = toml::Value::String(v.to_string());
        let why = match rule(path) {
            Rule::Choice(_) | Rule::Named(_) => "is unknown",
            _ => "is invalid",
        };
        Err(format!("{path} = {shown} {why}: {}", allowed(path)))
    }
}

/// The documentation table (Markdown) of every key.
pub fn markdown_table() -> String {
    let mut s = String::from("| key | type | unit | allowed | meaning |\n|---|---|---|---|---|\n");
    for k in KEYS {
        s += &format!(
            "| `{}` | {} | {} | {} | {} |\n",
            k.path,
            k.ty,
            k.unit,
            k.allowed().replace('|', "\\|"),
            k.about
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accuracy_choices_are_the_presets() {
        assert_eq!(
            choices("accuracy").unwrap(),
            "\"fast\", \"balanced\" or \"accurate\""
        );
    }

    #[test]
    fn words_follow_the_rules() {
        assert_eq!(allowed_values("dim").unwrap(), "2 or 3");
        assert_eq!(allowed_values("steps").unwrap(), "0 to 2^63 - 1");
        assert_eq!(allowed_values("box.jitter").unwrap(), "0 <= jitter < 0.5");
        assert_eq!(allowed_values("box.dx").unwrap(), "> 0 and finite");
        assert_eq!(allowed_values("eos.gamma").unwrap(), "1 to 16");
        assert_eq!(
            allowed_values("time.dt_fraction").unwrap(),
            "0 < dt_fraction <= 1; give dt or dt_fraction, not both"
        );
    }

    /// The value each rule offers as bad is refused by the rule's own check.
    #[test]
    fn every_bad_value_breaks_its_rule() {
        for k in KEYS {
            let bad = k.rule.bad_value().expect("a bad value");
            let v: toml::Value = format!("x = {bad}").parse::<toml::Table>().unwrap()["x"].clone();
            let refused = match (&k.rule, &v) {
                (Rule::Cross { .. }, _) => true,
                (_, toml::Value::Integer(i)) if *i < 0 => true,
                (_, toml::Value::Integer(i)) => !k.rule.check_int(*i as u64),
                (_, toml::Value::Float(x)) => !k.rule.check_real(*x),
                (Rule::Bool, toml::Value::String(_)) => true,
                (_, toml::Value::String(s)) => !k.rule.check_str(s),
                _ => false,
            };
            assert!(refused, "{}: {bad}", k.path);
        }
    }
}

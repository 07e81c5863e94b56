//! Where a scene came from, for error messages: `file:line:column` of a key and
//! the key path at the offset of a TOML error.

use crate::error::Failure;
use crate::keys;
use toml::de::{DeTable, DeValue};

/// Where a scene came from, for error messages.
#[derive(Clone, Debug)]
pub struct Source {
    /// File name or `preset NAME`.
    pub origin: String,
    /// The TOML text.
    pub text: String,
    /// Keys overridden on the command line (`--set`, `--seed`, `--steps`).
    pub overridden: Vec<String>,
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn walk<'a, 'i>(t: &'a DeTable<'i>, path: &str) -> Option<&'a toml::Spanned<DeValue<'i>>> {
    let mut parts = path.split('.');
    let first = parts.next()?;
    let mut cur = t.get(first)?;
    for p in parts {
        cur = cur.get_ref().as_table()?.get(p)?;
    }
    Some(cur)
}

/// The innermost dotted key whose value span contains `offset`.
fn path_at(t: &DeTable<'_>, offset: usize, prefix: &str) -> Option<String> {
    for (k, v) in t.iter() {
        let path = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        let span = v.span();
        let kspan = k.span();
        if let Some(sub) = v.get_ref().as_table()
            && let Some(p) = path_at(sub, offset, &path)
        {
            return Some(p);
        }
        if span.contains(&offset) || kspan.contains(&offset) {
            return Some(path);
        }
    }
    None
}

/// The innermost table whose span contains `offset` (a missing field is reported
/// at its table).
fn table_at(t: &DeTable<'_>, offset: usize, prefix: &str) -> Option<String> {
    for (k, v) in t.iter() {
        let Some(sub) = v.get_ref().as_table() else {
            continue;
        };
        let path = if prefix.is_empty() {
            k.get_ref().to_string()
        } else {
            format!("{prefix}.{}", k.get_ref())
        };
        if v.span().contains(&offset) || k.span().contains(&offset) {
            return table_at(sub, offset, &path).or(Some(path));
        }
    }
    None
}

impl Source {
    /// `origin:line:column` of the value at `path` (`box.n[2]` points at the element),
    /// or `origin (from the command line)` for an overridden key.
    pub fn locate(&self, path: &str) -> String {
        let base = path.split('[').next().unwrap_or(path);
        if self
            .overridden
            .iter()
            .any(|o| o == base || base.starts_with(&format!("{o}.")))
        {
            return format!("{} (--set {base})", self.origin);
        }
        let Ok(doc) = DeTable::parse(&self.text) else {
            return self.origin.clone();
        };
        let Some(v) = walk(doc.get_ref(), base) else {
            return self.origin.clone();
        };
        let mut span = v.span();
        if let Some(i) = path
            .split('[')
            .nth(1)
            .and_then(|s| s.trim_end_matches(']').parse::<usize>().ok())
            && let Some(e) = v.get_ref().as_array().and_then(|a| a.get(i))
        {
            span = e.span();
        }
        let (l, c) = line_col(&self.text, span.start);
        format!("{}:{l}:{c}", self.origin)
    }

    /// A bad-input failure about `path`: `origin:line:col: path = value ...`.
    pub fn bad(&self, path: &str, msg: impl std::fmt::Display) -> Failure {
        Failure::input(format!("{}: {msg}", self.locate(path)))
    }

    pub(crate) fn serde_error(&self, e: &toml::de::Error) -> Failure {
        let msg = e.message().trim().to_string();
        let Some(span) = e.span() else {
            return Failure::input(format!("{}: {msg}", self.origin));
        };
        let (l, c) = line_col(&self.text, span.start);
        // `duplicate key`, reported at the key: name it, in its table.
        if msg.starts_with("duplicate key") {
            let key = self
                .text
                .get(span.clone())
                .unwrap_or("")
                .trim()
                .trim_matches('"');
            let table = self.text[..span.start]
                .lines()
                .rev()
                .map(str::trim)
                .find(|l| l.starts_with('[') && !l.starts_with("[["))
                .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
            let full = match table {
                Some(t) if !key.contains('.') => format!("{t}.{key}"),
                _ => key.to_string(),
            };
            return Failure::input(format!(
                "{}:{l}:{c}: {full} is given twice: allowed each key once",
                self.origin
            ));
        }
        let doc = DeTable::parse(&self.text).ok();
        // `missing field `dx``, reported at its table: name the full key.
        if let Some(field) = msg
            .strip_prefix("missing field `")
            .and_then(|r| r.strip_suffix('`'))
        {
            let table = doc
                .as_ref()
                .and_then(|d| table_at(d.get_ref(), span.start, ""));
            // The innermost table around the span that has such a key (a
            // top-level field is reported at a span inside some table).
            let mut key = field.to_string();
            let mut t = table.as_deref();
            while let Some(tab) = t {
                let k = format!("{tab}.{field}");
                if keys::find(&k).is_some() {
                    key = k;
                    break;
                }
                t = tab.rsplit_once('.').map(|x| x.0);
            }
            let allowed = keys::allowed(&key);
            let sep = if allowed.is_empty() { "" } else { ": " };
            return Failure::input(format!(
                "{}:{l}:{c}: {key} is missing{sep}{allowed}",
                self.origin
            ));
        }
        let mut path = doc.and_then(|d| path_at(d.get_ref(), span.start, ""));
        // A value of the wrong type may itself be a table (`name = { a = 1 }`): name
        // the scene key it stands for, not a key inside it.
        if !msg.starts_with("unknown field")
            && let Some(p) = &path
            && keys::find(p).is_none()
        {
            let mut parent = p.as_str();
            while let Some((up, _)) = parent.rsplit_once('.') {
                parent = up;
                if keys::find(parent).is_some() {
                    path = Some(parent.to_string());
                    break;
                }
            }
        }
        match path {
            Some(p) => {
                let allowed = keys::allowed(&p);
                let sep = if allowed.is_empty() { "" } else { "; " };
                Failure::input(format!("{}:{l}:{c}: {p}: {msg}{sep}{allowed}", self.origin))
            }
            None => Failure::input(format!("{}:{l}:{c}: {msg}", self.origin)),
        }
    }
}

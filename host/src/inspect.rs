//! `sdpd inspect`: channels, message counts, step range, how the run ended, and the
//! scene stored in a trace. Reads finished traces through their summary and
//! unfinished ones (`.part`) by streaming as far as they go.

use crate::error::{Failure, InputContext, Result};
use mcap::records::Record;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// One channel of a trace.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ChannelInfo {
    /// Topic.
    pub topic: String,
    /// Schema name.
    pub schema: String,
    /// Schema encoding.
    pub schema_encoding: String,
    /// Message encoding.
    pub encoding: String,
    /// Messages.
    pub messages: u64,
}

/// What a trace holds.
#[derive(Clone, Debug, Default)]
pub struct TraceInfo {
    /// Channels by id.
    pub channels: BTreeMap<u16, ChannelInfo>,
    /// Metadata records by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// First and last step of `/observables`.
    pub steps: Option<(u64, u64)>,
    /// First and last log time.
    pub log_times: Option<(u64, u64)>,
    /// Whether the file has a summary and footer (a finished trace).
    pub finished: bool,
    /// Why reading stopped early, for an unfinished trace.
    pub truncated: Option<String>,
}

fn span(r: &mut Option<(u64, u64)>, x: u64) {
    *r = Some(match *r {
        None => (x, x),
        Some((a, b)) => (a.min(x), b.max(x)),
    });
}

/// Read everything `inspect` shows from the bytes of a trace.
pub fn read(name: &str, buf: &[u8]) -> Result<TraceInfo> {
    if buf.len() < 8 || &buf[..8] != mcap::MAGIC {
        return Err(Failure::input(format!(
            "trace {name}: not an MCAP file (wrong magic): allowed a trace written by sdpd run"
        )));
    }
    let mut info = TraceInfo {
        finished: mcap::Summary::read(buf).ok().flatten().is_some(),
        ..TraceInfo::default()
    };
    let mut observables: Option<u16> = None;
    let stream = mcap::MessageStream::new(buf).input(format!("trace {name}"))?;
    for m in stream {
        let m = match m {
            Ok(m) => m,
            Err(e) => {
                info.truncated = Some(e.to_string());
                break;
            }
        };
        let id = m.channel.id;
        let entry = info.channels.entry(id).or_insert_with(|| ChannelInfo {
            topic: m.channel.topic.clone(),
            schema: m
                .channel
                .schema
                .as_ref()
                .map_or(String::new(), |s| s.name.clone()),
            schema_encoding: m
                .channel
                .schema
                .as_ref()
                .map_or(String::new(), |s| s.encoding.clone()),
            encoding: m.channel.message_encoding.clone(),
            messages: 0,
        });
        entry.messages += 1;
        if entry.topic == "/observables" {
            observables = Some(id);
        }
        span(&mut info.log_times, m.log_time);
        if observables == Some(id)
            && let Ok(v) = serde_json::from_slice::<serde_json::Value>(&m.data)
            && let Some(s) = v.get("step").and_then(|s| s.as_u64())
        {
            span(&mut info.steps, s);
        }
    }
    // Channels without messages, and metadata records, from a linear pass.
    if let Ok(reader) = mcap::read::LinearReader::new(buf) {
        for rec in reader {
            match rec {
                Ok(Record::Metadata(m)) => {
                    info.metadata.insert(m.name, m.metadata);
                }
                Ok(Record::Channel(c)) => {
                    info.channels.entry(c.id).or_insert_with(|| ChannelInfo {
                        topic: c.topic.clone(),
                        schema: String::new(),
                        schema_encoding: String::new(),
                        encoding: c.message_encoding.clone(),
                        messages: 0,
                    });
                }
                Ok(_) => {}
                Err(_) => break,
            }
        }
    }
    Ok(info)
}

/// The `inspect` report.
pub fn report(path: &Path) -> Result<String> {
    let name = path.display().to_string();
    let buf = std::fs::read(path).input(format!("trace {name}"))?;
    let info = read(&name, &buf)?;
    let mut s = String::new();
    let state = if info.finished {
        "finished".to_string()
    } else {
        format!(
            "NOT finished{}",
            info.truncated
                .as_ref()
                .map_or(String::new(), |t| format!(": {t}"))
        )
    };
    let _ = writeln!(s, "trace      {name} ({} bytes, {state})", buf.len());
    let meta = info.metadata.get("sdpd");
    if let Some(m) = meta {
        let g = |k: &str| m.get(k).map_or("?", |v| v.as_str());
        let _ = writeln!(
            s,
            "scene      {} (physics hash {}), units {}, seed {}",
            g("scene_name"),
            g("scene_hash"),
            g("units"),
            g("seed")
        );
        let _ = writeln!(
            s,
            "written by sdpd {} (commit {}, {}), log time {} ticks per {} time unit",
            g("sdpd_version"),
            g("commit"),
            g("precision"),
            g("log_time_per_time_unit"),
            g("time_unit")
        );
        if let Some(r) = m.get("resumed_from") {
            let _ = writeln!(s, "resumed    from {r}");
        }
    }
    match info.steps {
        Some((a, b)) => {
            let _ = writeln!(s, "steps      {a} to {b} (from /observables)");
        }
        None => {
            let _ = writeln!(s, "steps      none recorded in /observables");
        }
    }
    if let Some(e) = info.metadata.get("sdpd.end") {
        let g = |k: &str| e.get(k).map_or("?", |v| v.as_str());
        let _ = write!(
            s,
            "ended      {} at step {} (state-hash {})",
            g("status"),
            g("last_step"),
            g("state_hash")
        );
        if let Some(err) = e.get("error") {
            let _ = write!(s, ": {err}");
        }
        s.push('\n');
    }
    let _ = writeln!(s, "channels");
    for c in info.channels.values() {
        let _ = writeln!(
            s,
            "  {:<13} {:<22} {}/{}  {} messages",
            c.topic, c.schema, c.encoding, c.schema_encoding, c.messages
        );
    }
    if let Some(scene) = meta.and_then(|m| m.get("scene")) {
        let _ = writeln!(s, "scene file stored in the trace:\n{scene}");
    }
    Ok(s)
}

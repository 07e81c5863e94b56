//! `sdpd inspect`: channels, message counts, step range, how the run ended, and the
//! scene stored in a trace. Reads finished traces through their summary and
//! unfinished ones (`.part`) by streaming as far as they go. Every chunk's CRC is
//! checked and the end record compared with what was read
//! ([`crate::salvage::scan`]): a damaged trace is refused (exit 2) unless the
//! caller salvages what is readable ([`check_intact`]).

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
    /// What is damaged (empty for an intact trace; a `.part` cut off by a killed
    /// run is not damaged).
    pub problems: Vec<String>,
}

/// What is damaged in the trace `buf`: a record that does not read (a chunk whose
/// CRC or compression fails) before the end of the file, a summary that does not
/// read or counts other messages than the data holds, a finished file without its
/// end record, or an end record whose last step is not the last step read.
pub fn problems(buf: &[u8]) -> Vec<String> {
    let scan = crate::salvage::scan(buf);
    let mut out = Vec::new();
    if let Some(p) = &scan.problem
        && (scan.end_magic || !scan.cut_short)
    {
        out.push(p.clone());
    }
    let reached = scan.step_reached();
    // The end record: as read, or through the summary's index when the data
    // before it is damaged.
    let mut end = scan.end().map(|e| e.map.clone());
    if scan.end_magic {
        match mcap::Summary::read(buf) {
            Err(e) => out.push(format!("the summary does not read: {e}")),
            Ok(None) => out.push("the file has no summary".into()),
            Ok(Some(sum)) => {
                if let Some(st) = &sum.stats
                    && scan.problem.is_none()
                    && st.message_count != scan.messages()
                {
                    out.push(format!(
                        "{} messages read, but the summary counts {}",
                        scan.messages(),
                        st.message_count
                    ));
                }
                if end.is_none() {
                    end = sum
                        .metadata_indexes
                        .iter()
                        .filter(|m| m.name == "sdpd.end")
                        .find_map(|m| mcap::read::metadata(buf, m).ok())
                        .map(|m| m.metadata);
                }
            }
        }
        if scan.problem.is_none() && !scan.data_end {
            out.push("the data section has no end".into());
        }
        if end.is_none() {
            out.push("no sdpd.end record was read".into());
        }
    }
    if let Some(e) = &end
        && let Some(last) = e.get("last_step").and_then(|v| v.parse::<u64>().ok())
        && let Some(r) = reached
        && r != last
    {
        out.push(format!(
            "the end record says the run ended at step {last}, but the readable records end at step {r}"
        ));
    }
    out
}

/// Refuse (exit 2) a damaged trace, naming the file and what is wrong; with
/// `salvage`, warn on stderr instead and go on with what is readable.
pub fn check_intact(name: &str, info: &TraceInfo, salvage: bool) -> Result<()> {
    if info.problems.is_empty() {
        return Ok(());
    }
    let what = info.problems.join("; ");
    if salvage {
        eprintln!("warning: trace {name} is damaged: {what}; using what is readable (--salvage)");
        return Ok(());
    }
    Err(Failure::input(format!(
        "trace {name} is damaged: {what}: allowed an intact trace (--salvage uses what is readable; sdpd recover {name} -o NEW.mcap writes a trace of the intact part)"
    )))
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
        problems: problems(buf),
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
    report_with(path, false)
}

/// The `inspect` report; `salvage`: of what is readable of a damaged trace (else
/// refused, [`check_intact`]).
pub fn report_with(path: &Path, salvage: bool) -> Result<String> {
    let name = path.display().to_string();
    let buf = std::fs::read(path).input(format!("trace {name}"))?;
    let info = read(&name, &buf)?;
    check_intact(&name, &info, salvage)?;
    let mut s = String::new();
    let state = if !info.problems.is_empty() {
        format!("DAMAGED: {}", info.problems.join("; "))
    } else if info.finished {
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

//! Reading the time series `analyze` needs out of an sdpd trace: the scene from
//! the `sdpd` metadata record, and every `/observables` and `/profiles` message.

use crate::error::{Failure, InputContext, Result};
use crate::scenefile::{self, Spec};
use std::path::Path;

/// One `/observables` message, as the trace writes it.
pub type Obs = crate::trace::Observables;
/// One `/profiles` message, as the trace writes it.
pub type Prof = crate::trace::Profiles;

/// A trace read for analysis.
#[derive(Clone, Debug)]
pub struct TraceData {
    /// The path as given.
    pub path: String,
    /// The scene stored in the trace.
    pub spec: Spec,
    /// `completed`, `interrupted`, `failed`, or `unfinished` (no end record).
    pub status: String,
    /// Observations in step order (duplicated steps dropped).
    pub obs: Vec<Obs>,
    /// Profiles in step order.
    pub prof: Vec<Prof>,
    /// The length of every bond of every chain in each `/chains` frame, frames in
    /// step order (the step from the frame's log time), bonds chain by chain.
    pub bond_frames: Vec<(u64, Vec<f64>)>,
    /// The legacy physics hash of the scene (`scene_hash` metadata,
    /// [`crate::render::legacy_physics_hash`]), which a resumed run shares with the
    /// run it continues. Traces keep the legacy hash (checkpoints moved to
    /// [`crate::identity::physics_hash`]) so that segments written by any version
    /// join.
    pub scene_hash: String,
}

/// Read `path`: bad input (exit 2) when it is missing, not MCAP, not written by
/// sdpd, damaged (a chunk's CRC, the summary, the end record: see
/// [`crate::inspect::check_intact`]), or its stored scene does not parse.
pub fn read(path: &Path) -> Result<TraceData> {
    read_with(path, false)
}

/// [`read`]; `salvage`: use what is readable of a damaged trace, with a warning.
pub fn read_with(path: &Path, salvage: bool) -> Result<TraceData> {
    let name = path.display().to_string();
    let buf = std::fs::read(path).input(format!("trace {name}"))?;
    let info = crate::inspect::read(&name, &buf)?;
    crate::inspect::check_intact(&name, &info, salvage)?;
    let Some(meta) = info.metadata.get("sdpd") else {
        return Err(Failure::input(format!(
            "trace {name}: no `sdpd` metadata record: allowed a trace written by sdpd run"
        )));
    };
    let Some(scene) = meta.get("scene") else {
        return Err(Failure::input(format!(
            "trace {name}: the `sdpd` metadata record has no scene: allowed a trace written by sdpd run"
        )));
    };
    let origin = format!("scene stored in trace {name}");
    let (spec, _) = scenefile::parse(&origin, scene, &[])?;
    let status = info
        .metadata
        .get("sdpd.end")
        .and_then(|e| e.get("status").cloned())
        .unwrap_or_else(|| "unfinished".to_string());
    let mut obs: Vec<Obs> = Vec::new();
    let mut prof: Vec<Prof> = Vec::new();
    let mut frames: Vec<(u64, Vec<f64>)> = Vec::new();
    let ticks: f64 = meta
        .get("log_time_per_time_unit")
        .and_then(|t| t.parse().ok())
        .unwrap_or(1e9);
    let ticks_per_step = ticks * spec.config.dt as f64;
    let stream = mcap::MessageStream::new(&buf).input(format!("trace {name}"))?;
    for m in stream {
        let Ok(m) = m else { break };
        match m.channel.topic.as_str() {
            "/observables" => {
                let o: Obs = serde_json::from_slice(&m.data)
                    .input(format!("trace {name}: /observables message"))?;
                obs.push(o);
            }
            "/profiles" => {
                let p: Prof = serde_json::from_slice(&m.data)
                    .input(format!("trace {name}: /profiles message"))?;
                prof.push(p);
            }
            "/chains" => {
                let f: serde_json::Value = serde_json::from_slice(&m.data)
                    .input(format!("trace {name}: /chains message"))?;
                let step = (m.log_time as f64 / ticks_per_step).round() as u64;
                frames.push((step, bond_lengths(&f)));
            }
            _ => {}
        }
    }
    obs.sort_by_key(|o| o.step);
    obs.dedup_by_key(|o| o.step);
    prof.sort_by_key(|p| p.step);
    prof.dedup_by_key(|p| p.step);
    frames.sort_by_key(|f| f.0);
    frames.dedup_by_key(|f| f.0);
    if obs.is_empty() {
        return Err(Failure::input(format!(
            "trace {name}: no /observables messages: allowed a trace with output.observe_every > 0"
        )));
    }
    Ok(TraceData {
        path: name,
        spec,
        status,
        obs,
        prof,
        bond_frames: frames,
        scene_hash: meta.get("scene_hash").cloned().unwrap_or_default(),
    })
}

/// The bond lengths of one `/chains` frame (a `foxglove.SceneUpdate` whose lines
/// are the chains, unwrapped): `|p[k+1] - p[k]|` along every line.
fn bond_lengths(frame: &serde_json::Value) -> Vec<f64> {
    let mut out = Vec::new();
    let lines = frame["entities"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|e| e["lines"].as_array())
        .flatten();
    for line in lines {
        let pts: Vec<[f64; 3]> = line["points"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|p| ["x", "y", "z"].map(|a| p[a].as_f64().unwrap_or(f64::NAN)))
            .collect();
        for w in pts.windows(2) {
            let d = [w[1][0] - w[0][0], w[1][1] - w[0][1], w[1][2] - w[0][2]];
            out.push((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt());
        }
    }
    out
}

/// Join the traces that continue one another: a run and its resumes share the
/// scene's physics hash and seed, and each starts no later than the first step of
/// the observation grid (the multiples of `observe_every`, the steps the
/// measurements use) that the one before it did not reach. A resume starts at its
/// checkpoint's step; an interrupted segment may run past the checkpoint its
/// successor resumed from, with the same states, since resume is bit-identical;
/// a killed one ends at its last complete record, which may be the grid step
/// before a checkpoint that is not on the grid. Joined traces keep the first
/// one's path with ` + ` and the others' appended, the last one's status, and every
/// observation, profile and frame once (by step). Traces of other runs are kept
/// apart and in their order.
pub fn join_segments(traces: Vec<TraceData>) -> Vec<TraceData> {
    let mut out: Vec<TraceData> = Vec::new();
    let mut rest = traces;
    // Stable: sort each run's segments by their first step, runs in input order.
    let key = |t: &TraceData| (t.scene_hash.clone(), t.spec.config.seed);
    while !rest.is_empty() {
        let k = key(&rest[0]);
        let (mut run, others): (Vec<_>, Vec<_>) = rest.into_iter().partition(|t| key(t) == k);
        rest = others;
        run.sort_by_key(|t| t.obs[0].step);
        let mut cur = run.remove(0);
        for next in run {
            let last = cur.obs.last().map_or(0, |o| o.step);
            let every = cur.spec.output.observe_every.max(1);
            let next_grid = last - last % every + every;
            if cur.scene_hash.is_empty() || next.obs[0].step > next_grid {
                out.push(std::mem::replace(&mut cur, next));
                continue;
            }
            let from = next.obs[0].step;
            cur.path = format!("{} + {}", cur.path, next.path);
            cur.status = next.status;
            // The later segment replaces the earlier one from its first step (both
            // hold the same states there).
            cur.obs.retain(|o| o.step < from);
            cur.obs.extend(next.obs);
            cur.bond_frames.retain(|f| f.0 < from);
            cur.bond_frames.extend(next.bond_frames);
            cur.prof.retain(|p| p.step < from);
            cur.prof.extend(next.prof);
            cur.spec.steps = next.spec.steps;
        }
        out.push(cur);
    }
    out
}

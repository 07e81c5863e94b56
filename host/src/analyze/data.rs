//! Reading the time series `analyze` needs out of an sdpd trace: the scene from
//! the `sdpd` metadata record, and every `/observables` and `/profiles` message.

use crate::error::{Failure, InputContext, Result};
use crate::scenefile::{self, Spec};
use serde::Deserialize;
use std::path::Path;

/// One `/observables` message (the fields `analyze` reads).
#[derive(Clone, Debug, Deserialize)]
pub struct Obs {
    /// Step.
    pub step: u64,
    /// Simulation time.
    pub time: f64,
    /// `Rg^2` per chain.
    pub rg2: Vec<f64>,
    /// `Re^2` per chain.
    pub re2: Vec<f64>,
    /// Centre of mass per chain.
    #[serde(default)]
    pub com: Option<Vec<[f64; 3]>>,
    /// Rouse modes per chain.
    #[serde(default)]
    pub rouse: Option<Vec<Vec<[f64; 3]>>>,
    /// Wave numbers.
    #[serde(default)]
    pub k: Option<Vec<f64>>,
    /// `S(k)` per chain.
    #[serde(default)]
    pub sk: Option<Vec<Vec<f64>>>,
}

/// One `/profiles` message.
#[derive(Clone, Debug, Deserialize)]
pub struct Prof {
    /// Step.
    pub step: u64,
    /// Slab centres.
    pub y: Vec<f64>,
    /// Mean `v_x` per slab.
    pub vx: Vec<f64>,
    /// Number density `density[kind][slab]`.
    pub density: Vec<Vec<f64>>,
    /// Shear stress per slab.
    #[serde(default)]
    pub tau_xy: Option<Vec<f64>>,
    /// `N1` per slab.
    #[serde(default)]
    pub n1: Option<Vec<f64>>,
    /// `N2` per slab.
    #[serde(default)]
    pub n2: Option<Vec<f64>>,
    /// `[sigma_xx, sigma_yy, sigma_zz]` per slab.
    #[serde(default)]
    pub sigma_diag: Option<Vec<[f64; 3]>>,
}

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
}

/// Read `path`: bad input (exit 2) when it is missing, not MCAP, not written by
/// sdpd, or its stored scene does not parse.
pub fn read(path: &Path) -> Result<TraceData> {
    let name = path.display().to_string();
    let buf = std::fs::read(path).input(format!("trace {name}"))?;
    let info = crate::inspect::read(&name, &buf)?;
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
            _ => {}
        }
    }
    obs.sort_by_key(|o| o.step);
    obs.dedup_by_key(|o| o.step);
    prof.sort_by_key(|p| p.step);
    prof.dedup_by_key(|p| p.step);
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
    })
}

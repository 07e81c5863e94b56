//! Traces read back with the Rust `mcap` reader: channels, schemas, message counts
//! from the cadences, point clouds that hold the final state, observables that equal
//! the core's observables of the checkpointed state, the metadata record.

mod common;
use base64::Engine as _;
use common::*;
use sdpd::HeapStore;
use sdpd_cli::checkpoint;
use sdpd_cli::scenefile::{self, Spec};
use serde_json::Value;
use std::collections::BTreeMap;

fn messages(buf: &[u8]) -> BTreeMap<String, Vec<(u64, Value)>> {
    let mut m: BTreeMap<String, Vec<(u64, Value)>> = BTreeMap::new();
    for msg in mcap::MessageStream::new(buf).unwrap() {
        let msg = msg.unwrap();
        assert_eq!(msg.channel.message_encoding, "json");
        let v: Value = serde_json::from_slice(&msg.data).unwrap();
        m.entry(msg.channel.topic.clone())
            .or_default()
            .push((msg.log_time, v));
    }
    m
}

#[test]
fn run_without_scene_writes_the_default_trace() {
    let d = scratch();
    let out = ok(d.path(), &["run", "--steps", "50", "--frames-every", "25"]);
    assert!(out.contains("trace out/default.mcap"), "{out}");
    let buf = std::fs::read(d.path().join("out/default.mcap")).unwrap();
    let summary = mcap::Summary::read(&buf)
        .unwrap()
        .expect("a finished trace has a summary");
    let mut topics: Vec<(String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().unwrap();
            (c.topic.clone(), s.name.clone(), s.encoding.clone())
        })
        .collect();
    topics.sort();
    assert_eq!(
        topics,
        vec![
            (
                "/chains".into(),
                "foxglove.SceneUpdate".into(),
                "jsonschema".into()
            ),
            (
                "/observables".into(),
                "sdpd.Observables".into(),
                "jsonschema".into()
            ),
            (
                "/particles".into(),
                "foxglove.PointCloud".into(),
                "jsonschema".into()
            ),
            (
                "/profiles".into(),
                "sdpd.Profiles".into(),
                "jsonschema".into()
            ),
        ]
    );
    assert!(!summary.chunk_indexes.is_empty(), "the trace is chunked");
    assert!(
        summary
            .chunk_indexes
            .iter()
            .all(|c| c.compression == "zstd"),
        "chunks are zstd-compressed"
    );
    // Every schema is valid JSON.
    for c in summary.channels.values() {
        let s = c.schema.as_ref().unwrap();
        let v: Value = serde_json::from_slice(&s.data).unwrap();
        assert_eq!(v["title"], s.name.as_str());
    }
    let m = messages(&buf);
    // Frames at 0, 25, 50; observations at the preset's cadence, from step 0.
    let every = Spec::from_preset(sdpd::preset::default_scene())
        .output
        .observe_every;
    assert!(every > 1 && 50 % every == 0);
    assert_eq!(m["/particles"].len(), 3);
    assert_eq!(m["/chains"].len(), 3);
    assert_eq!(m["/observables"].len() as u64, 50 / every + 1);
    assert_eq!(m["/profiles"].len() as u64, 50 / every + 1);
}

#[test]
fn trace_holds_the_checkpointed_state_and_its_observables() {
    let d = scratch();
    ok(
        d.path(),
        &[
            "run",
            "golden",
            "--steps",
            "30",
            "--frames-every",
            "10",
            "--observe-every",
            "5",
            "-q",
            "--out",
            "t/g.mcap",
        ],
    );
    let buf = std::fs::read(d.path().join("t/g.mcap")).unwrap();
    let m = messages(&buf);
    let ck = checkpoint::read(&d.path().join("t/g.ckpt")).unwrap();
    assert_eq!(ck.step, 30);
    let (spec, src) = scenefile::parse("ck", &ck.scene_toml, &[]).unwrap();
    let params = sdpd::Params::new(&spec.config).unwrap();
    let mut store = HeapStore::new(ck.sizes(&params));
    let sim = ck.restore(params, &mut store).unwrap();
    let _ = src;

    // Log time is simulation time in ns-scaled ticks; steps 0, 10, 20, 30.
    let frames = &m["/particles"];
    assert_eq!(frames.len(), 4);
    for (k, (lt, v)) in frames.iter().enumerate() {
        let t = ((((k * 10) as sdpd::Real) * spec.config.dt) as f64 * 1e9).round() as u64;
        assert_eq!(*lt, t);
        assert_eq!(v["timestamp"]["sec"].as_u64().unwrap(), t / 1_000_000_000);
        assert_eq!(v["timestamp"]["nsec"].as_u64().unwrap(), t % 1_000_000_000);
        assert_eq!(v["point_stride"], 20);
    }
    // The last point cloud is the checkpointed state, as float32.
    let last = &frames.last().unwrap().1;
    let data = base64::engine::general_purpose::STANDARD
        .decode(last["data"].as_str().unwrap())
        .unwrap();
    assert_eq!(data.len(), sim.len() * 20);
    let f = |i: usize, o: usize| {
        f32::from_le_bytes(data[i * 20 + o..i * 20 + o + 4].try_into().unwrap())
    };
    for i in 0..sim.len() {
        let p = sim.positions()[i];
        let v = sim.velocities()[i];
        assert_eq!(f(i, 0), p.x as f32);
        assert_eq!(f(i, 4), p.y as f32);
        assert_eq!(f(i, 8), p.z as f32);
        assert_eq!(f(i, 12), v.x as f32);
        let kind = u32::from_le_bytes(data[i * 20 + 16..i * 20 + 20].try_into().unwrap());
        assert_eq!(kind, sim.kinds()[i] as u32);
    }
    let fields: Vec<&str> = last["fields"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(fields, ["x", "y", "z", "vx", "kind"]);

    // Chains: one line strip per chain with one point per bead, bonds short.
    let chains = &m["/chains"].last().unwrap().1;
    let lines = chains["entities"][0]["lines"].as_array().unwrap();
    assert_eq!(lines.len(), sim.chains().len());
    for (c, l) in lines.iter().enumerate() {
        let pts = l["points"].as_array().unwrap();
        assert_eq!(pts.len(), sim.chains()[c].len as usize);
        for w in pts.windows(2) {
            let d2: f64 = ["x", "y", "z"]
                .iter()
                .map(|a| {
                    let d = w[1][a].as_f64().unwrap() - w[0][a].as_f64().unwrap();
                    d * d
                })
                .sum();
            assert!(
                d2.sqrt() < spec.config.fene.r0 as f64,
                "unwrapped bonds are short"
            );
        }
    }

    // Observables every 5 steps; the last equals the core's observables of the
    // checkpointed state, exactly.
    let obs = &m["/observables"];
    let steps: Vec<u64> = obs
        .iter()
        .map(|(_, v)| v["step"].as_u64().unwrap())
        .collect();
    assert_eq!(steps, [0, 5, 10, 15, 20, 25, 30]);
    let want = serde_json::to_value(sdpd_cli::trace::Observables::of(&sim)).unwrap();
    assert_eq!(obs.last().unwrap().1, want);
    let k = sdpd::observe::kinetic(&sim);
    assert_eq!(want["kinetic_energy"].as_f64().unwrap(), k.energy as f64);
    assert_eq!(want["rg2"].as_array().unwrap().len(), 3);
    assert_eq!(
        want["max_bond_stretch"].as_f64().unwrap(),
        sdpd::observe::max_stretch(&sim) as f64
    );

    // Profiles: slab centres across Ly, every particle counted once.
    let prof = &m["/profiles"].last().unwrap().1;
    let y = prof["y"].as_array().unwrap();
    assert_eq!(y.len(), spec.output.profile_slabs as usize);
    let total: u64 = prof["count"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap())
        .sum();
    assert_eq!(total, sim.len() as u64);
    assert_eq!(
        prof["number_density"].as_array().unwrap().len(),
        spec.config.kinds as usize
    );
    let mut slabs = vec![sdpd::observe::Slab::default(); y.len()];
    sdpd::observe::profile(&sim, &mut slabs);
    for (s, v) in slabs.iter().zip(prof["vx"].as_array().unwrap()) {
        assert_eq!(s.vx as f64, v.as_f64().unwrap());
    }

    // Metadata: resolved scene (same physics hash), version, seed, units.
    let info = sdpd_cli::inspect::read("g", &buf).unwrap();
    let meta = &info.metadata["sdpd"];
    let (stored, _) = scenefile::parse("stored", &meta["scene"], &[]).unwrap();
    assert_eq!(stored.config, spec.config);
    assert_eq!(
        meta["scene_hash"],
        format!("0x{:016x}", sdpd_cli::render::legacy_physics_hash(&spec))
    );
    assert_eq!(meta["sdpd_version"], sdpd::VERSION);
    assert_eq!(meta["seed"], "20161");
    assert_eq!(meta["units"], "reduced");
    assert!(!meta["commit"].is_empty());
    let end = &info.metadata["sdpd.end"];
    assert_eq!(end["status"], "completed");
    assert_eq!(end["last_step"], "30");
    assert_eq!(end["state_hash"], format!("0x{:016x}", sim.state_hash()));
    assert_eq!(info.steps, Some((0, 30)));
    assert!(info.finished);
}

#[test]
fn inspect_shows_channels_counts_steps_and_scene() {
    let d = scratch();
    ok(
        d.path(),
        &[
            "run",
            "golden",
            "--steps",
            "8",
            "--frames-every",
            "4",
            "--observe-every",
            "2",
            "-q",
        ],
    );
    let out = ok(d.path(), &["inspect", "out/golden.mcap"]);
    for want in [
        "finished",
        "/particles    foxglove.PointCloud    json/jsonschema  3 messages",
        "/chains       foxglove.SceneUpdate   json/jsonschema  3 messages",
        "/observables  sdpd.Observables       json/jsonschema  5 messages",
        "/profiles     sdpd.Profiles          json/jsonschema  5 messages",
        "steps      0 to 8",
        "ended      completed at step 8",
        "name = \"golden\"",
    ] {
        assert!(out.contains(want), "no {want:?} in\n{out}");
    }
    let o = sdpd(d.path(), &["inspect", "nope.mcap"]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::write(d.path().join("x.mcap"), b"not a trace").unwrap();
    let o = sdpd(d.path(), &["inspect", "x.mcap"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not an MCAP file"));
}

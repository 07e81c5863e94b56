//! The trace format: the topics and their JSON Schemas, the chunking, the
//! log-time scale, and the `sdpd` and `sdpd.end` metadata records. Readers
//! (`inspect`, `analyze`, `salvage`, the Python reader) rely on every byte of it:
//! the channel ids, the schema text and the message encoding.

use sdpd::Real;
use serde_json::{Value, json};
use std::collections::BTreeMap;

/// The channels of a trace, in channel order: a topic's channel id is its
/// position here (the ids are part of the format).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Topic {
    /// `/particles`: foxglove.PointCloud of positions, `vx` and kinds.
    Particles,
    /// `/chains`: foxglove.SceneUpdate line strips, one per chain.
    Chains,
    /// `/observables`: [`super::message::Observables`].
    Observables,
    /// `/profiles`: [`super::message::Profiles`].
    Profiles,
}

impl Topic {
    /// Every topic, in channel order.
    pub const ALL: [Topic; 4] = [
        Topic::Particles,
        Topic::Chains,
        Topic::Observables,
        Topic::Profiles,
    ];

    /// The topic name (`/particles`).
    pub const fn name(self) -> &'static str {
        match self {
            Topic::Particles => "/particles",
            Topic::Chains => "/chains",
            Topic::Observables => "/observables",
            Topic::Profiles => "/profiles",
        }
    }

    /// The schema name (`foxglove.PointCloud`).
    pub const fn schema_name(self) -> &'static str {
        match self {
            Topic::Particles => "foxglove.PointCloud",
            Topic::Chains => "foxglove.SceneUpdate",
            Topic::Observables => "sdpd.Observables",
            Topic::Profiles => "sdpd.Profiles",
        }
    }

    /// The JSON Schema of the topic's messages.
    pub fn schema(self) -> Value {
        match self {
            Topic::Particles => point_cloud_schema(),
            Topic::Chains => scene_update_schema(),
            Topic::Observables => observables_schema(),
            Topic::Profiles => profiles_schema(),
        }
    }

    /// The position in [`Topic::ALL`] (also the index of its channel and count).
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// Bytes per point in `/particles`: x, y, z, vx as float32, kind as uint32.
pub const POINT_STRIDE: usize = 20;
/// Uncompressed bytes of a chunk (a quarter of the mcap default): a killed run
/// loses at most the chunk it was writing. On the default scene the trace is 0.5%
/// larger than with 1 MiB chunks and the run time is the same within its noise.
pub const CHUNK_BYTES: u64 = 256 * 1024;
/// Frame id of every message.
pub const FRAME_ID: &str = "sdpd";

/// Log-time ticks per unit of simulation time: 1e9 (ns per second in SI), times ten
/// until one step is at least one tick.
pub fn ticks_per_time_unit(dt: Real) -> f64 {
    let mut s = 1e9f64;
    while (dt as f64) * s < 1.0 && s < 1e300 {
        s *= 10.0;
    }
    s
}

/// Log-time ticks per unit of simulation time for a trace that ends at step
/// `last_step`: [`ticks_per_time_unit`], divided by ten while the log time of the
/// last step, `last_step * dt * S`, would not fit in the u64 log time (and one step
/// stays at least one tick). So no log time saturates; a run whose last step
/// cannot be given one tick per step within u64 (beyond 1.8e18 to 1.8e19 steps) is
/// refused with the reason.
pub fn log_time_scale(dt: Real, last_step: u64) -> Result<f64, String> {
    let dt = dt as f64;
    let mut s = ticks_per_time_unit(dt as Real);
    let limit = u64::MAX as f64;
    let end = |s: f64| last_step as f64 * dt * s;
    while end(s) >= limit && dt * s >= 10.0 {
        s /= 10.0;
    }
    if end(s) >= limit {
        let most = (limit / (dt * s)).floor();
        return Err(format!(
            "steps = {last_step} with time.dt = {}: the trace's log time (u64 ticks, at least one per step, {s:e} per time unit) cannot reach step {last_step}: allowed steps <= {most:e}",
            crate::number::real(dt as Real)
        ));
    }
    Ok(s)
}

/// Everything the metadata record holds.
#[derive(Clone, Debug)]
pub struct Meta {
    /// Resolved scene file.
    pub scene_toml: String,
    /// Scene name.
    pub name: String,
    /// The legacy physics hash of the scene ([`crate::render::legacy_physics_hash`]):
    /// the key that joins the segments of a run, the same in traces of every version.
    pub scene_hash: u64,
    /// Seed.
    pub seed: u64,
    /// `si` or `reduced`.
    pub units: &'static str,
    /// Step the trace starts at (non-zero for a resumed run).
    pub first_step: u64,
    /// Time step.
    pub dt: Real,
    /// Step the run ends at (sets the log-time scale, [`log_time_scale`]).
    pub last_step: u64,
    /// Checkpoint this run was resumed from, if any.
    pub resumed_from: Option<String>,
}

/// How a run ended, for the `sdpd.end` record.
#[derive(Clone, Debug)]
pub struct End {
    /// `completed`, `interrupted` or `failed`.
    pub status: &'static str,
    /// Last step in the trace (the last good state).
    pub last_step: u64,
    /// State hash at that step.
    pub state_hash: u64,
    /// The core's error for a failed run.
    pub error: Option<String>,
}

impl End {
    /// The keys of the `sdpd.end` record.
    pub fn record(&self) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        m.insert("status".into(), self.status.into());
        m.insert("last_step".into(), self.last_step.to_string());
        m.insert("state_hash".into(), format!("0x{:016x}", self.state_hash));
        if let Some(e) = &self.error {
            m.insert("error".into(), e.clone());
        }
        m
    }
}

// ---------------------------------------------------------------- schemas

fn number() -> Value {
    json!({"type": "number"})
}

fn xyz(title: &str, names: &[&str]) -> Value {
    let mut props = serde_json::Map::new();
    for n in names {
        props.insert((*n).to_string(), number());
    }
    json!({"title": title, "type": "object", "properties": props})
}

fn time_schema() -> Value {
    json!({"type": "object", "title": "time", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}})
}

fn pose_schema() -> Value {
    json!({"title": "foxglove.Pose", "type": "object", "properties": {
        "position": xyz("foxglove.Vector3", &["x", "y", "z"]),
        "orientation": xyz("foxglove.Quaternion", &["x", "y", "z", "w"])}})
}

/// The `foxglove.PointCloud` JSON Schema.
pub fn point_cloud_schema() -> Value {
    let types = [
        "UNKNOWN", "UINT8", "INT8", "UINT16", "INT16", "UINT32", "INT32", "FLOAT32", "FLOAT64",
    ];
    let one_of: Vec<Value> = types
        .iter()
        .enumerate()
        .map(|(i, t)| json!({"title": t, "const": i}))
        .collect();
    json!({
        "title": "foxglove.PointCloud",
        "description": "A collection of N-dimensional points, which may contain additional fields with information like normals, intensity, etc.",
        "type": "object",
        "properties": {
            "timestamp": time_schema(),
            "frame_id": {"type": "string"},
            "pose": pose_schema(),
            "point_stride": {"type": "integer", "minimum": 0},
            "fields": {"type": "array", "items": {
                "title": "foxglove.PackedElementField", "type": "object", "properties": {
                    "name": {"type": "string"},
                    "offset": {"type": "integer", "minimum": 0},
                    "type": {"title": "foxglove.NumericType", "oneOf": one_of}}}},
            "data": {"type": "string", "contentEncoding": "base64"}
        }
    })
}

/// The `foxglove.SceneUpdate` JSON Schema (the parts sdpd writes: entities of line
/// primitives).
pub fn scene_update_schema() -> Value {
    let color = xyz("foxglove.Color", &["r", "g", "b", "a"]);
    let line = json!({
        "title": "foxglove.LinePrimitive", "type": "object", "properties": {
            "type": {"title": "foxglove.LineType", "oneOf": [
                {"title": "LINE_STRIP", "const": 0}, {"title": "LINE_LOOP", "const": 1}, {"title": "LINE_LIST", "const": 2}]},
            "pose": pose_schema(),
            "thickness": number(),
            "scale_invariant": {"type": "boolean"},
            "points": {"type": "array", "items": xyz("foxglove.Point3", &["x", "y", "z"])},
            "color": color,
            "colors": {"type": "array", "items": color},
            "indices": {"type": "array", "items": {"type": "integer", "minimum": 0}}}});
    let any_array = json!({"type": "array", "items": {"type": "object"}});
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": {"title": "foxglove.SceneEntityDeletion", "type": "object", "properties": {
                "timestamp": time_schema(),
                "type": {"title": "foxglove.SceneEntityDeletionType", "oneOf": [{"title": "MATCHING_ID", "const": 0}, {"title": "ALL", "const": 1}]},
                "id": {"type": "string"}}}},
            "entities": {"type": "array", "items": {"title": "foxglove.SceneEntity", "type": "object", "properties": {
                "timestamp": time_schema(),
                "frame_id": {"type": "string"},
                "id": {"type": "string"},
                "lifetime": {"type": "object", "title": "duration", "properties": {
                    "sec": {"type": "integer"}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}},
                "frame_locked": {"type": "boolean"},
                "metadata": {"type": "array", "items": {"title": "foxglove.KeyValuePair", "type": "object", "properties": {
                    "key": {"type": "string"}, "value": {"type": "string"}}}},
                "arrows": any_array, "cubes": any_array, "spheres": any_array, "cylinders": any_array,
                "lines": {"type": "array", "items": line},
                "triangles": any_array, "texts": any_array, "models": any_array}}}
        }
    })
}

fn vec3_schema(description: &str) -> Value {
    json!({"type": "array", "items": number(), "minItems": 3, "maxItems": 3, "description": description})
}

fn per_chain(description: &str) -> Value {
    json!({"type": "array", "items": number(), "description": description})
}

/// The `sdpd.Observables` JSON Schema.
pub fn observables_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "sdpd.Observables",
        "description": "Observables of one state, computed by sdpd::observe. Units are the scene's.",
        "type": "object",
        "required": ["step", "time", "temperature", "mean_temperature", "kinetic_energy", "momentum", "summation_density", "max_bond_stretch", "rg2", "re2"],
        "additionalProperties": false,
        "properties": {
            "step": {"type": "integer", "minimum": 0, "description": "step counter"},
            "time": {"type": "number", "description": "simulation time step * dt"},
            "temperature": vec3_schema("per-axis kinetic temperature sum m (v_a - u_a)^2 / (N - 1), energy units (z = 0 in 2D)"),
            "mean_temperature": {"type": "number", "description": "mean of the per-axis temperatures over dim axes"},
            "kinetic_energy": {"type": "number", "description": "sum m v^2 / 2"},
            "momentum": vec3_schema("total momentum sum m v"),
            "summation_density": {"type": "object", "required": ["min", "mean", "max"], "additionalProperties": false,
                "description": "statistics over the particles of the SPH summation density d_i = sum_j W(r_ij), self term included: a number density per unit volume (area in 2D), the mass density of particle i is m_i d_i (called density in older traces)",
                "properties": {"min": number(), "mean": number(), "max": number()}},
            "max_bond_stretch": {"type": "number", "minimum": 0, "description": "largest r / R0 of any bond (0 without bonds)"},
            "wall_reflections": {"type": "integer", "minimum": 0, "description": "uses of the walls' safety net (a fluid particle reflected at the first wall row) since this run or segment began; only in walled scenes, and 0 in a proper one"},
            "kind_temperature": {"type": "array", "items": number(),
                "description": "kinetic temperature of each particle kind, sum over the kind of m |v - u|^2 / (dim n_kind), u the centre-of-mass velocity of all particles, energy units (0 for a kind without particles)"},
            "rg2": per_chain("squared radius of gyration of each chain"),
            "re2": per_chain("squared end-to-end distance of each chain"),
            "com": {"type": "array", "items": vec3_schema("centre of mass"),
                "description": "centre of mass of each chain, unwrapped from its first bead (output.chains; jumps by a box length when the first bead crosses the boundary)"},
            "rouse": {"type": "array", "items": {"type": "array", "items": vec3_schema("X_p")},
                "description": "Rouse modes rouse[chain][p-1] = X_p = (1/N) sum_n cos(p pi (n - 1/2)/N) r_n (output.rouse_modes)"},
            "k": {"type": "array", "items": number(), "description": "wave numbers of sk (output.structure_factor)"},
            "sk": {"type": "array", "items": {"type": "array", "items": number()},
                "description": "single-chain structure factor sk[chain][i] = S(k[i]) = (1/N) sum_ij sin(k r_ij)/(k r_ij)"},
            "tracers": {"type": "array", "items": vec3_schema("unwrapped position"),
                "description": "unwrapped positions of K solvent particles, evenly spaced among the particles in no chain (output.tracers): each the previous sample plus the minimum image of its displacement since, from its stored position at the trace's first observation"},
            "tracer_ids": {"type": "array", "items": {"type": "integer", "minimum": 0},
                "description": "particle indices of tracers, in their order (first message of a trace only)"}
        }
    })
}

/// The `sdpd.Profiles` JSON Schema.
pub fn profiles_schema() -> Value {
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "sdpd.Profiles",
        "description": "Profiles along y over slabs of equal width, computed by sdpd::observe::profile.",
        "type": "object",
        "required": ["step", "time", "y", "vx", "count", "number_density"],
        "additionalProperties": false,
        "properties": {
            "step": {"type": "integer", "minimum": 0},
            "time": {"type": "number"},
            "y": {"type": "array", "items": number(), "description": "slab centres along y"},
            "vx": {"type": "array", "items": number(), "description": "mean v_x of each slab (0 when empty)"},
            "vy": {"type": "array", "items": number(), "description": "mean v_y of each slab (0 when empty; absent in older traces)"},
            "vz": {"type": "array", "items": number(), "description": "mean v_z of each slab (0 when empty, 0 in 2D; absent in older traces)"},
            "count": {"type": "array", "items": {"type": "integer", "minimum": 0}, "description": "particles in each slab"},
            "number_density": {"type": "array", "items": {"type": "array", "items": number()},
                "description": "number density of each kind in each slab: number_density[kind][slab], the particle count over the slab volume (area in 2D); called density in older traces"},
            "tau_xy": {"type": "array", "items": number(), "description": "Irving-Kirkwood shear stress of each slab, sigma_yx = -(sum m u_y u_x + sum r_y f_x)/V (output.stress)"},
            "n1": {"type": "array", "items": number(), "description": "first normal-stress difference sigma_xx - sigma_yy of each slab (output.stress)"},
            "n2": {"type": "array", "items": number(), "description": "second normal-stress difference sigma_yy - sigma_zz of each slab (output.stress)"},
            "sigma_diag": {"type": "array", "items": {"type": "array", "items": number(), "minItems": 3, "maxItems": 3},
                "description": "diagonal [sigma_xx, sigma_yy, sigma_zz] of the Irving-Kirkwood stress of each slab (minus the pressure tensor; output.stress)"}
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_times_never_saturate() {
        // The usual scale is unchanged.
        assert_eq!(log_time_scale(0.015, 4000), Ok(1e9));
        assert_eq!(log_time_scale(1e-12, 10), Ok(1e12));
        // dx = 1e9, dt = 1.25e7, 2000 steps: 2.5e10 time units do not fit at 1e9.
        let s = log_time_scale(1.25e7, 2000).unwrap();
        assert_eq!(s, 1e8);
        assert!(2000.0 * 1.25e7 * s < u64::MAX as f64);
        // Every step at least one tick, the last one within u64.
        for (dt, n) in [(1e300, 1u64), (3.0, 1 << 60), (0.1, i64::MAX as u64)] {
            let s = log_time_scale(dt, n).unwrap();
            assert!(
                dt * s >= 1.0 && n as f64 * dt * s < u64::MAX as f64,
                "{dt} {n} {s}"
            );
        }
        // One tick per step cannot reach 9e18 steps when a step is 9 ticks.
        let e = log_time_scale(0.009, 9_000_000_000_000_000_000).unwrap_err();
        assert!(e.contains("allowed steps <="), "{e}");
    }
}

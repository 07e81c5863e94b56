//! The JSON messages of `/observables` and `/profiles`: written by the trace
//! writer and read back by `analyze` (fields added over time are optional when
//! read, so older traces still read).

use sdpd::observe;
use sdpd::{Real, Sim};
use serde::{Deserialize, Serialize};

/// A core number as JSON's f64.
pub(super) fn num(v: Real) -> f64 {
    v as f64
}

/// One `/observables` message.
#[derive(Serialize, Deserialize, Clone, Debug)]
pub struct Observables {
    /// Step.
    pub step: u64,
    /// Simulation time `step * dt`.
    pub time: f64,
    /// Per-axis kinetic temperature (energy units).
    #[serde(default)]
    pub temperature: [f64; 3],
    /// Mean of the per-axis temperatures over the dimensions.
    #[serde(default)]
    pub mean_temperature: f64,
    /// Kinetic energy.
    #[serde(default)]
    pub kinetic_energy: f64,
    /// Total momentum.
    #[serde(default)]
    pub momentum: [f64; 3],
    /// Statistics of the summation density `d_i` (traces before the rename call
    /// it `density`).
    #[serde(default, alias = "density")]
    pub summation_density: Density,
    /// Largest `r / R0` of any bond (0 without bonds).
    #[serde(default)]
    pub max_bond_stretch: f64,
    /// Uses of the walls' safety net since this run (or segment) began
    /// (`Sim::wall_reflections`); only in walled scenes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_reflections: Option<u64>,
    /// Kinetic temperature of each particle kind (`sdpd::observe::kind_temperatures`).
    #[serde(default)]
    pub kind_temperature: Vec<f64>,
    /// `Rg^2` of each chain.
    pub rg2: Vec<f64>,
    /// `Re^2` of each chain.
    pub re2: Vec<f64>,
    /// Centre of mass of each chain, unwrapped from its first bead (`output.chains`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub com: Option<Vec<[f64; 3]>>,
    /// Rouse modes `rouse[chain][p - 1] = X_p` (`output.rouse_modes`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rouse: Option<Vec<Vec<[f64; 3]>>>,
    /// Wave numbers of `sk` (`output.structure_factor`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub k: Option<Vec<f64>>,
    /// Single-chain structure factor `sk[chain][i] = S(k[i])`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sk: Option<Vec<Vec<f64>>>,
    /// Unwrapped positions of the solvent tracers (`output.tracers`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracers: Option<Vec<[f64; 3]>>,
    /// The particle indices of `tracers`, on a trace's first message only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracer_ids: Option<Vec<u32>>,
}

/// Statistics over the particles of the SPH summation density
/// `d_i = sum_j W(r_ij)` (self term included): a number density, per unit volume
/// (area in 2D); the mass density of particle `i` is `m_i d_i`.
#[derive(Serialize, Deserialize, Clone, Debug, Default)]
pub struct Density {
    /// Minimum.
    pub min: f64,
    /// Mean.
    pub mean: f64,
    /// Maximum.
    pub max: f64,
}

impl Observables {
    /// The observables of the current state, all from `sdpd::observe`.
    pub fn of(sim: &Sim<'_>) -> Self {
        let k = observe::kinetic(sim);
        let d = observe::density(sim);
        let dim = sim.params().config().dim;
        let kinds = sim.params().config().kinds as usize;
        let shapes: Vec<_> = (0..sim.chains().len())
            .map(|c| observe::chain_shape(sim, c))
            .collect();
        Observables {
            step: sim.step_count(),
            time: num(sim.time()),
            temperature: k.temperature.map(num),
            mean_temperature: num(k.mean_temperature(dim)),
            kinetic_energy: num(k.energy),
            momentum: [num(k.momentum.x), num(k.momentum.y), num(k.momentum.z)],
            summation_density: Density {
                min: num(d.min),
                mean: num(d.mean),
                max: num(d.max),
            },
            max_bond_stretch: num(observe::max_stretch(sim)),
            wall_reflections: sim.params().config().walls.map(|_| sim.wall_reflections()),
            kind_temperature: observe::kind_temperatures(sim)[..kinds]
                .iter()
                .map(|&t| num(t))
                .collect(),
            rg2: shapes.iter().map(|s| num(s.rg2)).collect(),
            re2: shapes.iter().map(|s| num(s.re2)).collect(),
            com: None,
            rouse: None,
            k: None,
            sk: None,
            tracers: None,
            tracer_ids: None,
        }
    }
}

/// One `/profiles` message: per-slab columns along y.
#[derive(Serialize, Deserialize, Clone, Debug)]
pub struct Profiles {
    /// Step.
    pub step: u64,
    /// Simulation time.
    #[serde(default)]
    pub time: f64,
    /// Slab centres.
    pub y: Vec<f64>,
    /// Mean `v_x` per slab.
    pub vx: Vec<f64>,
    /// Mean `v_y` per slab (empty in traces written before it was added).
    #[serde(default)]
    pub vy: Vec<f64>,
    /// Mean `v_z` per slab (0 in 2D; empty in traces written before it was added).
    #[serde(default)]
    pub vz: Vec<f64>,
    /// Particles per slab.
    #[serde(default)]
    pub count: Vec<u32>,
    /// Number density `number_density[kind][slab]`: the particles of the kind in
    /// the slab over its volume (traces before the rename call it `density`).
    #[serde(alias = "density")]
    pub number_density: Vec<Vec<f64>>,
    /// The stress columns (`output.stress`).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub stress: Option<StressColumns>,
}

/// The Irving-Kirkwood stress of each slab in `/profiles`.
#[derive(Serialize, Deserialize, Clone, Debug)]
pub struct StressColumns {
    /// Shear stress per slab.
    pub tau_xy: Vec<f64>,
    /// `N1` per slab.
    pub n1: Vec<f64>,
    /// `N2` per slab.
    pub n2: Vec<f64>,
    /// `[sigma_xx, sigma_yy, sigma_zz]` per slab (empty in traces written before
    /// it was added).
    #[serde(default)]
    pub sigma_diag: Vec<[f64; 3]>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn traces_before_the_density_rename_still_read() {
        let obs: Observables = serde_json::from_str(
            r#"{"step": 10, "time": 0.1, "density": {"min": 0.9, "mean": 1.02, "max": 1.1}, "rg2": [], "re2": []}"#,
        )
        .expect("old observables read");
        assert_eq!(obs.summation_density.mean, 1.02);
        let prof: Profiles = serde_json::from_str(
            r#"{"step": 10, "y": [0.5], "vx": [0.0], "density": [[1.0]], "tau_xy": [0.0], "n1": [0.0], "n2": [0.0]}"#,
        )
        .expect("old profiles read");
        assert_eq!(prof.number_density, vec![vec![1.0]]);
        assert!(prof.stress.is_some());
        // New traces write the new names only.
        let text = serde_json::to_string(&prof).expect("serialises");
        assert!(
            text.contains("\"number_density\"") && !text.contains("\"density\""),
            "{text}"
        );
    }
}

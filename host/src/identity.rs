//! The identity of a scene's physics: a hash of the bits of its core configuration
//! and lattice, which a checkpoint records and `sdpd resume` checks. Two scenes
//! with the same hash build the same simulation; the name, steps and outputs are
//! not part of it.

use crate::scenefile::Spec;
use sdpd::hash::fnv1a;
use sdpd::{BodyForce, Real};

/// Tag at the start of the hashed bytes: a new layout gets a new tag.
const LAYOUT: &[u8] = b"sdpd physics 1";

/// Hash state over a byte stream of fields.
struct Hasher(u64);

impl Hasher {
    fn bytes(&mut self, b: &[u8]) {
        // The length first, so no two field lists give the same stream.
        self.0 = fnv1a(self.0, &(b.len() as u64).to_le_bytes());
        self.0 = fnv1a(self.0, b);
    }

    fn name(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }

    fn real(&mut self, x: Real) {
        self.bytes(&x.to_bits().to_le_bytes());
    }

    fn int(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
}

/// FNV-1a of the physics of `spec` (after a `dt_fraction` is resolved): the units,
/// every field of the core [`sdpd::Config`] (enums by their names, numbers by
/// their bits, the masses of the kinds in use) and of the [`sdpd::Lattice`].
pub fn physics_hash(spec: &Spec) -> u64 {
    let c = &spec.config;
    let l = &spec.lattice;
    let mut h = Hasher(0xcbf2_9ce4_8422_2325);
    h.bytes(LAYOUT);
    h.name(spec.units.name());
    h.int(c.dim as u64);
    for x in c.box_len {
        h.real(x);
    }
    h.real(c.dx);
    h.name(c.kernel.name());
    h.real(c.support);
    for x in [c.eos.p0, c.eos.rho0, c.eos.gamma, c.eos.b, c.eta, c.kt] {
        h.real(x);
    }
    h.name(c.noise.name());
    h.name(c.normals.name());
    match c.body {
        BodyForce::None => h.name("none"),
        BodyForce::Constant(g) => {
            h.name("constant");
            for x in [g.x, g.y, g.z] {
                h.real(x);
            }
        }
        BodyForce::ReversePoiseuille { g } => {
            h.name("reverse-poiseuille");
            h.real(g);
        }
    }
    h.real(c.fene.k);
    h.real(c.fene.r0);
    h.int(c.kinds as u64);
    for &m in c.masses.iter().take(c.kinds as usize) {
        h.real(m);
    }
    h.real(c.dt);
    h.real(c.lambda);
    h.int(c.seed);
    // Walls and shear count only when present, so the hash of a scene without
    // them is what it was before they existed.
    if let Some(w) = c.walls {
        h.name("walls");
        h.int(w.kind as u64);
        for x in [w.lo, w.hi, w.u_lo, w.u_hi] {
            h.real(x);
        }
        h.int(w.extrapolate as u64);
        h.real(w.repulsion);
    }
    if let Some(le) = c.shear {
        h.name("lees-edwards");
        h.real(le.gamma_dot);
    }
    for n in l.n {
        h.int(n as u64);
    }
    h.real(l.dx);
    h.real(l.jitter);
    h.int(l.solvent_kind as u64);
    h.int(l.bead_kind as u64);
    h.int(l.chains as u64);
    h.int(l.beads as u64);
    h.name(l.placement.name());
    h.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset(name: &str) -> Spec {
        Spec::from_preset(sdpd::preset::find(name).unwrap())
    }

    #[test]
    fn every_field_counts_and_only_the_physics() {
        let base = preset("default");
        let h = physics_hash(&base);
        let mut s = base.clone();
        s.name = "other".into();
        s.steps += 1;
        s.output.frames_every += 1;
        assert_eq!(physics_hash(&s), h);
        let changes: [fn(&mut Spec); 8] = [
            |s| s.config.seed += 1,
            |s| s.config.dt *= 2.0,
            |s| s.config.eos.gamma += 1.0,
            |s| s.lattice.jitter = 0.25,
            |s| s.lattice.beads += 1,
            |s| s.config.masses[0] *= 2.0,
            |s| {
                s.config.walls = Some(sdpd::Walls {
                    kind: 1,
                    lo: 3.0,
                    hi: 61.0,
                    u_lo: 0.0,
                    u_hi: 0.0,
                    extrapolate: false,
                    repulsion: 0.0,
                })
            },
            |s| s.config.shear = Some(sdpd::LeesEdwards { gamma_dot: 0.01 }),
        ];
        for f in changes {
            let mut s = base.clone();
            f(&mut s);
            assert_ne!(physics_hash(&s), h);
        }
        // A mass of a kind not in use does not count.
        let mut s = base.clone();
        s.config.masses[3] += 1.0;
        if s.config.kinds < 4 {
            assert_eq!(physics_hash(&s), h);
        }
    }
}

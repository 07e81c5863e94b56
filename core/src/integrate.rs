//! The one integrator every frontend uses: the modified velocity Verlet of Groot &
//! Warren (1997) with predictor weight `lambda`:
//!
//! ```text
//! r(t+dt)  = r(t) + dt v(t) + dt^2/2 a(t)
//! v~       = v(t) + lambda dt a(t)                  velocity the forces see
//! a(t+dt)  = F(r(t+dt), v~) / m                     density, pair forces, noise, bonds, body
//! v(t+dt)  = v(t) + dt/2 (a(t) + a(t+dt))
//! ```
//!
//! `lambda = 1/2` is velocity Verlet with the velocity-dependent forces evaluated at
//! the half-step velocity. The noise of step `n` is keyed by `n` (the step being
//! computed), time is `t = step * dt` with an integer step counter (see
//! [`Sim::time`] for a time step changed on the way). The new state is computed into
//! the scratch buffers (the new forces in the slots of the step's binning) and moved
//! into the state only when every check passed, so a failed step leaves the last
//! good state in place.

use crate::cells::wrap_coord;
use crate::error::{Quantity, StepError};
use crate::exec::{Runner, Serial};
use crate::pairs;
use crate::sim::Sim;
use crate::storage::{Eval, split};
use crate::{Vec3, math};

impl Sim<'_> {
    /// Advance one time step.
    pub fn step(&mut self) -> Result<(), StepError> {
        self.step_with(&mut Serial)
    }

    /// Advance one time step, running the pair passes with `runner`. Any runner
    /// that keeps the [`Runner`] contract gives the same bits as [`Sim::step`].
    pub fn step_with<R: Runner>(&mut self, runner: &mut R) -> Result<(), StepError> {
        let next = self.step_count() + 1;
        let cfg = *self.run.params.config();
        let inv_m = *self.run.params.inv_mass();
        let (dt, lam) = (cfg.dt, cfg.lambda);
        let half_dt2 = 0.5 * dt * dt;
        let dim = cfg.dim as usize;
        let n = self.len();
        let shear = self.shearing_at(next);
        let ly = cfg.box_len[1];
        let (st, sc) = (&self.st, &mut self.sc);
        let (pos, vel, force, kind, id) = (&*st.pos, &*st.vel, &*st.force, &*st.kind, &*st.id);
        let out = (&mut sc.pos_next[..n], &mut sc.vel_next[..n]);
        runner.for_chunks(out, |start, (pos_next, vel_next)| {
            for (k, (xo, vo)) in pos_next.iter_mut().zip(vel_next).enumerate() {
                let i = start + k;
                let a = force[i] * inv_m[kind[i] as usize];
                let mut x = drift(pos[i], vel[i], a, dt, half_dt2);
                let mut v = vel[i] + a * (lam * dt);
                for ax in 0..dim {
                    if !x[ax].is_finite() {
                        return Err(StepError::NonFinite {
                            step: next,
                            particle: id[i],
                            quantity: Quantity::Position,
                        });
                    }
                }
                if let Some(sh) = shear {
                    // Through the top: in again at the bottom as the image below
                    // was, displaced by -offset and slower by the jump (and the
                    // opposite through the bottom).
                    let k = crossing(x.y, ly);
                    x.x -= k * sh.offset;
                    v.x -= k * sh.jump;
                }
                for ax in 0..dim {
                    x[ax] = wrap_coord(x[ax], cfg.box_len[ax]);
                }
                *xo = x;
                *vo = v;
            }
            Ok(())
        })?;
        let (mut input, mut w) = split(&self.st, &mut self.sc, Eval::Next);
        input.shear = shear;
        let res = pairs::forces(
            &self.run.params,
            &self.run.grid,
            input,
            &mut w,
            next,
            runner,
        );
        let res = res.and_then(|()| {
            let limit = 10.0 * cfg.eos.sound_speed();
            let limit2 = limit * limit;
            let (st, sc) = (&self.st, &mut self.sc);
            let (vel, force, force_next) = (&*st.vel, &*st.force, &*sc.force_next);
            let (kind, id, slot) = (&*st.kind, &*st.id, &*sc.slot);
            let pos = &*st.pos;
            runner.for_chunks(&mut sc.vel_next[..n], |start, vel_next| {
                for (k, vo) in vel_next.iter_mut().enumerate() {
                    let i = start + k;
                    let h = 0.5 * dt * inv_m[kind[i] as usize];
                    let mut v = vel[i] + (force[i] + force_next[slot[i] as usize]) * h;
                    if let Some(sh) = shear {
                        // The jump of a particle that crossed the sliding boundary,
                        // counted from the same unwrapped drift as the first half.
                        let a = force[i] * inv_m[kind[i] as usize];
                        let y = drift(pos[i], vel[i], a, dt, half_dt2).y;
                        v.x -= crossing(y, ly) * sh.jump;
                    }
                    let v2 = v.norm_squared();
                    if !v2.is_finite() {
                        return Err(StepError::NonFinite {
                            step: next,
                            particle: id[i],
                            quantity: Quantity::Velocity,
                        });
                    }
                    if v2 > limit2 {
                        return Err(StepError::TooFast {
                            step: next,
                            particle: id[i],
                            speed: math::sqrt(v2) as f64,
                            limit: limit as f64,
                        });
                    }
                    *vo = v;
                }
                Ok(())
            })
        });
        match res {
            Ok(()) => {
                // Move the new state in: forces to particle order, positions and
                // velocities as they are.
                let (st, sc) = (&mut self.st, &self.sc);
                let (force_next, slot) = (&*sc.force_next, &*sc.slot);
                let (pos_next, vel_next) = (&*sc.pos_next, &*sc.vel_next);
                let out = (&mut st.force[..n], (&mut st.pos[..n], &mut st.vel[..n]));
                let Ok(()) = runner.for_chunks(out, |first, (force, (pos, vel))| {
                    for (k, f) in force.iter_mut().enumerate() {
                        *f = force_next[slot[first + k] as usize];
                    }
                    let m = pos.len();
                    pos.copy_from_slice(&pos_next[first..first + m]);
                    vel.copy_from_slice(&vel_next[first..first + m]);
                    Ok::<(), core::convert::Infallible>(())
                });
                self.st.counts.step = next;
                if let Some(w) = cfg.walls {
                    self.run.reflections += self.reflect(&w);
                }
                Ok(())
            }
            Err(e) => {
                // Densities and cells were overwritten by the failed attempt.
                let _ = self.refresh_density();
                Err(e)
            }
        }
    }

    /// The safety net of the walls: reflect every fluid particle that passed the
    /// first row of wall particles, half a lattice spacing beyond a wall surface
    /// (`lo - dx/2`, `hi + dx/2`; fluid particles fluctuate across the surface
    /// itself), back into the fluid (`y -> 2 y_net - y`, `v_y -> -v_y`), and return
    /// how many were. Only positions and velocities change: the forces kept are
    /// those computed where the particle had gone, as a proper scene, which never
    /// uses the net, needs no better.
    fn reflect(&mut self, w: &crate::Walls) -> u64 {
        let n = self.len();
        let half = 0.5 * self.run.params.config().dx;
        let (lo, hi) = (w.lo - half, w.hi + half);
        let (pos, vel, kind) = (
            &mut self.st.pos[..n],
            &mut self.st.vel[..n],
            &self.st.kind[..n],
        );
        let mut count = 0;
        for ((p, v), &k) in pos.iter_mut().zip(vel.iter_mut()).zip(kind) {
            if k == w.kind || (p.y >= lo && p.y < hi) {
                continue;
            }
            // A step moves a particle by far less than a wall's thickness, so below
            // the bottom net means through it, at or above the top net through that
            // one. A reflection that still misses the fluid (a jump across the
            // channel) lands in its middle.
            let mut y = if p.y < lo {
                2.0 * lo - p.y
            } else {
                2.0 * hi - p.y
            };
            if !(y >= lo && y < hi) {
                y = 0.5 * (w.lo + w.hi);
            }
            p.y = y;
            v.y = -v.y;
            count += 1;
        }
        count
    }

    /// Advance `steps` steps, stopping at the first failure.
    pub fn run(&mut self, steps: u64) -> Result<(), StepError> {
        self.run_with(steps, &mut Serial)
    }

    /// [`Sim::run`] with the pair passes run by `runner` (same bits).
    pub fn run_with<R: Runner>(&mut self, steps: u64, runner: &mut R) -> Result<(), StepError> {
        for _ in 0..steps {
            self.step_with(runner)?;
        }
        Ok(())
    }
}

/// The unwrapped position after one step of velocity Verlet's drift.
#[inline(always)]
fn drift(x: Vec3, v: Vec3, a: Vec3, dt: crate::Real, half_dt2: crate::Real) -> Vec3 {
    x + v * dt + a * half_dt2
}

/// How many times an unwrapped `y` crossed the top of the box (`+1`, or more),
/// the bottom (`-1`), or neither (`0`).
#[inline(always)]
fn crossing(y: crate::Real, ly: crate::Real) -> crate::Real {
    if (0.0..ly).contains(&y) {
        0.0
    } else {
        math::floor(y / ly)
    }
}

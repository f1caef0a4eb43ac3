//! Live parameter changes: every key can change while the simulation runs, without a
//! restart. A change is checked first and either applied whole or refused with an error
//! that leaves the simulation exactly as it was.
//!
//! - Gravity, driving, restitutions, guards, friction: applied at once (all disks are
//!   brought to the current time, those at rest set flying, and all re-predicted).
//! - The piston keeps its height continuous: a new frequency or amplitude picks the phase
//!   that keeps the piston where it is ([`Base::phase0_after`]). When that is impossible
//!   without the piston jumping up into the disks, the change waits
//!   ([`PendingChange`]).
//! - `n`: new disks go to random free spots (Maxwellian at the gas's current temperature);
//!   removed disks are chosen at random.
//! - `lx`, `ly`, `wall_angle`, `top`: disks that are still inside stay where they are; the
//!   others move to random free spots; if there is no room for them all, the whole gas is
//!   re-laid on a lattice (velocities kept). If even that fails the change is refused.

use crate::disk::Disk;
use crate::effects::{Base, Effects, PendingChange};
use crate::geometry::{BoxGeometry, RADIUS, SIGMA};
use crate::params::{ParamError, ParamKey, ParamValue, SPECS, SimParams};
use crate::placement::{lattice, placement_band};
use crate::rng::SimRng;
use crate::simulation::Simulation;

/// Attempts to find a free spot for one disk before giving up on random placement.
const INSERT_ATTEMPTS: usize = 4000;

/// A uniform grid of occupied spots for overlap checks while placing disks.
struct Occupancy {
    x0: f64,
    y0: f64,
    s: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<(f64, f64)>>,
}

impl Occupancy {
    fn new(geom: &BoxGeometry, n: usize) -> Self {
        let (x0, x1, y0, y1) = geom.bounds();
        let area = (x1 - x0) * (y1 - y0);
        let s = (area / (4.0 * n as f64 + 1024.0)).sqrt().max(SIGMA);
        let nx = ((x1 - x0) / s).ceil().max(1.0) as usize;
        let ny = ((y1 - y0) / s).ceil().max(1.0) as usize;
        Self {
            x0,
            y0,
            s,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }

    fn cell(&self, x: f64, y: f64) -> (usize, usize) {
        let cx = (((x - self.x0) / self.s).floor().max(0.0) as usize).min(self.nx - 1);
        let cy = (((y - self.y0) / self.s).floor().max(0.0) as usize).min(self.ny - 1);
        (cx, cy)
    }

    fn fits(&self, x: f64, y: f64) -> bool {
        let (cx, cy) = self.cell(x, y);
        for row in cy.saturating_sub(1)..=(cy + 1).min(self.ny - 1) {
            for col in cx.saturating_sub(1)..=(cx + 1).min(self.nx - 1) {
                for &(ox, oy) in &self.cells[row * self.nx + col] {
                    let (dx, dy) = (ox - x, oy - y);
                    if dx * dx + dy * dy < SIGMA * SIGMA * (1.0 + 1e-6) {
                        return false;
                    }
                }
            }
        }
        true
    }

    fn insert(&mut self, x: f64, y: f64) {
        let (cx, cy) = self.cell(x, y);
        self.cells[cy * self.nx + cx].push((x, y));
    }
}

/// Places `disks` (positions ignored) at random free spots of the box among `occupied`.
fn scatter(
    p: &SimParams,
    geom: &BoxGeometry,
    occupied: &mut Occupancy,
    disks: &mut [Disk],
    rng: &mut SimRng,
) -> bool {
    let (y_lo, y_hi) = placement_band(p, geom);
    if y_hi < y_lo {
        return false;
    }
    for d in disks {
        let mut placed = false;
        for _ in 0..INSERT_ATTEMPTS {
            let y = y_lo + rng.uniform() * (y_hi - y_lo);
            let x = geom.x_left(y) + rng.uniform() * geom.width_at(y);
            if geom.contains(x, y, 1e-6) && occupied.fits(x, y) {
                occupied.insert(x, y);
                d.x = x;
                d.y = y;
                placed = true;
                break;
            }
        }
        if !placed {
            return false;
        }
    }
    true
}

impl Simulation {
    /// Sets one parameter while running (on top of a change still waiting, if any); on
    /// error nothing changes. Text becomes a value at the edges ([`crate::Setting::parse`]).
    pub fn set(&mut self, key: ParamKey, value: impl Into<ParamValue>) -> Result<(), ParamError> {
        let mut p = self
            .systems
            .pending_change
            .map_or(self.params, |c| c.params);
        p.set_value(key, value.into())?;
        self.set_params(p)
    }

    /// Changes parameters while running; on error nothing changes.
    pub fn set_params(&mut self, p: SimParams) -> Result<(), ParamError> {
        p.validate()?;
        if p == self.params && self.systems.pending_change.is_none() {
            return Ok(());
        }
        // A piston that would have to jump up into the disks waits for a safe moment.
        if let Some(change) = PendingChange::needed(self.effects.base(), &p, self.now) {
            // Check everything else now, so that a refusal is immediate.
            self.check(&p)?;
            self.systems.pending_change = Some(change);
            return Ok(());
        }
        let mut next = self.clone();
        next.apply(p).map_err(|e| self.blame(&p, e))?;
        *self = next;
        Ok(())
    }

    /// Whether `p` could be applied now (disks fit), without changing anything.
    fn check(&self, p: &SimParams) -> Result<(), ParamError> {
        let mut probe = self.clone();
        probe.apply(*p).map_err(|e| self.blame(p, e))
    }

    /// Names the changed key in a "does not fit" error: a smaller box is refused as a
    /// bad `lx` (or another key that changes the disks' room,
    /// [`crate::params::ParamSpec::room`]), not as a bad `n`.
    fn blame(&self, p: &SimParams, mut e: ParamError) -> ParamError {
        if e.param() == Some(ParamKey::N) && p.n == self.params.n {
            let changed = SPECS
                .iter()
                .find(|s| s.room && p.value(s.key) != self.params.value(s.key));
            if let Some(s) = changed {
                e.key = s.name.to_owned();
            }
        }
        e
    }

    /// Applies a deferred change (the piston has reached its safe height).
    pub(super) fn apply_now(&mut self, p: SimParams) {
        let mut next = self.clone();
        if next.apply(p).is_ok() {
            *self = next;
        } else {
            // It was checked when asked; if the gas changed since and it no longer fits,
            // keep the old parameters.
            log::warn!("a deferred parameter change no longer fits and was dropped");
        }
    }

    /// Applies `p` in place; on error `self` is left half-changed, so callers work on a
    /// clone. The rebuild restarts every system: a change that was waiting is superseded.
    fn apply(&mut self, p: SimParams) -> Result<(), ParamError> {
        // The running sums reach now under the old effects.
        self.observe_now();
        self.sync_all();
        // Disks at rest take off with the base's velocity: the base may change under them.
        self.wake_all();
        let geom = BoxGeometry::new(&p);
        let mut rng = self.rng.clone();
        let phase0 = Base::phase0_after(self.effects.base(), &p, self.now);
        let base = Base::new(&p, phase0);
        let base_now = base.height(self.now);

        // Which disks are still inside the (possibly new) box?
        let mut disks = std::mem::take(&mut self.disks);
        let mut keep = Vec::with_capacity(disks.len());
        let mut moved = Vec::new();
        for d in &disks {
            let inside = geom.contains(d.x, d.y, -1e-9) && d.y >= base_now + RADIUS - 1e-9;
            if inside {
                keep.push(*d)
            } else {
                moved.push(*d)
            }
        }
        // n: drop random disks, or add new ones.
        if p.n < keep.len() + moved.len() {
            let mut all: Vec<Disk> = keep.drain(..).chain(moved.drain(..)).collect();
            while all.len() > p.n {
                let k = rng.below(all.len());
                all.swap_remove(k);
            }
            for d in all {
                let inside = geom.contains(d.x, d.y, -1e-9) && d.y >= base_now + RADIUS - 1e-9;
                if inside { keep.push(d) } else { moved.push(d) }
            }
        }
        let have = keep.len() + moved.len();
        if p.n > have {
            let t = if disks.is_empty() {
                p.initial_temperature()
            } else {
                let k: f64 = disks
                    .iter()
                    .map(|d| 0.5 * (d.vx * d.vx + d.vy * d.vy))
                    .sum();
                k / disks.len() as f64
            };
            let sd = t.sqrt();
            for _ in have..p.n {
                let (a, b) = rng.normal_pair();
                moved.push(Disk::new(0.0, 0.0, sd * a, sd * b, self.now));
            }
        }
        if !moved.is_empty() {
            let mut occupied = Occupancy::new(&geom, p.n);
            for d in &keep {
                occupied.insert(d.x, d.y);
            }
            if scatter(&p, &geom, &mut occupied, &mut moved, &mut rng) {
                keep.append(&mut moved);
            } else {
                // No room for them at random: lay everyone on a lattice, keeping velocities.
                keep.append(&mut moved);
                let sites = lattice(&p, &geom, &mut rng, p.n)?;
                for (d, s) in keep.iter_mut().zip(sites) {
                    d.x = s.x;
                    d.y = s.y;
                }
            }
        }
        disks.clear();
        for mut d in keep {
            d.t = self.now;
            d.count = d.count.wrapping_add(1);
            disks.push(d);
        }
        self.disks = disks;
        self.rng = rng;
        self.params = p;
        self.geom = geom;
        self.effects = Effects::new(&p, &geom, phase0);
        self.generation += 1;
        self.rebuild();
        Ok(())
    }
}

//! Jams: a few disks in flight pressed together between fixed supports with no room at
//! all (a bottom row that exactly fills the box beside a pile at rest, a row squeezed
//! between a wall and the pile, two disks sliding into a slot a hair narrower than 2σ).
//! Their contacts stay shut: gravity (against supports riding the base) presses them
//! together again at once, and within tc every collision is elastic (the TC model), so
//! the exchange never dies out and the clock creeps (10⁴ events per microsecond) or
//! stands still.
//!
//! When the stall watch sees a creeping or standing clock, the disks it names and every
//! disk in flight touching them (within [`JAM_TOUCH`]) get one step of Moreau–Jean's
//! time-stepping of their contacts (nonsmooth contact dynamics, plastic impact law): the
//! velocities nearest to theirs (in kinetic energy) that, flown for [`JAM_STEP`] s,
//! approach no touching pair and no touching support (wall, base, disk at rest, each with
//! its own acceleration), each contact opening at least at [`JAM_OPEN`]. The event loop
//! then flies them exactly: a contact that gravity presses shut is met again about
//! [`JAM_STEP`] later, not 10⁻¹⁰ s later. The answer is exact (least-distance
//! programming, `least_distance.rs`); sequential impulses, which converge like
//! 1 − n_y² per sweep when the normals are nearly parallel (a row in a slot), are only the
//! fallback where the exact answer finds the contacts contradictory.
//!
//! Energy: the plastic part removes the approach along the normals; the look-ahead moves
//! each member's velocity by at most |g + a_base|·[`JAM_STEP`] from the plastic answer
//! (that answer shifted as if every member rode the base meets every contact). A cluster
//! that the answer does not free ([`JAM_STREAK`] answers in a row) is a stall.

mod least_distance;

use crate::cells::NONE;
use crate::geometry::SIGMA;
use crate::simulation::Simulation;

/// Gap, mm, within which two disks (or a disk and a support) of a jam touch.
pub const JAM_TOUCH: f64 = 1e-7;

/// Most disks of one jam.
const MAX_JAM: usize = 64;

/// Most sweeps of sequential impulses.
const MAX_SWEEPS: usize = 1000;

/// The least speed, as a fraction of the cluster's largest velocity component (≥ 1 mm/s),
/// at which the jam answer opens each contact: far above round-off, so that the event
/// loop's own tests see it open, far below anything measurable.
pub const JAM_OPEN: f64 = 1e-9;

/// The step of the jam answer's look-ahead, s: its velocities are those of one
/// Moreau–Jean step this long.
pub const JAM_STEP: f64 = 1e-4;

/// Jams answered in a row, each within [`JAM_CLEAR`] s of the one before, after which the
/// next creeping clock is a stall (a slow jam takes a step every ~10 µs: this bounds its
/// cost at about 128 windows of the stall watch per millisecond).
pub const JAM_STREAK: u32 = 128;

/// Simulated time, s, after a resolved jam after which a new one counts afresh.
pub const JAM_CLEAR: f64 = 1e-3;

impl Simulation {
    /// Resolves the jam around the disks `seeds` (the stall watch's last events) if there
    /// is one: one Moreau–Jean step of every contact among the disks in flight touching
    /// them, and of their supports. Whether any velocity changed.
    #[cold]
    #[inline(never)]
    pub(super) fn resolve_jam(&mut self, seeds: &[usize]) -> bool {
        let mut cluster = [0usize; MAX_JAM];
        let mut n = 0;
        for &s in seeds {
            if s < self.disks.len()
                && !(self.n_resting > 0 && self.resting[s])
                && !cluster[..n].contains(&s)
                && n < MAX_JAM
            {
                self.sync(s);
                cluster[n] = s;
                n += 1;
            }
        }
        // Every disk in flight touching a member joins.
        let mut k = 0;
        while k < n {
            let d = self.disks[cluster[k]];
            let (cols, rows) = self.block(&d);
            for row in rows.0..=rows.1 {
                for col in cols.0..=cols.1 {
                    let mut j = self.grid.head[self.grid.index(col, row)];
                    while j != NONE {
                        let ju = j as usize;
                        j = self.disks[ju].next;
                        if n >= MAX_JAM || cluster[..n].contains(&ju) {
                            continue;
                        }
                        self.sync(ju);
                        let o = &self.disks[ju];
                        let (dx, dy) = (o.x - d.x, o.y - d.y);
                        if (dx * dx + dy * dy).sqrt() - SIGMA <= JAM_TOUCH {
                            cluster[n] = ju;
                            n += 1;
                        }
                    }
                }
            }
            k += 1;
        }
        let members = &cluster[..n];
        if members.is_empty() {
            return false;
        }
        // The contacts: pairs of members (their places in `members`, the normal from the
        // first to the second), and each member's supports.
        let mut pairs = Vec::new();
        for (ka, &a) in members.iter().enumerate() {
            for (kb, &b) in members.iter().enumerate().skip(ka + 1) {
                let (da, db) = (self.disks[a], self.disks[b]);
                let (dx, dy) = (db.x - da.x, db.y - da.y);
                let dist = (dx * dx + dy * dy).sqrt();
                if dist - SIGMA <= JAM_TOUCH && dist > 0.0 {
                    pairs.push((ka, kb, (dx / dist, dy / dist)));
                }
            }
        }
        let supports: Vec<_> = members
            .iter()
            .map(|&i| self.supports(i, JAM_TOUCH))
            .collect();
        let v0: Vec<(f64, f64)> = members
            .iter()
            .map(|&i| (self.disks[i].vx, self.disks[i].vy))
            .collect();
        let v = self
            .nearest_unjammed(&v0, &pairs, &supports)
            .unwrap_or_else(|| sequential_impulses(&v0, &pairs, &supports));
        let mut changed = false;
        for (k, &i) in members.iter().enumerate() {
            let d = self.disks[i];
            if (d.vx, d.vy) != v[k] {
                changed = true;
                self.kick(i, v[k].0, v[k].1);
            }
        }
        if changed {
            for &i in members {
                self.schedule(i);
            }
        }
        changed
    }
}

impl Simulation {
    /// The velocities nearest to `v0` (in kinetic energy, mm/s) at which, [`JAM_STEP`] s
    /// of flight later, no contact of `pairs` (members' places, normal from the first to
    /// the second) and `supports` (each member's) closes, exactly; `None` when the
    /// contacts contradict each other. Each support moves with its own acceleration (the
    /// base's for the base and a disk at rest on it), each member with its flight's.
    fn nearest_unjammed(
        &self,
        v0: &[(f64, f64)],
        pairs: &[(usize, usize, (f64, f64))],
        supports: &[crate::resting::Supports],
    ) -> Option<Vec<(f64, f64)>> {
        use least_distance::{Dense, least_distance};
        let n = v0.len();
        let rows = pairs.len() + supports.iter().map(|s| s.n).sum::<usize>();
        if rows == 0 {
            return None;
        }
        let flight = self.effects.flight();
        let a_base = self.effects.base().map_or(0.0, |b| b.motion(self.now).2);
        // Each member's acceleration in flight (gravity, and the drag under friction).
        let a: Vec<(f64, f64)> = v0
            .iter()
            .map(|&(vx, vy)| flight.acceleration(vx, vy))
            .collect();
        let scale = v0
            .iter()
            .fold(0.0f64, |m, w| m.max(w.0.abs()).max(w.1.abs()))
            .max(1.0);
        let open = JAM_OPEN * scale;
        let mut g = Dense::zeros(rows, 2 * n);
        let mut h = vec![0.0; rows];
        let mut r = 0;
        for &(ka, kb, (nx, ny)) in pairs {
            *g.at_mut(r, 2 * ka) = -nx;
            *g.at_mut(r, 2 * ka + 1) = -ny;
            *g.at_mut(r, 2 * kb) = nx;
            *g.at_mut(r, 2 * kb + 1) = ny;
            let closing = JAM_STEP * ((a[ka].0 - a[kb].0) * nx + (a[ka].1 - a[kb].1) * ny);
            h[r] = closing.max(open) - ((v0[kb].0 - v0[ka].0) * nx + (v0[kb].1 - v0[ka].1) * ny);
            r += 1;
        }
        for (k, s) in supports.iter().enumerate() {
            let (ax, ay) = a[k];
            for (row, &((nx, ny), (sx, sy))) in s.rows[..s.n].iter().enumerate() {
                let a_s = if s.rides[row] { a_base } else { 0.0 };
                *g.at_mut(r, 2 * k) = nx;
                *g.at_mut(r, 2 * k + 1) = ny;
                let closing = JAM_STEP * (-ax * nx + (a_s - ay) * ny);
                h[r] = (sx - v0[k].0) * nx + (sy - v0[k].1) * ny + closing.max(open);
                r += 1;
            }
        }
        let u = least_distance(&g, &h)?;
        Some(
            (0..n)
                .map(|k| (v0[k].0 + u[2 * k], v0[k].1 + u[2 * k + 1]))
                .collect(),
        )
    }
}

/// The plastic answer (no look-ahead) of `pairs` and `supports` by sequential impulses,
/// from `v0`: the fallback where the exact answer finds none.
fn sequential_impulses(
    v0: &[(f64, f64)],
    pairs: &[(usize, usize, (f64, f64))],
    supports: &[crate::resting::Supports],
) -> Vec<(f64, f64)> {
    let mut v = v0.to_vec();
    let scale = v
        .iter()
        .fold(0.0f64, |m, w| m.max(w.0.abs()).max(w.1.abs()))
        .max(1.0);
    let tolerance = 1e-13 * scale;
    for _ in 0..MAX_SWEEPS {
        let mut worst = 0.0f64;
        for &(ka, kb, (nx, ny)) in pairs {
            let rel = (v[kb].0 - v[ka].0) * nx + (v[kb].1 - v[ka].1) * ny;
            if rel < 0.0 {
                worst = worst.max(-rel);
                let h = 0.5 * rel;
                v[ka] = (v[ka].0 + h * nx, v[ka].1 + h * ny);
                v[kb] = (v[kb].0 - h * nx, v[kb].1 - h * ny);
            }
        }
        for (k, s) in supports.iter().enumerate() {
            for &((nx, ny), (sx, sy)) in &s.rows[..s.n] {
                let rel = (v[k].0 - sx) * nx + (v[k].1 - sy) * ny;
                if rel < 0.0 {
                    worst = worst.max(-rel);
                    v[k] = (v[k].0 - rel * nx, v[k].1 - rel * ny);
                }
            }
        }
        if worst <= tolerance {
            break;
        }
    }
    v
}

//! Jams: a few disks in flight pressed together between fixed supports with no room at
//! all (a bottom row that exactly fills the box beside a pile at rest, three disks
//! wedged between a wall and the pile), exchanging their tiny normal velocities at
//! round-off gaps. Within tc every such collision is elastic (the TC model), so the
//! exchange never dies out and the clock creeps: 10⁴ events per microsecond.
//!
//! When the stall watch sees a creeping or standing clock, the disks it names and every
//! disk in flight touching them (within [`JAM_TOUCH`]) get the plastic answer of their
//! contacts at once: the nearest velocities (in kinetic energy) at which no touching pair
//! and no touching support (wall, base, disk at rest) closes, by sequential impulses.
//! Only normal velocities change, so at most the kinetic energy of the cluster's normal
//! approach goes in; sliding along a contact is untouched. A cluster that the answer does
//! not free (the clock creeps again at once, [`JAM_STREAK`] times) is a stall.

use crate::cells::NONE;
use crate::geometry::SIGMA;
use crate::simulation::Simulation;

/// Gap, mm, within which two disks (or a disk and a support) of a jam touch.
pub const JAM_TOUCH: f64 = 1e-9;

/// Most disks of one jam.
const MAX_JAM: usize = 64;

/// Most sweeps of sequential impulses.
const MAX_SWEEPS: usize = 1000;

/// Jams resolved in a row, each within [`JAM_CLEAR`] s of the one before, after which the
/// next creeping clock is a stall.
pub const JAM_STREAK: u32 = 8;

/// Simulated time, s, after a resolved jam after which a new one counts afresh.
pub const JAM_CLEAR: f64 = 1e-3;

impl Simulation {
    /// Resolves the jam around the disks `seeds` (the stall watch's last events) if there
    /// is one: the plastic answer of every contact among the disks in flight touching
    /// them, and of their supports. Whether any velocity changed.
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
        let mut v: Vec<(f64, f64)> = members
            .iter()
            .map(|&i| (self.disks[i].vx, self.disks[i].vy))
            .collect();
        let scale = v
            .iter()
            .fold(0.0f64, |m, w| m.max(w.0.abs()).max(w.1.abs()))
            .max(1.0);
        let tolerance = 1e-13 * scale;
        for _ in 0..MAX_SWEEPS {
            let mut worst = 0.0f64;
            for &(ka, kb, (nx, ny)) in &pairs {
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

//! Resting contacts: a disk that comes to rest on the base, in a pile or against a wall
//! is followed exactly, at rest, until something knocks it off or its support goes away,
//! instead of hopping once per tc (10⁵ events per disk per simulated second, 10⁹ with
//! tc = 0) or colliding without end inside a pile.
//!
//! # The rules
//! docs/core.md ("Resting contacts") states them with their energy bounds; in short:
//! - **Held.** The supports a disk touches (the elastic floor or a pushing piston, side
//!   walls, disks at rest) hold it when the upward vertical lies in the cone of their
//!   normals, or, for a slow disk, when they press on it from both sides (a wedge).
//! - **Coming to rest.** A held disk leaving a contact slower than the rest speed
//!   (v_rest = max(v_el, ½·g·tc) in a dissipative scene,
//!   [`crate::effects::CollapseGuard::rest_speed`]) rests, losing ≤ ½·v_rest². One
//!   rattling (its second lasting contact in a row, each less than ½·tc after the
//!   previous: [`TRAP_RATTLES`]) slower than the trap speed
//!   v_trap = √(2·g′·(1 − √3/2)·σ) rests too, but only among neighbours (not on the floor
//!   alone: a slider slides), losing ≤ ½·v_trap². In an elastic scene only a disk at rest
//!   to round-off rests, and the hop guard is paid for by the motion along the support.
//! - **Staying at rest.** A disk at rest has no events of its own on a fixed base; riding
//!   the piston it crosses cell rows and may meet a leaning wall, and its neighbours in
//!   flight predict their contacts with it ([`crate::effects::RestingPair`]). An impact
//!   slower than the rest speed is taken by the support; so is one the pile cannot give
//!   way to (a chain of disks at rest that ends at a wall, or a rattle); otherwise the
//!   disk is knocked off and the two collide as usual (Newton's cradle).
//! - **Leaving rest.** A faster impact, or a wall it rides into, sets it flying again,
//!   and with it every disk at rest that it held up, and so on up the pile. A piston
//!   that decelerates faster than g by [`crate::effects::HOLD_PUSH`]·g (only when
//!   Γ > 1) leaves all of them behind at that moment (the system
//!   [`crate::effects::PistonRelease`]).
//! - **The hop guard.** A slow contact that gravity presses shut but whose supports do
//!   not hold the disk (a leaning wall alone, the top of another disk) leaves with at
//!   least the hop speed: a hop of at least tc (or 2·v_el/g), so the disk slides off in
//!   a bounded number of events, and at most ½·v_rest² of energy goes in per hop.
//!
//! # The bound
//! A pile at rest on a fixed base costs no events at all. Riding a piston with Γ ≤ 1
//! each disk at rest crosses at most 2·(2A/s + 1) cell rows of height s per period, so a
//! pile costs at most 2·f·(2A/s + 1) events per disk per simulated second (≈ 10 for the
//! 2 Hz, A = 1 mm piston of the hard cases). Settling, and a piston with Γ > 1 that throws
//! the pile every period, cost what the flying disks cost.

use crate::cells::NONE;
use crate::effects::{LocalKind, RestContact, Support};
use crate::geometry::SIGMA;
use crate::simulation::Simulation;

/// Lasting contacts in a row (each less than ½·tc after the disk's previous collision)
/// after which a slow disk is trapped: a single one is no rattle (a disk met by two
/// neighbours at once in a landing layer), and trapping it took energy that the TC model
/// keeps (a dense layer on a Γ = 3 piston came out denser in the corners and thinner in
/// the bulk than without resting contacts).
pub(crate) const TRAP_RATTLES: u16 = 2;

/// Most supports a disk can touch at once (six disks around it, two walls, the base).
const MAX_SUPPORTS: usize = 12;

/// Most disks that come to rest together ([`Simulation::group_rest`]).
const MAX_GROUP: usize = 32;

/// Most disks at rest a push is followed through ([`Simulation::blocked`]).
const MAX_CHAIN: usize = 32;

/// Most constraints of one plastic multi-contact ([`project_feasible`]).
const MAX_PROJECTED: usize = 10;

/// A support a disk touches: (its unit normal, pointing to the disk; its velocity, mm/s).
pub(super) type SupportRow = ((f64, f64), (f64, f64));

/// The supports a disk touches ([`Simulation::supports`]).
#[derive(Clone, Copy)]
pub(super) struct Supports {
    /// The first `n` are the supports.
    pub(super) rows: [SupportRow; MAX_SUPPORTS],
    /// Which disk at rest each is, [`NONE`] for a fixed local (a wall, the base).
    from: [u32; MAX_SUPPORTS],
    /// Whether each moves with the base (the base itself, a disk at rest on it).
    pub(super) rides: [bool; MAX_SUPPORTS],
    /// How many there are.
    pub(super) n: usize,
    /// Whether one forbids rest.
    forbids: bool,
}

impl Supports {
    /// The supports' unit normals (pointing to the disk), into `out`; how many.
    fn normals(&self, out: &mut [(f64, f64)]) -> usize {
        for k in 0..self.n {
            out[k] = self.rows[k].0;
        }
        self.n
    }
}

/// How a contact ended for the disk in flight ([`Simulation::land`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Landing {
    /// It came to rest (the rest kick was booked as the base's impulse).
    Rest,
    /// It flies on with this velocity (mm/s).
    Flying((f64, f64)),
}

/// Whether the upward vertical lies in the cone of the support normals (pointing to the
/// disk): a frictionless disk pressed down by gravity is then in equilibrium.
fn holds_up(normals: &[(f64, f64)]) -> bool {
    for (k, &(ax, ay)) in normals.iter().enumerate() {
        if ax == 0.0 && ay > 0.0 {
            return true;
        }
        for &(bx, by) in &normals[k + 1..] {
            // ŷ = a·n_a + b·n_b with a, b ≥ 0.
            let det = ax * by - ay * bx;
            if det != 0.0 {
                let (a, b) = (-bx / det, ax / det);
                if a >= 0.0 && b >= 0.0 {
                    return true;
                }
            }
        }
    }
    false
}

/// Whether velocity `v` (mm/s) is within `rest` (mm/s) of the base's velocity (0, `vp`) in
/// both components.
fn slow(v: (f64, f64), vp: f64, rest: f64) -> bool {
    v.0.abs() <= rest && (v.1 - vp).abs() <= rest
}

/// Whether supports with these unit normals (pointing to the disk) press on it from both
/// sides: a disk wedged in a slot of a pile.
fn wedged(normals: &[(f64, f64)]) -> bool {
    normals.iter().any(|n| n.0 > 0.5) && normals.iter().any(|n| n.0 < -0.5)
}

/// The velocity nearest to `v` that approaches none of `supports` ((unit normal towards
/// the disk, support velocity) each), `None` when there is none.
fn nearest_feasible(supports: &[SupportRow], v: (f64, f64)) -> Option<(f64, f64)> {
    let mut rows = [([0.0; 2], 0.0); MAX_SUPPORTS];
    for (k, &((nx, ny), (sx, sy))) in supports.iter().enumerate() {
        rows[k] = ([nx, ny], nx * sx + ny * sy);
    }
    project_feasible([v.0, v.1], &rows[..supports.len()]).map(|w| (w[0], w[1]))
}

/// The velocity all of `supports` move with, if they move together (the walls and the
/// base and the disks at rest on it, when the base is fixed; the piston and its disks):
/// the plastic answer where the nearest feasible velocity cannot be found (supports on
/// both sides that close a wedge a hair narrower than the disk).
fn common_velocity(supports: &[SupportRow]) -> Option<(f64, f64)> {
    let first = supports.first()?.1;
    supports.iter().all(|s| s.1 == first).then_some(first)
}

/// The point nearest to `v` that satisfies `a·w ≥ b` for every row (a, b) of `rows` (the
/// plastic outcome of a contact with several supports at once, for one disk in 2-D or a
/// pair in 4-D: equal masses make the kinetic-energy metric Euclidean); `None` when there
/// is none. The nearest point lies on the faces of an active set of at most `D` rows: a
/// small exact search over them (at most [`MAX_PROJECTED`] rows are taken).
pub(crate) fn project_feasible<const D: usize>(
    v: [f64; D],
    rows: &[([f64; D], f64)],
) -> Option<[f64; D]> {
    let rows = &rows[..rows.len().min(MAX_PROJECTED)];
    let scale =
        1.0 + v.iter().map(|x| x.abs()).sum::<f64>() + rows.iter().map(|r| r.1.abs()).sum::<f64>();
    let feasible = |w: &[f64; D]| {
        rows.iter().all(|(a, b)| {
            let dot: f64 = (0..D).map(|k| a[k] * w[k]).sum();
            dot - b >= -1e-12 * scale
        })
    };
    if feasible(&v) {
        return Some(v);
    }
    let m = rows.len();
    let mut best: Option<([f64; D], f64)> = None;
    // Every non-empty subset of at most D rows, as a bit mask.
    for mask in 1u32..(1 << m) {
        let k = mask.count_ones() as usize;
        if k > D {
            continue;
        }
        let active: Vec<usize> = (0..m).filter(|&r| mask & (1 << r) != 0).collect();
        // w = v − Σ λ_r a_r with the active rows met exactly: G λ = A v − b, G = A Aᵀ.
        let mut g = [[0.0; 5]; 4];
        for (p, &r) in active.iter().enumerate() {
            for (q, &c) in active.iter().enumerate() {
                g[p][q] = (0..D).map(|x| rows[r].0[x] * rows[c].0[x]).sum();
            }
            let av: f64 = (0..D).map(|x| rows[r].0[x] * v[x]).sum();
            g[p][4] = av - rows[r].1;
        }
        let Some(lambda) = solve(&mut g, k) else {
            continue;
        };
        let mut w = v;
        for (p, &r) in active.iter().enumerate() {
            for x in 0..D {
                w[x] -= lambda[p] * rows[r].0[x];
            }
        }
        let d: f64 = (0..D).map(|x| (w[x] - v[x]).powi(2)).sum();
        if feasible(&w) && best.is_none_or(|(_, b)| d < b) {
            best = Some((w, d));
        }
    }
    best.map(|(w, _)| w)
}

/// Solves the k × k system in the first k rows of `g` (column 4 holds the right-hand
/// side) by Gaussian elimination with partial pivoting; `None` when it is singular.
fn solve(g: &mut [[f64; 5]; 4], k: usize) -> Option<[f64; 4]> {
    for c in 0..k {
        let p = (c..k).max_by(|&a, &b| g[a][c].abs().total_cmp(&g[b][c].abs()))?;
        if g[p][c].abs() < 1e-14 {
            return None;
        }
        g.swap(c, p);
        for r in 0..k {
            if r != c {
                let f = g[r][c] / g[c][c];
                for x in c..5 {
                    g[r][x] -= f * g[c][x];
                }
            }
        }
    }
    let mut out = [0.0; 4];
    for r in 0..k {
        out[r] = g[r][4] / g[r][r];
    }
    Some(out)
}

impl Simulation {
    /// The gap (mm) within which a disk counts as touching a support, for a disk leaving
    /// a contact with speed `speed` (mm/s) relative to the base: twice the height it could
    /// hop at the rest speed, or the way it goes in tc, whichever is larger (a disk in a
    /// lasting contact rattles in a gap of about that size).
    pub(super) fn rest_touch(&self, speed: f64) -> f64 {
        let g = self.effects.gravity;
        let v = self.effects.guard.rest_speed(g);
        (2.0 * v * v / g)
            .max(speed * self.effects.guard.tc)
            .clamp(1e-9, 1e-3)
    }

    /// The speed (mm/s) below which a disk in a lasting contact cannot climb out of the cup
    /// its neighbours form: √(2·g′·(1 − √3/2)·σ), the rise over the top of a neighbour,
    /// with g′ the push in the base's frame (gravity less the piston's acceleration).
    pub(super) fn trap_speed(&self) -> f64 {
        let push = self.base_push().max(0.0);
        (2.0 * push * (1.0 - 0.75f64.sqrt()) * SIGMA).sqrt()
    }

    /// How hard gravity (and the drag, under exact friction) presses a disk riding the
    /// base onto it now, mm/s² ([`crate::effects::Base::push`]; g without a base).
    fn base_push(&self) -> f64 {
        let flight = self.effects.flight();
        self.effects
            .base()
            .map_or(flight.g, |b| b.push(flight.g, flight.gamma, self.now))
    }

    /// Height and velocity of the base surface now.
    #[inline]
    pub(super) fn base_motion(&self) -> (f64, f64) {
        self.effects
            .base()
            .map_or((0.0, 0.0), |b| (b.height(self.now), b.velocity(self.now)))
    }

    /// Disk `i` (in flight, at the current time) leaves a contact with velocity `v`; its
    /// previous collision was at local time `last`. A contact that `support` presses shut
    /// leaves with at least the hop speed (the hop guard; in an elastic scene the hop is
    /// paid for by the motion along the support, so no energy goes in). Where disks may
    /// come to rest, the fixed supports it touches confine it (a contact with several at
    /// once is plastic on the others); then it comes to rest if it is held and either slow
    /// (below the rest speed) or rattling in a cup (its previous collision less than ½·tc
    /// ago, and too slow to climb out). Otherwise the new velocity is recorded.
    #[inline(always)]
    pub(super) fn land(
        &mut self,
        i: usize,
        v: (f64, f64),
        support: Option<Support>,
        last: f64,
    ) -> Landing {
        if !self.effects.resting && support.is_none() {
            // Nothing can rest and nothing presses: the new velocity, no more (a gas's
            // collisions, inline).
            self.kick(i, v.0, v.1);
            return Landing::Flying(v);
        }
        self.land_where_resting(i, v, support, last)
    }

    /// [`Simulation::land`] where disks may rest, or a support presses the disk.
    fn land_where_resting(
        &mut self,
        i: usize,
        v: (f64, f64),
        support: Option<Support>,
        last: f64,
    ) -> Landing {
        if self.resting[i] {
            // Brought to rest with a neighbour it holds up, during this same contact.
            return Landing::Rest;
        }
        let mut v = v;
        let pressed = support.filter(|s| s.push > 0.0);
        crate::evals::count_eval!(crate::evals::Eval::Resting, if self.effects.resting);
        if !self.effects.resting {
            if let Some(s) = pressed {
                v = self.hop_guard(v, s).0;
            }
            self.kick(i, v.0, v.1);
            return Landing::Flying(v);
        }
        if !self.effects.guard.dissipative {
            // Nothing dissipates: a disk rests only where it is at rest on its supports to
            // round-off (ELASTIC_REST_SPEED), which costs no energy to speak of.
            let rest = self.effects.guard.rest_speed(self.effects.gravity);
            if slow(v, self.base_motion().1, rest) && self.held(i, self.rest_touch(0.0), false) {
                self.come_to_rest(i, v);
                return Landing::Rest;
            }
            if let Some(s) = pressed {
                let (hop, paid) = self.hop_guard(v, s);
                // Too slow along the support to pay for its hop (slower than the hop speed
                // in all): it rests there if that costs less energy than the hop adds
                // (slower than the hop speed over √2), if held; either way at most
                // ¼·(hop speed)² of energy.
                let (rx, ry) = (v.0 - s.velocity.0, v.1 - s.velocity.1);
                let (hx, hy) = (hop.0 - s.velocity.0, hop.1 - s.velocity.1);
                let (before, after) = (rx * rx + ry * ry, hx * hx + hy * hy);
                if !paid && 2.0 * before < after && self.held(i, self.rest_touch(0.0), false) {
                    self.come_to_rest(i, v);
                    return Landing::Rest;
                }
                v = hop;
            }
            self.kick(i, v.0, v.1);
            return Landing::Flying(v);
        }
        if let Some(s) = pressed {
            v = self.hop_guard(v, s).0;
        }
        v = self.confine(i, v, last);
        let g = self.effects.gravity;
        let rest = self.effects.guard.rest_speed(g);
        let lasting = self.now - last < 0.5 * self.effects.guard.tc;
        // A rattle is a run of lasting contacts: the first (a disk met by two neighbours
        // within ½·tc, as in any dense landing) traps nothing.
        let rattles = if lasting {
            self.rattles[i].saturating_add(1)
        } else {
            0
        };
        self.rattles[i] = rattles;
        // The square root only in a rattle (rare in a gas).
        let trap = if rattles >= TRAP_RATTLES {
            self.trap_speed()
        } else {
            0.0
        };
        let bound = trap.max(rest);
        if v.0.abs() <= bound {
            let vp = self.base_motion().1;
            let vy = v.1 - vp;
            let speed = (v.0 * v.0 + vy * vy).sqrt();
            let below_rest = slow(v, vp, rest);
            if below_rest || (lasting && speed <= trap) {
                let touch = self.rest_touch(speed);
                if self.held(i, touch, !below_rest) {
                    self.come_to_rest(i, v);
                    return Landing::Rest;
                }
                if self.group_rest(i, v) {
                    return Landing::Rest;
                }
            }
        }
        self.kick(i, v.0, v.1);
        Landing::Flying(v)
    }

    /// The hop guard: velocity `v` of a disk leaving support `s`, which presses it on
    /// (push above 0), made to leave it with at least the hop speed, so that it does not
    /// touch it again at once, for ever. In an elastic scene the speed comes out of the
    /// motion along the support (kinetic energy relative to a fixed support unchanged), as
    /// far as it goes. Also whether no energy went in.
    fn hop_guard(&self, v: (f64, f64), s: Support) -> ((f64, f64), bool) {
        let (nx, ny) = s.normal;
        let (rx, ry) = (v.0 - s.velocity.0, v.1 - s.velocity.1);
        let out = rx * nx + ry * ny;
        // At least a few rounding steps of the support's speed, so the disk really leaves
        // (a push known only to its round-off gives a hop speed below them).
        let grain = 8.0 * f64::EPSILON * (s.velocity.0.abs() + s.velocity.1.abs());
        let least = self.effects.guard.hop_speed(s.push).max(grain);
        // A disk that already hops at the hop speed (to its round-off) hops on.
        if out >= least * (1.0 - 1e-9) {
            return (v, true);
        }
        let fixed = s.velocity == (0.0, 0.0);
        if fixed && !self.effects.guard.dissipative {
            // (t_x, t_y) along the support; v_t² + out² = v_t′² + least².
            let (tx, ty) = (-ny, nx);
            let along = rx * tx + ry * ty;
            let left = along * along + out * out - least * least;
            if left >= 0.0 {
                let along = left.sqrt().copysign(along);
                return ((least * nx + along * tx, least * ny + along * ty), true);
            }
        }
        let dv = least - out;
        ((v.0 + dv * nx, v.1 + dv * ny), false)
    }

    /// Whether disk `i` (in flight, slow enough to rest, not held on its own) comes to
    /// rest with the slow disks in flight around it that hold it up and that it holds up
    /// (frictionless arches): the group of slow disks touching it, and each other, less
    /// every member that static supports and the other members do not hold, until all
    /// left are held. The lowest member of a group in mid-air is never held (all its
    /// supports are beside or above it), so no group rests in mid-air. At most
    /// [`MAX_GROUP`] disks are considered.
    pub(super) fn group_rest(&mut self, i: usize, v: (f64, f64)) -> bool {
        let (g, now, tc) = (self.effects.gravity, self.now, self.effects.guard.tc);
        let flight = self.effects.flight();
        let (rest, trap) = (self.effects.guard.rest_speed(g), self.trap_speed());
        let (_, vp) = self.base_motion();
        // Members: (disk, x, y, touch).
        let mut group: Vec<(usize, f64, f64, f64)> = Vec::new();
        let speed = (v.0 * v.0 + (v.1 - vp) * (v.1 - vp)).sqrt();
        group.push((i, self.disks[i].x, self.disks[i].y, self.rest_touch(speed)));
        let mut k = 0;
        while k < group.len() && group.len() < MAX_GROUP {
            let (_, x, y, _) = group[k];
            k += 1;
            let probe = crate::disk::Disk::new(x, y, 0.0, 0.0, now);
            let (cols, rows) = self.block_at(&probe);
            for row in rows.0..=rows.1 {
                for col in cols.0..=cols.1 {
                    let mut j = self.grid.head[self.grid.index(col, row)];
                    while j != NONE {
                        let ju = j as usize;
                        let o = self.disks[ju];
                        j = o.next;
                        if group.iter().any(|m| m.0 == ju) || group.len() >= MAX_GROUP {
                            continue;
                        }
                        let (ox, oy, vx, vy) = flight.fly(o.x, o.y, o.vx, o.vy, now - o.t);
                        let speed = (vx * vx + (vy - vp) * (vy - vp)).sqrt();
                        let lasting = now - o.last < 0.5 * tc;
                        if !(slow((vx, vy), vp, rest) || (lasting && speed <= trap)) {
                            continue;
                        }
                        let touch = self.rest_touch(speed);
                        let (dx, dy) = (ox - x, oy - y);
                        if (dx * dx + dy * dy).sqrt() - SIGMA <= touch {
                            group.push((ju, ox, oy, touch));
                        }
                    }
                }
            }
        }
        if group.len() < 2 {
            return false;
        }
        // Peel off the members that nothing left holds.
        loop {
            let mut kept = Vec::with_capacity(group.len());
            for &(m, x, y, touch) in &group {
                let mut probe = self.disks[m];
                (probe.x, probe.y) = (x, y);
                let supports = self.supports_at(&probe, None, touch);
                let mut normals = [(0.0, 0.0); MAX_SUPPORTS + MAX_GROUP];
                let mut count = supports.normals(&mut normals);
                for &(o, ox, oy, _) in &group {
                    let (dx, dy) = (x - ox, y - oy);
                    let dist = (dx * dx + dy * dy).sqrt();
                    if o != m && dist - SIGMA <= touch {
                        normals[count] = (dx / dist, dy / dist);
                        count += 1;
                    }
                }
                if !supports.forbids && holds_up(&normals[..count]) {
                    kept.push((m, x, y, touch));
                }
            }
            let done = kept.len() == group.len();
            group = kept;
            if done || group.is_empty() {
                break;
            }
        }
        if !group.iter().any(|m| m.0 == i) {
            return false;
        }
        for &(m, ..) in &group {
            if m == i {
                self.come_to_rest(i, v);
            } else {
                self.sync(m);
                let (_, _, vx, vy) = self.disk(m);
                self.come_to_rest(m, (vx, vy));
                self.schedule(m);
            }
        }
        true
    }

    /// The fixed supports disk `i` (in flight, at the current time) touches within `touch`
    /// mm: the walls and the base, and the disks at rest.
    pub(super) fn supports(&self, i: usize, touch: f64) -> Supports {
        self.supports_at(&self.disks[i], None, touch)
    }

    /// The same for a disk `d` centred where it is now, leaving out disk `skip`.
    fn supports_at(&self, d: &crate::disk::Disk, skip: Option<usize>, touch: f64) -> Supports {
        let now = self.now;
        let moving = self.effects.moving_base().is_some();
        let (hp, vp) = self.base_motion();
        let mut out = Supports {
            rows: [((0.0, 0.0), (0.0, 0.0)); MAX_SUPPORTS],
            from: [NONE; MAX_SUPPORTS],
            rides: [false; MAX_SUPPORTS],
            n: 0,
            forbids: false,
        };
        for local in self.effects.locals.iter() {
            match local.rest_contact(d.x, d.y, self.effects.flight(), now, touch, moving) {
                RestContact::Holds(normal) if out.n < MAX_SUPPORTS => {
                    let base = local.kind() == LocalKind::Base;
                    let v = if base { (0.0, vp) } else { (0.0, 0.0) };
                    out.rows[out.n] = (normal, v);
                    out.rides[out.n] = base;
                    out.n += 1;
                }
                RestContact::Forbids => out.forbids = true,
                _ => {}
            }
        }
        if self.n_resting == 0 {
            return out;
        }
        let (cols, rows) = self.block(d);
        for row in rows.0..=rows.1 {
            for col in cols.0..=cols.1 {
                let mut j = self.grid.rest_head[self.grid.index(col, row)];
                while j != NONE {
                    let o = &self.disks[j as usize];
                    let (dx, dy) = (d.x - o.x, d.y - (o.y + hp));
                    let dist = (dx * dx + dy * dy).sqrt();
                    if Some(j as usize) != skip && dist - SIGMA <= touch && out.n < MAX_SUPPORTS {
                        out.rows[out.n] = ((dx / dist, dy / dist), (0.0, vp));
                        out.from[out.n] = j;
                        out.rides[out.n] = true;
                        out.n += 1;
                    }
                    j = o.next;
                }
            }
        }
        out
    }

    /// The supports disk `i` (in flight, at the current time, leaving a contact with
    /// velocity `v`, its previous collision at local time `last`) touches within 1e-9 mm
    /// that do not give way: the walls and the base, and the disks at rest that it cannot
    /// move ([`Simulation::gives_way`]).
    fn firm_supports(&self, i: usize, v: (f64, f64), last: f64) -> Supports {
        let mut all = self.supports(i, 1e-9);
        let mut kept = 0;
        for k in 0..all.n {
            let (row, from) = (all.rows[k], all.from[k]);
            if from != NONE {
                let ((nx, ny), (sx, sy)) = row;
                let approach = -((v.0 - sx) * nx + (v.1 - sy) * ny);
                if self.gives_way(from as usize, (-nx, -ny), approach, last) {
                    continue;
                }
            }
            all.rows[kept] = row;
            all.from[kept] = from;
            kept += 1;
        }
        all.n = kept;
        all
    }

    /// Whether disk `r` (at rest) gives way to a disk whose previous collision was at
    /// local time `last` and that pushes it along `dir` at speed `approach` (mm/s): unless
    /// [`Simulation::blocked`] holds it, and unless, in a dissipative scene, the push is
    /// part of a rattle (less than tc after the pusher's previous collision, and slower
    /// than the trap speed: the pile then takes it as a rigid body, as it takes a disk
    /// that comes to rest in it).
    fn gives_way(&self, r: usize, dir: (f64, f64), approach: f64, last: f64) -> bool {
        let guard = &self.effects.guard;
        let rattle =
            guard.dissipative && self.now - last < guard.tc && approach <= self.trap_speed();
        !rattle && !self.blocked(r, dir)
    }

    /// Whether disk `i` (in flight) may touch a support: its cell is near a local, or
    /// some disk is at rest. A cheap test before [`Simulation::firm_supports`].
    #[inline(always)]
    fn may_touch_support(&self, i: usize) -> bool {
        self.n_resting > 0 || self.grid.near[self.disks[i].cell as usize] != 0
    }

    /// The velocity `v` of disk `i` (in flight, at the current time) made to approach no
    /// firm support it touches ([`Simulation::firm_supports`]): the plastic answer of a
    /// contact with several at once (a wall or the base and a disk, two walls, a disk in
    /// a slot of a pile), the nearest such velocity.
    fn confine(&self, i: usize, v: (f64, f64), last: f64) -> (f64, f64) {
        if !self.may_touch_support(i) {
            return v;
        }
        let supports = self.firm_supports(i, v, last);
        let rows = &supports.rows[..supports.n];
        nearest_feasible(rows, v)
            .or_else(|| common_velocity(rows))
            .unwrap_or(v)
    }

    /// The velocities `v` just given to disks `i` and `j` (in flight, touching, at the
    /// current time) by their collision, made to approach neither each other nor any fixed
    /// support either touches: near disks at rest, a collision may press one of them into
    /// a support at once (a disk falling into a slot between its partner and a disk at
    /// rest), and the plastic answer of the three-body contact takes the place of an
    /// endless exchange at one instant.
    pub(super) fn confine_pair(&self, i: usize, j: usize, v: [(f64, f64); 2]) -> [(f64, f64); 2] {
        if !self.effects.resting
            || !self.effects.guard.dissipative
            || !(self.may_touch_support(i) || self.may_touch_support(j))
        {
            return v;
        }
        let si = self.firm_supports(i, v[0], self.disks[i].last);
        let sj = self.firm_supports(j, v[1], self.disks[j].last);
        if si.n + sj.n == 0 {
            return v;
        }
        let (a, b) = (self.disks[i], self.disks[j]);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let inv = 1.0 / (dx * dx + dy * dy).sqrt();
        let n = (dx * inv, dy * inv);
        let mut rows = [([0.0; 4], 0.0); MAX_PROJECTED];
        // (v_b − v_a)·n ≥ 0.
        rows[0] = ([-n.0, -n.1, n.0, n.1], 0.0);
        let mut m = 1;
        for &((nx, ny), (sx, sy)) in si.rows[..si.n].iter().take(MAX_PROJECTED / 2 - 1) {
            rows[m] = ([nx, ny, 0.0, 0.0], nx * sx + ny * sy);
            m += 1;
        }
        for &((nx, ny), (sx, sy)) in sj.rows[..sj.n].iter().take(MAX_PROJECTED / 2) {
            rows[m] = ([0.0, 0.0, nx, ny], nx * sx + ny * sy);
            m += 1;
        }
        match project_feasible([v[0].0, v[0].1, v[1].0, v[1].1], &rows[..m]) {
            Some(w) => [(w[0], w[1]), (w[2], w[3])],
            None => v,
        }
    }

    /// Whether disk `r` (at rest) is held against a push along `dir` (a unit vector): its
    /// fixed supports, and the disks at rest it would push that
    /// are held the same way in turn (a chain up to [`MAX_CHAIN`] disks long, taken as
    /// held beyond), leave it less than a tenth of the push. A jammed pile is rigid (hard
    /// disks): an impact on it is taken by its supports, not passed on; a row free to
    /// slide passes it on (Newton's cradle).
    fn blocked(&self, r: usize, dir: (f64, f64)) -> bool {
        let mut seen = [NONE; MAX_CHAIN];
        seen[0] = r as u32;
        let mut count = 1;
        self.blocked_chain(r, dir, self.rest_touch(0.0), &mut seen, &mut count)
    }

    /// [`Simulation::blocked`] for disk `r`, `seen[..count]` being the chain so far.
    fn blocked_chain(
        &self,
        r: usize,
        dir: (f64, f64),
        touch: f64,
        seen: &mut [u32; MAX_CHAIN],
        count: &mut usize,
    ) -> bool {
        let (hp, _) = self.base_motion();
        // The supports of a disk at rest, in the base's frame (all at rest in it).
        let mut probe = self.disks[r];
        probe.y += hp;
        let mut supports = self.supports_at(&probe, Some(r), touch);
        let mut kept = 0;
        for k in 0..supports.n {
            let (normal, from) = (supports.rows[k].0, supports.from[k]);
            if from != NONE {
                // `r` pushes it along −normal, if at all.
                let push = -(dir.0 * normal.0 + dir.1 * normal.1);
                if push <= 0.0 {
                    continue;
                }
                let firm = if seen[..*count].contains(&from) || *count == MAX_CHAIN {
                    true
                } else {
                    seen[*count] = from;
                    *count += 1;
                    let next = (-normal.0, -normal.1);
                    self.blocked_chain(from as usize, next, touch, seen, count)
                };
                if !firm {
                    continue;
                }
            }
            supports.rows[kept] = (normal, (0.0, 0.0));
            kept += 1;
        }
        match nearest_feasible(&supports.rows[..kept], dir) {
            Some(w) => (w.0 * w.0 + w.1 * w.1).sqrt() < 0.1,
            None => false,
        }
    }

    /// Whether the supports disk `i` (in flight, at the current time) touches, within
    /// `touch` mm, hold it up, and if `company`, whether it touches something besides the
    /// base (a wall, a disk at rest or in flight): a disk rattling among neighbours, not a
    /// disk sliding on the floor alone.
    pub(super) fn held(&self, i: usize, touch: f64, company: bool) -> bool {
        let supports = self.supports(i, touch);
        if supports.forbids {
            return false;
        }
        let mut normals = [(0.0, 0.0); MAX_SUPPORTS];
        let n = supports.normals(&mut normals);
        if !holds_up(&normals[..n]) {
            // A slow disk wedged between supports on both sides (two disks of a pile that
            // stand a hair higher than it) is held too.
            return !company && wedged(&normals[..n]);
        }
        if !company || normals[..n].iter().any(|&m| m != (0.0, 1.0)) {
            return true;
        }
        self.flying_neighbours(i, touch, &mut normals) > 0
    }

    /// The unit normals (pointing to disk `i`, in flight at the current time) of the
    /// disks in flight that it touches within `touch` mm, into `out`; how many.
    fn flying_neighbours(&self, i: usize, touch: f64, out: &mut [(f64, f64)]) -> usize {
        let flight = self.effects.flight();
        let d = self.disks[i];
        let (cols, rows) = self.block(&d);
        let mut n = 0;
        for row in rows.0..=rows.1 {
            for col in cols.0..=cols.1 {
                let mut j = self.grid.head[self.grid.index(col, row)];
                while j != NONE && n < out.len() {
                    let o = self.disks[j as usize];
                    if j as usize != i {
                        let (ox, oy, _, _) = flight.fly(o.x, o.y, o.vx, o.vy, self.now - o.t);
                        let (dx, dy) = (d.x - ox, d.y - oy);
                        let dist = (dx * dx + dy * dy).sqrt();
                        if dist - SIGMA <= touch {
                            out[n] = (dx / dist, dy / dist);
                            n += 1;
                        }
                    }
                    j = o.next;
                }
            }
        }
        n
    }

    /// Disk `i` (in flight, at the current time) comes to rest where it is, from the
    /// velocity `v` a contact just gave it.
    pub(super) fn come_to_rest(&mut self, i: usize, v: (f64, f64)) {
        let (hp, vp) = self.base_motion();
        self.kick(i, 0.0, vp);
        let g = self.effects.gravity;
        let base = LocalKind::Base as usize;
        self.impulses.given[base] += vp - v.1;
        // From now on the base holds the disk against gravity: g·dt plus the change of its
        // velocity, settled when it takes off (`impulses()` adds the running part).
        self.impulses.given[base] -= g * self.time() + vp;
        self.unlink(i);
        self.resting[i] = true;
        self.n_resting += 1;
        let d = &mut self.disks[i];
        d.vx = 0.0;
        d.vy = 0.0;
        d.y -= hp;
        let (cell, y_frame) = (d.cell as usize, d.y);
        self.link(i, cell);
        let riding = self.effects.moving_base().is_some();
        self.observe_now();
        if let Some(obs) = &mut self.observables {
            obs.rest(y_frame, riding);
        }
        if self.n_resting == 1 {
            self.systems
                .piston_release
                .first_at_rest(&self.effects, self.now);
        }
    }

    /// Disk `i` (at rest) takes off with the base's velocity; it is not re-predicted.
    fn take_off(&mut self, i: usize) {
        let (hp, vp) = self.base_motion();
        self.unlink(i);
        self.resting[i] = false;
        self.n_resting -= 1;
        let now = self.now;
        let d = &mut self.disks[i];
        let y_frame = d.y;
        d.y += hp;
        d.vy = vp;
        d.t = now;
        d.count = d.count.wrapping_add(1);
        let cell = d.cell as usize;
        self.link(i, cell);
        let base = LocalKind::Base as usize;
        self.impulses.given[base] += self.effects.gravity * self.time() + vp;
        let riding = self.effects.moving_base().is_some();
        self.observe_now();
        if let Some(obs) = &mut self.observables {
            obs.take_off(y_frame, riding);
        }
        if self.n_resting == 0 {
            self.systems.piston_release.none_at_rest();
        }
    }

    /// Disk `i` (at rest) is set flying, and with it every disk at rest that it holds up,
    /// up the pile; all but `i` are re-predicted.
    pub(super) fn knock_off(&mut self, i: usize) {
        self.take_off(i);
        let touch = self.rest_touch(0.0).max(1e-3);
        let mut stack = vec![i];
        while let Some(k) = stack.pop() {
            let d = self.disks[k];
            let (hp, _) = self.base_motion();
            let (cols, rows) = self.block(&d);
            let mut lifted = Vec::new();
            for row in rows.0..=rows.1 {
                for col in cols.0..=cols.1 {
                    let mut j = self.grid.rest_head[self.grid.index(col, row)];
                    while j != NONE {
                        let o = &self.disks[j as usize];
                        let (dx, dy) = (o.x - d.x, o.y + hp - d.y);
                        if dy >= -touch && (dx * dx + dy * dy).sqrt() - SIGMA <= touch {
                            lifted.push(j as usize);
                        }
                        j = o.next;
                    }
                }
            }
            for j in lifted {
                self.take_off(j);
                self.schedule(j);
                stack.push(j);
            }
        }
    }

    /// The piston leaves every disk at rest behind: they all take off, and are
    /// re-predicted.
    pub(super) fn release_all(&mut self) {
        let resting: Vec<usize> = (0..self.disks.len()).filter(|&i| self.resting[i]).collect();
        for &i in &resting {
            self.take_off(i);
        }
        for i in resting {
            self.schedule(i);
        }
    }

    /// Every disk at rest takes off, without re-predictions (before a rebuild).
    pub(super) fn wake_all(&mut self) {
        for i in 0..self.disks.len() {
            if self.resting[i] {
                self.take_off(i);
            }
        }
    }

    /// Disk `f` in flight meets disk `r` at rest (both at the current time): a slow impact
    /// is taken by the support (`f` bounces off `r` as off a wall moving with the base), a
    /// faster one knocks `r` off and the two collide as usual. A search that stopped short
    /// (not touching, or no longer closing) re-predicts both.
    pub(super) fn meet_resting(&mut self, f: usize, r: usize) {
        let (df, dr) = (self.disks[f], self.disks[r]);
        let pair = self.resting_pair(&df, &dr);
        if !pair.closing_now() {
            self.counters.stale += 1;
            self.schedule(f);
            self.schedule(r);
            return;
        }
        let g = self.effects.gravity;
        let (n, vn) = pair.normal();
        let impact = (-vn).max(0.0);
        if impact > self.effects.guard.rest_speed(g)
            && self.gives_way(r, (-n.0, -n.1), impact, df.last)
        {
            self.knock_off(r);
            self.collide_flying(f, r);
            return;
        }
        let since = self.now - df.last.max(dr.last);
        let alpha =
            self.effects
                .disk_disk
                .restitution
                .coefficient(&self.effects.guard, impact, since);
        // The flying disk's normal velocity becomes α·impact, and at least enough for the
        // search's own test to see the pair open.
        let mut out = alpha * impact;
        let mut bit = (df.vx.abs() + df.vy.abs()) * f64::EPSILON + f64::MIN_POSITIVE;
        let mut v;
        loop {
            let dv = out - vn;
            v = (df.vx + dv * n.0, df.vy + dv * n.1);
            let after = crate::effects::RestingPair { v, ..pair };
            if !after.closing_now() || !out.is_finite() {
                break;
            }
            out += bit;
            bit *= 2.0;
        }
        let (_, vp) = self.base_motion();
        let push = self.base_push() * n.1;
        let rest = self.effects.guard.rest_speed(g);
        let landing = if slow(v, vp, rest) && df.last == self.now && self.effects.guard.dissipative
        {
            // A slow disk that meets the pile again at the instant of its previous
            // collision (pressed between the pile and another disk) joins it.
            self.come_to_rest(f, v);
            Landing::Rest
        } else {
            self.land(
                f,
                v,
                Some(Support {
                    normal: n,
                    velocity: (0.0, vp),
                    push,
                }),
                df.last,
            )
        };
        let after = match landing {
            Landing::Flying(w) => w.1,
            Landing::Rest => v.1,
        };
        self.impulses.given[LocalKind::Base as usize] += after - df.vy;
        self.counters.disk_disk += 1;
        self.schedule(f);
        self.schedule(r);
    }
}

#[cfg(test)]
mod tests {
    use super::holds_up;

    #[test]
    fn the_floor_or_a_cup_holds_a_disk_up_a_single_slope_does_not() {
        assert!(holds_up(&[(0.0, 1.0)]));
        let s = 0.5f64;
        let c = (1.0 - s * s).sqrt();
        assert!(holds_up(&[(-s, c), (s, c)]), "a cup of two disks");
        assert!(!holds_up(&[(-s, c)]), "one disk below and to the side");
        assert!(!holds_up(&[(-s, c), (-0.1, 0.99)]), "two on the same side");
        assert!(
            holds_up(&[(1.0, 0.0), (-s, c)]),
            "a vertical wall and a disk"
        );
        assert!(!holds_up(&[(1.0, 0.0), (-1.0, 0.0)]), "two vertical walls");
    }
}

//! [`Simulation`]: the one scheduler that all effects hang on, and its event loop.

use crate::calendar::CalendarQueue;
use crate::cells::{CellGrid, NONE};
use crate::counters::EventCounters;
use crate::disk::{Disk, EventKind, NextEvent};
use crate::dynamics::NEVER;
use crate::effects::{Effects, LocalKind, PerLocalKind, Systems, Touch};
use crate::flight::DecayClock;
use crate::geometry::{BoxGeometry, RADIUS};
use crate::observables::Observables;
use crate::params::{ParamError, ParamKey, SimParams};
use crate::resting::Landing;
use crate::rng::SimRng;
use crate::stall::{Stall, StallWatch};

/// The local clock is moved back to 0 once it passes this many seconds, so that round-off
/// in positions (∝ time × speed × 1e-16) stays far below 1e-9 mm in arbitrarily long runs.
const REBASE_AFTER: f64 = 64.0;

/// Vertical momentum the walls and the base gave the gas (m = 1), for the force balance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Impulses {
    /// Σ Δv_y at the contacts with each kind of local since the last reset, mm/s
    /// (indexed by [`LocalKind`]; the top's is negative: it takes momentum).
    pub given: PerLocalKind<f64>,
    /// Simulated time since the last reset, s.
    pub span: f64,
}

impl Impulses {
    /// Σ Δv_y given at contacts with locals of `kind`, mm/s.
    pub fn given(&self, kind: LocalKind) -> f64 {
        self.given[kind as usize]
    }

    /// Σ (−Δv_y) at the contacts with locals of `kind`: the momentum they took from the
    /// gas, mm/s (`0 −` rather than `−`, so that nothing taken reads 0, not −0).
    pub fn taken(&self, kind: LocalKind) -> f64 {
        0.0 - self.given(kind)
    }

    /// Σ Δv_y given by every local, mm/s: N·g_eff·span in a steady state.
    pub fn net(&self) -> f64 {
        self.given.iter().sum()
    }
}

/// Something that looks at the gas at its own times (a sampler: series, profiles,
/// fields). [`Simulation::run`] calls it between events, at exactly the times it asks;
/// a requested time that is already past (the simulation was advanced without this
/// sampler) is served at once, at the current time.
pub trait Sampler {
    /// Global simulation time of the next sample, s (∞ for none).
    fn next_sample_time(&self) -> f64;
    /// Takes the sample; `sim.time()` is the sample time.
    fn sample(&mut self, sim: &Simulation);
}

/// A sampler that never samples.
pub struct NoSampler;

impl Sampler for NoSampler {
    fn next_sample_time(&self) -> f64 {
        f64::INFINITY
    }
    fn sample(&mut self, _sim: &Simulation) {}
}

/// Why [`Simulation::run`] returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunEnd {
    /// The requested time was reached.
    Time,
    /// The event budget was used up first.
    Events,
    /// Nothing will ever happen again (no disk has a future event, nothing samples) and
    /// the requested time is infinite: the clock stays where it is.
    Idle,
    /// The stall detector stopped the run: the clock did not move for more than
    /// [`crate::stall::stall_limit`] events ([`Simulation::stall`] says which). Further
    /// runs return this at once, until a parameter change rebuilds the state.
    Stalled,
}

/// An exact event-driven simulation of inelastic hard disks in a vibrated box.
#[derive(Clone, Debug)]
pub struct Simulation {
    pub(super) params: SimParams,
    pub(super) seed: u64,
    pub(super) geom: BoxGeometry,
    pub(super) effects: Effects,
    pub(super) disks: Vec<Disk>,
    pub(super) next: Vec<NextEvent>,
    pub(super) queue: CalendarQueue,
    pub(super) grid: CellGrid,
    pub(super) rng: SimRng,
    /// Local time, s.
    pub(super) now: f64,
    /// Global time of local time 0, s.
    pub(super) epoch: f64,
    pub(super) counters: EventCounters,
    pub(super) impulses: Impulses,
    pub(super) observables: Option<Observables>,
    /// The effects on their own clock (`effects/systems/`).
    pub(super) systems: Systems,
    /// Incremented at every parameter change (samplers restart their averages).
    pub(super) generation: u64,
    /// Whether each disk is at rest on the base (`resting.rs`).
    pub(super) resting: Vec<bool>,
    /// Lasting contacts in a row of each disk (`resting.rs`, [`crate::resting::TRAP_RATTLES`]).
    pub(super) rattles: Vec<u16>,
    /// How many are.
    pub(super) n_resting: usize,
    /// What the stall detector found, if it stopped a run.
    pub(super) stall: Option<Stall>,
    /// The stall detector's counts, carried from one run to the next.
    pub(super) watch: StallWatch,
    /// Jams resolved in a row ([`crate::jam::JAM_STREAK`]) and the global time, s, of the
    /// last.
    pub(super) jams: (u32, f64),
    /// Factors that fly neighbours to now under drag (`flight/decay_clock.rs`).
    pub(super) decay_clock: DecayClock,
}

impl Simulation {
    /// A new simulation of `params`: disks placed without overlap (lattice, random
    /// subset), Maxwellian velocities at `init_t`, everything drawn from `seed`.
    pub fn new(params: SimParams, seed: u64) -> Result<Self, ParamError> {
        params.validate()?;
        let geom = BoxGeometry::new(&params);
        let mut rng = SimRng::new(seed);
        let disks = crate::placement::lattice(&params, &geom, &mut rng, params.n)?;
        let effects = Effects::new(&params, &geom, 0.0);
        let mut sim = Self {
            params,
            seed,
            geom,
            effects,
            // A one-cell placeholder: `rebuild` sizes the real grid from the gas.
            grid: CellGrid::new(&geom, 0.0, &effects.locals),
            disks,
            next: Vec::new(),
            queue: CalendarQueue::new(1),
            rng,
            now: 0.0,
            epoch: 0.0,
            counters: EventCounters::default(),
            impulses: Impulses::default(),
            observables: None,
            systems: Systems::start(&effects, 0.0),
            generation: 0,
            resting: Vec::new(),
            rattles: Vec::new(),
            n_resting: 0,
            stall: None,
            watch: StallWatch::new(0.0, 0),
            jams: (0, f64::NEG_INFINITY),
            decay_clock: DecayClock::default(),
        };
        sim.rebuild();
        Ok(sim)
    }

    /// A simulation of `params` with the disks given explicitly as (x, y, vx, vy) in mm and
    /// mm/s (`params.n` is replaced by their number). Disks must lie inside the box and
    /// must not overlap.
    pub fn from_disks(
        mut params: SimParams,
        seed: u64,
        disks: &[(f64, f64, f64, f64)],
    ) -> Result<Self, ParamError> {
        params.n = disks.len();
        let mut sim = Self::new(SimParams { n: 1, ..params }, seed)?;
        let floor = sim.base_height();
        for (k, &(x, y, vx, vy)) in disks.iter().enumerate() {
            if ![x, y, vx, vy].iter().all(|v| v.is_finite()) {
                return Err(ParamError::of(
                    ParamKey::N,
                    format!("disk {k} has a non-finite value"),
                ));
            }
            if !sim.geom.contains(x, y, 0.0) || y < floor + RADIUS {
                return Err(ParamError::of(
                    ParamKey::N,
                    format!("disk {k} at ({x}, {y}) is outside the box"),
                ));
            }
        }
        sim.params = params;
        sim.disks = disks
            .iter()
            .map(|&(x, y, vx, vy)| Disk::new(x, y, vx, vy, 0.0))
            .collect();
        sim.rebuild();
        let v = sim.validate();
        if v.max_overlap > 1e-12 {
            return Err(ParamError::of(
                ParamKey::N,
                format!("disks overlap by {:.3e} mm", v.max_overlap),
            ));
        }
        Ok(sim)
    }

    /// Rebuilds the cell grid, the event queue and every prediction from the disks' current
    /// state (all disks must be at the current time and in flight).
    pub(super) fn rebuild(&mut self) {
        debug_assert_eq!(self.n_resting, 0, "rebuild with disks at rest");
        self.resting = vec![false; self.disks.len()];
        self.rattles = vec![0; self.disks.len()];
        self.n_resting = 0;
        self.systems = Systems::start(&self.effects, self.now);
        self.stall = None;
        self.watch = StallWatch::new(self.now, self.disks.len());
        self.grid = CellGrid::new(&self.geom, self.base_density(), &self.effects.locals);
        for d in &mut self.disks {
            d.cell = NONE;
            d.next = NONE;
            d.prev = NONE;
        }
        for i in 0..self.disks.len() {
            let (cx, cy) = self.grid.locate(self.disks[i].x, self.disks[i].y);
            self.link(i, self.grid.index(cx, cy));
        }
        self.queue = CalendarQueue::new(self.disks.len());
        self.next = vec![NextEvent::NONE; self.disks.len()];
        for i in 0..self.disks.len() {
            let e = self.predict(i);
            self.next[i] = e;
            self.queue.set_lazy(i, e.time());
        }
        self.queue.rebuild();
        if let Some(obs) = self.observables {
            self.remeasure(obs);
        }
    }

    /// Replaces the running sums by a fresh measurement now, keeping `keep`'s integrals.
    fn remeasure(&mut self, keep: Observables) {
        let mut obs = self.measure();
        obs.kinetic_integral = keep.kinetic_integral;
        obs.height_integral = keep.height_integral;
        obs.span = keep.span;
        self.observables = Some(obs);
    }

    /// Number density near the base, per mm², for sizing the cells: N over the width
    /// times the lesser of the box height and the gas's barometric height T/g.
    fn base_density(&self) -> f64 {
        let n = self.disks.len().max(1) as f64;
        let t = self.params.initial_temperature().max(self.params.v0_sq());
        let g = self.effects.gravity;
        let height = if g > 0.0 {
            (t / g).clamp(5.0, self.geom.ly)
        } else {
            self.geom.ly
        };
        n / (self.geom.lx * height)
    }

    /// The running sums measured now.
    fn measure(&self) -> Observables {
        let n = self.disks.len() as f64;
        let mut obs = Observables {
            t: self.now,
            n,
            falling: n - self.n_resting as f64,
            ..Default::default()
        };
        let riding = self.effects.moving_base().is_some();
        for (i, d) in self.disks.iter().enumerate() {
            let (_, y, vx, vy) = self.disk(i);
            obs.kinetic += 0.5 * (vx * vx + vy * vy);
            obs.momentum_y += vy;
            obs.height += y;
            if riding && self.resting[i] {
                obs.riding += 1.0;
                obs.riding_height += d.y;
            }
        }
        obs
    }

    /// The list heads disk `i` belongs to: in flight or at rest.
    #[inline(always)]
    fn heads(&mut self, i: usize) -> &mut Vec<u32> {
        if self.n_resting > 0 && self.resting[i] {
            &mut self.grid.rest_head
        } else {
            &mut self.grid.head
        }
    }

    /// Lists disk `i` first in `cell`. Without a branch on whether the cell was empty (it
    /// is random, and mispredicted): the old head's back link is written to `i` itself when
    /// there is none, and then overwritten.
    #[inline(always)]
    pub(super) fn link(&mut self, i: usize, cell: usize) {
        let head = self.heads(i)[cell];
        let back = if head != NONE { head as usize } else { i };
        self.disks[back].prev = i as u32;
        let d = &mut self.disks[i];
        d.cell = cell as u32;
        d.prev = NONE;
        d.next = head;
        self.heads(i)[cell] = i as u32;
    }

    /// Takes disk `i` out of its cell's list, without a branch on its place in it: where it
    /// has no neighbour before (after) it, its own forward (back) link is written instead,
    /// with the value it already holds.
    #[inline(always)]
    pub(super) fn unlink(&mut self, i: usize) {
        let Disk {
            prev, next, cell, ..
        } = self.disks[i];
        let heads = self.heads(i);
        let head = &mut heads[cell as usize];
        *head = std::hint::select_unpredictable(prev == NONE, next, *head);
        let before = if prev == NONE { i } else { prev as usize };
        self.disks[before].next = next;
        let after = if next != NONE { next as usize } else { i };
        self.disks[after].prev = prev;
    }

    /// Brings disk `i` to the current time (one at rest keeps its state).
    #[inline(always)]
    pub(super) fn sync(&mut self, i: usize) {
        let flight = self.effects.flight();
        let now = self.now;
        if self.n_resting > 0 && self.resting[i] {
            self.disks[i].t = now;
            return;
        }
        let d = &mut self.disks[i];
        let (x, y, vx, vy) = flight.fly(d.x, d.y, d.vx, d.vy, now - d.t);
        d.x = x;
        d.y = y;
        d.vx = vx;
        d.vy = vy;
        d.t = now;
    }

    /// Brings every disk to the current time.
    pub(super) fn sync_all(&mut self) {
        for i in 0..self.disks.len() {
            self.sync(i);
        }
    }

    /// Re-predicts disk `i` from scratch and files the result.
    #[inline(always)]
    pub(super) fn schedule(&mut self, i: usize) {
        let e = self.predict(i);
        self.next[i] = e;
        self.queue.set(i, e.time());
    }

    /// Records a velocity change of disk `i` (in flight) at the current time.
    #[inline(always)]
    pub(super) fn kick(&mut self, i: usize, vx: f64, vy: f64) {
        let d = &mut self.disks[i];
        if let Some(obs) = &mut self.observables {
            obs.advance(self.now, self.effects.flight(), self.effects.moving_base());
            obs.kick(d.vx, d.vy, vx, vy);
        }
        d.vx = vx;
        d.vy = vy;
        d.count = d.count.wrapping_add(1);
        d.last = self.now;
    }

    /// Runs events until global time `t_end` (s) or until `max_events` events have been
    /// processed, calling `sampler` at its times. Always returns: when nothing will ever
    /// happen ([`RunEnd::Idle`]), and when the clock stops moving ([`RunEnd::Stalled`]).
    pub fn run(&mut self, t_end: f64, max_events: u64, sampler: &mut dyn Sampler) -> RunEnd {
        if self.stall.is_some() {
            return RunEnd::Stalled;
        }
        let mut watch = self.watch;
        let end = self.run_watched(t_end, max_events, sampler, &mut watch);
        self.watch = watch;
        self.observe_now();
        end
    }

    /// [`Simulation::run`] with the stall detector's counts in `watch`.
    fn run_watched(
        &mut self,
        t_end: f64,
        max_events: u64,
        sampler: &mut dyn Sampler,
        watch: &mut StallWatch,
    ) -> RunEnd {
        let mut budget = max_events;
        let mut end = t_end - self.epoch;
        let mut t_sample = sampler.next_sample_time() - self.epoch;
        loop {
            let (i, t) = self.queue.min();
            let t_system = self.systems.next_time(&self.effects, self.now);
            let t_first = t.min(t_system).min(t_sample);
            if t_first > end {
                self.advance_clock(end);
                return RunEnd::Time;
            }
            if t_first == NEVER {
                // `end` is infinite too: nothing will ever happen.
                return RunEnd::Idle;
            }
            if budget == 0 {
                return RunEnd::Events;
            }
            let (disk, kind) = if t_sample <= t && t_sample <= t_system {
                self.advance_clock(t_sample);
                self.observe_now();
                sampler.sample(self);
                t_sample = sampler.next_sample_time() - self.epoch;
                (None, "sample")
            } else {
                budget -= 1;
                if t_system <= t {
                    self.advance_clock(t_system);
                    self.run_system();
                    (None, "system")
                } else {
                    self.advance_clock(t);
                    let kind = if watch.naming() {
                        self.event_name(i)
                    } else {
                        ""
                    };
                    #[cfg(feature = "event-timing")]
                    let timed = (self.next[i].crosses_first(), std::time::Instant::now());
                    self.run_event(i);
                    #[cfg(feature = "event-timing")]
                    crate::event_timing::record(timed.0, timed.1);
                    (Some(i as u32), kind)
                }
            };
            if watch.after(self.now, disk, kind) && self.tripped(watch) {
                return RunEnd::Stalled;
            }
            if self.now > REBASE_AFTER {
                let shift = self.now;
                self.rebase();
                end -= shift;
                t_sample -= shift;
                watch.restart(self.now);
            }
        }
    }

    /// The stall watch in `watch` tripped: the jam of the disks it names is answered
    /// ([`Simulation::resolve_jam`]) unless [`crate::jam::JAM_STREAK`] jams were answered
    /// in a row already, or the run has stalled (recorded in [`Simulation::stall`]);
    /// whether it stalled.
    #[cold]
    #[inline(never)]
    fn tripped(&mut self, watch: &mut StallWatch) -> bool {
        let t = self.time();
        if t - self.jams.1 > crate::jam::JAM_CLEAR {
            self.jams.0 = 0;
        }
        if self.jams.0 < crate::jam::JAM_STREAK {
            let seeds: Vec<usize> = watch.named().collect();
            if self.resolve_jam(&seeds) {
                self.jams = (self.jams.0 + 1, t);
                self.counters.jams += 1;
                watch.restart(self.now);
                return false;
            }
        }
        let guard = &self.effects.guard;
        let unguarded = !guard.is_active() && guard.dissipative;
        let stall = watch.stall(t, self.now, unguarded);
        log::error!("{stall}");
        self.stall = Some(stall);
        true
    }

    /// The kind of disk `i`'s pending event, as the counters name it.
    fn event_name(&self, i: usize) -> &'static str {
        let e = &self.next[i];
        if e.crosses_first() {
            return "cell";
        }
        match e.kind {
            EventKind::Pair if self.disks[e.partner as usize].count != e.partner_count => "stale",
            EventKind::Pair => "disk_disk",
            EventKind::Local(k) => self
                .effects
                .locals
                .get(k.index())
                .map_or("local", |l| l.kind().counter_name()),
            EventKind::None => "none",
        }
    }

    /// Runs for `dt` more simulated seconds with no sampler.
    pub fn advance(&mut self, dt: f64) -> RunEnd {
        let t = self.time() + dt;
        self.run(t, u64::MAX, &mut NoSampler)
    }

    /// Runs `events` more events with no sampler.
    pub fn run_events(&mut self, events: u64) -> RunEnd {
        self.run(f64::INFINITY, events, &mut NoSampler)
    }

    /// What stopped the last stalled run (see [`RunEnd::Stalled`]), if one did.
    pub fn stall(&self) -> Option<&Stall> {
        self.stall.as_ref()
    }

    #[inline(always)]
    fn advance_clock(&mut self, t: f64) {
        if t > self.now {
            self.now = t;
        }
    }

    /// Brings the running sums ([`Observables`]) to the current time. They are moved on
    /// only where they change or are read (a velocity jump, a disk coming to rest or
    /// taking off, a sample, the end of a run, a change of the effects), not at every
    /// event: between jumps each sum is a closed form in time, so one step over many
    /// events is as exact as many.
    #[inline]
    pub(super) fn observe_now(&mut self) {
        if let Some(obs) = &mut self.observables {
            obs.advance(self.now, self.effects.flight(), self.effects.moving_base());
        }
    }

    fn run_event(&mut self, i: usize) {
        let e = self.next[i];
        if e.crosses_first() {
            self.sync(i);
            self.counters.cell += 1;
            // The new cell by arithmetic, not a branch on the side (which is random).
            let (cx, cy) = self.grid.coords(self.disks[i].cell as usize);
            let (dx, dy) = e.cross.step();
            let (cx, cy) = (cx.wrapping_add_signed(dx), cy.wrapping_add_signed(dy));
            self.unlink(i);
            self.link(i, self.grid.index(cx, cy));
            let e = self.predict_after_crossing(i, (cx, cy), (dx, dy));
            self.next[i] = e;
            self.queue.set(i, e.time());
            return;
        }
        match e.kind {
            EventKind::Pair => {
                let j = e.partner as usize;
                if self.disks[j].count != e.partner_count {
                    self.counters.stale += 1;
                    self.sync(i);
                    self.schedule(i);
                    return;
                }
                self.collide(i, j);
            }
            EventKind::Local(k) => {
                self.sync(i);
                self.touch_local(i, k.index());
                self.schedule(i);
            }
            EventKind::None => {
                self.queue.set(i, NEVER);
            }
        }
    }

    /// A disk-disk contact: two disks in flight collide ([`crate::effects::DiskDisk`]); a
    /// disk in flight meets one at rest (`resting.rs`).
    fn collide(&mut self, i: usize, j: usize) {
        self.sync(i);
        self.sync(j);
        if self.n_resting > 0 {
            match (self.resting[i], self.resting[j]) {
                (false, true) => return self.meet_resting(i, j),
                (true, false) => return self.meet_resting(j, i),
                (true, true) => {
                    // Two disks at rest never meet: a prediction from before both rested.
                    self.counters.stale += 1;
                    self.schedule(i);
                    self.schedule(j);
                    return;
                }
                (false, false) => {}
            }
        }
        self.collide_flying(i, j);
    }

    /// Two disks in flight, touching at the current time, collide; each may come to rest.
    pub(super) fn collide_flying(&mut self, i: usize, j: usize) {
        let (a, b) = (&self.disks[i], &self.disks[j]);
        let bounce = self
            .effects
            .disk_disk
            .bounce(a, b, self.now, &self.effects.guard);
        if let Some([va, vb]) = bounce {
            let [va, vb] = self.confine_pair(i, j, [va, vb]);
            // The TC clocks before this collision: a lasting contact is one that follows
            // another by less than tc, whatever `land` records now.
            let (last_i, last_j) = (self.disks[i].last, self.disks[j].last);
            let (a, b) = (
                self.land(i, va, None, last_i),
                self.land(j, vb, None, last_j),
            );
            // One came to rest: the other is confined by it too (a disk pressed between
            // the two, at once).
            match (a, b) {
                (Landing::Flying(v), Landing::Rest) => {
                    self.land(i, v, None, last_i);
                }
                (Landing::Rest, Landing::Flying(v)) => {
                    self.land(j, v, None, last_j);
                }
                _ => {}
            }
            self.counters.disk_disk += 1;
        } else {
            // Touching but already separating (round-off): nothing to do.
            self.counters.stale += 1;
        }
        self.schedule(i);
        self.schedule(j);
    }

    /// Disk `i` (at the current time) touches local `k`: the local's bounce, counted
    /// under its kind with the vertical momentum it gave. A disk at rest that rides into
    /// a wall is knocked off first. A contact that turns out not to be one (a search that
    /// stopped short, a disk already moving away) counts as stale.
    fn touch_local(&mut self, i: usize, k: usize) {
        let Some(&local) = self.effects.locals.get(k) else {
            return;
        };
        if self.n_resting > 0 && self.resting[i] {
            self.knock_off(i);
        }
        let d = self.disks[i];
        let kind = local.kind() as usize;
        let touch = Touch {
            x: d.x,
            y: d.y,
            vx: d.vx,
            vy: d.vy,
            g: self.effects.gravity,
            gamma: self.effects.flight().gamma,
            now: self.now,
            since: self.now - d.last,
            guard: &self.effects.guard,
            rng: &mut self.rng,
        };
        let Some(bounce) = local.bounce(touch) else {
            self.counters.stale += 1;
            return;
        };
        self.counters.locals[kind] += 1;
        let vy = match self.land(i, bounce.v, bounce.support, d.last) {
            Landing::Flying(v) => v.1,
            Landing::Rest => bounce.v.1,
        };
        self.impulses.given[kind] += vy - d.vy;
    }

    /// Runs the system event that is due: the first system that is, in their
    /// registration order (`effects/systems/mod.rs`): a pending change, then the piston
    /// leaving the disks at rest behind, then a tick of time-stepped friction.
    fn run_system(&mut self) {
        self.counters.system += 1;
        Systems::run_due(self);
    }

    /// A system changes every velocity at once to `f(vx, vy)`: all disks in flight are
    /// brought to now, changed, and every disk is re-predicted (one at rest has none to
    /// change). It is not a collision: the disks' TC clocks stay.
    pub(crate) fn change_all_velocities(&mut self, f: impl Fn(f64, f64) -> (f64, f64)) {
        self.sync_all();
        for i in 0..self.disks.len() {
            if self.resting[i] {
                continue;
            }
            let d = self.disks[i];
            let (vx, vy) = f(d.vx, d.vy);
            self.kick(i, vx, vy);
            self.disks[i].last = d.last;
        }
        for i in 0..self.disks.len() {
            let e = self.predict(i);
            self.next[i] = e;
            self.queue.set_lazy(i, e.time());
        }
        self.queue.rebuild();
    }

    /// Moves the local time origin to now.
    fn rebase(&mut self) {
        self.observe_now();
        self.sync_all();
        let shift = self.now;
        for d in &mut self.disks {
            d.t = 0.0;
            d.last -= shift;
        }
        self.queue.shift(shift);
        for e in &mut self.next {
            e.t -= shift;
            e.cross_t -= shift;
        }
        self.systems.rebase(shift);
        for local in self.effects.locals.iter_mut() {
            local.rebase(shift);
        }
        self.epoch += shift;
        self.now = 0.0;
        if let Some(obs) = self.observables {
            self.remeasure(obs);
        }
        self.counters.system += 1;
    }

    // ----- Read access -----

    /// Global simulated time, s.
    pub fn time(&self) -> f64 {
        self.epoch + self.now
    }

    /// The parameters in force.
    pub fn params(&self) -> &SimParams {
        &self.params
    }

    /// The seed the run started from.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The box.
    pub fn geometry(&self) -> &BoxGeometry {
        &self.geom
    }

    /// The effects in force.
    pub fn effects(&self) -> &Effects {
        &self.effects
    }

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.disks.len()
    }

    /// Whether there are no disks.
    pub fn is_empty(&self) -> bool {
        self.disks.is_empty()
    }

    /// Event counts by kind.
    pub fn counters(&self) -> &EventCounters {
        &self.counters
    }

    /// Momentum given by the base and taken by the top since the last reset. The base
    /// also holds the disks at rest (on it, or in a pile on it) against gravity: that
    /// counts as given by the base, continuously.
    pub fn impulses(&self) -> Impulses {
        let mut given = self.impulses.given;
        given[LocalKind::Base as usize] += self.resting_support();
        Impulses {
            given,
            span: self.time() - self.impulses.span,
        }
    }

    /// The running part of the base's support of the disks at rest: Σ (g·t + v_base(t))
    /// over them, settled as each takes off.
    fn resting_support(&self) -> f64 {
        if self.n_resting == 0 {
            return 0.0;
        }
        let vp = self.effects.base().map_or(0.0, |b| b.velocity(self.now));
        self.n_resting as f64 * (self.effects.gravity * self.time() + vp)
    }

    /// How many disks are at rest on the base, on it or in a pile (see `resting.rs`).
    pub fn resting(&self) -> usize {
        self.n_resting
    }

    /// Bumped at every parameter change: averages taken before it are of another system.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Height of the base surface now, mm.
    pub fn base_height(&self) -> f64 {
        self.effects.base().map_or(0.0, |b| b.height(self.now))
    }

    /// The cell grid (for tests and diagnostics).
    pub fn grid(&self) -> &CellGrid {
        &self.grid
    }

    /// State of disk `i` now: (x, y, vx, vy) in mm and mm/s.
    #[inline]
    pub fn disk(&self, i: usize) -> (f64, f64, f64, f64) {
        let d = &self.disks[i];
        if self.n_resting > 0 && self.resting[i] {
            // At rest on the base: held at its height above the surface.
            let (h, v) = self.base_motion();
            return (d.x, d.y + h, 0.0, v);
        }
        self.effects
            .flight()
            .fly(d.x, d.y, d.vx, d.vy, self.now - d.t)
    }

    /// Calls `f(x, y, vx, vy)` for every disk, at the current time (each as
    /// [`Simulation::disk`] gives it; the flight law and the base's motion are looked up
    /// once, not per disk).
    #[inline]
    pub fn for_each_disk(&self, mut f: impl FnMut(f64, f64, f64, f64)) {
        let (flight, now) = (self.effects.flight(), self.now);
        let riding = if self.n_resting > 0 {
            self.base_motion()
        } else {
            (0.0, 0.0)
        };
        for (i, d) in self.disks.iter().enumerate() {
            if self.n_resting > 0 && self.resting[i] {
                f(d.x, d.y + riding.0, 0.0, riding.1);
            } else {
                let (x, y, vx, vy) = flight.fly(d.x, d.y, d.vx, d.vy, now - d.t);
                f(x, y, vx, vy);
            }
        }
    }

    /// Starts exact energy/momentum bookkeeping (see [`Observables`]).
    pub fn enable_observables(&mut self) {
        self.observables = Some(self.measure());
    }

    /// The exact running sums, if enabled.
    pub fn observables(&self) -> Option<&Observables> {
        self.observables.as_ref()
    }

    /// Kinetic energy Σ|v|²/2 now, mm²/s² (m = 1).
    pub fn kinetic_energy(&self) -> f64 {
        let mut k = 0.0;
        self.for_each_disk(|_, _, vx, vy| k += 0.5 * (vx * vx + vy * vy));
        k
    }

    /// Potential energy g_eff·Σy now, mm²/s².
    pub fn potential_energy(&self) -> f64 {
        let mut s = 0.0;
        self.for_each_disk(|_, y, _, _| s += y);
        s * self.effects.gravity
    }

    /// Starts new measurement windows: impulses and observables' integrals restart now.
    pub fn reset_measurements(&mut self) {
        self.impulses = Impulses {
            span: self.time(),
            ..Impulses::default()
        };
        self.impulses.given[LocalKind::Base as usize] = -self.resting_support();
        let base = self.effects.moving_base();
        if let Some(obs) = &mut self.observables {
            obs.advance(self.now, self.effects.flight(), base);
            obs.reset_integrals();
        }
    }

    /// Total momentum Σv now, mm/s.
    pub fn momentum(&self) -> (f64, f64) {
        let (mut px, mut py) = (0.0, 0.0);
        self.for_each_disk(|_, _, vx, vy| {
            px += vx;
            py += vy;
        });
        (px, py)
    }

    /// A 64-bit hash of the complete state (positions, velocities, clocks, counters): equal
    /// hashes mean bit-identical trajectories.
    pub fn state_hash(&self) -> u64 {
        // FNV-1a over the raw bits: portable and dependency-free.
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |v: u64| {
            for b in v.to_le_bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x0000_0100_0000_01b3);
            }
        };
        eat(self.time().to_bits());
        for d in &self.disks {
            for v in [d.x, d.y, d.vx, d.vy, d.t] {
                eat(v.to_bits());
            }
            eat(d.count as u64);
        }
        eat(self.counters.total());
        h
    }
}

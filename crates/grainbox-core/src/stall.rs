//! The stall detector: a run whose clock does not move over a window of [`stall_limit`]
//! events, or creeps (moves less than [`CREEP_SPAN`] over that many events), is
//! stopped ([`crate::RunEnd::Stalled`]) with a [`Stall`] that names the last events (their
//! disks and kinds); [`crate::Simulation::validate`] reports it, and further runs return at
//! once until a parameter change rebuilds the state. Disks move only with the clock, so a
//! clock that stands still is also "no disk moved". The watch lives in the simulation, so
//! a run cut into chunks (the app's frames) is watched as one.
//!
//! A correct run never trips it: simultaneous events are legitimate (a symmetric lattice
//! of pairs colliding at one instant, a disk's collision and its partner's stale event),
//! but they are a few per disk, far below the limit. What trips it is a loop: a pair
//! predicted to touch again at once forever, a sampler that asks for the same instant,
//! an inelastic collapse with the guards off whose collision times fall below the clock's
//! resolution, and a jam whose events come ever closer without ever being simultaneous.
//! A creeping clock is a stall too: 16 events per disk in less than 10 µs (a steel bead's
//! contact time, [`CREEP_SPAN`]) is more than a million collisions per disk per simulated
//! second, far above any gas or pile the scenes make (the densest hard cases stay below one
//! event per disk per 10 µs).

use serde::Serialize;

/// How many of the last events a [`Stall`] names.
pub const STALL_TRAIL: usize = 8;

/// Least simulated time, s, that [`stall_limit`] events in a row must span: less is a
/// creeping clock ([`Stall::creeping`]). The guards' [`crate::effects::MIN_HOP`].
pub const CREEP_SPAN: f64 = crate::effects::MIN_HOP;

/// Events in a row without the clock moving that stop a run of `n` disks: 16 per disk
/// plus 10 000.
pub fn stall_limit(n: usize) -> u64 {
    16 * n as u64 + 10_000
}

/// What the stall detector saw when it stopped a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stall {
    /// Global simulated time at which the clock stood still (or crept), s.
    pub time: f64,
    /// Events of the window that tripped the watch ([`stall_limit`]): at one instant, or
    /// (a creeping clock) over the span [`Stall::span`].
    pub events: u64,
    /// Whether the clock crept rather than stood still: [`Stall::events`] events spanned
    /// only [`Stall::span`] < [`CREEP_SPAN`].
    pub creeping: bool,
    /// Simulated time those events spanned, s (0 when the clock stood still).
    pub span: f64,
    /// The last events, latest last: the disk (`None` for a system event or a sample)
    /// and the kind (a counter name: `disk_disk`, `cell`, `stale`, a local's, `system`,
    /// `sample`).
    pub last: [Option<(Option<u32>, &'static str)>; STALL_TRAIL],
    /// Whether the collapse guards were off in a dissipative scene (the likely cause is
    /// then inelastic collapse).
    pub unguarded: bool,
}

impl std::fmt::Display for Stall {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.creeping {
            write!(
                f,
                "the simulation stalled at t = {} s: its clock crept, {} events advanced \
                 simulated time by only {:.3e} s (less than {CREEP_SPAN} s); the last were",
                self.time, self.events, self.span
            )?;
        } else {
            write!(
                f,
                "the simulation stalled at t = {} s: {} events without simulated time \
                 advancing (no disk moved); the last were",
                self.time, self.events
            )?;
        }
        let mut first = true;
        for (disk, kind) in self.last.iter().flatten() {
            let sep = if first { ": " } else { ", " };
            first = false;
            match disk {
                Some(i) => write!(f, "{sep}{kind} of disk {i}")?,
                None => write!(f, "{sep}{kind}")?,
            }
        }
        if self.unguarded {
            write!(
                f,
                "; the collapse guards are off (tc = v_el = 0): likely an inelastic collapse, \
                 give tc or v_el a positive value"
            )?;
        }
        Ok(())
    }
}

/// The count of events in the current window, kept by [`crate::Simulation`] across its
/// runs. A window is [`stall_limit`] events; at its end the clock must have moved by at
/// least [`CREEP_SPAN`] since its start (not at all: the clock stood still). On the event
/// loop's hot path it costs one increment and one comparison per event (and one for
/// [`StallWatch::naming`]); the last [`STALL_TRAIL`] events of each window are named.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StallWatch {
    /// The local time the current window of events began at.
    window_start: f64,
    /// Events in the current window.
    window: u64,
    /// Events per window.
    limit: u64,
    /// The window's events from which on they are named (`limit` − [`STALL_TRAIL`]).
    named_from: u64,
    last: [Option<(Option<u32>, &'static str)>; STALL_TRAIL],
}

impl StallWatch {
    /// A watch over a run of `n` disks starting at local time `now`.
    pub fn new(now: f64, n: usize) -> Self {
        let limit = stall_limit(n);
        Self {
            window_start: now,
            window: 0,
            limit,
            named_from: limit - STALL_TRAIL as u64,
            last: [None; STALL_TRAIL],
        }
    }

    /// Whether the next event should be named (it is among the window's last).
    #[inline(always)]
    pub fn naming(&self) -> bool {
        self.window >= self.named_from
    }

    /// One event (of `disk`, of kind `kind`: only read when [`StallWatch::naming`]) has
    /// run, after which the clock reads `now`; whether the run must stop.
    #[inline(always)]
    pub fn after(&mut self, now: f64, disk: Option<u32>, kind: &'static str) -> bool {
        self.window += 1;
        if self.window <= self.named_from {
            return false;
        }
        self.window_end(now, disk, kind)
    }

    /// [`StallWatch::after`] for one of the window's last events: names it, and at the
    /// window's end checks how far the clock moved.
    #[cold]
    fn window_end(&mut self, now: f64, disk: Option<u32>, kind: &'static str) -> bool {
        self.last.rotate_left(1);
        self.last[STALL_TRAIL - 1] = Some((disk, kind));
        if self.window < self.limit {
            return false;
        }
        if now - self.window_start < CREEP_SPAN {
            return true;
        }
        self.window = 0;
        self.window_start = now;
        false
    }

    /// The disks the last events named.
    pub fn named(&self) -> impl Iterator<Item = usize> + '_ {
        self.last
            .iter()
            .flatten()
            .filter_map(|(d, _)| d.map(|i| i as usize))
    }

    /// The clock's origin moved to `now` (a rebase): it moved.
    pub fn restart(&mut self, now: f64) {
        self.window_start = now;
        self.window = 0;
    }

    /// The record of the stop at global time `time`, the clock reading local time `now`;
    /// `unguarded`: see [`Stall::unguarded`].
    pub fn stall(&self, time: f64, now: f64, unguarded: bool) -> Stall {
        // The whole window at one instant: the clock stood still.
        let span = now - self.window_start;
        Stall {
            time,
            events: self.window,
            creeping: span > 0.0,
            span,
            last: self.last,
            unguarded,
        }
    }
}

//! Wall time spent in cell crossings against every other event, for measuring what a
//! neighbour structure could save at best (feature `event-timing`, native only: it reads
//! the clock twice per event, which itself costs tens of ns).

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Instant;

/// Nanoseconds and counts, indexed by `crossing as usize`.
static NANOS: [AtomicU64; 2] = [AtomicU64::new(0), AtomicU64::new(0)];
static COUNT: [AtomicU64; 2] = [AtomicU64::new(0), AtomicU64::new(0)];

/// What [`take`] returns: wall time and number of the events handled since the last call.
#[derive(Clone, Copy, Debug, Default)]
pub struct EventTiming {
    /// Wall time in cell crossings, s (timer reads included).
    pub crossing_s: f64,
    /// Number of cell crossings.
    pub crossings: u64,
    /// Wall time in every other event (collisions, walls, base, stale), s (timer reads
    /// included).
    pub other_s: f64,
    /// Number of the other events.
    pub others: u64,
}

/// Adds one event, started at `start`, to the sums.
#[inline]
pub(crate) fn record(crossing: bool, start: Instant) {
    let ns = start.elapsed().as_nanos() as u64;
    NANOS[crossing as usize].fetch_add(ns, Relaxed);
    COUNT[crossing as usize].fetch_add(1, Relaxed);
}

/// The sums since the last call (of every simulation in the process), reset to zero.
pub fn take() -> EventTiming {
    let s = |k: usize| NANOS[k].swap(0, Relaxed) as f64 * 1e-9;
    let n = |k: usize| COUNT[k].swap(0, Relaxed);
    EventTiming {
        crossing_s: s(1),
        crossings: n(1),
        other_s: s(0),
        others: n(0),
    }
}

/// Wall time of one clock read, s (the median of a few thousand), to subtract per event.
pub fn clock_read_s() -> f64 {
    let mut t: Vec<f64> = (0..4001)
        .map(|_| {
            let a = Instant::now();
            let _ = std::hint::black_box(Instant::now());
            a.elapsed().as_secs_f64() * 0.5
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

//! The core's top speed on the scene that is running, without pacing, sampling or
//! drawing: what `window.grainbox.bench(seconds)` reports in the browser and
//! `grainbox bench picture` natively — one function for both, so that the two figures
//! compare like with like.

use web_time::Instant;

use grainbox_core::Simulation;

/// Events the speed measurement runs between two looks at the clock.
pub const CHUNK: u64 = 20_000;

/// How fast the core ran.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct CoreSpeed {
    /// Events per wall second.
    pub events_per_s: f64,
    /// Simulated seconds per wall second.
    pub sim_per_wall: f64,
    /// Events run.
    pub events: u64,
    /// Wall time it took, s.
    pub wall: f64,
    /// Disks.
    pub n: usize,
}

/// Runs a copy of `sim` (its state now, e.g. a settled gas) as fast as it goes for
/// `seconds` of wall time, with no sampler, and reports the rates. `sim` is untouched.
pub fn core_speed(sim: &Simulation, seconds: f64) -> CoreSpeed {
    let mut s = sim.clone();
    let (e0, t0) = (s.counters().total(), s.time());
    let clock = Instant::now();
    loop {
        s.run_events(CHUNK);
        let wall = clock.elapsed().as_secs_f64();
        if wall >= seconds {
            let events = s.counters().total() - e0;
            return CoreSpeed {
                events_per_s: events as f64 / wall,
                sim_per_wall: (s.time() - t0) / wall,
                events,
                wall,
                n: s.len(),
            };
        }
    }
}

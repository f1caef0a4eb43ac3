//! `grainbox bench core --only friction-split`: what exact friction's price on `experiment`
//! is made of. A gas under friction is colder and denser than one without, so it collides
//! more; and its flights are curves, not parabolas. Switching friction off in a settled
//! friction gas (and on in a frictionless one) separates the two: for half a simulated
//! second after the switch the gas keeps its state while the flights change.

use std::time::Instant;

use super::CliError;
use super::stats::upper_median;
use grainbox_core::{ParamKey, SimParams, Simulation};

/// Simulated seconds of warm-up before the switch (the friction gas settles in ~20 s).
const WARMUP: f64 = 30.0;
/// Simulated seconds measured after the switch.
const WINDOW: f64 = 0.2;
/// Interleaved rounds (each from the same state), of which the median is shown.
const ROUNDS: usize = 15;
/// The friction rate, 1/s (as in `experiment-friction`).
const GAMMA: f64 = 1.0;

/// Prints the four rows: each gas with its own flights and with the other's.
pub fn friction_split() -> Result<(), CliError> {
    let new = |friction: f64| {
        let mut sim = Simulation::new(
            SimParams {
                friction,
                ..SimParams::default()
            },
            1,
        )
        .map_err(|e| CliError::BadInput(e.to_string()))?;
        sim.advance(WARMUP);
        Ok::<_, CliError>(sim)
    };
    let switched = |sim: &Simulation, friction: f64| {
        let mut s = sim.clone();
        s.set(ParamKey::Friction, friction)
            .map_err(|e| CliError::BadInput(e.to_string()))?;
        Ok::<_, CliError>(s)
    };
    let dragged = new(GAMMA)?;
    let free = new(0.0)?;
    let cases = [
        ("friction gas, exact friction", dragged.clone()),
        (
            "friction gas, friction switched off",
            switched(&dragged, 0.0)?,
        ),
        ("frictionless gas, no friction", free.clone()),
        (
            "frictionless gas, friction switched on",
            switched(&free, GAMMA)?,
        ),
    ];
    let mut wall = vec![Vec::with_capacity(ROUNDS); cases.len()];
    let mut counts = vec![(0, 0); cases.len()];
    for _ in 0..ROUNDS {
        for (k, (_, sim)) in cases.iter().enumerate() {
            let mut s = sim.clone();
            let c0 = *s.counters();
            let clock = Instant::now();
            s.advance(WINDOW);
            wall[k].push(clock.elapsed().as_secs_f64() / WINDOW);
            let c = *s.counters();
            counts[k] = (c.total() - c0.total(), c.disk_disk - c0.disk_disk);
        }
    }
    println!(
        "exact friction γ = {GAMMA}/s on `experiment`, split ({WARMUP} s warm-up, then {WINDOW} s \
         after the switch, median of {ROUNDS}):"
    );
    println!(
        "{:<44} {:>14} {:>12} {:>12}",
        "gas, flights", "wall ms/sim s", "ev/sim s", "coll/sim s"
    );
    let mut ms = [0.0; 4];
    for (k, (name, _)) in cases.iter().enumerate() {
        ms[k] = upper_median(&wall[k]) * 1e3;
        println!(
            "{name:<44} {:>14.2} {:>12.0} {:>12.0}",
            ms[k],
            counts[k].0 as f64 / WINDOW,
            counts[k].1 as f64 / WINDOW
        );
    }
    println!(
        "  the friction gas itself: ×{:.2}; its drag flights: ×{:.2} (×{:.2} on the frictionless gas); \
         together ×{:.2}",
        ms[1] / ms[2],
        ms[0] / ms[1],
        ms[3] / ms[2],
        ms[0] / ms[2]
    );
    Ok(())
}

//! How the wall time of a scene splits between cell crossings and every other event: the
//! best any neighbour structure could do is to make the crossings free (docs/benchmarks.md,
//! "What crossings cost").
//!
//!     cargo run --release -p grainbox-core --features event-timing --example event_split -- paper
//!
//! Scenes: `paper` (the `bench core` paper scene) or any built-in scene's name. Runs 20 s
//! of warm-up, then 20 simulated s with every event timed (one clock read subtracted from
//! each), five times from the same state; medians. On a quiet machine only: the split moves
//! by ±25 % with the load.

use std::time::Instant;

use grainbox_core::event_timing::{clock_read_s, take};
use grainbox_core::{Simulation, scenes};

fn main() {
    let name = std::env::args().nth(1).unwrap_or_else(|| "paper".into());
    let params = if name == "paper" {
        scenes::paper_scene()
    } else {
        match scenes::find(&name) {
            Some(scene) => scene.params,
            None => {
                eprintln!("no scene named {name:?} (see `grainbox scenes`)");
                std::process::exit(2);
            }
        }
    };
    let span = 20.0;
    let mut warm = Simulation::new(params, 1).expect("a built-in scene is valid");
    warm.advance(span);
    let clock = clock_read_s();
    let (mut plain, mut crossing, mut other) = (vec![], vec![], vec![]);
    let mut counts = (0, 0);
    for _ in 0..5 {
        let mut sim = warm.clone();
        take();
        let start = Instant::now();
        sim.advance(span);
        plain.push(start.elapsed().as_secs_f64() / span);
        let t = take();
        // Each timed interval holds about one clock read.
        crossing.push((t.crossing_s - t.crossings as f64 * clock) / span);
        other.push((t.other_s - t.others as f64 * clock) / span);
        counts = (t.crossings, t.others);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (plain, crossing, other) = (
        median(&mut plain),
        median(&mut crossing),
        median(&mut other),
    );
    let per = |n: u64| n as f64 / span;
    println!(
        "{name}: {:.1} simulated s per wall s with the clock read at every event ({:.0} ns per read; \
         `grainbox bench core` gives the speed without)",
        1.0 / plain,
        clock * 1e9
    );
    println!(
        "  cell crossings: {:8.0} /sim s, {:5.2} ms per sim s ({:.0} ns each)",
        per(counts.0),
        crossing * 1e3,
        crossing / per(counts.0) * 1e9
    );
    println!(
        "  other events:   {:8.0} /sim s, {:5.2} ms per sim s ({:.0} ns each)",
        per(counts.1),
        other * 1e3,
        other / per(counts.1) * 1e9
    );
    println!(
        "  with crossings free and nothing else changed: at most {:.0} simulated s per wall s",
        1.0 / other
    );
}

//! `grainbox bench core`: speed of the event loop on fixed scenes (one core); its
//! `friction-split` and `queue` measurements live in [`super::friction_split`] and
//! [`super::queue`].

use std::time::Instant;

use clap::Args;
use clap::builder::PossibleValuesParser;

use super::CliError;
use grainbox_core::scenes::{dense_elastic, paper_scene};
use grainbox_core::{SimParams, Simulation};

/// Flags of `grainbox bench core`.
#[derive(Args, Debug)]
pub struct CoreArgs {
    /// Wall seconds per measurement.
    #[arg(long, default_value_t = 3.0, value_parser = crate::cli::args::positive)]
    pub seconds: f64,
    /// Run exactly this many events per measurement instead of `--seconds` (for
    /// instruction counts under `valgrind --tool=callgrind`, which do not depend on the
    /// machine's load).
    #[arg(long)]
    pub events: Option<u64>,
    /// Run only this measurement.
    #[arg(long, value_parser = PossibleValuesParser::new(MEASUREMENTS))]
    pub only: Option<String>,
}

/// The measurements of `bench core`, in order.
const MEASUREMENTS: [&str; 8] = [
    "dense",
    "paper",
    "experiment",
    "experiment-friction",
    "dense-1e3",
    "dense-1e5",
    "friction-split",
    "queue",
];

/// How long each measurement runs.
#[derive(Clone, Copy, Debug)]
enum Span {
    Seconds(f64),
    Events(u64),
}

struct Measured {
    /// Events per wall second.
    events: f64,
    /// Disk-disk collisions per wall second.
    collisions: f64,
    /// Simulated seconds per wall second.
    sim_per_wall: f64,
    /// Fraction of the events that were cell crossings.
    cell: f64,
    /// Fraction of the events found stale.
    stale: f64,
}

/// Runs `sim` for `span` after a short warm-up.
fn measure(sim: &mut Simulation, span: Span) -> Measured {
    // Warm-up: let the lattice melt.
    sim.run_events(20 * sim.len() as u64);
    let (c0, t0) = (*sim.counters(), sim.time());
    let clock = Instant::now();
    match span {
        Span::Seconds(seconds) => {
            let chunk = 200_000;
            while clock.elapsed().as_secs_f64() < seconds {
                sim.run_events(chunk);
            }
        }
        Span::Events(n) => {
            sim.run_events(n);
        }
    }
    let wall = clock.elapsed().as_secs_f64();
    let c = *sim.counters();
    let events = (c.total() - c0.total()) as f64;
    let span = sim.time() - t0;
    Measured {
        events: events / wall,
        collisions: (c.disk_disk - c0.disk_disk) as f64 / wall,
        sim_per_wall: span / wall,
        cell: (c.cell - c0.cell) as f64 / events.max(1.0),
        stale: (c.stale - c0.stale) as f64 / events.max(1.0),
    }
}

impl Measured {
    /// Events per simulated second.
    fn per_sim_s(&self) -> f64 {
        self.events / self.sim_per_wall
    }

    /// What `target` simulated seconds per wall second would take: events per wall
    /// second, with and without the cell crossings.
    fn needed(&self, target: f64) -> (f64, f64) {
        let all = self.per_sim_s() * target;
        (all, all * (1.0 - self.cell))
    }
}

fn row(name: &str, m: &Measured) {
    println!(
        "{name:<44} {:>9.3} {:>9.3} {:>12} {:>12.0} {:>6.1} {:>6.1}",
        m.events / 1e6,
        m.collisions / 1e6,
        // Three significant figures below 10 (N = 10⁵ runs at ~0.05).
        if m.sim_per_wall < 10.0 {
            format!("{:.3}", m.sim_per_wall)
        } else {
            format!("{:.1}", m.sim_per_wall)
        },
        m.per_sim_s(),
        100.0 * m.cell,
        100.0 * m.stale
    );
}

/// Runs `grainbox bench core`.
pub fn bench_core(args: &CoreArgs) -> Result<(), CliError> {
    let span = match args.events {
        Some(n) => Span::Events(n),
        None => Span::Seconds(args.seconds),
    };
    core(span, args.only.as_deref())
}

fn core(span: Span, only: Option<&str>) -> Result<(), CliError> {
    let new = |p: SimParams| Simulation::new(p, 1).map_err(|e| CliError::BadInput(e.to_string()));
    let wanted = |name: &str| only.is_none_or(|o| o == name);
    if !matches!(only, Some("friction-split" | "queue")) {
        println!(
            "{:<44} {:>9} {:>9} {:>12} {:>12} {:>6} {:>6}",
            "scene", "Mev/s", "Mcoll/s", "sim s/wall s", "ev/sim s", "cell%", "stale%"
        );
    }
    if wanted("dense") {
        let mut dense = new(dense_elastic(10_000, 0.5))?;
        row("dense elastic ν=0.5 N=1e4 g=0", &measure(&mut dense, span));
    }
    if wanted("paper") {
        let mut sim = new(paper_scene())?;
        sim.advance(5.0);
        let m = measure(&mut sim, span);
        row("paper scene N=2000 lx=720", &m);
        let (all, no_cells) = m.needed(500.0);
        println!(
            "  500 sim s/wall s (target) would take {:.1} M events/s, {:.1} M without cell crossings",
            all / 1e6,
            no_cells / 1e6
        );
    }
    if wanted("experiment") {
        let mut sim = new(SimParams::default())?;
        row("experiment N=1000 lx=175", &measure(&mut sim, span));
    }
    if wanted("experiment-friction") {
        // Exact friction at γ = 1/s (the price of the effect: compare with `experiment`).
        let mut sim = new(SimParams {
            friction: 1.0,
            ..SimParams::default()
        })?;
        row("experiment, exact friction γ=1/s", &measure(&mut sim, span));
    }
    let (mut m3, mut m5) = (None, None);
    if wanted("dense-1e3") {
        let mut small = new(dense_elastic(1_000, 0.5))?;
        let m = measure(&mut small, span);
        row("dense elastic ν=0.5 N=1e3 g=0", &m);
        m3 = Some(m);
    }
    if wanted("dense-1e5") {
        let mut large = new(dense_elastic(100_000, 0.5))?;
        let m = measure(&mut large, span);
        row("dense elastic ν=0.5 N=1e5 g=0", &m);
        m5 = Some(m);
    }
    if let (Some(m3), Some(m5)) = (m3, m5) {
        println!(
            "events/s ratio N=1e3 / N=1e5: {:.2} (target ≤ 1.5)",
            m3.events / m5.events
        );
    }
    if wanted("friction-split") {
        super::friction_split::friction_split()?;
    }
    if !wanted("queue") {
        return Ok(());
    }
    println!();
    println!("queue, hold workload (M holds/s)   tournament tree  binary heap  calendar (core)");
    for n in [1_000, 10_000, 100_000] {
        let r = super::queue::hold_rates(n, 3_000_000);
        println!(
            "N = {n:<8}                        {:>15.2} {:>12.2} {:>16.2}",
            r.tree, r.heap, r.calendar
        );
    }
    Ok(())
}

//! One measured window of the event loop for `scripts/instructions`, which counts its
//! instructions under callgrind (docs/benchmarks.md, "Instruction counts of the event
//! loop"):
//!
//!     cargo run --release -p grainbox-core --example instructions -- paper
//!
//! Builds the scene with seed 1, warms it up for a fixed simulated time, then runs a
//! window of fixed simulated time inside [`grainbox_measured_window`]: callgrind collects
//! only there (`--collect-atstart=no --toggle-collect='*grainbox_measured_window*'`).
//! Prints one line, `scene=… events=… sim_s=…`, the window's events and simulated seconds.
//! Everything is deterministic: the same binary gives the same events and instructions.
//!
//! Scenes: `paper`, `experiment`, `piston`, `dense`, `friction` (`--list` names them
//! with their windows).

use std::hint::black_box;
use std::process::ExitCode;

use grainbox_core::scenes::{dense_elastic, paper_scene};
use grainbox_core::{RunEnd, SimParams, Simulation};

/// A scene of the instruction-count guard: its parameters and its two spans.
struct Window {
    /// The name `scripts/instructions` and the baseline file use.
    name: &'static str,
    /// What it is, for `--list`.
    what: &'static str,
    /// Simulated seconds run before the window, uninstrumented (s).
    warmup_s: f64,
    /// Simulated seconds of the measured window (s).
    window_s: f64,
    /// The parameters.
    params: fn() -> SimParams,
}

/// The piston deck of issue 29: `grainbox run --set n=2000 lx=720 ly=2000 base=piston
/// freq=45 amp=1.85 alpha=0.95 alpha_w=0.9 alpha_b=0.9 tilt=0.05`.
fn piston_deck() -> SimParams {
    let mut p = SimParams::default();
    for (key, value) in [
        ("n", "2000"),
        ("lx", "720"),
        ("ly", "2000"),
        ("base", "piston"),
        ("freq", "45"),
        ("amp", "1.85"),
        ("alpha", "0.95"),
        ("alpha_w", "0.9"),
        ("alpha_b", "0.9"),
        ("tilt", "0.05"),
    ] {
        p.set(key, value)
            .expect("the piston deck's settings are valid");
    }
    p
}

/// The experiment with exact friction at γ = 1 /s (`bench core --only experiment-friction`).
fn friction() -> SimParams {
    SimParams {
        friction: 1.0,
        ..SimParams::default()
    }
}

/// Dense elastic disks, N = 10⁴ at ν = 0.5 (`bench core --only dense`).
fn dense() -> SimParams {
    dense_elastic(10_000, 0.5)
}

const WINDOWS: &[Window] = &[
    Window {
        name: "paper",
        what: "paper scene: N = 2000, lx = 720 mm (bench core --only paper)",
        warmup_s: 5.0,
        window_s: 1.0,
        params: paper_scene,
    },
    Window {
        name: "experiment",
        what: "experiment: N = 1000, lx = 175 mm (SimParams::default)",
        warmup_s: 5.0,
        window_s: 1.0,
        params: SimParams::default,
    },
    Window {
        name: "piston",
        what: "piston deck of issue 29: N = 2000, lx = 720, ly = 2000, piston",
        warmup_s: 10.0,
        window_s: 1.0,
        params: piston_deck,
    },
    Window {
        name: "dense",
        what: "dense elastic gas: N = 10^4, nu = 0.5, no gravity",
        warmup_s: 0.005,
        window_s: 0.02,
        params: dense,
    },
    Window {
        name: "friction",
        what: "experiment with exact friction, gamma = 1 /s",
        warmup_s: 5.0,
        window_s: 1.0,
        params: friction,
    },
];

/// The measured window: callgrind's `--toggle-collect` names this function.
#[inline(never)]
fn grainbox_measured_window(sim: &mut Simulation, span_s: f64) -> RunEnd {
    black_box(sim).advance(black_box(span_s))
}

fn main() -> ExitCode {
    let arg = std::env::args().nth(1).unwrap_or_default();
    if arg == "--list" {
        for w in WINDOWS {
            println!(
                "{:<11} warm-up {:>6} s, window {:>5} s: {}",
                w.name, w.warmup_s, w.window_s, w.what
            );
        }
        return ExitCode::SUCCESS;
    }
    let Some(w) = WINDOWS.iter().find(|w| w.name == arg) else {
        let names: Vec<_> = WINDOWS.iter().map(|w| w.name).collect();
        eprintln!(
            "usage: instructions SCENE|--list (scenes: {})",
            names.join(", ")
        );
        return ExitCode::from(2);
    };
    let mut sim = Simulation::new((w.params)(), 1).expect("the guard's scenes are valid");
    if sim.advance(w.warmup_s) != RunEnd::Time {
        eprintln!("{}: the warm-up did not run to its end", w.name);
        return ExitCode::FAILURE;
    }
    let before = sim.counters().total();
    let t0 = sim.time();
    let end = grainbox_measured_window(&mut sim, w.window_s);
    if end != RunEnd::Time {
        eprintln!("{}: the window ended early ({end:?})", w.name);
        return ExitCode::FAILURE;
    }
    println!(
        "scene={} events={} sim_s={}",
        w.name,
        sim.counters().total() - before,
        sim.time() - t0
    );
    ExitCode::SUCCESS
}

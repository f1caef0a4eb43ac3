//! Helpers shared by the core's integration tests.
#![allow(dead_code)]

use grainbox_core::effects::MIN_HOP;
use grainbox_core::scenes;
use grainbox_core::{BaseModel, Gravity, NoSampler, RunEnd, Sampler, SimParams, Simulation};

/// Dense or dilute disks without gravity at packing fraction `nu` in a square box with
/// elastic walls and an elastic floor.
pub fn box_gas(n: usize, nu: f64, alpha: f64, t0: f64) -> SimParams {
    let side = (n as f64 * std::f64::consts::PI / 4.0 / nu).sqrt();
    SimParams {
        n,
        lx: side,
        ly: side,
        gravity: Gravity::Fixed(0.0),
        alpha,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        init_t: Some(t0),
        ..SimParams::default()
    }
}

/// Time-averaged profiles in horizontal strips: number of disks and Σ v_x², Σ v_y².
pub struct Strips {
    pub dt: f64,
    pub next: f64,
    pub bin: f64,
    pub count: Vec<f64>,
    pub vx2: Vec<f64>,
    pub vy2: Vec<f64>,
    pub samples: usize,
}

impl Strips {
    pub fn new(t0: f64, dt: f64, bin: f64, strips: usize) -> Self {
        Self {
            dt,
            next: t0,
            bin,
            count: vec![0.0; strips],
            vx2: vec![0.0; strips],
            vy2: vec![0.0; strips],
            samples: 0,
        }
    }
}

impl Sampler for Strips {
    fn next_sample_time(&self) -> f64 {
        self.next
    }
    fn sample(&mut self, sim: &Simulation) {
        let last = self.count.len() - 1;
        sim.for_each_disk(|_, y, vx, vy| {
            let k = ((y / self.bin) as usize).min(last);
            self.count[k] += 1.0;
            self.vx2[k] += vx * vx;
            self.vy2[k] += vy * vy;
        });
        self.samples += 1;
        self.next += self.dt;
    }
}

/// Simulated time between two shifts of the core's time origin, s (`REBASE_AFTER` in
/// `simulation.rs`): each shift counts as a system event, outside `run`'s event budget.
const REBASE_AFTER: f64 = 64.0;

/// Runs `events` events in `chunks` chunks. After each chunk: `validate()` is clean, the
/// run used its whole event budget (`RunEnd::Events`) and the counters grew by exactly
/// that many events (plus one system event per shift of the time origin), and simulated
/// time advanced by at least `per × tc / N` for `per` events of `N` disks: on average no
/// disk had more than one event per TC contact time `tc` (with tc = 0: per `MIN_HOP`). That is the rate of a disk
/// resting on a support, which hops once per `tc` (`Guard::floor_speed`). A gas that flows
/// stays below it (the hard cases here by 1.9×, 250 disks piled up with tc = 1e-4, to
/// 7e6×, a cooled elastic lattice); a stalled clock (a pair looping at zero time, disks
/// hopping at 1 ns: issue 13) exceeds it by orders of magnitude. In an elastic scene
/// (α = α_w = 1, elastic floor, no friction) each chunk also conserves kinetic plus
/// potential energy to 1e-9 relative. Prints the smallest ratio of a chunk's time to
/// that minimum.
pub fn run_checked(sim: &mut Simulation, events: u64, chunks: u64) {
    let per = events / chunks;
    let mut margin = f64::INFINITY;
    let elastic = {
        let p = sim.params();
        !p.dissipative() && p.base == BaseModel::Elastic && p.friction == 0.0
    };
    for k in 0..chunks {
        let (t0, c0) = (sim.time(), sim.counters().total());
        let e0 = sim.kinetic_energy() + sim.potential_energy();
        let end = sim.run(f64::INFINITY, per, &mut NoSampler);
        let v = sim.validate();
        assert!(v.is_clean(), "after chunk {k}: {v:?} at t = {}", sim.time());
        if elastic {
            // Everything elastic, nothing driving: energy is conserved to round-off.
            let e1 = sim.kinetic_energy() + sim.potential_energy();
            assert!(
                (e1 - e0).abs() <= 1e-9 * e0.abs().max(1.0),
                "chunk {k}: energy {e0} -> {e1} (relative {:.2e})",
                (e1 - e0) / e0
            );
        }
        let (dt, counted) = (sim.time() - t0, sim.counters().total() - c0);
        if end == RunEnd::Idle {
            // Every disk at rest on a fixed base: nothing will ever happen again.
            assert_eq!(sim.resting(), sim.len(), "idle with disks in flight");
            break;
        }
        assert_eq!(
            end,
            RunEnd::Events,
            "chunk {k} ended early at t = {}",
            sim.time()
        );
        let shifts = (dt / REBASE_AFTER) as u64 + 1;
        assert!(
            (per..=per + shifts).contains(&counted),
            "chunk {k}: {counted} events counted for {per} run ({:?})",
            sim.counters()
        );
        // With tc = 0 the shortest hop is the guards' floor, MIN_HOP.
        let tc = sim.params().tc.max(MIN_HOP);
        let min_dt = per as f64 * tc / sim.len() as f64;
        assert!(
            dt >= min_dt,
            "chunk {k}: {per} events of {} disks advanced time by only {dt:.3e} s from \
             t = {t0:.6} s (at least {min_dt:.3e} s: one event per disk per tc = {tc:e} s); \
             {:?}",
            sim.len(),
            sim.counters()
        );
        margin = margin.min(dt / min_dt);
    }
    eprintln!("{events} events: each chunk took ≥ {margin:.3} times the least time");
}

/// Every built-in scene's parameters, and those of the first two members of its sweep,
/// each with its name.
pub fn every_scene() -> Vec<(String, SimParams)> {
    let mut all = Vec::new();
    for s in scenes::all() {
        all.push((s.name.to_owned(), s.params));
        for (label, p) in s.members.iter().take(2) {
            all.push((format!("{} {label}", s.name), *p));
        }
    }
    all
}

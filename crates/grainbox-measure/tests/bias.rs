//! The bias/noise split (grainbox-measure's `bias`, the measure of `grainbox bench
//! accuracy`) on the `experiment` scene, with answers known in advance: a deliberately coarse setting
//! (40 mm cells, read against the exact fields on 5 mm cells) has a bias resolved far
//! above zero; a knob that cannot bias the maps (the sampling interval: 100 ms instead of
//! the reference's 10 ms, same model, same cells) has a bias consistent with zero; and the
//! noise of one run falls as 1/√(averaging time) within its error.
//!
//! The scene: `experiment` (N = 1000 in a 175 mm box, two convection rolls), the exact
//! model (tc = v_el = 0) for every run: the smallest scene whose mean flow stands out of
//! a 10 s run's noise (in the width series' 2.78 layers, or with half the disks in half the
//! box, the velocity map's noise after 40 s is 90–250 % of the flow itself, and the
//! split of the combined error has nothing to resolve). Six reference runs of 80 s and
//! six test runs (10 and 40 s), all with independent seeds, each warmed up by the
//! relaxation criterion; about 15 s on two idle cores.

use std::sync::OnceLock;

use grainbox_core::{Sampler, SimParams, Simulation, scenes};
use grainbox_measure::bias::{Split, split};
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};
use grainbox_measure::relaxation::Relaxation;

/// Runs per setting, and reference runs.
const K: u64 = 6;
/// Averaging time of the reference runs, s.
const REFERENCE: f64 = 80.0;
/// Averaging times of the test runs, s (the noise test needs a factor 4).
const TIMES: [f64; 2] = [10.0, 40.0];

fn scene() -> SimParams {
    let mut p = scenes::find("experiment").expect("scene").params;
    p.tc = 0.0;
    p.v_el = 0.0;
    p
}

fn config(cell: f64, dt: f64) -> FieldConfig {
    FieldConfig {
        cell,
        dt,
        ..FieldConfig::default()
    }
}

/// Several samplers fed by one trajectory.
struct Fan(Vec<FieldSampler>);

impl Sampler for Fan {
    fn next_sample_time(&self) -> f64 {
        self.0
            .iter()
            .map(Sampler::next_sample_time)
            .fold(f64::INFINITY, f64::min)
    }

    fn sample(&mut self, sim: &Simulation) {
        let now = sim.time();
        for s in &mut self.0 {
            if s.next_sample_time() <= now {
                s.sample(sim);
            }
        }
    }
}

/// One run from `seed`, warmed up until relaxed, then averaged with every sampler of
/// `configs`: the maps after each of `times` s of averaging, [time][config].
fn run(seed: u64, configs: &[FieldConfig], times: &[f64]) -> Vec<Vec<Fields>> {
    let mut sim = Simulation::new(scene(), seed).expect("valid scene");
    let mut r = Relaxation::new(&sim);
    while !r.state().is_done() {
        let t = sim.time() + r.block();
        sim.run(t, u64::MAX, &mut r);
    }
    let t0 = sim.time();
    let mut fan = Fan(configs
        .iter()
        .map(|&c| FieldSampler::new(&sim, c))
        .collect());
    times
        .iter()
        .map(|&t| {
            sim.run(t0 + t, u64::MAX, &mut fan);
            fan.0.iter().map(FieldSampler::fields).collect()
        })
        .collect()
}

/// `K` runs from seeds `first`, … in parallel.
fn runs(first: u64, configs: &[FieldConfig], times: &[f64]) -> Vec<Vec<Vec<Fields>>> {
    std::thread::scope(|s| {
        let handles: Vec<_> = (first..first + K)
            .map(|seed| s.spawn(move || run(seed, configs, times)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a run"))
            .collect()
    })
}

/// The maps every test uses, made once.
struct Maps {
    /// The references: [run][5 mm every 5 ms, 10 mm every 10 ms].
    references: Vec<Vec<Fields>>,
    /// The test runs: [run][10 s, 40 s][10 mm / 10 ms, 10 mm / 100 ms, 40 mm / 10 ms].
    runs: Vec<Vec<Vec<Fields>>>,
}

fn maps() -> &'static Maps {
    static MAPS: OnceLock<Maps> = OnceLock::new();
    MAPS.get_or_init(|| {
        let references = runs(
            1001,
            &[config(5.0, 0.005), config(10.0, 0.01)],
            &[REFERENCE],
        )
        .into_iter()
        .map(|mut r| r.remove(0))
        .collect();
        let configs = [config(10.0, 0.01), config(10.0, 0.1), config(40.0, 0.01)];
        let runs = runs(1, &configs, &TIMES);
        Maps { references, runs }
    })
}

/// The split of the test runs' maps (`time` index, `sampler` index) against the
/// references' `reference` sampler.
fn split_of(time: usize, sampler: usize, reference: usize) -> Split {
    let m = maps();
    let runs: Vec<Fields> = m.runs.iter().map(|r| r[time][sampler].clone()).collect();
    let refs: Vec<Fields> = m.references.iter().map(|r| r[reference].clone()).collect();
    let s = split(&runs, &refs);
    for (name, p) in [("ν", s.density), ("T", s.temperature), ("u", s.velocity)] {
        eprintln!(
            "  {name}: bias² {:.3e} ± {:.1e}, noise {:.2} ± {:.2} %",
            p.bias2,
            p.bias2_err,
            100.0 * p.noise(),
            100.0 * p.noise_err()
        );
    }
    eprintln!(
        "t = {} s, sampler {sampler}, reference {reference}: bias² {:.3e} ± {:.1e} (bias {:.2} \
         %), noise {:.2} ± {:.2} %, coverage {:.3}",
        TIMES[time],
        s.combined.bias2,
        s.combined.bias2_err,
        100.0 * s.combined.bias(),
        100.0 * s.combined.noise(),
        100.0 * s.combined.noise_err(),
        s.coverage
    );
    s
}

#[test]
fn coarse_cells_have_a_bias_resolved_above_zero() {
    // 40 mm cells read against the exact fields (5 mm): the density and temperature
    // change over a few cm near the base, which 40 mm cells cannot show.
    let s = split_of(1, 2, 0);
    assert!(s.coverage > 0.5, "coverage {}", s.coverage);
    let c = s.combined;
    assert!(
        c.resolved(3.0),
        "bias² {} ± {} not resolved",
        c.bias2,
        c.bias2_err
    );
    assert!(c.bias() > 0.05, "bias {}", c.bias());
    // Resolved in every map, and above the noise of one 40 s run.
    for p in [s.density, s.temperature, s.velocity] {
        assert!(p.resolved(3.0), "{p:?}");
    }
    assert!(c.bias() > c.noise(), "{c:?}");
}

#[test]
fn the_sampling_interval_has_a_bias_consistent_with_zero() {
    // A sample every 100 ms against the references' 10 ms, on the same 10 mm cells and
    // the same model: only the noise may differ.
    for time in 0..TIMES.len() {
        let s = split_of(time, 1, 1);
        let c = s.combined;
        assert!(
            c.bias2.abs() < 3.0 * c.bias2_err,
            "t = {} s: bias² {} ± {} is not consistent with zero",
            TIMES[time],
            c.bias2,
            c.bias2_err
        );
        // And bounded well below the noise: the seeds resolve a bias this small.
        assert!(
            c.bias_bound(2.0) < 0.5 * c.noise(),
            "t = {} s: bound {} against noise {}",
            TIMES[time],
            c.bias_bound(2.0),
            c.noise()
        );
    }
}

#[test]
fn the_noise_falls_as_one_over_root_time() {
    // Four times the averaging, half the noise, within the errors of both.
    let (a, b) = (split_of(0, 0, 1).combined, split_of(1, 0, 1).combined);
    let ratio = b.noise() / a.noise();
    let err =
        ratio * ((a.noise_err() / a.noise()).powi(2) + (b.noise_err() / b.noise()).powi(2)).sqrt();
    let expected = (TIMES[0] / TIMES[1]).sqrt();
    assert!(
        (ratio - expected).abs() < 3.0 * err,
        "noise {:.4} → {:.4}: ratio {ratio:.3} ± {err:.3}, expected {expected}",
        a.noise(),
        b.noise()
    );
    // Sharp enough to tell 1/√t from 1/t^¼ (ratio 0.71) and from 1/t (0.25).
    assert!(err < 0.06, "ratio {ratio} ± {err}: too loose to tell");
}

//! The relaxation criterion (grainbox-measure's `relaxation`) and the picture quality
//! (`picture`) on gases whose answer is known: the `experiment` scene settles a few
//! seconds after its disks are dropped, whatever chunks it is run in; a gas cooling on an
//! elastic floor never settles; a converged convecting flow is a ready picture, and its
//! own estimate of the correlation agrees with the correlation against a long reference.

use grainbox_core::{BaseModel, Gravity, NoSampler, ParamKey, SimParams, Simulation, scenes};
use grainbox_measure::fields::FieldConfig;
use grainbox_measure::picture::{PictureQuality, Readiness, velocity_correlation};
use grainbox_measure::relaxation::{MAX_BLOCKS, RelaxState, Relaxation, RelaxedFields, WINDOW};

fn experiment() -> SimParams {
    scenes::find("experiment").expect("scene").params
}

/// Runs `sim` with `sampler` until it has settled (or `max` s), in steps of `step` s.
fn settle(sim: &mut Simulation, sampler: &mut RelaxedFields, step: f64, max: f64) -> RelaxState {
    let end = sim.time() + max;
    while !sampler.state().is_done() && sim.time() < end {
        let t = (sim.time() + step).min(end);
        sim.run(t, u64::MAX, sampler);
    }
    sampler.state()
}

#[test]
fn the_experiment_settles_soon_after_the_drop_whatever_the_chunks() {
    let mut times = Vec::new();
    for step in [0.013, 0.5, 7.0] {
        let mut sim = Simulation::new(experiment(), 1).expect("valid");
        let mut s = RelaxedFields::new(&sim, FieldConfig::default());
        let state = settle(&mut sim, &mut s, step, 60.0);
        let RelaxState::Settled { at } = state else {
            panic!("not settled: {state:?}");
        };
        times.push(at);
    }
    // The same simulated instant, bit for bit, however the run was chunked.
    assert_eq!(times[0], times[1]);
    assert_eq!(times[0], times[2]);
    // Energy and height level off ~3 s after the drop; the earliest possible verdict is
    // 2 windows of blocks of v0/(2g) = 4.2 s. Measured over seeds 1–8: 4.2–8.5 s.
    let block = Relaxation::new(&Simulation::new(experiment(), 1).expect("valid")).block();
    assert!((block - 0.528).abs() < 0.01, "block {block}");
    assert!(
        times[0] >= 2.0 * WINDOW as f64 * block - 1e-9 && times[0] < 12.0,
        "settled at {} s",
        times[0]
    );
}

#[test]
fn a_gas_that_cools_forever_is_given_up_on() {
    // No driving and no gravity: a free gas of inelastic disks between inelastic walls
    // cools for ever (Haff's law), so the criterion must give up after MAX_BLOCKS blocks,
    // not call it settled. (Under gravity the same gas would collapse onto the floor.)
    let p = SimParams {
        n: 100,
        lx: 60.0,
        ly: 120.0,
        gravity: Gravity::Tilt(0.0),
        base: BaseModel::Elastic,
        alpha: 0.9,
        alpha_w: 0.9,
        ..experiment()
    };
    let mut sim = Simulation::new(p, 3).expect("valid");
    let mut s = RelaxedFields::new(&sim, FieldConfig::default());
    let block = s.relaxation().block();
    let state = settle(&mut sim, &mut s, 1.0, 2.0 * MAX_BLOCKS as f64 * block);
    match state {
        RelaxState::GaveUp { at } => {
            assert!(
                (at - MAX_BLOCKS as f64 * block).abs() < block,
                "gave up at {at}, block {block}"
            )
        }
        other => panic!("a cooling gas is not stationary: {other:?}"),
    }
    // Averaging starts anyway.
    let t = sim.time() + 1.0;
    sim.run(t, u64::MAX, &mut s);
    assert!(s.span() > 0.9, "averaged {} s", s.span());
}

#[test]
fn a_parameter_change_settles_again_and_drops_the_old_averages() {
    let mut sim = Simulation::new(experiment(), 2).expect("valid");
    let mut s = RelaxedFields::new(&sim, FieldConfig::default());
    settle(&mut sim, &mut s, 1.0, 60.0);
    let t = sim.time() + 5.0;
    sim.run(t, u64::MAX, &mut s);
    assert!(s.span() > 4.9);
    sim.set(ParamKey::AlphaW, 1.0).expect("valid");
    let t = sim.time() + 0.2;
    sim.run(t, u64::MAX, &mut s);
    assert_eq!(s.state(), RelaxState::Settling);
    assert_eq!(s.span(), 0.0, "the old averages are gone");
    let state = settle(&mut sim, &mut s, 1.0, 60.0);
    assert!(matches!(state, RelaxState::Settled { .. }), "{state:?}");
}

#[test]
fn a_converged_flow_is_a_ready_picture_and_knows_how_good_it_is() {
    // The reference: 150 s of another seed. The test run: 20 s after settling.
    let run = |seed: u64, time: f64| {
        let mut sim = Simulation::new(experiment(), seed).expect("valid");
        let mut s = RelaxedFields::new(&sim, FieldConfig::default());
        settle(&mut sim, &mut s, 1.0, 60.0);
        let t = sim.time() + time;
        sim.run(t, u64::MAX, &mut s);
        let f = s.fields();
        let c = grainbox_measure::analysis::convection(&f, sim.geometry());
        (f, c)
    };
    let (reference, _) = run(101, 150.0);
    let (f, c) = run(7, 20.0);
    let q = PictureQuality::of(&f, &c);
    let rho = velocity_correlation(&f, &reference);
    assert_eq!(q.readiness, Readiness::Flow, "{q:?}");
    assert!(q.from_halves.is_finite() && q.from_noise > 0.0, "{q:?}");
    // The estimate from the run alone against the measured correlation: measured over
    // seeds 1–8 at 20 s, ρ = 0.90–0.97 and ρ̂ − ρ = −0.05…+0.04.
    assert!(rho > 0.85, "ρ = {rho}");
    assert!(
        (q.correlation - rho).abs() < 0.08,
        "ρ̂ = {}, ρ = {rho}",
        q.correlation
    );
    // Without averaging there is no picture.
    let sim = Simulation::new(experiment(), 7).expect("valid");
    let s = RelaxedFields::new(&sim, FieldConfig::default());
    let empty = s.fields();
    let q0 = PictureQuality::of(
        &empty,
        &grainbox_measure::analysis::convection(&empty, sim.geometry()),
    );
    assert_eq!(q0.readiness, Readiness::NotYet);
    let _ = NoSampler;
}

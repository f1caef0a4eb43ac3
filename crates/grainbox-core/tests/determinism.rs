//! Same seed and same sequence of changes: bit-identical trajectories, natively and on
//! wasm32 (this file also runs under `wasm-bindgen-test` in node; see scripts/test).

use grainbox_core::{BaseModel, Gravity, ParamKey, RunEnd, SimParams, Simulation, TopModel};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// A short scripted run touching every effect: piston, inelastic disks and walls, tilted
/// walls, a parameter change mid-flight, friction.
fn scripted_run(seed: u64) -> u64 {
    let p = SimParams {
        n: 300,
        lx: 60.0,
        ly: 120.0,
        gravity: Gravity::Fixed(1500.0),
        base: BaseModel::Piston,
        wall_angle: 5.0,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, seed).expect("valid");
    sim.run_events(60_000);
    sim.set(ParamKey::AlphaW, 0.4).expect("valid");
    sim.set(ParamKey::Base, BaseModel::Thermal).expect("valid");
    sim.set(ParamKey::N, 350).expect("fits");
    sim.run_events(60_000);
    sim.set(ParamKey::Friction, 1.5).expect("valid");
    sim.advance(0.05);
    sim.state_hash()
}

/// The golden hash of `scripted_run(42)`: equal on every platform (f64 arithmetic is
/// IEEE, transcendental functions come from `libm`, the random stream from PCG).
///
/// It changes whenever any disk's trajectory changes in its last bits (a contact time, a
/// flight, the random stream); `git log -p` on this line has each change and its reason.
const GOLDEN: u64 = 0x0108_d9a1_015a_864e;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn same_seed_same_changes_same_trajectory() {
    assert_eq!(scripted_run(42), scripted_run(42));
    assert_ne!(scripted_run(42), scripted_run(43));
}

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn golden_hash_matches_on_every_platform() {
    let hash = scripted_run(42);
    assert_eq!(hash, GOLDEN, "got {hash:#x}");
}

/// A second scripted run over what the first leaves out: gravity from a tilt, an elastic
/// floor with a pile coming to rest on it, an open top, the paper's time-stepped friction,
/// resting contacts switched off and on mid-flight, a piston switched in.
fn scripted_run_2(seed: u64) -> u64 {
    let p = SimParams {
        n: 250,
        lx: 40.0,
        ly: 60.0,
        gravity: Gravity::Tilt(0.08),
        base: BaseModel::Elastic,
        top: TopModel::Open,
        alpha: 0.6,
        alpha_w: 0.8,
        friction: 2.0,
        friction_dt: 1e-3,
        init_t: Some(1e4),
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, seed).expect("valid");
    // Each phase must run to its end: a change rebuilds the state and would hide a stall.
    let run = |sim: &mut Simulation, events: u64, phase: &str| {
        let end = sim.run_events(events);
        assert_eq!(end, RunEnd::Events, "{phase}: {:?}", sim.stall());
    };
    run(&mut sim, 80_000, "the pile");
    assert!(sim.resting() > 0, "the pile has no disk at rest");
    sim.set(ParamKey::Tilt, 0.12).expect("valid");
    sim.set(ParamKey::Rest, false).expect("valid");
    run(&mut sim, 40_000, "rest off");
    sim.set(ParamKey::Rest, true).expect("valid");
    sim.set(ParamKey::Base, BaseModel::Piston).expect("valid");
    sim.set(ParamKey::Amp, 0.5).expect("valid");
    sim.set(ParamKey::Freq, 20.0).expect("valid");
    run(&mut sim, 40_000, "the piston");
    sim.state_hash() ^ sim.time().to_bits().rotate_left(17) ^ sim.resting() as u64
}

/// The golden hash of `scripted_run_2(1)` (see [`GOLDEN`]).
const GOLDEN_2: u64 = 0x0907_ea0d_dbc1_2c42;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn second_golden_hash_matches_on_every_platform() {
    let hash = scripted_run_2(1);
    assert_eq!(hash, GOLDEN_2, "got {hash:#x}");
}

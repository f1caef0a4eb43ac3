//! Same seed and same sequence of changes: bit-identical trajectories, natively and on
//! wasm32 (this file also runs under `wasm-bindgen-test` in node; see scripts/test).

use grainbox_core::{BaseModel, Gravity, ParamKey, SimParams, Simulation};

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
/// Changed by issue 13 (was 0x0f1b_c185_30e6_01df): the piston's contact search now runs
/// only inside the piston's band, from analytic entry times, instead of walking the whole
/// flight above it; it reaches the same roots by other steps, so contact times differ in
/// their last bits. With the old search put back the old hash comes out unchanged, and
/// scenes without a piston keep their hashes.
///
/// Changed by issue 14 (was 0x59b2_8231_883e_8601): the run's last step turns friction
/// on, and friction is now exact by default (closed-form drag in every flight) instead
/// of a 1 ms ticker. With `friction_dt = 1e-3` (the old ticker) the old hash comes out
/// unchanged, and runs without friction keep their hashes and observables bit for bit
/// (checked on the experiment, paper, piston, pile and dense scenes against 7592cf4).
/// Changed again within issue 14 (was 0x8478_3181_e067_64ed): under drag the pairs'
/// roots are compared in τ and one time is computed for the earliest, and flights use
/// series for the drag factors below γt = 1: the same trajectories to rounding, other
/// last bits. Changed a third time within issue 14 (was 0xc75e_feb9_c71a_a1eb): the
/// neighbours of a disk are flown under drag on one shared decay clock (`drag_frame.rs`:
/// e^(−γ(t−s₀)) kept per disk, s₀ the last multiple of 1/γ, instead of one exponential
/// per flight), again the same trajectories to rounding. Changed a fourth time, after
/// issue 14 (was 0x86c6_f441_a3c5_36d8): under drag the cell crossings are found in τ
/// (`drag::rise_tau`, `drag::fall_tau`: Newton from the bounding parabolas) instead of by
/// conservative advancement in t, the same edges to rounding; runs without friction keep
/// their hashes.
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

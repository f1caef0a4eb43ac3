//! Effects that are off are absent from the event stream; effects that are on change the
//! physics in the expected direction.

mod common;

use common::box_gas;
use grainbox::sim::{SimParams, Simulation};

/// γ = 0: no friction ticks, no system events at all in a plain run.
#[test]
fn friction_off_makes_no_ticks() {
    let mut sim = Simulation::new(
        SimParams {
            n: 300,
            ..SimParams::default()
        },
        1,
    )
    .expect("valid");
    assert!(!sim.effects().active().contains(&"friction"));
    sim.advance(5.0);
    assert_eq!(sim.counters().system, 0, "{:?}", sim.counters());
    sim.set("friction", "2").expect("valid");
    assert!(sim.effects().active().contains(&"friction"));
    let before = sim.counters().system;
    sim.advance(1.0);
    let ticks = sim.counters().system - before;
    // One tick per friction_dt = 1 ms.
    assert!((990..=1010).contains(&ticks), "{ticks} ticks in 1 s");
}

/// Friction during flight cools the gas.
#[test]
fn friction_cools_the_gas() {
    let temperature = |gamma: &str| {
        let mut sim = Simulation::new(box_gas(500, 0.05, 1.0, 1e4), 2).expect("valid");
        sim.set("friction", gamma).expect("valid");
        sim.advance(0.5);
        sim.kinetic_energy() / sim.len() as f64
    };
    let (t0, t1) = (temperature("0"), temperature("1"));
    // dv/dt = −γv: T falls as exp(−2γt) = e^{−1} after 0.5 s at γ = 1.
    assert!((t0 / 1e4 - 1.0).abs() < 0.1, "elastic gas: T = {t0}");
    assert!(
        (t1 / t0 - (-1.0f64).exp()).abs() < 0.03,
        "T ratio {}",
        t1 / t0
    );
}

/// A larger TC time makes more contacts elastic, so the gas dissipates less.
#[test]
fn larger_tc_dissipates_less() {
    let temperature = |tc: &str| {
        let mut sim = Simulation::new(box_gas(1000, 0.3, 0.5, 1e4), 3).expect("valid");
        sim.set("tc", tc).expect("valid");
        sim.set("v_el", "0").expect("valid");
        sim.advance(0.05);
        sim.kinetic_energy() / sim.len() as f64
    };
    let (small, large) = (temperature("1e-6"), temperature("1e-2"));
    assert!(
        large > 1.5 * small,
        "T with tc = 1e-2: {large}, with 1e-6: {small}"
    );
}

/// Elastic walls and grains: the dissipation effects are not assembled.
#[test]
fn elastic_scene_assembles_no_dissipation() {
    let p = SimParams {
        alpha: 1.0,
        alpha_w: 1.0,
        ..SimParams::default()
    };
    let sim = Simulation::new(p, 4).expect("valid");
    let active = sim.effects().active();
    assert!(!active.contains(&"disk-disk-inelasticity"), "{active:?}");
    assert!(!active.contains(&"side-wall-inelasticity"), "{active:?}");
    assert!(active.contains(&"thermal-base"));
}

//! Effects that are off are absent from the event stream; effects that are on change the
//! physics in the expected direction.

mod common;

use common::box_gas;
use grainbox_core::effects::{Base, LocalKind};
use grainbox_core::{BaseModel, Gravity, ParamKey, SimParams, Simulation};

/// A small gravity-held gas for the effect checks: 300 disks in a 60 × 200 mm box at
/// g_eff = 1000 mm/s², thermal base at v0² ≈ 1.37e5 mm²/s².
fn small() -> SimParams {
    SimParams {
        n: 300,
        lx: 60.0,
        ly: 200.0,
        gravity: Gravity::Fixed(1000.0),
        ..SimParams::default()
    }
}

/// Time-averaged Σ|v|²/(2N) over `time` s after `warmup` s, mm²/s².
fn mean_temperature(p: SimParams, seed: u64, warmup: f64, time: f64) -> f64 {
    let mut sim = Simulation::new(p, seed).expect("valid");
    sim.advance(warmup);
    sim.enable_observables();
    sim.reset_measurements();
    sim.advance(time);
    let obs = sim.observables().copied().expect("enabled");
    obs.kinetic_integral / obs.span / sim.len() as f64
}

/// Kinetic plus potential energy now, mm²/s².
fn energy(sim: &Simulation) -> f64 {
    sim.kinetic_energy() + sim.potential_energy()
}

/// A larger TC time makes more contacts elastic, so the gas dissipates less.
#[test]
fn larger_tc_dissipates_less() {
    let temperature = |tc: f64| {
        let mut sim = Simulation::new(box_gas(1000, 0.3, 0.5, 1e4), 3).expect("valid");
        sim.set(ParamKey::Tc, tc).expect("valid");
        sim.set(ParamKey::VEl, 0.0).expect("valid");
        sim.advance(0.05);
        sim.kinetic_energy() / sim.len() as f64
    };
    let (small, large) = (temperature(1e-6), temperature(1e-2));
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

/// A thermal base is a flat wall: no piston motion, no deferred piston changes, and the
/// piston is not named among the effects.
#[test]
fn thermal_base_has_no_piston_events() {
    let mut sim = Simulation::new(small(), 5).expect("valid");
    assert!(matches!(sim.effects().base(), Some(Base::Thermal { .. })));
    let active = sim.effects().active();
    assert!(active.contains(&"thermal-base"), "{active:?}");
    assert!(!active.contains(&"piston-base"), "{active:?}");
    for _ in 0..20 {
        sim.advance(0.05);
        assert_eq!(sim.base_height(), 0.0);
    }
    assert!(
        sim.counters().local(LocalKind::Base) > 200,
        "{:?}",
        sim.counters()
    );
    assert_eq!(sim.counters().system, 0, "{:?}", sim.counters());
    // The piston, by contrast, moves.
    let mut piston = Simulation::new(
        SimParams {
            base: BaseModel::Piston,
            ..small()
        },
        5,
    )
    .expect("valid");
    assert!(piston.effects().active().contains(&"piston-base"));
    let mut heights = Vec::new();
    for _ in 0..10 {
        piston.advance(0.003);
        heights.push(piston.base_height());
    }
    let spread = heights.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b))
        - heights.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    assert!(spread > 1.0, "piston heights {heights:?}");
}

/// α_w = 1: side-wall contacts lose no energy (an all-elastic gas under gravity on an
/// elastic floor conserves energy through thousands of them); α_w < 1 loses energy.
#[test]
fn elastic_side_walls_lose_no_energy() {
    let run = |alpha_w: f64| {
        let p = SimParams {
            alpha: 1.0,
            alpha_w,
            base: BaseModel::Elastic,
            tc: 0.0,
            v_el: 0.0,
            ..small()
        };
        let mut sim = Simulation::new(p, 6).expect("valid");
        let e0 = energy(&sim);
        sim.advance(2.0);
        (sim.counters().local(LocalKind::SideWall), energy(&sim) / e0)
    };
    let (walls, ratio) = run(1.0);
    assert!(walls > 2000, "{walls} side-wall contacts");
    assert!((ratio - 1.0).abs() < 1e-9, "energy ratio {ratio}");
    let (_, lossy) = run(0.7);
    assert!(lossy < 0.97, "energy ratio with α_w = 0.7: {lossy}");
}

/// Dissipative side walls cool a driven gas; with elastic walls and grains it stays at
/// the base temperature v0² (equilibrium).
#[test]
fn dissipative_side_walls_cool_the_gas() {
    let elastic = SimParams {
        alpha: 1.0,
        alpha_w: 1.0,
        ..small()
    };
    let v0sq = elastic.v0_sq();
    let t1 = mean_temperature(elastic, 7, 3.0, 3.0);
    let t07 = mean_temperature(
        SimParams {
            alpha_w: 0.7,
            ..elastic
        },
        7,
        3.0,
        3.0,
    );
    assert!((t1 / v0sq - 1.0).abs() < 0.1, "T/v0² = {}", t1 / v0sq);
    assert!(t07 < 0.9 * t1, "T with α_w = 0.7: {t07}, with 1: {t1}");
}

/// Inelastic grains cool a driven gas relative to elastic ones.
#[test]
fn inelastic_grains_cool_the_gas() {
    let elastic = SimParams {
        alpha: 1.0,
        alpha_w: 1.0,
        ..small()
    };
    let t1 = mean_temperature(elastic, 8, 1.0, 3.0);
    let t09 = mean_temperature(
        SimParams {
            alpha: 0.9,
            ..elastic
        },
        8,
        1.0,
        3.0,
    );
    assert!(t09 < 0.8 * t1, "T with α = 0.9: {t09}, with 1: {t1}");
}

/// Guards off (tc = v_el = 0) are not assembled; a larger elastic-velocity threshold
/// makes more contacts elastic, so the gas dissipates less.
#[test]
fn collapse_guards_off_and_larger_v_el_dissipates_less() {
    let off = Simulation::new(
        SimParams {
            tc: 0.0,
            v_el: 0.0,
            ..small()
        },
        9,
    )
    .expect("valid");
    assert!(!off.effects().active().contains(&"collapse-guards"));
    assert!(!off.effects().guard.is_active());
    let temperature = |v_el: f64| {
        let mut sim = Simulation::new(box_gas(1000, 0.3, 0.5, 1e4), 3).expect("valid");
        sim.set(ParamKey::Tc, 0.0).expect("valid");
        sim.set(ParamKey::VEl, v_el).expect("valid");
        sim.advance(0.05);
        sim.kinetic_energy() / sim.len() as f64
    };
    // T0 = 1e4 mm²/s²: impact speeds of order 100 mm/s, most of them below 300.
    let (small_v, large_v) = (temperature(0.0), temperature(300.0));
    assert!(
        large_v > 1.5 * small_v,
        "T with v_el = 300: {large_v}, with 0: {small_v}"
    );
}

/// Straight walls are not an effect; leaning walls are, and keep every disk inside.
#[test]
fn tilted_walls_are_an_effect() {
    let straight = Simulation::new(small(), 10).expect("valid");
    assert!(!straight.effects().active().contains(&"tilted-walls"));
    let mut tilted = Simulation::new(
        SimParams {
            wall_angle: 5.0,
            ..small()
        },
        10,
    )
    .expect("valid");
    assert!(tilted.effects().active().contains(&"tilted-walls"));
    tilted.advance(1.0);
    let v = tilted.validate();
    assert!(v.is_clean(), "{v:?}");
    assert!(tilted.counters().local(LocalKind::SideWall) > 100);
}

/// g = 0: no gravity effect, straight flights; with gravity the gas sinks.
#[test]
fn gravity_holds_the_gas_down() {
    let height = |g: f64| {
        let p = SimParams {
            gravity: Gravity::Fixed(g),
            alpha: 1.0,
            alpha_w: 1.0,
            ..small()
        };
        let mut sim = Simulation::new(p, 11).expect("valid");
        assert_eq!(sim.effects().active().contains(&"gravity"), g != 0.0);
        sim.advance(2.0);
        let mut y = 0.0;
        sim.for_each_disk(|_, yy, _, _| y += yy);
        y / sim.len() as f64
    };
    let (flat, held) = (height(0.0), height(3000.0));
    assert!(
        held < 0.7 * flat,
        "mean height {held} with gravity, {flat} without"
    );
}

//! The named hard cases: each runs ≥ 1e6 events with `validate()` clean after every
//! chunk, the events counted as asked and simulated time advancing by a least amount in
//! every chunk (`common::run_checked`).

mod common;

use common::{box_gas, run_checked};
use grainbox_core::effects::LocalKind;
use grainbox_core::{BaseModel, Gravity, ParamKey, Setting, SimParams, Simulation, TopModel};

const EVENTS: u64 = 1_000_000;

/// α = 0.1–0.3 in a dense, driven gas: the inelastic-collapse regime.
#[test]
fn dense_strongly_inelastic_gas() {
    for alpha in [0.1, 0.3] {
        let p = SimParams {
            n: 1500,
            lx: 60.0,
            ly: 120.0,
            gravity: Gravity::Fixed(2000.0),
            alpha,
            ..SimParams::default()
        };
        let mut sim = Simulation::new(p, 2).expect("valid");
        run_checked(&mut sim, EVENTS / 2, 10);
    }
}

/// Perfectly plastic side walls, α_w = 0: disks stick to the walls' normal and slide.
#[test]
fn plastic_side_walls() {
    let p = SimParams {
        n: 600,
        lx: 40.0,
        ly: 200.0,
        alpha_w: 0.0,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 3).expect("valid");
    run_checked(&mut sim, EVENTS, 10);
    assert!(sim.counters().local(LocalKind::SideWall) > 10_000);
}

/// g_eff ≈ g with a dense layer on the floor.
#[test]
fn earth_gravity_dense_floor_layer() {
    let p = SimParams {
        n: 1500,
        lx: 100.0,
        ly: 200.0,
        gravity: Gravity::Fixed(9810.0),
        freq: 20.0,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 4).expect("valid");
    run_checked(&mut sim, EVENTS, 10);
}

/// Packing fraction ν ≈ 0.7, placed on a lattice and melted.
#[test]
fn packing_fraction_point_seven() {
    let mut sim = Simulation::new(box_gas(2000, 0.7, 1.0, 1e4), 5).expect("fits");
    run_checked(&mut sim, EVENTS, 10);
    let mut p = box_gas(2000, 0.7, 0.5, 1e4);
    p.gravity = Gravity::Fixed(1000.0);
    let mut sim = Simulation::new(p, 6).expect("fits");
    run_checked(&mut sim, EVENTS / 2, 5);
}

/// Exactly simultaneous collisions (a symmetric lattice) and grazing contacts (rows
/// sliding past each other at exactly one diameter).
#[test]
fn simultaneous_and_grazing_collisions() {
    let p = SimParams {
        lx: 80.0,
        ly: 80.0,
        gravity: Gravity::Fixed(0.0),
        alpha: 0.8,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        ..SimParams::default()
    };
    // Simultaneous: pairs on a square lattice flying at each other head-on.
    let mut disks = Vec::new();
    for i in 0..10 {
        for j in 0..10 {
            let (x, y) = (10.0 + 6.0 * i as f64, 10.0 + 6.0 * j as f64);
            disks.push((x, y, 50.0, 0.0));
            disks.push((x + 3.0, y, -50.0, 0.0));
        }
    }
    let mut sim = Simulation::from_disks(p, 1, &disks).expect("valid");
    run_checked(&mut sim, EVENTS / 2, 5);
    // Grazing: rows one diameter apart moving in opposite directions.
    let mut disks = Vec::new();
    for row in 0..30 {
        for k in 0..20 {
            let v = if row % 2 == 0 { 40.0 } else { -40.0 };
            disks.push((5.0 + 3.5 * k as f64, 5.0 + row as f64 * 1.0, v, 0.0));
        }
    }
    let mut sim = Simulation::from_disks(SimParams { alpha: 1.0, ..p }, 1, &disks).expect("valid");
    run_checked(&mut sim, EVENTS / 2, 5);
}

/// Disks crowding into the corners of tilted walls, leaning in and out.
#[test]
fn corners_of_tilted_walls() {
    for angle in [12.0, -12.0] {
        let p = SimParams {
            n: 800,
            lx: 60.0,
            ly: 100.0,
            gravity: Gravity::Fixed(5000.0),
            wall_angle: angle,
            alpha_w: 0.3,
            ..SimParams::default()
        };
        let mut sim = Simulation::new(p, 7).expect("valid");
        run_checked(&mut sim, EVENTS / 2, 10);
    }
}

/// A slow piston (Γ ≪ 1) that the disks come to rest on.
///
/// Stalls today: after t ≈ 0.16 s the disks pile on the piston and a chunk of 1e5 events
/// advances time by 1.5e-4 s (seed 8, chunk 5), 23 times faster than one event per disk
/// per tc; three quarters of them disk-disk contacts inside the pile. Issue 13's
/// resting-contact treatment is what it waits for.
#[test]
#[ignore = "stalls: see issue 13"]
fn low_frequency_piston_with_resting_disks() {
    let p = SimParams {
        n: 300,
        lx: 40.0,
        ly: 60.0,
        gravity: Gravity::Fixed(9810.0),
        base: BaseModel::Piston,
        freq: 2.0,
        amp: 1.0,
        alpha: 0.5,
        alpha_b: 0.5,
        alpha_w: 0.5,
        init_t: Some(1e3),
        ..SimParams::default()
    };
    assert!(p.gamma() < 0.05);
    let mut sim = Simulation::new(p, 8).expect("valid");
    run_checked(&mut sim, EVENTS, 10);
    assert!(sim.time() > 0.1, "only {} s simulated", sim.time());
}

/// Every parameter changed while the gas is running.
#[test]
fn every_parameter_changed_mid_flight() {
    let p = SimParams {
        n: 400,
        lx: 80.0,
        ly: 150.0,
        base: BaseModel::Piston,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 9).expect("valid");
    use ParamKey::*;
    let changes = [
        Setting::new(Tilt, 0.1),
        Setting::new(GEff, 3000.0),
        Setting::new(Freq, 30.0),
        Setting::new(Amp, 0.5),
        Setting::new(Amp, 2.5),
        Setting::new(Alpha, 0.5),
        Setting::new(AlphaW, 0.0),
        Setting::new(AlphaB, 0.8),
        Setting::new(WallAngle, 8.0),
        Setting::new(WallAngle, -5.0),
        Setting::new(Base, BaseModel::Thermal),
        Setting::new(Base, BaseModel::Piston),
        Setting::new(Base, BaseModel::Elastic),
        Setting::new(Top, TopModel::Open),
        Setting::new(Top, TopModel::Wall),
        Setting::new(Tc, 1e-4),
        Setting::new(VEl, 1.0),
        Setting::new(N, 700),
        Setting::new(N, 250),
        Setting::new(Lx, 50.0),
        Setting::new(Ly, 90.0),
        Setting::new(Lx, 120.0),
        Setting::new(InitT, 5000.0),
        Setting::new(Friction, 2.0),
        Setting::new(FrictionDt, 0.01),
        Setting::new(Friction, 0.0),
        Setting::new(Base, BaseModel::Thermal),
    ];
    for change in changes {
        sim.set(change.key, change.value)
            .unwrap_or_else(|e| panic!("{change}: {e}"));
        run_checked(&mut sim, EVENTS / changes.len() as u64 + 1000, 2);
        let v = sim.validate();
        assert!(v.is_clean(), "after {change}: {v:?}");
    }
    assert_eq!(sim.len(), 250);
    assert_eq!(sim.params().lx, 120.0);
}

/// Impossible changes are refused and leave the state bit-identical.
#[test]
fn impossible_changes_are_refused_without_side_effects() {
    let mut sim = Simulation::new(box_gas(500, 0.3, 0.9, 1e4), 10).expect("valid");
    sim.run_events(10_000);
    let hash = sim.state_hash();
    for (key, value) in [
        ("n", "100000"),
        ("alpha", "1.5"),
        ("amp", "-1"),
        ("lx", "NaN"),
        ("n", "banana"),
        ("lx", "5"),
    ] {
        // Text as a user gives it: parsed at the edge, then applied.
        let err = Setting::parse(key, value)
            .and_then(|s| sim.set(s.key, s.value))
            .expect_err(key);
        assert_eq!(err.key, key, "{err}");
        assert_eq!(sim.state_hash(), hash, "{key}={value} changed the state");
    }
}

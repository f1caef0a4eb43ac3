//! The named hard cases. Most run up to 1e6 events in chunks checked by
//! `common::run_checked`: `validate()` clean after every chunk, the events counted as
//! asked and simulated time advancing by a least amount in every chunk. The others check
//! what their doc says: refused changes leave the state bit-identical, a pile at rest
//! costs a bounded number of events, a run reaches its end time without a stall. Every
//! one of them passes; none is known to stall.

mod common;

use common::{box_gas, run_checked};
use grainbox_core::effects::LocalKind;
use grainbox_core::{
    BaseModel, Gravity, ParamKey, RunEnd, Setting, SimParams, Simulation, TopModel,
};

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
/// After t ≈ 0.16 s the disks pile on the piston; the resting contacts (`resting.rs`) let
/// them ride it at rest, so every chunk still advances the clock by at least one event per
/// disk per tc, instead of spending its events on disk-disk contacts inside the pile.
#[test]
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

/// One change of every parameter, in the order [`every_parameter_changed_mid_flight`]
/// makes them.
fn every_change() -> [Setting; 27] {
    use ParamKey::*;
    [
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
    ]
}

/// A 400-disk gas on a piston (seed 9) taking `changes` one after the other, with
/// `events` events in two checked chunks after each.
fn changed_mid_flight(changes: &[Setting], events: u64) -> Simulation {
    let p = SimParams {
        n: 400,
        lx: 80.0,
        ly: 150.0,
        base: BaseModel::Piston,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 9).expect("valid");
    for change in changes {
        sim.set(change.key, change.value)
            .unwrap_or_else(|e| panic!("{change}: {e}"));
        run_checked(&mut sim, events, 2);
        let v = sim.validate();
        assert!(v.is_clean(), "after {change}: {v:?}");
    }
    sim
}

/// Every parameter changed while the gas is running.
#[test]
fn every_parameter_changed_mid_flight() {
    let changes = every_change();
    let sim = changed_mid_flight(&changes, EVENTS / changes.len() as u64 + 1000);
    assert_eq!(sim.len(), 250);
    assert_eq!(sim.params().lx, 120.0);
}

/// The changes of [`every_parameter_changed_mid_flight`] with fewer events after each
/// (as if the list had two more), up to `top=wall` (α = 0.5, α_w = 0, walls leaning out
/// by 5°, elastic floor, 45 disks at rest). Under the earlier resting rules this reached a
/// grazing three-disk jam in flight (a disk rising past a neighbour pinched against a
/// third held by disks at rest: ~10⁷ events for 3 µs, a clock that crept past the stall
/// detector). It runs clean now; a jam like it would end as a stall with a creeping clock
/// (`resting_contacts.rs`, `a_creeping_clock_stops_a_chunked_run`).
#[test]
fn grazing_three_disk_jam_keeps_time_moving() {
    // The changes up to `top=wall`.
    changed_mid_flight(&every_change()[..15], EVENTS / 29 + 1000);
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

/// A 500-disk pile of strongly inelastic grains (α = 0.2) on an elastic floor under
/// g = 9810 mm/s², with the default guards: ten simulated seconds in a bounded number of
/// events. It settles in about 0.3 s (measured: 2e5 events); then the disks at rest cost
/// none, and only disks that still bounce on the floor (elastic: it never dissipates)
/// cost their bounces — here one, under an arch, about 500 events per second.
#[test]
fn inelastic_pile_at_rest_costs_no_events() {
    let p = SimParams {
        n: 500,
        lx: 40.0,
        ly: 60.0,
        gravity: Gravity::Fixed(9810.0),
        alpha: 0.2,
        base: BaseModel::Elastic,
        init_t: Some(1e4),
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 12).expect("valid");
    let end = sim.run(5.0, 1_000_000, &mut grainbox_core::NoSampler);
    assert_eq!(
        end,
        RunEnd::Time,
        "settling: only {} s ({:?})",
        sim.time(),
        sim.counters()
    );
    assert!(sim.resting() >= 490, "{} at rest", sim.resting());
    let before = sim.counters().total();
    let end = sim.run(10.0, 1_000_000, &mut grainbox_core::NoSampler);
    assert_eq!(end, RunEnd::Time, "{:?}", sim.counters());
    let at_rest = sim.counters().total() - before;
    // At most 4 events per disk per simulated second on average (measured: 1.03).
    assert!(
        at_rest <= 4 * 500 * 5,
        "{at_rest} events in 5 s at rest ({:?})",
        sim.counters()
    );
    eprintln!(
        "pile: {} events to 10 s, {at_rest} in the last 5 s, {} of 500 at rest",
        sim.counters().total(),
        sim.resting()
    );
    assert!(sim.validate().is_clean(), "{:?}", sim.validate());
}

/// The collapse guards off (tc = v_el = 0) with strongly inelastic grains: nothing stops
/// inelastic collapse, so the parameters are refused with a message that says so, at the
/// start and as a live change.
#[test]
fn guards_off_with_strongly_inelastic_grains_are_refused() {
    for alpha in [0.1, 0.2, 0.3] {
        let p = SimParams {
            n: 500,
            lx: 40.0,
            ly: 80.0,
            gravity: Gravity::Fixed(2000.0),
            alpha,
            tc: 0.0,
            v_el: 0.0,
            ..SimParams::default()
        };
        let err = Simulation::new(p, 13).expect_err("refused");
        assert!(err.message.contains("inelastic collapse"), "{err}");
        let mut sim = Simulation::new(SimParams { tc: 1e-5, ..p }, 13).expect("valid");
        sim.run_events(10_000);
        let hash = sim.state_hash();
        let err = sim.set(ParamKey::Tc, 0.0).expect_err("refused");
        assert!(err.message.contains("inelastic collapse"), "{err}");
        assert_eq!(sim.state_hash(), hash);
    }
}

/// Live changes under stress: every few hundred events (drawn in 100–600) a random
/// parameter — tilt, f, N up and down, α, α_w, wall angle, base model — takes a random
/// value, for 1e6 events in all; `validate()` is clean after every change and after every
/// stretch of events between two, and simulated time never stops (the stall detector
/// would say so: `validate()` reports a stall).
#[test]
fn live_changes_under_stress() {
    use grainbox_core::rng::SimRng;
    let p = SimParams {
        n: 300,
        lx: 60.0,
        ly: 120.0,
        base: BaseModel::Piston,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 14).expect("valid");
    let mut rng = SimRng::new(99);
    fn pick(rng: &mut SimRng, values: &[&'static str]) -> &'static str {
        values[rng.below(values.len())]
    }
    let (mut events, mut changes, mut refused) = (0u64, 0u32, 0u32);
    let mut slowest = f64::INFINITY;
    while events < EVENTS {
        let (key, value) = match rng.below(7) {
            0 => ("tilt", pick(&mut rng, &["0.011", "0.05", "0.13", "0.3"])),
            1 => ("freq", pick(&mut rng, &["1", "10", "25", "45", "60"])),
            2 => ("n", pick(&mut rng, &["50", "150", "300", "500", "800"])),
            3 => ("alpha", pick(&mut rng, &["0.1", "0.3", "0.6", "0.9", "1"])),
            4 => ("alpha_w", pick(&mut rng, &["0", "0.4", "0.8", "1"])),
            5 => ("wall_angle", pick(&mut rng, &["-12", "-5", "0", "8", "12"])),
            _ => ("base", pick(&mut rng, &["thermal", "piston", "elastic"])),
        };
        let before = sim.state_hash();
        match Setting::parse(key, value).and_then(|s| sim.set(s.key, s.value)) {
            Ok(()) => changes += 1,
            Err(e) => {
                // Only a change that cannot fit the disks may be refused, without effect.
                assert!(key == "n" || key == "wall_angle", "{key}={value}: {e}");
                assert_eq!(
                    sim.state_hash(),
                    before,
                    "refused {key}={value} changed the state"
                );
                refused += 1;
            }
        }
        let v = sim.validate();
        assert!(
            v.is_clean(),
            "after {key}={value} at t = {}: {v:?}",
            sim.time()
        );
        let chunk = 100 + rng.below(501) as u64;
        let (t0, c0) = (sim.time(), sim.counters().total());
        let end = sim.run(f64::INFINITY, chunk, &mut grainbox_core::NoSampler);
        events += sim.counters().total() - c0;
        let v = sim.validate();
        assert!(
            v.is_clean(),
            "{chunk} events after {key}={value}, from t = {t0}: {v:?} ({end:?})"
        );
        assert_ne!(
            end,
            RunEnd::Stalled,
            "after {key}={value}: {:?}",
            sim.stall()
        );
        if end == RunEnd::Idle {
            // All at rest on a fixed floor: a change later sets them flying again.
            assert_eq!(sim.resting(), sim.len());
        } else {
            // Time floor: on average no disk had more than one event per MIN_HOP.
            let floor = chunk as f64 * grainbox_core::effects::MIN_HOP / sim.len() as f64;
            let dt = sim.time() - t0;
            slowest = slowest.min(dt / floor);
            assert!(
                dt >= floor,
                "{chunk} events after {key}={value} advanced t = {t0} by only {dt:.3e} s"
            );
        }
    }
    eprintln!(
        "{changes} changes ({refused} refused) in {events} events, t = {} s, slowest window \
         {slowest:.1}× its floor",
        sim.time()
    );
    assert!(changes > 1000, "{changes} changes");
    // Measured: t = 74 s, the slowest window 9.8 times its floor.
    assert!(
        sim.time() > 20.0,
        "1e6 events reached only t = {} s",
        sim.time()
    );
}

/// One collapse guard off at a time (tc = 0 with v_el = 0.1 mm/s, or v_el = 0 with
/// tc = 1e-5 s) with strongly inelastic grains (α = 0.1–0.3) in a dense driven gas: the
/// other guard suffices, the run goes on, and every chunk of 1e5 events advances time by
/// at least one event per disk per tc (per `MIN_HOP` = 1e-5 s when tc = 0).
#[test]
fn one_guard_off_with_strongly_inelastic_grains_keeps_time_moving() {
    for (tc, v_el) in [(0.0, 0.1), (1e-5, 0.0)] {
        for alpha in [0.1, 0.2, 0.3] {
            let p = SimParams {
                n: 1500,
                lx: 60.0,
                ly: 120.0,
                gravity: Gravity::Fixed(2000.0),
                alpha,
                tc,
                v_el,
                ..SimParams::default()
            };
            let mut sim = Simulation::new(p, 2).expect("valid");
            eprintln!("tc = {tc}, v_el = {v_el}, alpha = {alpha}");
            run_checked(&mut sim, 300_000, 3);
        }
    }
}

/// The experiment's gas on its real base, a 45 Hz piston with α_b = 0.7: disks come to
/// rest on the piston and are left behind when it decelerates faster than gravity. A
/// disk that lands at that very instant was once held (the push, g − ω²y_p, is ±1e-9 g
/// there from the phase's round-off), released at once, landed again: a stall at
/// t = 38.5 s (seed 1) in 26 001 events at one instant. Now the piston must push by more
/// than `HOLD_PUSH`·g to hold a disk.
#[test]
fn disks_landing_on_the_piston_as_it_lets_go_keep_time_moving() {
    let p = SimParams {
        base: BaseModel::Piston,
        alpha_b: 0.7,
        ..SimParams::default()
    };
    for seed in [1, 2] {
        let mut sim = Simulation::new(p, seed).expect("valid");
        let end = sim.run(60.0, 20_000_000, &mut grainbox_core::NoSampler);
        assert_eq!(end, RunEnd::Time, "seed {seed}: {:?}", sim.stall());
        assert!(sim.validate().is_clean(), "{:?}", sim.validate());
    }
}

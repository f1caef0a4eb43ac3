//! Exact friction (linear drag in every flight, `friction_dt` = 0) against closed forms
//! written out here, its limits (γ → 0, the old time-stepped ticker as dt → 0), and the
//! hard cases with it on.

mod common;

use common::{box_gas, run_checked};
use grainbox_core::effects::LocalKind;
use grainbox_core::{BaseModel, Gravity, ParamKey, RunEnd, SimParams, Simulation};

/// One disk in a wide, tall box (elastic floor and walls, no top), gravity `g`, friction
/// `gamma` (stepped every `dt` s when `dt` > 0).
fn one_disk(g: f64, gamma: f64, dt: f64, state: (f64, f64, f64, f64)) -> Simulation {
    let p = SimParams {
        lx: 400.0,
        ly: 400.0,
        gravity: Gravity::Fixed(g),
        alpha: 1.0,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        friction: gamma,
        friction_dt: dt,
        ..SimParams::default()
    };
    Simulation::from_disks(p, 1, &[state]).expect("valid")
}

/// The textbook solution of dv/dt = −g ŷ − γ v: v∞ = −g/γ ŷ,
/// v(t) = v∞ + (v0 − v∞)·e^(−γt), r(t) = r0 + v∞·t + (v0 − v∞)·(1 − e^(−γt))/γ.
fn textbook(g: f64, gamma: f64, (x, y, vx, vy): (f64, f64, f64, f64), t: f64) -> [f64; 4] {
    let vinf = -g / gamma;
    let e = libm::exp(-gamma * t);
    [
        x + vx * (1.0 - e) / gamma,
        y + vinf * t + (vy - vinf) * (1.0 - e) / gamma,
        vx * e,
        vinf + (vy - vinf) * e,
    ]
}

/// A disk thrown across the box flies exactly the closed-form path, and meets the floor
/// when that path says (found here by bisection of the textbook formula).
#[test]
fn single_disk_flies_the_closed_form() {
    let (g, gamma) = (700.0, 1.7);
    let start = (50.0, 100.0, 120.0, 300.0);
    let mut sim = one_disk(g, gamma, 0.0, start);
    assert!(sim.effects().active().contains(&"friction"));
    // The floor contact: y(t) = σ/2.
    let (mut a, mut b) = (0.05, 5.0);
    assert!(textbook(g, gamma, start, a)[1] > 0.5 && textbook(g, gamma, start, b)[1] < 0.5);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if textbook(g, gamma, start, m)[1] > 0.5 {
            a = m
        } else {
            b = m
        }
    }
    let hit = 0.5 * (a + b);
    for t in [0.1, 0.37, hit - 1e-6] {
        sim.advance(t - sim.time());
        let (x, y, vx, vy) = sim.disk(0);
        let want = textbook(g, gamma, start, t);
        for (got, want) in [x, y, vx, vy].into_iter().zip(want) {
            assert!(
                (got - want).abs() < 1e-9 * (1.0 + want.abs()),
                "t = {t}: {got} vs {want}"
            );
        }
        assert_eq!(
            sim.counters().locals[LocalKind::Base as usize],
            0,
            "t = {t}"
        );
    }
    sim.advance(2e-6);
    assert_eq!(
        sim.counters().locals[LocalKind::Base as usize],
        1,
        "bounce at {hit} s"
    );
    // Elastic floor: the vertical velocity reversed at the contact, then the closed-form
    // flight again.
    let at_hit = textbook(g, gamma, start, hit);
    let bounced = (at_hit[0], 0.5, at_hit[2], -at_hit[3]);
    let (x, y, vx, vy) = sim.disk(0);
    let want = textbook(g, gamma, bounced, sim.time() - hit);
    for (got, want) in [x, y, vx, vy].into_iter().zip(want) {
        assert!(
            (got - want).abs() < 1e-7 * (1.0 + want.abs()),
            "{got} vs {want}"
        );
    }
}

/// A disk sliding towards a vertical wall under drag stops short of a wall it cannot
/// reach (x0 + vx/γ < wall) and hits one it can, at τ = distance/vx.
#[test]
fn drag_decides_which_walls_are_reached() {
    let gamma = 2.0;
    // No gravity: from x = 300 at 150 mm/s the disk could go 75 mm: the wall at
    // 399.5 mm is 99.5 mm away.
    let mut sim = one_disk(0.0, gamma, 0.0, (300.0, 200.0, 150.0, 0.0));
    sim.advance(20.0);
    assert_eq!(sim.counters().total(), 0, "{:?}", sim.counters());
    let (x, _, vx, _) = sim.disk(0);
    assert!((x - 375.0).abs() < 1e-9 && vx.abs() < 1e-12, "{x} {vx}");
    // At 250 mm/s it could go 125 mm: contact at τ = 99.5/250, t = −ln(1 − γτ)/γ.
    let mut sim = one_disk(0.0, gamma, 0.0, (300.0, 200.0, 250.0, 0.0));
    let t_hit = -libm::log(1.0 - gamma * 99.5 / 250.0) / gamma;
    sim.advance(t_hit - 1e-9);
    assert_eq!(sim.counters().locals[LocalKind::SideWall as usize], 0);
    sim.advance(2e-9);
    assert_eq!(sim.counters().locals[LocalKind::SideWall as usize], 1);
}

/// Two disks sliding at each other under drag meet at the root in τ, mapped back to
/// time: τ* = (d − σ)/(2v), t* = −ln(1 − γτ*)/γ; at twice the distance they stop short.
#[test]
fn pairs_meet_when_the_closed_form_says() {
    let gamma = 2.0;
    let p = SimParams {
        lx: 400.0,
        ly: 400.0,
        gravity: Gravity::Fixed(0.0),
        alpha: 1.0,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        friction: gamma,
        ..SimParams::default()
    };
    let (v, d) = (100.0, 60.0);
    let disks = [
        (200.0 - d / 2.0, 200.0, v, 0.0),
        (200.0 + d / 2.0, 200.0, -v, 0.0),
    ];
    let mut sim = Simulation::from_disks(p, 1, &disks).expect("valid");
    let t_hit = -libm::log(1.0 - gamma * (d - 1.0) / (2.0 * v)) / gamma;
    sim.advance(t_hit - 1e-9);
    assert_eq!(sim.counters().disk_disk, 0, "early: {:?}", sim.counters());
    sim.advance(2e-9);
    assert_eq!(sim.counters().disk_disk, 1, "at {t_hit} s");
    let gap = sim.disk(1).0 - sim.disk(0).0 - 1.0;
    // 1 ns after the contact, separating at about 82 mm/s.
    assert!(gap > 0.0 && gap < 2e-7, "gap {gap} mm at the contact");
    // Each disk can slide v/γ = 50 mm: from 120 mm apart they stop 20 mm apart.
    let disks = [(140.0, 200.0, v, 0.0), (260.0, 200.0, -v, 0.0)];
    let mut sim = Simulation::from_disks(p, 1, &disks).expect("valid");
    sim.advance(20.0);
    assert_eq!(sim.counters().total(), 0, "{:?}", sim.counters());
}

/// Elastic disks without gravity: collisions and walls keep the kinetic energy, and
/// drag takes it at dK/dt = −2γK, so K(t) = K(0)·e^(−2γt) exactly, collisions and all.
/// Under gravity, with everything elastic, drag alone changes the energy:
/// E(t) − E(0) = −2γ ∫K dt, with ∫K from the exact observables.
#[test]
fn a_free_gas_loses_energy_to_drag_at_the_analytic_rate() {
    let gamma = 1.5;
    let mut sim = Simulation::new(box_gas(400, 0.1, 1.0, 1e4), 3).expect("valid");
    sim.set(ParamKey::Friction, gamma).expect("valid");
    let k0 = sim.kinetic_energy();
    sim.advance(0.5);
    let ratio = sim.kinetic_energy() / k0;
    let collisions = sim.counters().disk_disk;
    assert!(collisions > 2_000, "{collisions} collisions");
    let want = libm::exp(-2.0 * gamma * 0.5);
    assert!(
        (ratio / want - 1.0).abs() < 1e-10,
        "K ratio {ratio} vs {want}"
    );
    assert_eq!(sim.counters().system, 0, "exact friction has no ticks");

    let p = SimParams {
        n: 300,
        lx: 60.0,
        ly: 200.0,
        gravity: Gravity::Fixed(1000.0),
        alpha: 1.0,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        init_t: Some(2e4),
        friction: gamma,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 4).expect("valid");
    sim.enable_observables();
    sim.reset_measurements();
    let e0 = sim.kinetic_energy() + sim.potential_energy();
    sim.advance(0.3);
    let e1 = sim.kinetic_energy() + sim.potential_energy();
    let obs = sim.observables().copied().expect("enabled");
    let lost = 2.0 * gamma * obs.kinetic_integral;
    assert!(
        ((e0 - e1) / lost - 1.0).abs() < 1e-9,
        "lost {} vs 2γ∫K = {lost}",
        e0 - e1
    );
    // The running sums agree with the disks.
    assert!((obs.kinetic / sim.kinetic_energy() - 1.0).abs() < 1e-9);
    let height: f64 = (0..sim.len()).map(|i| sim.disk(i).1).sum();
    assert!((obs.height / height - 1.0).abs() < 1e-9);
}

/// γ → 0: the trajectory of the frictionless run (a dilute gas over a few collisions per
/// disk, before chaos amplifies the difference).
#[test]
fn vanishing_drag_returns_the_frictionless_trajectory() {
    let p = SimParams {
        n: 200,
        lx: 100.0,
        ly: 200.0,
        gravity: Gravity::Fixed(1000.0),
        ..SimParams::default()
    };
    let run = |gamma: f64| {
        let mut sim = Simulation::new(
            SimParams {
                friction: gamma,
                ..p
            },
            5,
        )
        .expect("valid");
        sim.advance(0.02);
        (0..sim.len()).map(|i| sim.disk(i)).collect::<Vec<_>>()
    };
    let (free, dragged) = (run(0.0), run(1e-9));
    let worst = free
        .iter()
        .zip(&dragged)
        .map(|(a, b)| (a.0 - b.0).abs().max((a.1 - b.1).abs()))
        .fold(0.0, f64::max);
    assert!(worst > 0.0, "the drag did nothing");
    assert!(worst < 1e-6, "positions differ by {worst} mm");
}

/// The paper's time-stepped friction converges to the exact one, to first order in dt:
/// a disk bouncing on an elastic floor for 1 s, stepped at 10, 1 and 0.1 ms.
#[test]
fn stepped_friction_converges_to_the_exact_one() {
    let (g, gamma) = (2000.0, 3.0);
    let start = (100.0, 50.0, 80.0, 100.0);
    let at_one_second = |dt: f64| {
        let mut sim = one_disk(g, gamma, dt, start);
        sim.advance(1.0);
        let (x, y, _, _) = sim.disk(0);
        (x, y)
    };
    let exact = at_one_second(0.0);
    let errors: Vec<f64> = [1e-2, 1e-3, 1e-4]
        .iter()
        .map(|&dt| {
            let (x, y) = at_one_second(dt);
            ((x - exact.0).powi(2) + (y - exact.1).powi(2)).sqrt()
        })
        .collect();
    assert!(errors[0] > 1e-3, "{errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((5.0..20.0).contains(&ratio), "not first order: {errors:?}");
    }
}

/// Off costs nothing: no friction, no ticks; exact friction has no ticks either; the
/// stepped one ticks once per step.
#[test]
fn exact_friction_makes_no_ticks() {
    let mut sim = Simulation::new(
        SimParams {
            n: 300,
            ..SimParams::default()
        },
        1,
    )
    .expect("valid");
    assert!(!sim.effects().active().contains(&"friction"));
    sim.advance(2.0);
    assert_eq!(sim.counters().system, 0, "{:?}", sim.counters());
    sim.set(ParamKey::Friction, 2.0).expect("valid");
    assert!(sim.effects().active().contains(&"friction"));
    sim.advance(1.0);
    assert_eq!(sim.counters().system, 0, "{:?}", sim.counters());
    sim.set(ParamKey::FrictionDt, 1e-3).expect("valid");
    let before = sim.counters().system;
    sim.advance(1.0);
    let ticks = sim.counters().system - before;
    assert!((990..=1010).contains(&ticks), "{ticks} ticks in 1 s");
}

/// Friction on in the hard cases: a strongly inelastic pile comes to rest (and then
/// costs nothing), a piston-driven gas with leaning walls and α_w = 0 runs with time
/// moving, and friction changed mid-flight keeps `validate()` clean.
#[test]
fn hard_cases_hold_with_friction_on() {
    let pile = SimParams {
        n: 300,
        lx: 30.0,
        ly: 60.0,
        gravity: Gravity::Fixed(9810.0),
        alpha: 0.2,
        base: BaseModel::Elastic,
        init_t: Some(1e4),
        friction: 5.0,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(pile, 12).expect("valid");
    let end = sim.run(5.0, 2_000_000, &mut grainbox_core::NoSampler);
    assert_eq!(end, RunEnd::Time, "{} s, {:?}", sim.time(), sim.counters());
    assert!(sim.resting() >= 290, "{} at rest", sim.resting());
    assert!(sim.validate().is_clean(), "{:?}", sim.validate());

    let driven = SimParams {
        n: 400,
        lx: 80.0,
        ly: 150.0,
        base: BaseModel::Piston,
        wall_angle: 8.0,
        alpha_w: 0.0,
        friction: 3.0,
        ..SimParams::default()
    };
    let mut sim = Simulation::new(driven, 13).expect("valid");
    run_checked(&mut sim, 200_000, 4);
    for (key, value) in [(ParamKey::Friction, 20.0), (ParamKey::Friction, 0.5)] {
        sim.set(key, value).expect("valid");
        run_checked(&mut sim, 50_000, 2);
    }
    sim.set(ParamKey::Base, BaseModel::Thermal).expect("valid");
    sim.set(ParamKey::Alpha, 0.3).expect("valid");
    run_checked(&mut sim, 50_000, 2);
}

/// A disk riding up on a piston that decelerates faster than gravity but slower than
/// gravity plus drag (g < ω²·y_p < g + γ·v_y) is still pressed onto it by the drag: the
/// contact must see that push (and the hop guard lift the disk), not loop at one instant
/// with no push at all (it stalled the experiment on a piston with γ = 0.3 /s).
#[test]
fn drag_presses_a_disk_onto_a_decelerating_piston() {
    let p = SimParams {
        lx: 50.0,
        ly: 100.0,
        base: BaseModel::Piston,
        alpha_b: 0.7,
        friction: 50.0,
        ..SimParams::default()
    };
    let vp = p.amp * 2.0 * std::f64::consts::PI * p.freq;
    let mut sim = Simulation::from_disks(p, 1, &[(25.0, 0.5 + 1e-12, 0.0, vp)]).expect("valid");
    let end = sim.run(0.2, 10_000_000, &mut grainbox_core::NoSampler);
    assert_eq!(end, RunEnd::Time, "{:?} {:?}", sim.stall(), sim.counters());
    assert!(sim.validate().is_clean(), "{:?}", sim.validate());
}

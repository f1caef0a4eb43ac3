//! Live changes of the piston take effect as they should, and single contacts with a side
//! wall and the piston follow the restitution law exactly.

use grainbox_core::effects::LocalKind;
use grainbox_core::{BaseModel, Gravity, ParamKey, SimParams, Simulation};

/// A few disks over a piston of amplitude `amp` (mm) at `freq` (Hz) under g = 350 mm/s².
fn piston_gas(amp: f64, freq: f64) -> Simulation {
    let p = SimParams {
        n: 40,
        lx: 40.0,
        ly: 80.0,
        base: BaseModel::Piston,
        amp,
        freq,
        ..SimParams::default()
    };
    Simulation::new(p, 3).expect("valid")
}

/// The base's velocity now, mm/s (runs here stay below the first shift of the time
/// origin, so local time is global time).
fn base_velocity(sim: &Simulation) -> f64 {
    assert!(
        sim.time() < 60.0,
        "local time = global time only before the first shift"
    );
    sim.effects().base().expect("a base").velocity(sim.time())
}

/// An amplitude change 2.5 → 0.5 mm asked for while the piston is low would lift it at
/// once into the disks: the old parameters hold until it has risen into the new stroke,
/// the new ones apply within one period, the piston's height is continuous throughout,
/// and afterwards it moves within ±0.5 mm.
#[test]
fn an_amplitude_change_waits_for_the_piston() {
    let (freq, dt) = (10.0, 1e-4);
    let mut sim = piston_gas(2.5, freq);
    sim.advance(1.0);
    while sim.base_height() > -2.3 {
        sim.advance(dt);
    }
    sim.set(ParamKey::Amp, 0.5).expect("valid");
    assert_eq!(
        sim.params().amp,
        2.5,
        "the old amplitude holds while the piston is low"
    );
    let fastest = 2.5 * 2.0 * std::f64::consts::PI * freq;
    let (t0, mut h) = (sim.time(), sim.base_height());
    let mut applied = None;
    while sim.time() < t0 + 2.0 / freq {
        sim.advance(dt);
        let now = sim.base_height();
        assert!(
            (now - h).abs() <= fastest * dt * (1.0 + 1e-9),
            "the piston jumped from {h} to {now} mm at t = {}",
            sim.time()
        );
        h = now;
        if applied.is_none() && sim.params().amp == 0.5 {
            applied = Some(sim.time() - t0);
            assert!(now.abs() <= 0.5 + 1e-9, "switched at height {now} mm");
        }
        if applied.is_some() {
            assert!(now.abs() <= 0.5 + 1e-9, "height {now} mm after the change");
        }
    }
    let after = applied.expect("the new amplitude applies");
    assert!(
        after <= 1.0 / freq,
        "applied {after} s after it was asked for"
    );
}

/// A frequency change 45 → 30 Hz takes effect: over the next periods the base's speed
/// peaks at amp·2π·30 (sampled 400 times a period: to 3e-5).
#[test]
fn a_frequency_change_takes_effect() {
    let mut sim = piston_gas(1.85, 45.0);
    sim.advance(0.5);
    sim.set(ParamKey::Freq, 30.0).expect("valid");
    sim.advance(1.0 / 30.0);
    assert_eq!(sim.params().freq, 30.0);
    let period = 1.0 / 30.0;
    let mut peak: f64 = 0.0;
    for _ in 0..800 {
        sim.advance(period / 400.0);
        peak = peak.max(base_velocity(&sim).abs());
    }
    let expected = 1.85 * 2.0 * std::f64::consts::PI * 30.0;
    assert!(
        (peak / expected - 1.0).abs() < 1e-4,
        "peak base speed {peak} mm/s, expected {expected}"
    );
}

/// One disk's contacts with a side wall and the piston: the normal velocity relative to
/// the wall becomes −α times what it was, the tangential one is unchanged, to 1e-12.
#[test]
fn one_disk_bounces_off_a_side_wall_and_the_piston_by_the_law() {
    let g = 350.0;
    let p = SimParams {
        lx: 40.0,
        ly: 80.0,
        gravity: Gravity::Fixed(g),
        base: BaseModel::Piston,
        amp: 1.0,
        freq: 10.0,
        alpha_w: 0.7,
        alpha_b: 0.6,
        ..SimParams::default()
    };
    let mut sim = Simulation::from_disks(p, 1, &[(20.0, 30.0, -150.0, 40.0)]).expect("valid");
    let (mut wall, mut piston) = (0, 0);
    for _ in 0..200 {
        let (t0, (_, _, vx0, vy0)) = (sim.time(), sim.disk(0));
        let c0 = *sim.counters();
        sim.run_events(1);
        let c = *sim.counters();
        let (_, _, vx, vy) = sim.disk(0);
        let dt = sim.time() - t0;
        // Before the contact: the parabola from the last event.
        let (bx, by) = (vx0, vy0 - g * dt);
        let scale = 1e-12 * (1.0 + bx.abs() + by.abs());
        let (side, base) = (LocalKind::SideWall as usize, LocalKind::Base as usize);
        if c.locals[side] > c0.locals[side] {
            // A side wall (vertical: normal along x).
            assert!((vx + 0.7 * bx).abs() <= scale, "wall: vx {bx} → {vx}");
            assert!((vy - by).abs() <= scale, "wall: vy {by} → {vy}");
            wall += 1;
        }
        if c.locals[base] > c0.locals[base] {
            let vp = base_velocity(&sim);
            let (before, after) = (by - vp, vy - vp);
            if before < -1.0 {
                assert!(
                    (after + 0.6 * before).abs() <= scale * (1.0 + vp.abs()),
                    "piston: relative vy {before} → {after}"
                );
                assert_eq!(vx, bx, "piston: vx {bx} → {vx}");
                piston += 1;
            }
        }
    }
    assert!(
        wall >= 2 && piston >= 2,
        "{wall} wall and {piston} piston contacts checked"
    );
}

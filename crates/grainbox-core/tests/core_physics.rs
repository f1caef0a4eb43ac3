//! Exact checks a correct event-driven simulator passes (../shared/physics.md).

mod common;

use common::{Strips, box_gas};
use grainbox_core::{BaseModel, Gravity, SimParams, Simulation};

/// Everything elastic, thermal base at T0 = v0², dilute: T = T0 everywhere and
/// n(y) ∝ exp(−g y / T0).
#[test]
fn equilibrium_is_isothermal_and_barometric() {
    // v0² = 1e4 mm²/s² (v0 = 100 mm/s) and g = 100 mm/s²: scale height T0/g = 100 mm.
    let amp = 1.0;
    let freq = (2.0f64 * 1e4).sqrt() / (2.0 * std::f64::consts::PI * amp);
    let p = SimParams {
        n: 150,
        lx: 100.0,
        ly: 300.0,
        gravity: Gravity::Fixed(100.0),
        amp,
        freq,
        alpha: 1.0,
        alpha_w: 1.0,
        ..SimParams::default()
    };
    let t0 = p.v0_sq();
    assert!((t0 - 1e4).abs() < 1e-6);
    let mut sim = Simulation::new(p, 7).expect("valid");
    sim.advance(20.0);
    let mut strips = Strips::new(sim.time(), 0.05, 25.0, 12);
    let end = sim.time() + 400.0;
    sim.run(end, u64::MAX, &mut strips);
    assert!(sim.validate().is_clean());

    let (mut vx2, mut vy2, mut c) = (0.0, 0.0, 0.0);
    for k in 0..12 {
        vx2 += strips.vx2[k];
        vy2 += strips.vy2[k];
        c += strips.count[k];
    }
    let (tx, ty) = (vx2 / c / t0, vy2 / c / t0);
    assert!((tx - 1.0).abs() < 0.05, "T_x/T0 = {tx}");
    assert!((ty - 1.0).abs() < 0.05, "T_y/T0 = {ty}");
    // Temperature per strip (where there are enough samples) is uniform.
    for k in 0..8 {
        let tk = 0.5 * (strips.vx2[k] + strips.vy2[k]) / strips.count[k] / t0;
        assert!((tk - 1.0).abs() < 0.1, "strip {k}: T/T0 = {tk}");
    }
    // Barometric law: least-squares slope of ln n(y) against y equals −g/T0 = −0.01 /mm.
    let pts: Vec<(f64, f64)> = (0..12)
        .map(|k| ((k as f64 + 0.5) * 25.0, libm::log(strips.count[k])))
        .collect();
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mx, my) = (sx / m, sy / m);
    let slope = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    assert!((slope / -0.01 - 1.0).abs() < 0.08, "slope {slope} vs −0.01");
}

/// Elastic everything, no driving, gravity on: kinetic + potential energy is conserved to
/// round-off.
#[test]
fn energy_is_conserved_to_round_off() {
    let p = SimParams {
        n: 500,
        lx: 60.0,
        ly: 100.0,
        gravity: Gravity::Fixed(2000.0),
        alpha: 1.0,
        alpha_w: 1.0,
        base: BaseModel::Elastic,
        init_t: Some(1e4),
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 3).expect("valid");
    let e0 = sim.kinetic_energy() + sim.potential_energy();
    sim.run_events(1_000_000);
    let e1 = sim.kinetic_energy() + sim.potential_energy();
    assert!(sim.validate().is_clean());
    assert!(sim.counters().disk_disk > 100_000, "{:?}", sim.counters());
    let drift = ((e1 - e0) / e0).abs();
    assert!(drift < 1e-10, "relative energy drift {drift:e}");
}

/// Homogeneous cooling: T(t) = T0/(1 + t/t0)², 1/t0 = ζ(T0)/2,
/// ζ = √π (1 − α²) n σ χ √T.
#[test]
fn haff_law_of_homogeneous_cooling() {
    let (n, nu, alpha, t0_temp) = (4000, 0.05, 0.95, 1e4);
    let mut sim = Simulation::new(box_gas(n, nu, alpha, t0_temp), 11).expect("valid");
    let density = nu * 4.0 / std::f64::consts::PI;
    let chi = (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2);
    let t_start = sim.kinetic_energy() / n as f64;
    let zeta = std::f64::consts::PI.sqrt() * (1.0 - alpha * alpha) * density * chi * t_start.sqrt();
    let tau = 2.0 / zeta;
    for k in 1..=4 {
        let t = k as f64 * 0.75 * tau;
        sim.run(t, u64::MAX, &mut grainbox_core::NoSampler);
        let measured = sim.kinetic_energy() / n as f64 / t_start;
        let haff = 1.0 / (1.0 + t / tau).powi(2);
        assert!(
            (measured / haff - 1.0).abs() < 0.04,
            "t = {t:.3} s: T/T0 = {measured:.4}, Haff {haff:.4}"
        );
    }
    assert!(sim.validate().is_clean());
}

/// Enskog collision frequency per disk in 2D: ω = 2 n σ χ √(π T).
#[test]
fn enskog_collision_frequency_at_moderate_density() {
    let (n, nu, t) = (3000, 0.25, 1e4);
    let mut sim = Simulation::new(box_gas(n, nu, 1.0, t), 5).expect("valid");
    sim.run_events(200_000); // melt the lattice
    let temp = sim.kinetic_energy() / n as f64;
    let (c0, t0) = (sim.counters().disk_disk, sim.time());
    sim.run_events(1_500_000);
    let omega = 2.0 * (sim.counters().disk_disk - c0) as f64 / n as f64 / (sim.time() - t0);
    let density = nu * 4.0 / std::f64::consts::PI;
    let chi = (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2);
    let enskog = 2.0 * density * chi * (std::f64::consts::PI * temp).sqrt();
    // Walls take a little off the bulk rate (fewer partners within a diameter of them).
    assert!(
        (omega / enskog - 1.0).abs() < 0.05,
        "ω = {omega:.2}/s, Enskog {enskog:.2}/s"
    );
}

/// Momentum is exact per collision: inelastic disks in a big empty box, followed until the
/// first wall contact. In units of ε·Σ|v| (the round-off of summing the velocities), over
/// seven sets of initial velocities: each collision changes the total by at most 0.10–0.21,
/// and the total has moved by at most 0.57 after 3000–4650 collisions.
#[test]
fn momentum_is_conserved_by_every_collision() {
    let mut p = box_gas(400, 0.3, 0.5, 1e4);
    p.lx = 400.0;
    p.ly = 400.0;
    // A dense cluster in the middle of a large box.
    let mut disks = Vec::new();
    let mut rng = 12345u64;
    let mut uniform = || {
        rng = rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..20 {
        for j in 0..20 {
            let (x, y) = (190.0 + 1.05 * i as f64, 190.0 + 1.05 * j as f64);
            disks.push((x, y, 100.0 * (uniform() - 0.5), 100.0 * (uniform() - 0.5)));
        }
    }
    let mut sim = Simulation::from_disks(p, 1, &disks).expect("valid");
    let start = sim.momentum();
    let mut abs = 0.0;
    sim.for_each_disk(|_, _, vx, vy| abs += vx.abs() + vy.abs());
    let unit = f64::EPSILON * abs;
    let off = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs().max((a.1 - b.1).abs()) / unit;
    let (mut last, mut collisions) = (start, 0);
    loop {
        sim.run_events(1);
        let c = sim.counters();
        if c.local_contacts() > 0 {
            break;
        }
        let now = sim.momentum();
        let step = off(now, last);
        assert!(
            step < 0.5,
            "collision {}: momentum changed by {step:.3} ε·Σ|v|",
            c.disk_disk
        );
        (last, collisions) = (now, c.disk_disk);
    }
    assert!(
        collisions > 1000,
        "only {collisions} collisions before a wall"
    );
    let total = off(last, start);
    assert!(
        total < 2.0,
        "momentum moved by {total:.3} ε·Σ|v| over {collisions} collisions: {start:?} → {last:?}"
    );
}

/// Steady state with smooth lateral walls: the base gives, per unit time, the weight of
/// the gas plus what the top takes: the net impulse rate of the locals (base − top; the
/// smooth side walls give none) = N·g_eff.
#[test]
fn base_minus_top_impulse_balances_the_weight() {
    let p = SimParams {
        n: 300,
        lx: 60.0,
        ly: 150.0,
        gravity: Gravity::Fixed(2000.0),
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, 9).expect("valid");
    sim.advance(5.0);
    sim.reset_measurements();
    sim.advance(60.0);
    let imp = sim.impulses();
    let rate = imp.net() / imp.span;
    let weight = p.n as f64 * 2000.0;
    assert!(
        (rate / weight - 1.0).abs() < 0.02,
        "rate {rate} vs weight {weight}"
    );
}

//! Resting contacts change no physics that the fields can see: a dense layer on a piston
//! that throws it every period (Γ = 3), with disks coming to rest on the piston and in
//! the pile between throws, gives the same density and temperature fields with resting
//! contacts on and off, within their errors.

use grainbox_core::{BaseModel, RunEnd, SimParams, Simulation};
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};

/// The layer: 100 disks (5 layers) on a 10 Hz piston with Γ = 3, g_eff ≈ 350 mm/s²,
/// tc = 1e-4 s (without resting contacts a disk in the landed layer has an event per tc).
fn layer(rest: bool) -> SimParams {
    let omega = 2.0 * std::f64::consts::PI * 10.0;
    let g = SimParams::default().g_eff();
    SimParams {
        n: 100,
        lx: 20.0,
        ly: 80.0,
        tc: 1e-4,
        base: BaseModel::Piston,
        freq: 10.0,
        amp: 3.0 * g / (omega * omega),
        alpha: 0.8,
        alpha_b: 0.8,
        alpha_w: 0.8,
        rest,
        ..SimParams::default()
    }
}

/// The fields of `rest`'s layer from `seed` over `span` s after 5 s, and the most disks
/// at rest seen.
fn fields(rest: bool, seed: u64, span: f64) -> (Fields, usize) {
    let mut sim = Simulation::new(layer(rest), seed).expect("valid");
    sim.advance(5.0);
    let config = FieldConfig {
        cell: 2.0,
        ..FieldConfig::default()
    };
    let mut sampler = FieldSampler::new(&sim, config);
    let mut most = 0;
    let end = sim.time() + span;
    while sim.time() < end {
        let t = (sim.time() + 0.05).min(end);
        let run = sim.run(t, u64::MAX, &mut sampler);
        assert_ne!(run, RunEnd::Stalled, "rest = {rest}: {:?}", sim.stall());
        most = most.max(sim.resting());
    }
    (sampler.fields(), most)
}

/// Mean of z² and of z over the cells both runs measured reliably, z the difference of
/// the two over its standard error; the columns next to the side walls only if `walls`.
fn compare(
    a: &Fields,
    b: &Fields,
    walls: bool,
    value: impl Fn(&Fields) -> (&[f64], &[f64]),
) -> (f64, f64, usize) {
    let ((va, sa), (vb, sb)) = (value(a), value(b));
    let (mut z2, mut z1, mut n) = (0.0, 0.0, 0);
    for c in 0..a.nx * a.ny {
        let column = c % a.nx;
        let inner = column > 0 && column + 1 < a.nx;
        if a.reliable(c) && b.reliable(c) && (walls || inner) {
            let se = (sa[c] * sa[c] + sb[c] * sb[c]).sqrt();
            if se > 0.0 {
                let z = (va[c] - vb[c]) / se;
                z2 += z * z;
                z1 += z;
                n += 1;
            }
        }
    }
    (z2 / n as f64, z1 / n as f64, n)
}

/// The fields with and without resting contacts differ no more than two runs without them
/// from different seeds do, next to the side walls and away from them, and without a bias
/// (the mean z near 0). Measured: density χ² 0.84 (0.72 with the walls) against 0.83
/// between seeds, temperature 1.00 (0.92) against 1.39. Before the trap needed a rattle
/// (`TRAP_RATTLES`), the corners were denser with resting on (χ² 4.0 with the walls, mean
/// z −0.65 away from them).
#[test]
fn resting_contacts_on_or_off_give_the_same_fields() {
    let (on, resting) = fields(true, 1, 30.0);
    let (off, none) = fields(false, 1, 30.0);
    let (other, _) = fields(false, 2, 30.0);
    assert_eq!(none, 0, "no disk rests with rest = off");
    assert!(
        resting >= 2,
        "only {resting} disks ever at rest: nothing compared"
    );
    type Pick = fn(&Fields) -> (&[f64], &[f64]);
    let quantities: [(&str, Pick); 2] = [
        ("density", |f| (&f.nu, &f.stderr_nu)),
        ("temperature", |f| (&f.temperature, &f.stderr_t)),
    ];
    for (name, pick) in quantities {
        for walls in [false, true] {
            let (z2, z1, n) = compare(&on, &off, walls, pick);
            let (seeds, _, _) = compare(&off, &other, walls, pick);
            eprintln!(
                "{name} (walls {walls}): on/off χ² {z2:.2}, mean z {z1:.2} over {n} cells; \
                 two seeds off: χ² {seeds:.2} (up to {resting} at rest)"
            );
            assert!(n >= 20, "{name}: {n} cells");
            assert!(
                z2 < 1.5 * seeds + 0.5 && z1.abs() < 0.5,
                "{name} (walls {walls}) differs: χ² {z2} against {seeds} between seeds, mean z {z1}"
            );
        }
    }
}

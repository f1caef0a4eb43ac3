//! Resting contacts change no physics that the fields can see: a dense layer on a piston
//! that throws it every period (Γ ≈ 4), with disks coming to rest on the piston and in
//! the pile between throws, gives the same density and temperature fields with resting
//! contacts on and off, within their errors.

use grainbox_core::{BaseModel, NoSampler, SimParams, Simulation};
use grainbox_measure::fields::{FieldConfig, FieldSampler, Fields};

/// The layer: 240 disks (8 layers) on a 10 Hz piston with Γ = 4, g_eff ≈ 350 mm/s².
fn layer(rest: bool) -> SimParams {
    let omega = 2.0 * std::f64::consts::PI * 10.0;
    let g = SimParams::default().g_eff();
    SimParams {
        n: 240,
        lx: 30.0,
        ly: 80.0,
        base: BaseModel::Piston,
        freq: 10.0,
        amp: 4.0 * g / (omega * omega),
        alpha: 0.8,
        alpha_b: 0.8,
        alpha_w: 0.8,
        rest,
        ..SimParams::default()
    }
}

/// The fields of `rest`'s layer over `span` s after 5 s, and the most disks at rest seen.
fn fields(rest: bool, span: f64) -> (Fields, usize) {
    let mut sim = Simulation::new(layer(rest), 7).expect("valid");
    sim.advance(5.0);
    let config = FieldConfig {
        cell: 3.0,
        ..FieldConfig::default()
    };
    let mut sampler = FieldSampler::new(&sim, config);
    let mut most = 0;
    let end = sim.time() + span;
    while sim.time() < end {
        let t = (sim.time() + 0.05).min(end);
        sim.run(t, u64::MAX, &mut sampler);
        most = most.max(sim.resting());
    }
    let _ = NoSampler;
    (sampler.fields(), most)
}

/// Mean of z² and of z over the cells both runs measured reliably, z the difference of
/// the two over its standard error.
fn compare(a: &Fields, b: &Fields, value: impl Fn(&Fields) -> (&[f64], &[f64])) -> (f64, f64, usize) {
    let ((va, sa), (vb, sb)) = (value(a), value(b));
    let (mut z2, mut z1, mut n) = (0.0, 0.0, 0);
    for c in 0..a.nx * a.ny {
        if a.reliable(c) && b.reliable(c) {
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

#[test]
fn resting_contacts_on_or_off_give_the_same_fields() {
    let (on, resting) = fields(true, 40.0);
    let (off, none) = fields(false, 40.0);
    assert_eq!(none, 0, "no disk rests with rest = off");
    assert!(resting >= 24, "only {resting} disks ever at rest: nothing compared");
    let (z2, z1, n) = compare(&on, &off, |f| (&f.nu, &f.stderr_nu));
    eprintln!("density: χ² {z2:.2}, mean z {z1:.2} over {n} cells (up to {resting} at rest)");
    assert!(n >= 20, "{n} cells");
    assert!(z2 < 2.0 && z1.abs() < 0.6, "density differs: χ² {z2}, mean z {z1}");
    let (z2, z1, n) = compare(&on, &off, |f| (&f.temperature, &f.stderr_t));
    eprintln!("temperature: χ² {z2:.2}, mean z {z1:.2} over {n} cells");
    assert!(z2 < 2.0 && z1.abs() < 0.6, "temperature differs: χ² {z2}, mean z {z1}");
}

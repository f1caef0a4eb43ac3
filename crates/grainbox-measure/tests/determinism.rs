//! The measurement is as deterministic as the core: the fields of a run and the time the
//! relaxation criterion calls it settled are bit-identical natively and on wasm32 (this
//! file also runs under `wasm-bindgen-test` in node; see scripts/test), so the page and a
//! headless snapshot of the same seed show the same picture.

use grainbox_core::{Gravity, SimParams, Simulation};
use grainbox_measure::fields::FieldConfig;
use grainbox_measure::relaxation::{RelaxState, RelaxedFields};

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

/// FNV-1a over 64-bit words.
fn fnv(hash: u64, word: u64) -> u64 {
    word.to_le_bytes().iter().fold(hash, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A small convecting gas (300 disks on the thermal base between dissipative walls) from
/// `seed`, measured for 12 simulated s: the hash of every field value and its error
/// (their bits), and the settled time's bits (0 while still settling).
fn measured_run(seed: u64) -> (u64, RelaxState) {
    let p = SimParams {
        n: 300,
        lx: 60.0,
        ly: 120.0,
        gravity: Gravity::Fixed(1500.0),
        ..SimParams::default()
    };
    let mut sim = Simulation::new(p, seed).expect("valid");
    let config = FieldConfig {
        cell: 6.0,
        ..FieldConfig::default()
    };
    let mut sampler = RelaxedFields::new(&sim, config);
    sim.run(12.0, u64::MAX, &mut sampler);
    let f = sampler.fields();
    let mut h = 0xcbf2_9ce4_8422_2325;
    for column in [
        &f.nu,
        &f.ux,
        &f.uy,
        &f.temperature,
        &f.samples,
        &f.stderr_t,
        &f.stderr_u,
    ] {
        for v in column.iter() {
            h = fnv(h, v.to_bits());
        }
    }
    let state = sampler.state();
    let at = match state {
        RelaxState::Settled { at } | RelaxState::GaveUp { at } => at,
        RelaxState::Settling => 0.0,
    };
    (fnv(h, at.to_bits()), state)
}

/// The golden hash of `measured_run(7)`: equal on every platform. It changes when a
/// trajectory or the measurement changes in its last bits; `git log -p` on this line has
/// each change and its reason.
const GOLDEN_FIELDS: u64 = 0x5e64_2d0c_7687_e621;

#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
#[cfg_attr(not(target_arch = "wasm32"), test)]
fn fields_and_settled_time_match_on_every_platform() {
    let (hash, state) = measured_run(7);
    assert!(
        matches!(state, RelaxState::Settled { .. }),
        "the gas settles within the run: {state:?}"
    );
    assert_eq!(hash, GOLDEN_FIELDS, "got {hash:#018x}");
}

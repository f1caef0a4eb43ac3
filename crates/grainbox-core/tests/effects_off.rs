//! "An effect that is off costs nothing", checked without a clock: in every built-in
//! scene (and the first members of its sweep), each effect the scene has off leaves no
//! trace. It is missing from [`Effects`] (so the event loop has nothing to evaluate for
//! it), it adds no event to the counters, and the knobs that would tune it change
//! nothing at all: the events, their counts and the trajectory are bit-identical
//! whatever they are set to. An off effect that still evaluated something on its knobs
//! (a friction tick, a piston phase, a collapse guard's test) would show up here.

mod common;

use common::every_scene;
use grainbox_core::effects::{Base, Effects};
use grainbox_core::{BaseModel, EventCounters, NoSampler, SimParams, Simulation};

/// Events each run takes: a few simulated seconds of every scene.
const EVENTS: u64 = 100_000;

/// What a run of `p` from seed 1 did: its event counts, its state's hash, its time.
fn run(p: SimParams) -> (EventCounters, u64, f64) {
    let mut sim = Simulation::new(p, 1).expect("a valid scene");
    sim.run(f64::INFINITY, EVENTS, &mut NoSampler);
    (*sim.counters(), sim.state_hash(), sim.time())
}

fn effects(p: &SimParams) -> Effects {
    *Simulation::new(*p, 1).expect("a valid scene").effects()
}

/// Requires `changed` (the scene `name` with an off effect's knobs moved) to run exactly
/// as `p` does.
fn same_run(name: &str, what: &str, p: SimParams, changed: SimParams) {
    let (a, b) = (run(p), run(changed));
    assert_eq!(
        a, b,
        "{name}: {what} changed the run of an effect that is off"
    );
}

/// Every effect a scene has off is missing from its effects' list, and every one it has
/// on is there: restitutions of 1 are elastic (no coefficient to look up, no guard to
/// consult), straight walls are not tilted, an open top has no wall, γ = 0 has no
/// friction.
#[test]
fn the_effects_listed_are_the_ones_the_parameters_turn_on() {
    use grainbox_core::TopModel;
    for (name, p) in every_scene() {
        let active = effects(&p).active();
        for (effect, on) in [
            ("disk-disk-inelasticity", p.alpha < 1.0),
            ("side-wall-inelasticity", p.alpha_w < 1.0),
            ("tilted-walls", p.wall_angle != 0.0),
            ("thermal-base", p.base == BaseModel::Thermal),
            ("piston-base", p.base == BaseModel::Piston),
            ("top-wall", p.top == TopModel::Wall),
            ("friction", p.friction > 0.0),
        ] {
            assert_eq!(
                active.contains(&effect),
                on,
                "{name}: {effect} in {active:?}"
            );
        }
    }
}

/// Without friction (γ = 0) there is no friction effect, flights have no drag, no
/// friction tick is an event, and its time step (the time-stepped dynamics' dt)
/// changes nothing.
#[test]
fn friction_off_has_no_drag_no_ticks_and_ignores_its_step() {
    let mut checked = 0;
    for (name, p) in every_scene().into_iter().filter(|(_, p)| p.friction == 0.0) {
        let e = effects(&p);
        assert!(e.friction.is_none(), "{name}: {:?}", e.friction);
        assert_eq!(e.flight().gamma, 0.0, "{name}");
        assert!(
            !e.active().contains(&"friction"),
            "{name}: {:?}",
            e.active()
        );
        let (counters, _, _) = run(p);
        assert_eq!(counters.system, 0, "{name}: system events {counters:?}");
        for dt in [1e-4, 1e-2] {
            same_run(
                &name,
                &format!("friction_dt = {dt}"),
                p,
                SimParams {
                    friction_dt: dt,
                    ..p
                },
            );
        }
        checked += 1;
    }
    assert!(checked >= 10, "{checked} scenes without friction");
}

/// A thermal base is no piston: no piston in the effects, and the piston's own knob
/// (its restitution α_b) changes nothing; the drive enters only through v0 = 2π·f·A, so
/// twice the frequency at half the amplitude runs bit for bit the same.
#[test]
fn a_thermal_base_has_no_piston_and_ignores_its_knobs() {
    let mut checked = 0;
    for (name, p) in every_scene()
        .into_iter()
        .filter(|(_, p)| p.base == BaseModel::Thermal)
    {
        let e = effects(&p);
        assert!(
            !matches!(e.base(), Some(Base::Piston(_))),
            "{name}: {:?}",
            e.base()
        );
        assert!(
            !e.active().contains(&"piston-base"),
            "{name}: {:?}",
            e.active()
        );
        same_run(&name, "alpha_b = 0.5", p, SimParams { alpha_b: 0.5, ..p });
        let same_v0 = SimParams {
            freq: 2.0 * p.freq,
            amp: 0.5 * p.amp,
            ..p
        };
        same_run(&name, "2f and A/2", p, same_v0);
        checked += 1;
    }
    assert!(checked >= 10, "{checked} scenes with a thermal base");
}

/// With nothing dissipative (α = α_w = 1, no dissipative piston) nothing can collapse:
/// no disk ever comes to rest, and the elastic-velocity threshold v_el, which only
/// dissipative contacts consult, changes nothing even far above the disks' speeds near
/// the base. (The guards' tc stays on: the thermal wall's floor speed is the speed of a
/// hop lasting tc, in any scene.)
#[test]
fn nothing_dissipative_nothing_resting_and_no_elastic_threshold() {
    let mut checked = 0;
    for (name, p) in every_scene().into_iter().filter(|(_, p)| !p.dissipative()) {
        for v_el in [0.0, 100.0] {
            let changed = SimParams { v_el, ..p };
            let mut sim = Simulation::new(changed, 1).expect("a valid scene");
            for _ in 0..10 {
                sim.run(f64::INFINITY, EVENTS / 10, &mut NoSampler);
                assert_eq!(
                    sim.resting(),
                    0,
                    "{name}, v_el = {v_el}: resting disks at t = {}",
                    sim.time()
                );
            }
            same_run(&name, &format!("v_el = {v_el}"), p, changed);
        }
        checked += 1;
    }
    assert!(checked >= 1, "no scene with nothing dissipative");
}

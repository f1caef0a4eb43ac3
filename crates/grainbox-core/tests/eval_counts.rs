//! "An effect that is off costs nothing", counted: with the feature `eval-counts` the core
//! counts what each effect evaluates (guard consultations, leaning-wall and piston and
//! top-wall searches, thermal draws, drag factors, friction ticks, resting checks:
//! `grainbox_core::evals`). In every built-in scene (and the first members of its sweep)
//! and in the experiment with each effect switched on alone, every effect that is off
//! evaluates nothing, and every one that is on evaluates something (so each counter can
//! fail). scripts/test runs it: `cargo test -p grainbox-core --features eval-counts --test
//! eval_counts`.
#![cfg(feature = "eval-counts")]

mod common;

use common::every_scene;
use grainbox_core::evals::{self, Eval};
use grainbox_core::{BaseModel, NoSampler, SimParams, Simulation, TopModel, scenes};

/// Events each run takes.
const EVENTS: u64 = 50_000;

/// Whether the parameters `p` turn on what `e` counts.
fn on(e: Eval, p: &SimParams) -> bool {
    match e {
        Eval::DiskRestitution => p.alpha < 1.0,
        Eval::WallRestitution => p.alpha_w < 1.0,
        Eval::TiltedWall => p.wall_angle != 0.0,
        Eval::ThermalDraw => p.base == BaseModel::Thermal,
        Eval::PistonSearch => p.base == BaseModel::Piston,
        Eval::TopWall => p.top == TopModel::Wall,
        Eval::Drag => p.friction > 0.0 && p.friction_dt == 0.0,
        Eval::FrictionTick => p.friction > 0.0 && p.friction_dt > 0.0,
        Eval::Resting => {
            p.rest && p.g_eff() > 0.0 && (p.base != BaseModel::Thermal || p.wall_angle != 0.0)
        }
    }
}

/// The experiment with each effect switched on (or off) alone.
fn one_effect_each() -> Vec<(String, SimParams)> {
    let base = scenes::find("experiment").expect("a built-in scene").params;
    type Change = fn(&mut SimParams);
    let variants: [(&str, Change); 8] = [
        ("elastic everything", |p| {
            p.alpha = 1.0;
            p.alpha_w = 1.0;
        }),
        ("exact friction", |p| p.friction = 2.0),
        ("stepped friction", |p| {
            p.friction = 2.0;
            p.friction_dt = 1e-3;
        }),
        ("top wall", |p| p.top = TopModel::Wall),
        ("open top", |p| p.top = TopModel::Open),
        ("piston", |p| p.base = BaseModel::Piston),
        ("elastic floor", |p| p.base = BaseModel::Elastic),
        ("leaning walls, rest off", |p| {
            p.wall_angle = 5.0;
            p.rest = false;
        }),
    ];
    variants
        .iter()
        .map(|(name, change)| {
            let mut p = base;
            change(&mut p);
            (format!("experiment, {name}"), p)
        })
        .collect()
}

#[test]
fn an_effect_that_is_off_evaluates_nothing() {
    let mut seen_on = [false; 9];
    for (name, p) in every_scene().into_iter().chain(one_effect_each()) {
        let mut sim = Simulation::new(p, 1).expect("a valid scene");
        evals::reset();
        sim.run(f64::INFINITY, EVENTS, &mut NoSampler);
        let counts = evals::counts();
        for (k, &e) in Eval::ALL.iter().enumerate() {
            if on(e, &p) {
                seen_on[k] |= counts[k] > 0;
            } else {
                assert_eq!(
                    counts[k], 0,
                    "{name}: {e:?} is off but evaluated {} times",
                    counts[k]
                );
            }
        }
    }
    for (k, e) in Eval::ALL.iter().enumerate() {
        assert!(
            seen_on[k],
            "{e:?} counted nothing in any scene that has it on"
        );
    }
}

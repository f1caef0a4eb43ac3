//! The lesson says only what the simulation shows: every step, opened in the app's own
//! session (its scene, changes and seed), is run until its picture is ready and then
//! averaged for the step's `averaging` seconds, and each claim of its caption is checked
//! on those fields with the measurement crate (`grainbox::app::lesson::Claim::check`).
//! One test per step (a step that compares with an earlier one runs that one too).

use grainbox::app::lesson::{Claim, STEPS};
use grainbox::app::session::Session;
use grainbox::app::state::Settings;
use grainbox_measure::analysis::Convection;
use grainbox_measure::fields::Fields;

/// Opens step `k` as the app does and returns its fields and analysis once it has
/// averaged for the step's time, and the simulated time then.
fn converged(k: usize) -> (Fields, Convection, f64) {
    let mut session = Session::new(Settings::default());
    session.lesson_step(k);
    assert_eq!(session.settings.lesson, Some(k));
    session.run_until_picture(300.0).expect("no stall");
    let step = &STEPS[k];
    loop {
        let snap = session.a.measure.snapshot().expect("a picture");
        if snap.fields.span >= step.averaging {
            break;
        }
        let t = session.a.sim.time() + step.averaging - snap.fields.span + 0.1;
        session.a.advance_to(t);
        session.refresh_measurements(true);
    }
    let snap = session.a.measure.snapshot().expect("a picture");
    let (fields, c) = (snap.fields.clone(), snap.convection.clone());
    (fields, c, session.a.sim.time())
}

/// Checks every claim of step `k` (0-based) on its converged fields; the analyses of
/// the steps it compares with are computed too.
fn check_step(k: usize) {
    let step = &STEPS[k];
    let mut earlier: Vec<Option<Convection>> = vec![None; k];
    for claim in step.claims {
        if let Claim::NarrowerThan(j) = *claim
            && earlier[j].is_none()
        {
            earlier[j] = Some(converged(j).1);
        }
    }
    let (fields, c, t) = converged(k);
    eprintln!(
        "step {} ({}): t = {t:.0} s, {} rolls at {:?}, sides {}/{}, width {:.1} ± {:.1} mm, \
         intensity {:.1} ± {:.1} mm/s, symmetry {:.2}",
        k + 1,
        step.title,
        c.cells,
        c.roll_centres,
        c.side_flow_left.as_str(),
        c.side_flow_right.as_str(),
        c.cell_width,
        c.cell_width_err,
        c.intensity,
        c.intensity_err,
        c.symmetry
    );
    let failures: Vec<String> = step
        .claims
        .iter()
        .filter_map(|claim| claim.check(&fields, &c, &earlier).err())
        .collect();
    assert!(
        failures.is_empty(),
        "step {} ({}) does not show what its caption says:\n{}",
        k + 1,
        step.title,
        failures.join("\n")
    );
}

#[test]
fn the_lesson_has_a_test_for_each_of_its_steps() {
    assert_eq!(STEPS.len(), 6, "add or remove a test below");
}

#[test]
fn step_1_bouncy_walls_show_no_rolls() {
    check_step(0);
}

#[test]
fn step_2_soft_walls_make_two_rolls_sinking_at_the_walls() {
    check_step(1);
}

#[test]
fn step_3_the_walls_are_colder_and_denser() {
    check_step(2);
}

#[test]
fn step_4_soft_walls_alone_suffice() {
    check_step(3);
}

#[test]
fn step_5_stronger_gravity_narrows_the_rolls() {
    check_step(4);
}

#[test]
fn step_6_leaning_walls_make_one_roll() {
    check_step(5);
}

//! The lesson says only what the simulation shows: every step, opened in the app's own
//! session (its scene, changes and seed), is run until its picture is ready and then
//! averaged for the step's `averaging` seconds, and each claim of its caption is checked
//! on those fields with the measurement crate (`grainbox::app::lesson::Claim::check`).

use grainbox::app::lesson::STEPS;
use grainbox::app::session::Session;
use grainbox::app::state::Settings;
use grainbox_measure::analysis::Convection;

/// Opens step `k` as the app does and returns its fields and analysis once it has
/// averaged for the step's time.
fn converged(k: usize) -> (grainbox_measure::fields::Fields, Convection, f64) {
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

#[test]
fn every_lesson_step_shows_what_its_caption_says() {
    let mut analyses: Vec<Convection> = Vec::new();
    let mut failures = Vec::new();
    for (k, step) in STEPS.iter().enumerate() {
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
        for claim in step.claims {
            if let Err(e) = claim.check(&fields, &c, &analyses) {
                failures.push(format!("step {} ({}): {e}", k + 1, step.title));
            }
        }
        analyses.push(c);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

//! The price table against today's code: the committed `prices_table.rs` is checked
//! elsewhere against its renderer and the docs; here one cheap row of it, the `quick`
//! preset's, is measured again as the bench measures it (the same scene, seeds, averaging
//! times, samplers and references; none of the other rows' runs) and must agree with the
//! table within the errors it states. With unchanged trajectories the numbers come out
//! the same to the table's four digits; a change of the physics that moves them by more
//! than their errors fails here, until the table is measured again
//! (`grainbox bench accuracy --prices src/app/accuracy/prices_table.rs`).
//!
//! Ignored under plain `cargo test` (about 50 CPU s); `scripts/test` runs it in its step
//! of long tests.

use rayon::prelude::*;

use super::runs::{self, Done, Job};
use super::{AVERAGING, FINE, REFERENCE, REFERENCE_DT, REFERENCE_SEEDS, TIMING, field, set};
use crate::app::accuracy::Preset;
use crate::cli::progress::Progress;
use grainbox_core::ParamKey;
use grainbox_measure::bias::{Part, split};
use grainbox_measure::fields::Fields;

/// How many standard errors a re-measured figure may be from the table's.
const Z: f64 = 3.0;

/// bias² of a table row and its standard error, back from its bias b and one-sigma upper
/// error e (`Part::bias_err`: e = √(b² + σ) − b).
fn table_bias2(bias: f64, err: f64) -> (f64, f64) {
    let b = bias.max(0.0);
    (b * b, (b + err).powi(2) - b * b)
}

/// Whether `today` is within [`Z`] combined standard errors of `table`; the message.
fn agrees(what: &str, (table, table_err): (f64, f64), (today, today_err): (f64, f64)) -> String {
    let sigma = table_err.hypot(today_err);
    let ok = (today - table).abs() <= Z * sigma;
    let line = format!(
        "{what}: table {table:.5} ± {table_err:.5}, today {today:.5} ± {today_err:.5} \
         ({:.1} σ)",
        (today - table).abs() / sigma
    );
    if ok { line } else { format!("FAILS {line}") }
}

#[test]
#[ignore = "long: the quick preset's prices measured again (about 50 CPU s; scripts/test runs it)"]
fn the_quick_presets_prices_still_hold() {
    let preset = Preset::QuickLook;
    let row = preset.price();
    assert_eq!(row.preset, preset.name());
    // As `grainbox bench accuracy` with its defaults: the experiment scene, seeds 1–6,
    // references 1001–1006 of the exact model.
    let scene = grainbox_core::scenes::find("experiment")
        .expect("scene")
        .params;
    let exact = set(
        set(scene, ParamKey::Tc, 0.0).expect("tc"),
        ParamKey::VEl,
        0.0,
    )
    .expect("v_el");
    let k = preset.knobs();
    let cells = field(k.cell, k.dt);
    assert_eq!((cells.cell, cells.dt), (row.cell, row.dt));
    let job = |params, seed, time, fields, timing| Job {
        params,
        seed,
        time,
        fields,
        snapshots: vec![],
        timing,
    };
    let mut jobs = Vec::new();
    for i in 0..6 {
        let fine = field(FINE.0, FINE.1);
        let own = field(k.cell, REFERENCE_DT);
        jobs.push(job(
            exact,
            1 + REFERENCE_SEEDS + i,
            REFERENCE,
            vec![fine, own],
            false,
        ));
    }
    for i in 0..6 {
        jobs.push(job(scene, 1 + i, AVERAGING, vec![cells], false));
    }
    jobs.push(job(scene, 1, TIMING, vec![cells], true));
    let progress = Progress::hidden();
    let done: Vec<Done> = jobs
        .par_iter()
        .map(|j| runs::run(j, &progress).expect("a run"))
        .collect();
    let maps = |from: std::ops::Range<usize>, sampler: usize| -> Vec<Fields> {
        done[from]
            .iter()
            .map(|d| d.maps[sampler].fields.clone())
            .collect()
    };
    let runs = maps(6..12, 0);
    let own: Part = split(&runs, &maps(0..6, 1)).combined;
    let fine: Part = split(&runs, &maps(0..6, 0)).combined;
    let timing = &done[12];
    let cost = timing.cost / timing.job.time;

    // The deterministic figures, within their errors. The table states bias_err for the
    // bias on the preset's own cells; its resolution and noise carry today's errors (the
    // same runs' jackknife: the docs quote them, e.g. 17.5 ± 0.2 %), counted twice.
    let noise_table = (row.noise_t / row.time).sqrt();
    let lines = [
        agrees(
            "bias² on its own cells",
            table_bias2(row.bias, row.bias_err),
            (own.bias2, own.bias2_err),
        ),
        agrees(
            "bias against the exact fields (resolution)",
            (row.resolution, fine.bias_err()),
            (fine.bias(), fine.bias_err()),
        ),
        agrees(
            "noise of one run after 40 s",
            (noise_table, own.noise_err()),
            (own.noise(), own.noise_err()),
        ),
    ];
    println!("the quick preset, today against prices_table.rs:");
    for l in &lines {
        println!("  {l}");
    }
    // The stated error itself: today's jackknife within a factor 2 of the table's.
    let err_ratio = own.bias_err() / row.bias_err;
    println!(
        "  bias error: table {:.5}, today {:.5} (× {err_ratio:.2})",
        row.bias_err,
        own.bias_err()
    );
    // Cost: the table holds CPU seconds per simulated second (no event or instruction
    // count), so only loosely: within a factor 3 either way (scripts/instructions guards
    // the event loop's instructions exactly).
    println!(
        "  CPU s per simulated s: table {:.4}, today {cost:.4} (× {:.2})",
        row.cost,
        cost / row.cost
    );
    let failed: Vec<&String> = lines.iter().filter(|l| l.starts_with("FAILS")).collect();
    assert!(
        failed.is_empty(),
        "the price table no longer holds for today's code (measure it again: grainbox bench \
         accuracy --prices src/app/accuracy/prices_table.rs):\n{failed:#?}"
    );
    assert!(
        (0.5..2.0).contains(&err_ratio),
        "the bias's error moved: table {}, today {}",
        row.bias_err,
        own.bias_err()
    );
    assert!(
        (row.cost / 3.0..row.cost * 3.0).contains(&cost),
        "cost {cost} CPU s per simulated s, the table says {}",
        row.cost
    );
}

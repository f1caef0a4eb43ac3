//! `grainbox bench picture`: the time to picture, natively, through the app's own code.
//!
//! The time to picture is the wall time from opening (or from a change) until the
//! density-weighted correlation of A's flow with the converged flow of the same
//! parameters reaches [`TARGET_CORRELATION`]; for a change that kills the convection,
//! until the intensity is within [`INTENSITY_SIGMA`] of its own standard errors of the
//! converged intensity. The converged flows ("references") come from long runs of an
//! independent seed; they are written to `DIR/reference-<case>.json` for the browser's
//! run of the same benchmark (`tests/browser/picture.bench.mjs`).
//!
//! Each case drives a real [`GrainboxApp`] frame by frame in a headless egui context:
//! the whole UI is laid out and tessellated every frame (what the page's main thread
//! does, less the GPU's own work), frames start on a 60 Hz clock as a display's would,
//! and the session paces itself as in the browser. A change is made once the opening
//! picture is ready (converged untimed, first), at a frame boundary, as a slider would.
//! Also printed: the core's top speed on the settled scene ([`core_speed`]), the same
//! measurement as `window.grainbox.bench(seconds)` in the page.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;
use rayon::prelude::*;

use super::CliError;
use crate::GrainboxApp;
use crate::app::measure::Phase;
use crate::app::reference::Reference;
use crate::app::session::Session;
use crate::app::speed::core_speed;
use crate::app::state::{Settings, scene_params};
use grainbox_core::{ParamKey, ParamValue, Setting, SimParams, Simulation};
use grainbox_measure::analysis::convection;
use grainbox_measure::fields::FieldConfig;
use grainbox_measure::picture::velocity_correlation;
use grainbox_measure::relaxation::RelaxedFields;

/// The correlation at which the picture is there.
pub const TARGET_CORRELATION: f64 = 0.9;
/// A vanishing flow is there when its intensity is within this many standard errors of
/// the converged intensity.
pub const INTENSITY_SIGMA: f64 = 2.0;
/// The frame clock of the emulated display, s (60 Hz).
pub const FRAME: f64 = 1.0 / 60.0;

/// Flags of `grainbox bench picture`.
#[derive(Args, Debug)]
pub struct PictureArgs {
    /// Simulated seconds each reference averages (after it has settled).
    #[arg(long, default_value_t = 300.0, value_parser = crate::cli::args::positive)]
    pub reference_time: f64,
    /// Seed of the app's runs (the references use 1000 + this).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Longest wall time a case may take before it counts as not reached, s.
    #[arg(long, default_value_t = 60.0, value_parser = crate::cli::args::positive)]
    pub timeout: f64,
    /// Wall seconds of the core-speed measurement.
    #[arg(long, default_value_t = 3.0, value_parser = crate::cli::args::positive)]
    pub speed_seconds: f64,
    /// Output directory: picture.csv and the references.
    #[arg(long, default_value = "target/bench-picture")]
    pub out: PathBuf,
}

/// What a case waits for.
#[derive(Clone, Copy, Debug)]
enum Criterion {
    /// The flow's correlation with the reference reaches [`TARGET_CORRELATION`].
    Correlation,
    /// The intensity comes within [`INTENSITY_SIGMA`] standard errors of the
    /// reference's.
    Intensity,
}

/// One case of the table.
struct Case {
    name: &'static str,
    /// Parameters to open with over the experiment scene.
    open: &'static [Setting],
    /// The change made once the opening picture is ready (none: time the opening).
    change: Option<Setting>,
    criterion: Criterion,
}

/// `key` set to the number `v`.
const fn number(key: ParamKey, v: f64) -> Setting {
    Setting {
        key,
        value: ParamValue::Number(v),
    }
}

const CASES: [Case; 4] = [
    Case {
        name: "opening experiment",
        open: &[],
        change: None,
        criterion: Criterion::Correlation,
    },
    Case {
        name: "alpha_w 0.7 -> 1.0",
        open: &[],
        change: Some(number(ParamKey::AlphaW, 1.0)),
        criterion: Criterion::Intensity,
    },
    Case {
        name: "alpha_w 1.0 -> 0.7",
        open: &[number(ParamKey::AlphaW, 1.0)],
        change: Some(number(ParamKey::AlphaW, 0.7)),
        criterion: Criterion::Correlation,
    },
    Case {
        name: "tilt 0.05 -> 0.12",
        open: &[],
        change: Some(number(ParamKey::Tilt, 0.12)),
        criterion: Criterion::Correlation,
    },
];

impl Case {
    /// The parameters the picture converges to (after the change).
    fn final_params(&self) -> Result<SimParams, CliError> {
        let mut p = self.open_params()?;
        if let Some(s) = self.change {
            p.apply(s).map_err(|e| CliError::BadInput(e.to_string()))?;
        }
        Ok(p)
    }

    fn open_params(&self) -> Result<SimParams, CliError> {
        let mut p = scene_params("experiment").unwrap_or_default();
        for s in self.open {
            p.apply(*s).map_err(|e| CliError::BadInput(e.to_string()))?;
        }
        Ok(p)
    }

    /// File-name form of the case's reference.
    fn slug(&self) -> String {
        self.name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
            .collect::<String>()
            .split('-')
            .filter(|s| !s.is_empty())
            .collect::<Vec<_>>()
            .join("-")
    }
}

/// A converged flow of `p`: settled, then averaged `time` simulated seconds.
fn reference(name: &str, p: SimParams, seed: u64, time: f64) -> Result<Reference, CliError> {
    let mut sim = Simulation::new(p, seed).map_err(|e| CliError::BadInput(e.to_string()))?;
    let mut sampler = RelaxedFields::new(&sim, FieldConfig::default());
    while !sampler.state().is_done() {
        let t = sim.time() + 1.0;
        sim.run(t, u64::MAX, &mut sampler);
    }
    let t = sim.time() + time;
    sim.run(t, u64::MAX, &mut sampler);
    let fields = sampler.fields();
    let c = convection(&fields, sim.geometry());
    Ok(Reference::new(name, &fields, &c))
}

/// What one timed case found.
struct Timing {
    /// Wall s from the start (or change) to the picture; None: not within the timeout.
    picture: Option<f64>,
    /// Wall s to the end of settling, and to the app's own "converged".
    settled: Option<f64>,
    converged: Option<f64>,
    /// Simulated s from the start (or change) to the picture.
    sim_time: Option<f64>,
    /// Frames drawn until the picture, and their mean rate, 1/s.
    frames: u32,
    fps: f64,
}

/// Draws frames of `app` on a 60 Hz clock until `done(session)` holds or `timeout` wall
/// seconds pass.
fn drive(
    app: &mut GrainboxApp,
    ctx: &egui::Context,
    timeout: f64,
    mut done: impl FnMut(&Session) -> bool,
) -> Timing {
    let start = Instant::now();
    let t0 = app.session().a.sim.time();
    let mut t = Timing {
        picture: None,
        settled: None,
        converged: None,
        sim_time: None,
        frames: 0,
        fps: 0.0,
    };
    let mut next = start;
    let mut seen_settling = false;
    loop {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(1200.0, 800.0),
            )),
            time: Some(start.elapsed().as_secs_f64()),
            ..Default::default()
        };
        let out = ctx.run_ui(input, |ui| app.show(ui));
        let _ = ctx.tessellate(out.shapes, out.pixels_per_point);
        t.frames += 1;
        let wall = start.elapsed().as_secs_f64();
        {
            let s = app.session();
            let phase = s.a.phase();
            seen_settling |= phase == Phase::Settling;
            if seen_settling && phase != Phase::Settling && t.settled.is_none() {
                t.settled = Some(wall);
            }
            if seen_settling && phase == Phase::Converged && t.converged.is_none() {
                t.converged = Some(wall);
            }
            if t.picture.is_none() && done(&s) {
                t.picture = Some(wall);
                t.sim_time = Some(s.a.sim.time() - t0);
                t.fps = f64::from(t.frames) / wall.max(1e-9);
            }
        }
        // A stalled simulation stays paused: no picture will come.
        let stalled = app.session().stalled().is_err();
        if (t.picture.is_some() && t.converged.is_some()) || wall > timeout || stalled {
            return t;
        }
        // The next frame starts at the next tick of a 60 Hz display.
        while next <= Instant::now() {
            next += Duration::from_secs_f64(FRAME);
        }
        std::thread::sleep(next.saturating_duration_since(Instant::now()));
    }
}

/// Whether A's picture meets `criterion` against `r` (whose fields are `rf`).
fn reached(
    s: &Session,
    criterion: Criterion,
    r: &Reference,
    rf: &grainbox_measure::fields::Fields,
) -> bool {
    let Some(snap) = s.a.measure.snapshot() else {
        return false;
    };
    match criterion {
        Criterion::Correlation => velocity_correlation(&snap.fields, rf) >= TARGET_CORRELATION,
        Criterion::Intensity => {
            let (i, e) = (snap.convection.intensity, snap.convection.intensity_err);
            i.is_finite() && e.is_finite() && (i - r.intensity).abs() <= INTENSITY_SIGMA * e
        }
    }
}

/// Runs `grainbox bench picture`.
pub fn bench_picture(args: &PictureArgs) -> Result<(), CliError> {
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", args.out.display())))?;
    eprintln!(
        "grainbox: {} references of {} simulated s each (in parallel)…",
        CASES.len(),
        args.reference_time
    );
    let refs: Vec<Reference> = CASES
        .par_iter()
        .map(|c| {
            reference(
                &c.slug(),
                c.final_params()?,
                1000 + args.seed,
                args.reference_time,
            )
        })
        .collect::<Result<_, _>>()?;
    for (case, r) in CASES.iter().zip(&refs) {
        let path = args.out.join(format!("reference-{}.json", case.slug()));
        let text = serde_json::to_string(r).map_err(|e| CliError::Io(e.to_string()))?;
        std::fs::write(&path, text)
            .map_err(|e| CliError::Io(format!("cannot write {}: {e}", path.display())))?;
    }

    let mut csv = String::from(
        "case,criterion,time_to_picture_s,sim_s,settled_s,converged_s,frames,fps,reference_intensity_mm_s\n",
    );
    println!(
        "{:<22} {:>11} {:>10} {:>9} {:>10} {:>12} {:>6}",
        "case", "criterion", "picture s", "sim s", "settled s", "converged s", "fps"
    );
    for (case, r) in CASES.iter().zip(&refs) {
        let rf = r.fields();
        let settings = Settings {
            scene: "experiment".into(),
            params: case.open_params()?,
            seed: args.seed,
            ..Settings::default()
        };
        let mut session = Session::new(settings);
        if let Some(s) = case.change {
            // Open, let the picture converge untimed, then change as a slider would.
            session
                .run_until_picture(crate::snapshot::MAX_TIME)
                .map_err(CliError::Stalled)?;
            session
                .set(s.key, s.value)
                .map_err(|e| CliError::BadInput(e.to_string()))?;
        }
        let mut app = GrainboxApp::with_session(session);
        let ctx = egui::Context::default();
        let t = drive(&mut app, &ctx, args.timeout, |s| {
            reached(s, case.criterion, r, &rf)
        });
        let f = |v: Option<f64>| v.map_or("–".to_owned(), |v| format!("{v:.2}"));
        let criterion = match case.criterion {
            Criterion::Correlation => "ρ ≥ 0.9",
            Criterion::Intensity => "I ± 2 se",
        };
        println!(
            "{:<22} {:>11} {:>10} {:>9} {:>10} {:>12} {:>6.0}",
            case.name,
            criterion,
            f(t.picture),
            f(t.sim_time),
            f(t.settled),
            f(t.converged),
            t.fps
        );
        let c = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.3}"));
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{:.1},{:.3}\n",
            case.name,
            criterion,
            c(t.picture),
            c(t.sim_time),
            c(t.settled),
            c(t.converged),
            t.frames,
            t.fps,
            r.intensity
        ));
    }
    let path = args.out.join("picture.csv");
    std::fs::write(&path, csv)
        .map_err(|e| CliError::Io(format!("cannot write {}: {e}", path.display())))?;

    // The core's top speed on the settled experiment, as window.grainbox.bench measures it.
    let mut session = Session::new(Settings {
        seed: args.seed,
        ..Settings::default()
    });
    session
        .run_until_picture(crate::snapshot::MAX_TIME)
        .map_err(CliError::Stalled)?;
    let speed = core_speed(&session.a.sim, args.speed_seconds);
    let speed_path = args.out.join("core-speed.json");
    std::fs::write(&speed_path, serde_json::json!(speed).to_string())
        .map_err(|e| CliError::Io(format!("cannot write {}: {e}", speed_path.display())))?;
    println!(
        "core speed on the settled experiment (as window.grainbox.bench): {:.2} M events/s, \
         {:.1} simulated s per wall s",
        speed.events_per_s / 1e6,
        speed.sim_per_wall
    );
    eprintln!("grainbox: wrote {} and the references", path.display());
    Ok(())
}

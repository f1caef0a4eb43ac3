//! `grainbox bench frame`: the frame CPU time of the whole app (stepping within the
//! budget, meshes, UI layout and tessellation; headless, no GPU) at N = 4000, paced at
//! 60 fps, for a few scenes and layouts; then where one frame's time goes, piece by piece.
//!
//! Run it in a release build (`cargo run --release -- bench frame`).

use std::time::{Duration, Instant};

use clap::Args;
use egui_kittest::Harness;

use super::CliError;
use super::stats::{mean, percentile, sorted, upper_median};
use crate::GrainboxApp;
use crate::app::maps::{MapKind, map_image};
use crate::app::state::{FieldSettings, Settings};
use crate::app::world::World;
use crate::cli::args;
use crate::map_scale::MapScale;
use grainbox_core::scenes;

/// Flags of `grainbox bench frame`.
#[derive(Args, Debug)]
pub struct FrameArgs {
    /// Frames measured per scenario (after 40 not counted).
    #[arg(long, default_value_t = 200, value_parser = args::at_least_one)]
    pub frames: usize,
}

/// Runs `grainbox bench frame`.
pub fn bench_frame(args: &FrameArgs) -> Result<(), CliError> {
    for (query, label) in [
        (
            "n=4000&overlays=disks,cells",
            "experiment box 175×600, N=4000, ×1 real time",
        ),
        (
            "scene=width-1440&overlays=disks,cells,density,temperature",
            "width-1440 (N=4000), all overlays, ×1 real time",
        ),
        (
            "scene=width-1440&speed=max",
            "width-1440 (N=4000), as fast as possible",
        ),
        (
            "scene=width-1440&layout=three&ab=alpha_w:1",
            "width-1440 (N=4000), A/B in three panels, ×1 real time",
        ),
        (
            "scene=width-1440&paused=1&overlays=disks,cells,density,temperature",
            "width-1440, paused (UI only)",
        ),
    ] {
        let query = query.to_owned();
        let mut h = Harness::builder()
            .with_size(egui::vec2(1400.0, 900.0))
            .build_eframe(move |_cc| GrainboxApp::from_query(&query, Settings::default()));
        h.run_steps(5);
        let (mut frames, mut tess, mut step_ms) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..40 + args.frames {
            let t0 = Instant::now();
            h.step();
            let ui = t0.elapsed();
            let shapes = h.output().shapes.clone();
            let t1 = Instant::now();
            let prims = h.ctx.tessellate(shapes, 1.0);
            let te = t1.elapsed();
            if prims.is_empty() {
                return Err(CliError::Io(format!("{label}: nothing drawn")));
            }
            if i >= 40 {
                frames.push((ui + te).as_secs_f64() * 1e3);
                tess.push(te.as_secs_f64() * 1e3);
                step_ms.push(h.state().session().rates.step_ms);
            }
            if let Some(rest) = Duration::from_secs_f64(1.0 / 60.0).checked_sub(t0.elapsed()) {
                std::thread::sleep(rest);
            }
        }
        // Means summed in ascending order.
        let (fm, f50, f95) = (
            mean(&sorted(&frames)),
            upper_median(&frames),
            percentile(&frames, 95),
        );
        let tm = mean(&sorted(&tess));
        let sm = mean(&sorted(&step_ms));
        let app = h.state();
        let s = app.session();
        println!(
            "{label}: frame CPU mean {fm:.2} ms (median {f50:.2}, p95 {f95:.2}); of which \
             stepping {sm:.2} ms, tessellation {tm:.2} ms; {:.2} M events/s, {:.3} sim s per \
             wall s, sim t = {:.2} s",
            s.rates.events_per_s / 1e6,
            s.rates.sim_per_wall,
            s.a.sim.time()
        );
    }
    println!();
    breakdown()
}

/// Where a frame's time goes at N = 4000 (the width-1440 scene), piece by piece.
fn breakdown() -> Result<(), CliError> {
    let settings = FieldSettings::default();
    let p = scenes::find("width-1440")
        .ok_or_else(|| CliError::Io("no width-1440 scene".into()))?
        .params;
    let mut w = World::new(p, 1, &settings).map_err(|e| CliError::BadInput(e.to_string()))?;
    // Maps exist once the gas has settled: settle, then average for 3 s.
    let t0 = Instant::now();
    let since = w.settle(300.0).ok_or_else(|| match w.stall() {
        Some(stall) => CliError::Stalled(stall),
        None => CliError::Io("width-1440 did not settle within 300 s".into()),
    })?;
    let e0 = w.sim.counters().total();
    let t1 = Instant::now();
    if w.advance_to(since + 3.0) == grainbox_core::RunEnd::Stalled {
        return Err(CliError::Stalled(w.stall().unwrap_or_default()));
    }
    let run = t1.elapsed().as_secs_f64();
    println!(
        "width-1440 settled at t = {since:.1} s ({:.1} s wall); 3 s more in {run:.2} s wall: \
         {:.2} M events/s",
        t1.duration_since(t0).as_secs_f64(),
        (w.sim.counters().total() - e0) as f64 / run / 1e6
    );
    let time = |label: &str, reps: u32, f: &mut dyn FnMut()| {
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        println!(
            "{label}: {:.3} ms",
            1e3 * t.elapsed().as_secs_f64() / f64::from(reps)
        );
    };
    let mut fields = None;
    time("sampler.fields()", 5, &mut || {
        fields = Some(w.measure.sampler_mut().fields());
    });
    if let Some(fields) = &fields {
        time("analysis::convection()", 5, &mut || {
            grainbox_measure::analysis::convection(fields, w.sim.geometry());
        });
    }
    w.measure.refresh(&w.sim, &settings, true);
    let snap = w
        .measure
        .snapshot()
        .ok_or_else(|| CliError::Io("no snapshot 3 s after settling".into()))?;
    let rect = egui::Rect::from_min_size(egui::pos2(0.0, 0.0), egui::vec2(1100.0, 500.0));
    let t = crate::app::transform::BoxTransform::fit(rect, w.sim.geometry());
    time("disk mesh", 20, &mut || {
        crate::app::disks::disk_mesh(&w.sim, &t, false);
    });
    time("map image (both)", 20, &mut || {
        map_image(&snap.fields, MapKind::Density, MapScale::Paper);
        map_image(&snap.fields, MapKind::Temperature, MapScale::Paper);
    });
    let mut contours = Vec::new();
    time("ψ contours (once per snapshot)", 5, &mut || {
        contours = crate::app::flow::psi_contours(snap);
    });
    let ctx = egui::Context::default();
    time("flow overlay (arrows, contour quads)", 20, &mut || {
        let painter = egui::Painter::new(ctx.clone(), egui::LayerId::background(), rect);
        crate::app::flow::draw_flow(&painter, snap, &contours, &t);
    });
    println!("grid {} × {}", snap.fields.nx, snap.fields.ny);
    Ok(())
}

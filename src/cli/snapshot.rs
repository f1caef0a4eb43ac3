//! `grainbox snapshot`: renders the app or one of its views headless to a PNG, through the
//! same renderer as the snapshot tests ([`crate::snapshot::render`]).

use std::path::PathBuf;

use clap::Args;
use clap::builder::PossibleValuesParser;

use super::CliError;
use super::args::{self, Setting, apply};
use crate::app::lesson::STEPS;
use crate::map_scale::MapScale;
use crate::snapshot::{Backend, MAX_TIME, Shot, View, render};
use grainbox_core::Scene;

/// Flags of `grainbox snapshot`.
#[derive(Args, Debug)]
pub struct SnapshotArgs {
    /// Built-in scene to start from (see `grainbox scenes`).
    #[arg(long, default_value = "experiment", value_parser = args::scene)]
    pub scene: Scene,
    /// Override a parameter, `key=value` (repeatable), e.g. `--set alpha_w=0.5`.
    #[arg(long = "set", value_name = "KEY=VALUE", value_parser = args::setting)]
    pub sets: Vec<Setting>,
    /// Seed of the simulation's random stream.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated time to run from t = 0 before the picture, s (default: until the gas
    /// has settled and its flow picture is ready, at most 300 s).
    #[arg(long, value_parser = time)]
    pub time: Option<f64>,
    /// What to show: the whole app, one view with its colour bar, the three panels of
    /// the paper's Fig. 2, or the side panel.
    #[arg(long, value_parser = PossibleValuesParser::new(View::NAMES))]
    pub view: String,
    /// Picture size in pixels, WIDTHxHEIGHT (default: 1200x800 for app, 900x420 for
    /// fig2, 360x780 for panel, 600x400 otherwise).
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub size: Option<[u32; 2]>,
    /// Colour theme.
    #[arg(long, default_value = "dark", value_parser = PossibleValuesParser::new(["dark", "light"]))]
    pub theme: String,
    /// wgpu backend: auto (Vulkan, else GL; software adapters first), gl or vulkan.
    #[arg(long, default_value = "auto", value_parser = PossibleValuesParser::new(Backend::NAMES))]
    pub backend: String,
    /// Presentation mode (app view): the panel folded into a strip, large readouts.
    #[arg(long)]
    pub present: bool,
    /// Show step K of the lesson (1 to 6; app view): its scene, changes and layers, with
    /// `--set` on top (`--scene` is then ignored).
    #[arg(long, value_name = "K")]
    pub lesson: Option<usize>,
    /// Colour scale of the density and temperature maps: paper, viridis or cividis.
    #[arg(long, default_value = "paper", value_parser = PossibleValuesParser::new(["paper", "viridis", "cividis"]))]
    pub scale: String,
    /// Output file (.png).
    #[arg(long)]
    pub out: PathBuf,
}

/// Parses `WIDTHxHEIGHT` (e.g. `600x400`), pixels.
pub fn parse_size(text: &str) -> Result<[u32; 2], String> {
    let bad = || "expected WIDTHxHEIGHT in pixels, e.g. --size 600x400".to_owned();
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(bad());
    }
    Ok([w, h])
}

/// A simulated time from 0 to 1e6 s.
fn time(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(t) if (0.0..=1e6).contains(&t) => Ok(t),
        _ => Err("must be a number from 0 to 1e6 (s)".to_owned()),
    }
}

/// The shot the flags ask for.
pub fn shot(args: &SnapshotArgs) -> Result<Shot, CliError> {
    let bad = |flag: &str, e: String| CliError::BadInput(format!("{flag}: {e}"));
    let view = View::from_name(&args.view)
        .ok_or_else(|| bad("--view", format!("unknown view '{}'", args.view)))?;
    let mut shot = match args.lesson {
        Some(k) if !(1..=STEPS.len()).contains(&k) => {
            return Err(bad(
                "--lesson",
                format!("{k}: use a step from 1 to {}", STEPS.len()),
            ));
        }
        Some(k) => Shot::lesson_step(k - 1, view).map_err(|e| bad("--lesson", e))?,
        None => Shot::new(args.scene.name, view).map_err(|e| bad("--scene", e))?,
    };
    shot.params = apply(shot.params, &args.sets)?;
    shot.present = args.present;
    shot.scale = MapScale::from_name(&args.scale)
        .ok_or_else(|| bad("--scale", format!("unknown scale '{}'", args.scale)))?;
    shot.seed = args.seed;
    shot.time = args.time;
    if let Some(size) = args.size {
        shot.size = size;
    }
    shot.theme = match args.theme.as_str() {
        "light" => egui::Theme::Light,
        _ => egui::Theme::Dark,
    };
    shot.check().map_err(CliError::BadInput)?;
    let png = args
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        return Err(bad(
            "--out",
            format!("{}: the file name must end in .png", args.out.display()),
        ));
    }
    Ok(shot)
}

/// Runs `grainbox snapshot`.
pub fn snapshot(args: &SnapshotArgs) -> Result<(), CliError> {
    let shot = shot(args)?;
    let backend = Backend::from_name(&args.backend)
        .ok_or_else(|| CliError::BadInput(format!("--backend {}: unknown", args.backend)))?;
    let rendered =
        render(&shot, backend).map_err(|e| CliError::Io(format!("cannot render: {e}")))?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError::Io(format!("cannot create {}: {e}", dir.display())))?;
    }
    rendered
        .image
        .save(&args.out)
        .map_err(|e| CliError::Io(format!("cannot write {}: {e}", args.out.display())))?;
    let [w, h] = shot.size;
    let when = match shot.time {
        Some(t) => format!("t = {t} s"),
        None => format!("its picture (ready within {MAX_TIME} s)"),
    };
    eprintln!(
        "grainbox: {} of {} at {when}, {w}x{h}, rendered on {}; wrote {}",
        shot.view.name(),
        shot.scene,
        rendered.adapter,
        args.out.display()
    );
    Ok(())
}

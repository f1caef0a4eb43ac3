//! Headless renderings of the app and its views (native only): what the window would
//! show, drawn by the app's own code ([`GrainboxApp::show`], [`view::show`],
//! [`panel::show`]) and rendered by egui's wgpu renderer through egui_kittest, on any
//! adapter wgpu finds, including Mesa's software drivers (llvmpipe for GL, lavapipe for
//! Vulkan) on machines without a GPU.
//!
//! The snapshot tests (`tests/snapshots.rs`) and `grainbox snapshot` both call
//! [`render`]. The content is deterministic: the simulation is run with its real physics
//! from a fixed seed until its flow picture is ready (the gas has settled and the maps
//! have averaged: [`Session::run_until_picture`], on simulated time only) or to a given
//! simulated time, then paused; the fields are taken then;
//! the frame is drawn a fixed number of times ([`FRAMES`]); the readouts that depend on
//! the wall clock show "–" ([`Session::hide_wall_clock`]).

use std::sync::Arc;

use eframe::egui_wgpu::{self, wgpu};
use egui_kittest::wgpu::WgpuTestRenderer;
use egui_kittest::{Harness, HarnessBuilder};

use crate::GrainboxApp;
use crate::app::lesson::STEPS;
use crate::app::session::Session;
use crate::app::state::{Layout, Overlays, Settings};
use crate::app::{panel, view};
use crate::map_scale::MapScale;
use grainbox_core::{ParamKey, ParamValue, SimParams, Simulation, scenes};

/// Most simulated time a snapshot runs for while waiting for its picture, s.
pub const MAX_TIME: f64 = 300.0;
/// Frames drawn before the picture is taken (layout settles in two; textures in one more).
pub const FRAMES: usize = 4;
/// Largest width or height of a snapshot, pixels.
pub const MAX_SIDE: u32 = 8192;

/// What a snapshot shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// The whole app: readouts, side panel, plots and the view (disks and convection).
    App,
    /// The box with its disks only.
    Particles,
    /// Convection alone: mean-velocity arrows, stream-function contours, roll centres.
    Velocity,
    /// The packing-fraction map ν with its colour bar.
    Density,
    /// The temperature map T/v0² with its colour bar.
    Temperature,
    /// Velocity | temperature | density side by side (the paper's Fig. 2).
    Fig2,
    /// The side panel with its controls.
    Panel,
}

impl View {
    /// Every view, in the order of [`View::NAMES`].
    pub const ALL: [Self; 7] = [
        Self::App,
        Self::Particles,
        Self::Velocity,
        Self::Density,
        Self::Temperature,
        Self::Fig2,
        Self::Panel,
    ];
    /// The views' names, as `--view` takes them.
    pub const NAMES: [&'static str; 7] = [
        "app",
        "particles",
        "velocity",
        "density",
        "temperature",
        "fig2",
        "panel",
    ];

    /// The view's name (one of [`View::NAMES`]).
    pub fn name(self) -> &'static str {
        let i = Self::ALL.iter().position(|&v| v == self).unwrap_or(0);
        Self::NAMES[i]
    }

    /// The view called `name` (one of [`View::NAMES`]).
    pub fn from_name(name: &str) -> Option<Self> {
        let i = Self::NAMES.iter().position(|&n| n == name)?;
        Some(Self::ALL[i])
    }

    /// The size a snapshot of this view has when not told otherwise, pixels (width,
    /// height): 1200 × 800 for the app, 360 × 780 for the panel, 900 × 420 for the three
    /// panels and 600 × 400 for a single view.
    pub fn default_size(self) -> [u32; 2] {
        match self {
            Self::App => [1200, 800],
            Self::Panel => [360, 780],
            Self::Fig2 => [900, 420],
            _ => [600, 400],
        }
    }

    /// The layers and layout the view is drawn with (the app and the panel keep the
    /// defaults: disks and convection in one box).
    fn overlays_and_layout(self) -> (Overlays, Layout) {
        let only = |disks, cells, density, temperature| Overlays {
            disks,
            cells,
            density,
            temperature,
        };
        match self {
            Self::App | Self::Panel => (Overlays::default(), Layout::Single),
            Self::Particles => (only(true, false, false, false), Layout::Single),
            Self::Velocity => (only(false, true, false, false), Layout::Single),
            Self::Density => (only(false, false, true, false), Layout::Single),
            Self::Temperature => (only(false, false, false, true), Layout::Single),
            Self::Fig2 => (Overlays::default(), Layout::Three),
        }
    }
}

/// Which wgpu backend renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Backend {
    /// Whatever wgpu finds (`WGPU_BACKEND` narrows it), Vulkan before GL, software
    /// adapters first.
    Auto,
    /// OpenGL (ES) through EGL: Mesa's llvmpipe on a machine without a GPU.
    Gl,
    /// Vulkan: Mesa's lavapipe on a machine without a GPU.
    Vulkan,
}

impl Backend {
    /// The backends' names, as `--backend` takes them.
    pub const NAMES: [&'static str; 3] = ["auto", "gl", "vulkan"];

    /// The backend called `name` (one of [`Backend::NAMES`]).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "auto" => Some(Self::Auto),
            "gl" => Some(Self::Gl),
            "vulkan" => Some(Self::Vulkan),
            _ => None,
        }
    }

    /// The backend's name (one of [`Backend::NAMES`]).
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Gl => "gl",
            Self::Vulkan => "vulkan",
        }
    }

    fn backends(self) -> wgpu::Backends {
        match self {
            Self::Auto => wgpu::Backends::from_env()
                .unwrap_or(wgpu::Backends::PRIMARY | wgpu::Backends::GL)
                .difference(wgpu::Backends::BROWSER_WEBGPU),
            Self::Gl => wgpu::Backends::GL,
            Self::Vulkan => wgpu::Backends::VULKAN,
        }
    }
}

/// One snapshot to take.
#[derive(Clone, Debug, PartialEq)]
pub struct Shot {
    /// Name of the scene the parameters come from (shown in the panel).
    pub scene: String,
    /// The simulation's parameters.
    pub params: SimParams,
    /// Seed of the simulation's random stream.
    pub seed: u64,
    /// Simulated time to run to before the picture, s (from t = 0); `None`: until the
    /// flow picture is ready (at most [`MAX_TIME`]).
    pub time: Option<f64>,
    /// What to show.
    pub view: View,
    /// Size of the picture, pixels (width, height); one pixel per egui point.
    pub size: [u32; 2],
    /// Light or dark theme.
    pub theme: egui::Theme,
    /// Presentation mode (the app view: the panel folded, large readouts).
    pub present: bool,
    /// The lesson step shown (index into [`crate::app::lesson::STEPS`]; its layers), if
    /// any; [`Shot::lesson_step`] takes its scene and changes too.
    pub lesson: Option<usize>,
    /// The colour scale of the value maps.
    pub scale: MapScale,
}

impl Shot {
    /// A snapshot of `view` for the built-in scene `scene`, with its parameters, seed 1,
    /// taken when the picture is ready, at the view's [`View::default_size`] and in the
    /// dark theme.
    pub fn new(scene: &str, view: View) -> Result<Self, String> {
        let found = scenes::find(scene)
            .ok_or_else(|| format!("unknown scene '{scene}'; known scenes: {}", scenes::names()))?;
        Ok(Self {
            scene: scene.to_owned(),
            params: found.params,
            seed: 1,
            time: None,
            view,
            size: view.default_size(),
            theme: egui::Theme::Dark,
            present: false,
            lesson: None,
            scale: MapScale::Paper,
        })
    }

    /// A snapshot of `view` showing step `k` (0-based) of the lesson: its scene, its
    /// changes and its layers, otherwise as [`Shot::new`].
    pub fn lesson_step(k: usize, view: View) -> Result<Self, String> {
        let step = STEPS
            .get(k)
            .ok_or_else(|| format!("no lesson step with index {k} (there are {})", STEPS.len()))?;
        let mut shot = Self::new(step.scene, view)?;
        shot.params = step.params()?;
        shot.lesson = Some(k);
        Ok(shot)
    }

    /// The same snapshot with `key` set to `value`, if the parameters stay valid.
    pub fn with(mut self, key: ParamKey, value: impl Into<ParamValue>) -> Result<Self, String> {
        self.params
            .set_value(key, value.into())
            .map_err(|e| e.to_string())?;
        self.params.validate().map_err(|e| e.to_string())?;
        Ok(self)
    }

    /// Checks the shot's values before anything runs.
    pub fn check(&self) -> Result<(), String> {
        if let Some(t) = self.time
            && !(t.is_finite() && (0.0..=1e6).contains(&t))
        {
            return Err(format!("time {t}: must be a number from 0 to 1e6 (s)"));
        }
        let [w, h] = self.size;
        if !(1..=MAX_SIDE).contains(&w) || !(1..=MAX_SIDE).contains(&h) {
            return Err(format!(
                "size {w}x{h}: width and height must be 1 to {MAX_SIDE} pixels"
            ));
        }
        Simulation::new(self.params, self.seed)
            .map(drop)
            .map_err(|e| e.to_string())
    }
}

/// The session a shot shows: its simulation run from t = 0 until its picture is ready
/// (or to [`Shot::time`]), paused, with its fields and convection analysis taken at that
/// time, and the wall-clock readouts hidden. A simulation that stalls on the way is an
/// error that says why (no picture of a frozen state labelled with a time it never
/// reached).
pub fn session(shot: &Shot) -> Result<Session, String> {
    shot.check()?;
    let (mut overlays, layout) = shot.view.overlays_and_layout();
    if let Some(step) = shot.lesson.and_then(|k| STEPS.get(k))
        && matches!(shot.view, View::App)
    {
        overlays = step.overlays;
    }
    let settings = Settings {
        scene: shot.scene.clone(),
        params: shot.params,
        seed: shot.seed,
        running: false,
        overlays,
        layout,
        present: shot.present,
        lesson: shot.lesson,
        scale: shot.scale,
        ..Settings::default()
    };
    let mut session = Session::new(settings);
    session.hide_wall_clock = true;
    match shot.time {
        Some(t) => {
            session.a.advance_to(t);
            session.refresh_measurements(true);
            session.stalled()?;
        }
        None => session.run_until_picture(MAX_TIME)?,
    }
    Ok(session)
}

/// A finished picture.
pub struct Rendered {
    /// The pixels, RGBA, [`Shot::size`].
    pub image: image::RgbaImage,
    /// The adapter that rendered it, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)".
    pub adapter: String,
}

/// A wgpu renderer on `backend`, preferring software (CPU) adapters, and its adapter's
/// name. Fails with a readable message when the backend has no adapter here.
/// [`Backend::Auto`] tries the native APIs (Vulkan) before GL, unless `WGPU_BACKEND`
/// names the backends to use.
pub fn renderer(backend: Backend) -> Result<(WgpuTestRenderer, String), String> {
    match backend {
        Backend::Auto if wgpu::Backends::from_env().is_none() => {
            let native = wgpu::Backends::PRIMARY.difference(wgpu::Backends::BROWSER_WEBGPU);
            renderer_on(native, "auto").or_else(|_| renderer_on(wgpu::Backends::GL, "auto"))
        }
        _ => renderer_on(backend.backends(), backend.name()),
    }
}

/// A wgpu renderer on one of `backends` (see [`renderer`]); `label` names them in errors.
fn renderer_on(
    backends: wgpu::Backends,
    label: &'static str,
) -> Result<(WgpuTestRenderer, String), String> {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = backends;
    setup.native_adapter_selector = Some(Arc::new(move |adapters, _surface| {
        let mut adapters: Vec<&wgpu::Adapter> = adapters.iter().collect();
        adapters.sort_by_key(|a| {
            let info = a.get_info();
            let device = match info.device_type {
                wgpu::DeviceType::Cpu => 0,
                wgpu::DeviceType::DiscreteGpu => 1,
                _ => 2,
            };
            let api = match info.backend {
                wgpu::Backend::Vulkan => 0,
                wgpu::Backend::Metal | wgpu::Backend::Dx12 => 1,
                _ => 2,
            };
            (device, api)
        });
        adapters.first().map(|a| (*a).clone()).ok_or_else(|| {
            format!(
                "no {label} adapter (on Debian: apt-get install libegl1 libegl-mesa0 \
                 libgl1-mesa-dri mesa-vulkan-drivers)"
            )
        })
    }));
    let setup = egui_wgpu::WgpuSetup::CreateNew(setup);
    let instance = pollster::block_on(setup.new_instance());
    let state = pollster::block_on(egui_wgpu::RenderState::create(
        &egui_wgpu::WgpuConfiguration {
            wgpu_setup: setup,
            ..Default::default()
        },
        &instance,
        None,
        egui_wgpu::RendererOptions::PREDICTABLE,
    ))
    .map_err(|e| format!("wgpu ({label}): {e}"))?;
    let info = state.adapter.get_info();
    let name = format!("{} ({:?})", info.name, info.backend);
    Ok((WgpuTestRenderer::from_render_state(state), name))
}

/// Renders `shot` with `backend`: runs the simulation (see [`session`]), draws
/// [`FRAMES`] frames and returns the last one.
pub fn render(shot: &Shot, backend: Backend) -> Result<Rendered, String> {
    let session = session(shot)?;
    let (renderer, adapter) = renderer(backend)?;
    let image = match shot.view {
        View::App => picture(
            shot,
            renderer,
            |ui, app: &mut GrainboxApp| app.show(ui),
            GrainboxApp::with_session(session),
        ),
        View::Panel => {
            let ab = session.settings.ab.value.to_string();
            picture(
                shot,
                renderer,
                |ui, (s, ab): &mut (Session, String)| {
                    egui::CentralPanel::default().show(ui, |ui| {
                        panel::show(ui, s, ab);
                    });
                },
                (session, ab),
            )
        }
        _ => picture(
            shot,
            renderer,
            |ui, (s, cache): &mut (Session, view::ViewCache)| {
                egui::CentralPanel::default().show(ui, |ui| view::show(ui, s, cache));
            },
            (session, view::ViewCache::default()),
        ),
    }?;
    Ok(Rendered { image, adapter })
}

/// Draws `app` over `state` [`FRAMES`] times at the shot's size and theme, and renders
/// the last frame.
fn picture<S>(
    shot: &Shot,
    renderer: WgpuTestRenderer,
    app: impl FnMut(&mut egui::Ui, &mut S),
    state: S,
) -> Result<image::RgbaImage, String> {
    let [w, h] = shot.size;
    let mut harness: Harness<'_, S> = HarnessBuilder::default()
        .with_size(egui::vec2(w as f32, h as f32))
        .with_pixels_per_point(1.0)
        .with_theme(shot.theme)
        .with_render_cursor(false)
        .renderer(renderer)
        .build_ui_state(app, state);
    harness.run_steps(FRAMES);
    harness.render()
}

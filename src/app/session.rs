//! [`Session`]: the app's state without any UI: the settings, the running simulations,
//! messages and rates. Every control (slider, keyboard, URL, JS hook) goes through it, so
//! it is tested without a window.

use super::budget::{FrameReport, Stepper};
use super::measure::Phase;
use super::state::{AbConfig, Settings, scene_params};
use super::world::World;
use grainbox_core::{ParamError, ParamKey, ParamValue, SimParams};

/// The end of a stall's notice (the panel offers a restart beside it).
pub const STALL_NOTICE: &str = "paused until a change or a restart";

/// How often [`Session::run_until_picture`] looks at the fields, simulated s.
pub const PICTURE_CHECK: f64 = 0.5;

/// Simulated time one "step" advances at speed factor 1, s (one frame at 60 fps).
pub const STEP_SECONDS: f64 = 1.0 / 60.0;
/// Longest wall interval one frame may make up for in real-time mode, s: enough for a
/// slow (4 fps) software-rendered page, while a hidden tab does not come back to one huge
/// jump.
pub const MAX_FRAME_GAP: f64 = 0.25;
/// How often the rates are recomputed, wall s.
const RATE_WINDOW: f64 = 0.5;
/// The frame period the app keeps while it races to a picture (settling and averaging,
/// see [`super::measure::Phase`]): 30 frames per second, s.
pub const FAST_FRAME: f64 = 1.0 / 30.0;
/// Least wall time a racing frame steps, s.
pub const MIN_FAST_BUDGET: f64 = 0.008;
/// Most wall time a racing frame steps, s: where the rest of a frame alone takes longer
/// than [`FAST_FRAME`] (a software-rendered page), stepping takes as long as the rest —
/// half the frame rate for twice the simulation speed — up to this.
pub const MAX_FAST_BUDGET: f64 = 0.25;

/// Most wall time the app steps before its first frame, s ([`Session::head_start`]).
pub const HEAD_START: f64 = 0.6;
/// The wall time one step of the head start takes before the picture is looked at
/// again, s.
const HEAD_START_STEP: f64 = 0.05;

/// The wall time a racing frame steps, s, when the rest of a frame (drawing, painting,
/// waiting for the display) takes `other` s: what keeps [`FAST_FRAME`], or as long as the
/// rest when even that is out of reach (see [`MAX_FAST_BUDGET`]).
pub fn fast_budget(other: f64) -> f64 {
    if other < FAST_FRAME - MIN_FAST_BUDGET {
        FAST_FRAME - other
    } else if other < FAST_FRAME {
        MIN_FAST_BUDGET
    } else {
        other.min(MAX_FAST_BUDGET)
    }
}

/// Rates measured over the last [`RATE_WINDOW`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    /// Frames per wall second.
    pub fps: f64,
    /// Events per wall second (all simulations).
    pub events_per_s: f64,
    /// Simulated seconds per wall second (A).
    pub sim_per_wall: f64,
    /// Whether A fell short of its real-time target in the window.
    pub behind: bool,
    /// Wall time the simulation stepping took per frame, ms.
    pub step_ms: f64,
    /// Wall time a whole frame of the app took (stepping, meshes, UI), ms; set by the app.
    pub frame_cpu_ms: f64,
}

/// Accumulates one window of rate measurements.
#[derive(Clone, Copy, Debug, Default)]
struct RateWindow {
    start: Option<f64>,
    frames: u32,
    events: u64,
    sim_start: f64,
    step_wall: f64,
    behind: bool,
}

/// The app's state without any UI.
pub struct Session {
    /// What the user chose (saved, and written to the URL).
    pub settings: Settings,
    /// The main simulation.
    pub a: World,
    /// The comparison simulation of A/B mode.
    pub b: Option<World>,
    /// Messages for the user (bad URL values, refused changes of B); shown until dismissed.
    pub notices: Vec<String>,
    /// The last refused control change, shown next to the controls.
    pub error: Option<ParamError>,
    /// The parameter changed last (slider, key, hook), for presentation mode's readouts.
    pub last_change: Option<ParamKey>,
    /// Measured rates.
    pub rates: Rates,
    /// Hide what depends on the wall clock (events/s, sim s / wall s, fps, frame time):
    /// the readouts show "–" instead, so that a rendering depends on the simulation
    /// only. Set by the headless snapshots; off in the app.
    pub hide_wall_clock: bool,
    /// The graphics wgpu renders with, as it reports them (`None` until the app is given a
    /// wgpu render state): shown by [`Session::status`].
    pub graphics: Option<Graphics>,
    /// A converged flow to measure A's picture against (the time-to-picture benchmark),
    /// with its fields; `status()` then reports the correlation.
    pub reference: Option<(
        super::reference::Reference,
        grainbox_measure::fields::Fields,
    )>,
    /// Screen rectangle of the simulation view, points (min x, min y, max x, max y); set
    /// by the app each frame, for `status()` (the browser test screenshots it).
    pub view_rect: Option<[f32; 4]>,
    /// What the page's live region says ([`super::announce::Announcer`]), for `status()`.
    pub announced: String,
    /// Where the last frame drew the parameter sliders, the drawer's button and A's box,
    /// for `status()` (a browser test aims pointer and touch events at them).
    pub places: super::places::Places,
    stepper: Stepper,
    last_frame: Option<f64>,
    window: RateWindow,
    /// Wall time of the rest of a frame (everything but stepping), smoothed, s.
    other: Option<f64>,
    /// Wall time stepping took last frame, s.
    last_step: f64,
}

/// The backend and adapter wgpu chose, from its own adapter info.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Graphics {
    /// wgpu's name of the backend: "webgpu" or "gl" (WebGL2) in the browser, "vulkan",
    /// "gl", "metal" or "dx12" natively.
    pub backend: &'static str,
    /// The adapter's name and driver, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), llvmpipe, Mesa 22.3.6".
    pub adapter: String,
}

impl Session {
    /// Starts the simulations of `settings`. Parameters that cannot run (an old saved
    /// state, say) fall back to their scene's, with a notice.
    pub fn new(mut settings: Settings) -> Self {
        let mut notices = Vec::new();
        let a = match World::new(settings.params, settings.seed, &settings.fields) {
            Ok(a) => a,
            Err(e) => {
                notices.push(format!(
                    "the saved parameters cannot run ({e}): scene restored"
                ));
                settings.params = scene_params(&settings.scene).unwrap_or_default();
                World::new(settings.params, settings.seed, &settings.fields)
                    .or_else(|_| {
                        settings.params = SimParams::default();
                        World::new(settings.params, settings.seed, &settings.fields)
                    })
                    .unwrap_or_else(|e| unreachable_world(&e))
            }
        };
        let mut s = Self {
            settings,
            a,
            b: None,
            notices,
            error: None,
            last_change: None,
            rates: Rates::default(),
            hide_wall_clock: false,
            graphics: None,
            view_rect: None,
            announced: String::new(),
            places: super::places::Places::default(),
            reference: None,
            stepper: Stepper::default(),
            last_frame: None,
            window: RateWindow::default(),
            other: None,
            last_step: 0.0,
        };
        s.sync_b();
        s.sync_tracers();
        s
    }

    /// Makes every simulation follow as many tracers as the settings ask for.
    pub fn sync_tracers(&mut self) {
        let count = self.settings.tracers.min(super::state::MAX_TRACERS);
        for w in std::iter::once(&mut self.a).chain(self.b.as_mut()) {
            w.set_tracers(count);
        }
    }

    /// Changes one parameter of the running simulation, as a slider does (no restart);
    /// the simulation checks the new set, once. On error nothing changes and the error is
    /// kept in [`Session::error`].
    pub fn set(&mut self, key: ParamKey, value: impl Into<ParamValue>) -> Result<(), ParamError> {
        let mut next = self.settings.params;
        let result = next.set_value(key, value.into()).and_then(|()| {
            if next == self.settings.params {
                Ok(())
            } else {
                self.a.set_params(next)
            }
        });
        match result {
            Ok(()) => {
                self.settings.params = next;
                self.error = None;
                self.last_change = Some(key);
                self.sync_b();
                Ok(())
            }
            Err(e) => {
                self.error = Some(e.clone());
                Err(e)
            }
        }
    }

    /// Starts both simulations again from t = 0 with the current parameters and seed.
    pub fn restart(&mut self) {
        match World::new(
            self.settings.params,
            self.settings.seed,
            &self.settings.fields,
        ) {
            Ok(a) => self.a = a,
            Err(e) => self.notices.push(format!("cannot restart: {e}")),
        }
        self.b = None;
        self.sync_b();
        self.sync_tracers();
        self.error = None;
        self.last_frame = None;
        self.window = RateWindow::default();
    }

    /// Shows step `k` of the lesson (its scene with its changes and layers, from t = 0);
    /// past the last step the lesson ends, and the view stays as it is.
    pub fn lesson_step(&mut self, k: usize) {
        let Some(step) = super::lesson::STEPS.get(k) else {
            self.settings.lesson = None;
            return;
        };
        match step.params() {
            Ok(p) => {
                self.settings.scene = step.scene.to_owned();
                self.settings.params = p;
                self.settings.overlays = step.overlays;
                self.settings.layout = super::state::Layout::Single;
                self.settings.lesson = Some(k);
                self.last_change = None;
                self.restart();
            }
            Err(e) => self.notices.push(format!("lesson step {}: {e}", k + 1)),
        }
    }

    /// Switches to the scene called `name` (its parameters, from t = 0); a lesson ends.
    pub fn select_scene(&mut self, name: &str) {
        if let Some(p) = scene_params(name) {
            self.settings.scene = name.to_owned();
            self.settings.params = p;
            self.settings.lesson = None;
            self.last_change = None;
            self.restart();
        } else {
            self.notices.push(format!("no scene called '{name}'"));
        }
    }

    /// Puts back the current scene's parameters and restarts.
    pub fn reset_to_scene(&mut self) {
        let name = self.settings.scene.clone();
        self.select_scene(&name);
    }

    /// A new seed: restarts.
    pub fn set_seed(&mut self, seed: u64) {
        self.settings.seed = seed;
        self.restart();
    }

    /// Turns A/B mode on or off, or changes B's override, and follows it. An override
    /// that B cannot run with is refused (a notice says why) and nothing changes.
    pub fn set_ab(
        &mut self,
        on: bool,
        key: ParamKey,
        value: impl Into<ParamValue>,
    ) -> Result<(), String> {
        let mut next = self.settings.clone();
        next.ab = AbConfig {
            on,
            key,
            value: value.into(),
        };
        if let Some(Err(e)) = next.b_params() {
            self.note_b(e.clone());
            return Err(e);
        }
        let ab = &self.settings.ab;
        if (ab.key, ab.value) != (next.ab.key, next.ab.value) {
            self.b = None;
        }
        self.settings.ab = next.ab;
        self.sync_b();
        Ok(())
    }

    /// [`Session::set_ab`] from text (the panel's box is an edge: `text` is parsed here,
    /// once, as a value of `key`). A new key whose values `text` is not (`base` after
    /// `alpha_w = 1`) starts from A's value of it, to be edited next; else text that is
    /// not a value of `key` is refused with a notice and nothing changes.
    pub fn set_ab_text(&mut self, on: bool, key: ParamKey, text: &str) -> Result<(), String> {
        match key.parse(text) {
            Ok(value) => self.set_ab(on, key, value),
            Err(_) if key != self.settings.ab.key => {
                let value = self.settings.params.value(key);
                self.set_ab(on, key, value)
            }
            Err(e) => {
                let e = format!("B: {e}");
                self.note_b(e.clone());
                Err(e)
            }
        }
    }

    /// Shows `message` about B (e.g. "B: …" for an override that was refused), in place
    /// of the last one.
    pub fn note_b(&mut self, message: String) {
        self.notices.retain(|n| !n.starts_with("B: "));
        self.notices.push(message);
    }

    /// Makes B follow A's parameters (except the A/B key); drops B when A/B is off.
    fn sync_b(&mut self) {
        self.notices.retain(|n| !n.starts_with("B: "));
        match self.settings.b_params() {
            None => self.b = None,
            Some(Err(e)) => {
                self.b = None;
                self.notices.push(e);
            }
            Some(Ok(p)) => {
                let result = match &mut self.b {
                    Some(b) => b.set_params(p),
                    // B starts from A's current state, with its own parameters.
                    None => World::fork(&self.a, p, &self.settings.fields).map(|w| {
                        self.b = Some(w);
                    }),
                };
                if let Err(e) = result {
                    self.notices.push(format!("B: {e}"));
                }
            }
        }
    }

    /// Field settings changed (cell size, window): measurements start again.
    pub fn fields_changed(&mut self) {
        let f = self.settings.fields;
        self.a.measure.reconfigure(&self.a.sim, &f);
        if let Some(b) = &mut self.b {
            b.measure.reconfigure(&b.sim, &f);
        }
    }

    /// Starts the averages again now (keeps the simulations running).
    pub fn restart_averages(&mut self) {
        let f = self.settings.fields;
        self.a.measure.reconfigure(&self.a.sim, &f);
        if let Some(b) = &mut self.b {
            b.measure.reconfigure(&b.sim, &f);
        }
    }

    /// Advances one step ([`STEP_SECONDS`] × the speed factor) regardless of the budget.
    pub fn step_once(&mut self) {
        self.sync_tracers();
        let dt = STEP_SECONDS * self.settings.speed.factor.max(0.01);
        for w in std::iter::once(&mut self.a).chain(self.b.as_mut()) {
            let t = w.sim.time() + dt;
            w.advance_to(t);
        }
        self.refresh_measurements(true);
    }

    /// One frame: steps the simulations within the budget when running, updates the
    /// rates and (every so often) the measurements. `clock` gives wall time in s.
    pub fn frame(&mut self, clock: &dyn Fn() -> f64) -> FrameReport {
        self.sync_tracers();
        let now = clock();
        let raw_gap = self.last_frame.map(|t| (now - t).max(0.0));
        let gap = raw_gap.map_or(0.0, |g| g.min(MAX_FRAME_GAP));
        self.last_frame = Some(now);
        if let Some(g) = raw_gap {
            let other = (g - self.last_step).max(0.0);
            self.other = Some(self.other.map_or(other, |o| 0.7 * o + 0.3 * other));
        }
        let w = &mut self.window;
        let start = *w.start.get_or_insert(now);
        if w.frames == 0 {
            w.sim_start = self.a.sim.time();
        }
        w.frames += 1;

        let mut report = FrameReport {
            reached: true,
            ..FrameReport::default()
        };
        // Maps and analysis first: their (occasional) cost comes out of this frame's budget.
        let before_refresh = clock();
        self.refresh_measurements(false);
        let refresh = clock() - before_refresh;
        let after = clock();
        for w in std::iter::once(&mut self.a).chain(self.b.as_mut()) {
            let phase = w.phase();
            w.clock.follow(phase, after);
        }
        if self.settings.running {
            let speed = self.settings.speed;
            // Until the picture is ready, run as fast as a responsive UI allows.
            let racing = self.racing();
            let budget = if racing {
                fast_budget(self.other.unwrap_or(MIN_FAST_BUDGET))
            } else {
                speed.budget_ms.clamp(1.0, 100.0) * 1e-3
            };
            let budget = (budget - refresh).max(0.5e-3);
            // Real time: each world aims at where it should be, catching up on what a
            // busy frame left undone, but never by more than MAX_FRAME_GAP.
            let target = |w: &World| {
                if speed.max || racing {
                    return f64::INFINITY;
                }
                let t = w.sim.time();
                let behind = w.target.map_or(t, |old| old.max(t));
                (behind + speed.factor * gap).min(t + speed.factor * MAX_FRAME_GAP)
            };
            let mut targets = vec![target(&self.a)];
            self.a.target = targets[0].is_finite().then_some(targets[0]);
            let mut worlds: Vec<&mut dyn super::budget::Chunked> = vec![&mut self.a];
            if let Some(b) = &mut self.b {
                let tb = target(b);
                b.target = tb.is_finite().then_some(tb);
                targets.push(tb);
                worlds.push(b);
            }
            report = self.stepper.step(&mut worlds, &targets, budget, clock);
            self.notice_stalls();
        } else {
            self.a.target = None;
            if let Some(b) = &mut self.b {
                b.target = None;
            }
        }
        self.last_step = report.wall;
        let w = &mut self.window;
        w.events += report.events;
        w.step_wall += report.wall;
        w.behind |= !report.reached && !self.settings.speed.max;
        let span = now - start;
        if span >= RATE_WINDOW {
            self.rates = Rates {
                fps: f64::from(w.frames) / span,
                events_per_s: w.events as f64 / span,
                sim_per_wall: (self.a.sim.time() - w.sim_start) / span,
                behind: w.behind,
                step_ms: 1e3 * w.step_wall / f64::from(w.frames),
                frame_cpu_ms: self.rates.frame_cpu_ms,
            };
            self.window = RateWindow::default();
            self.window.start = Some(now);
            self.window.sim_start = self.a.sim.time();
        }
        report
    }

    /// A notice, once, for each simulation whose clock stopped (the core stalled): it stays
    /// paused until a parameter change or a restart.
    fn notice_stalls(&mut self) {
        let worlds = std::iter::once(("A", &self.a)).chain(self.b.as_ref().map(|b| ("B", b)));
        for (name, w) in worlds {
            if let Some(stall) = w.sim.stall() {
                let msg = format!("{name}: {stall}; {STALL_NOTICE}");
                if !self.notices.contains(&msg) {
                    self.notices.push(msg);
                }
            }
        }
    }

    /// Runs the simulations ahead of the first frame, as fast as they go, until every
    /// picture is ready or [`HEAD_START`] wall s have passed (`clock` gives wall time in s).
    /// The page is still loading then (wasm compiled, the canvas not yet drawn), so no one
    /// waits for it, and the first frame already shows the scene's flow, or comes closer
    /// to it; where rendering is slow (a software-rendered page draws a few frames per
    /// second) this saves most of the opening's racing frames. The time to picture counts
    /// from here.
    pub fn head_start(&mut self, clock: &dyn Fn() -> f64) {
        let start = clock();
        for w in std::iter::once(&mut self.a).chain(self.b.as_mut()) {
            w.clock.follow(w.phase(), start);
        }
        while self.settings.running && self.racing() && clock() - start < HEAD_START {
            let budget = (HEAD_START - (clock() - start)).min(HEAD_START_STEP);
            let mut worlds: Vec<&mut dyn super::budget::Chunked> = vec![&mut self.a];
            if let Some(b) = &mut self.b {
                worlds.push(b);
            }
            let targets = vec![f64::INFINITY; worlds.len()];
            self.stepper.step(&mut worlds, &targets, budget, clock);
            self.refresh_measurements(true);
            let now = clock();
            for w in std::iter::once(&mut self.a).chain(self.b.as_mut()) {
                w.clock.follow(w.phase(), now);
            }
        }
    }

    /// Whether the app races: some simulation has no ready picture yet (it settles or
    /// averages), so it runs as fast as a responsive UI allows, whatever the chosen speed.
    pub fn racing(&self) -> bool {
        std::iter::once(&self.a)
            .chain(self.b.as_ref())
            .any(|w| w.phase() != Phase::Converged)
    }

    /// Runs every simulation until its flow picture is ready, for at most `max`
    /// simulated seconds each (deterministic: for headless renderings and tests), or
    /// until it stalls: then the error names the simulation and what stalled it.
    pub fn run_until_picture(&mut self, max: f64) -> Result<(), String> {
        self.sync_tracers();
        let f = self.settings.fields;
        for w in std::iter::once(&mut self.a).chain(self.b.as_mut()) {
            w.run_until_picture(&f, PICTURE_CHECK, max);
        }
        self.stalled()
    }

    /// An error naming each simulation that stalled (A, B) and why, if one did.
    pub fn stalled(&self) -> Result<(), String> {
        let worlds = std::iter::once(("A", &self.a)).chain(self.b.as_ref().map(|b| ("B", b)));
        let stalls: Vec<String> = worlds
            .filter_map(|(name, w)| w.stall().map(|s| format!("{name}: {s}")))
            .collect();
        if stalls.is_empty() {
            Ok(())
        } else {
            Err(stalls.join("; "))
        }
    }

    /// Restarts from another random start: the next seed of a fixed sequence.
    pub fn new_seed(&mut self) {
        let next = self
            .settings
            .seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407)
            >> 40;
        self.set_seed(next);
    }

    /// Restarts after a stall from another random start (the same seed would stall again,
    /// at the same moment), and drops the stall's notice.
    pub fn restart_after_stall(&mut self) {
        self.notices.retain(|n| !n.contains(STALL_NOTICE));
        self.new_seed();
    }

    /// Sets the reference flow A is measured against (see [`Session::reference`]).
    pub fn set_reference(&mut self, r: super::reference::Reference) {
        let f = r.fields();
        self.reference = Some((r, f));
    }

    /// A's picture against the reference: its name, the correlation of A's flow with it,
    /// and both intensities (null without a reference or maps).
    pub fn reference_status(&self) -> serde_json::Value {
        let Some((r, f)) = &self.reference else {
            return serde_json::Value::Null;
        };
        let snap = self.a.measure.snapshot();
        let correlation = snap
            .map(|s| grainbox_measure::picture::velocity_correlation(&s.fields, f))
            .filter(|c| c.is_finite());
        serde_json::json!({
            "name": r.name,
            "correlation": correlation,
            "intensity": r.intensity,
            "intensity_err": r.intensity_err,
        })
    }

    /// Recomputes fields and analysis if they are due (or `force`).
    pub fn refresh_measurements(&mut self, force: bool) {
        let f = self.settings.fields;
        self.a.measure.refresh(&self.a.sim, &f, force);
        if let Some(b) = &mut self.b {
            b.measure.refresh(&b.sim, &f, force);
        }
    }

    /// The status for tests and embedding (`window.grainbox.status()`), as JSON; with
    /// [`Session::places`] as its keys `sliders`, `drawer_button`, `drawer_open` and `box`.
    pub fn status(&self) -> serde_json::Value {
        let world = |w: &World| {
            let snap = w.measure.snapshot();
            let relaxation = w.measure.relaxation();
            serde_json::json!({
                "phase": w.phase().as_str(),
                "time_to_picture": w.clock.time_to_picture,
                "phases": w.clock.history.iter()
                    .map(|(p, t)| serde_json::json!({ "phase": p.as_str(), "at": t }))
                    .collect::<Vec<_>>(),
                "settled_at": relaxation.since(),
                "settled": matches!(relaxation, grainbox_measure::relaxation::RelaxState::Settled { .. }),
                "picture_ready_at": w.measure.ready_at(),
                "sim_time": w.sim.time(),
                "events": w.sim.counters().total(),
                "counters": w.sim.counters(),
                "n": w.sim.len(),
                "generation": w.sim.generation(),
                "params": w.sim.params().resolved_json(),
                "mean_packing": w.mean_packing(),
                "fields": snap.map(|s| s.summary_json()),
                "stall": w.stall(),
            })
        };
        let mut status = world(&self.a);
        if let Some(map) = status.as_object_mut() {
            map.insert("announce".into(), serde_json::json!(self.announced));
            map.insert("fps".into(), serde_json::json!(self.rates.fps));
            map.insert(
                "events_per_s".into(),
                serde_json::json!(self.rates.events_per_s),
            );
            map.insert(
                "sim_per_wall".into(),
                serde_json::json!(self.rates.sim_per_wall),
            );
            map.insert(
                "frame_cpu_ms".into(),
                serde_json::json!(self.rates.frame_cpu_ms),
            );
            map.insert("running".into(), serde_json::json!(self.settings.running));
            map.insert("racing".into(), serde_json::json!(self.racing()));
            map.insert("reference".into(), self.reference_status());
            map.insert("view".into(), serde_json::json!(self.view_rect));
            if let serde_json::Value::Object(places) = serde_json::json!(self.places) {
                map.extend(places);
            }
            map.insert("scene".into(), serde_json::json!(self.settings.scene));
            map.insert("seed".into(), serde_json::json!(self.settings.seed));
            map.insert(
                "query".into(),
                serde_json::json!(super::url::query_from_settings(&self.settings)),
            );
            map.insert("messages".into(), serde_json::json!(self.notices));
            let graphics = self.graphics.as_ref();
            map.insert(
                "backend".into(),
                serde_json::json!(graphics.map(|g| g.backend)),
            );
            map.insert(
                "adapter".into(),
                serde_json::json!(graphics.map(|g| &g.adapter)),
            );
            map.insert(
                "error".into(),
                serde_json::json!(self.error.as_ref().map(ToString::to_string)),
            );
            map.insert(
                "b".into(),
                self.b.as_ref().map_or(serde_json::Value::Null, world),
            );
        }
        status
    }
}

/// The default parameters always run; if they did not, nothing could be shown.
#[cold]
fn unreachable_world(e: &ParamError) -> World {
    panic!("the default parameters cannot run: {e}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use grainbox_core::Gravity;
    use std::cell::Cell;

    fn small() -> Settings {
        let mut s = Settings::default();
        s.params.n = 200;
        s
    }

    #[test]
    fn a_change_reaches_the_running_simulation_without_restart() {
        let mut s = Session::new(small());
        s.a.sim.advance(0.05);
        let t = s.a.sim.time();
        s.set(ParamKey::AlphaW, 0.5).expect("valid");
        assert_eq!(s.a.sim.params().alpha_w, 0.5);
        assert_eq!(s.settings.params.alpha_w, 0.5);
        assert_eq!(s.a.sim.time(), t, "no restart");
        assert!(s.error.is_none());
    }

    #[test]
    fn a_refused_change_keeps_the_last_good_value() {
        let mut s = Session::new(small());
        let before = s.settings.params;
        let e = s.set(ParamKey::AlphaW, 7.0).expect_err("outside [0, 1]");
        assert_eq!(e.key, "alpha_w");
        let e = s.set(ParamKey::N, 1_000_000).expect_err("does not fit");
        assert_eq!(e.key, "n");
        assert_eq!(s.settings.params, before);
        assert_eq!(*s.a.sim.params(), before);
        assert!(s.error.is_some());
        s.set(ParamKey::AlphaW, 0.6).expect("valid");
        assert!(s.error.is_none(), "a good change clears the error");
    }

    #[test]
    fn b_follows_a_except_for_its_key() {
        let mut s = Session::new(small());
        s.set_ab(true, ParamKey::AlphaW, 1.0).expect("valid");
        let b = s.b.as_ref().expect("B runs");
        assert_eq!(b.sim.params().alpha_w, 1.0);
        s.set(ParamKey::Tilt, 0.08).expect("valid");
        s.set(ParamKey::AlphaW, 0.3).expect("valid");
        let b = s.b.as_ref().expect("B runs");
        assert_eq!(b.sim.params().gravity, Gravity::Tilt(0.08));
        assert_eq!(b.sim.params().alpha_w, 1.0);
        assert!(s.set_ab(true, ParamKey::AlphaW, 7.0).is_err());
        assert_eq!(
            s.settings.ab.value,
            ParamValue::Number(1.0),
            "a bad override changes nothing"
        );
        assert!(s.b.is_some());
        s.set_ab(false, ParamKey::AlphaW, 1.0).expect("off");
        assert!(s.b.is_none());
    }

    /// The A/B box's text is parsed once; a new key the old text is no value of starts
    /// from A's value (so the key list never gets stuck), a bad text changes nothing.
    #[test]
    fn a_b_text_is_parsed_at_the_box() {
        let mut s = Session::new(small());
        s.set_ab_text(true, ParamKey::AlphaW, "0.5").expect("valid");
        assert_eq!(s.settings.ab.value, ParamValue::Number(0.5));
        let err = s
            .set_ab_text(true, ParamKey::AlphaW, "soft")
            .expect_err("not a number");
        assert!(err.contains("alpha_w"), "{err}");
        assert!(
            s.notices.iter().any(|n| n.contains("'soft'")),
            "{:?}",
            s.notices
        );
        assert_eq!(s.settings.ab.value, ParamValue::Number(0.5), "unchanged");
        s.set_ab_text(true, ParamKey::Base, "0.5")
            .expect("A's base");
        assert_eq!(
            (s.settings.ab.key, s.settings.ab.value),
            (ParamKey::Base, ParamValue::Base(s.settings.params.base))
        );
        s.set_ab_text(true, ParamKey::Base, "piston")
            .expect("valid");
        let b = s.b.as_ref().expect("B runs");
        assert_eq!(b.sim.params().base, grainbox_core::BaseModel::Piston);
    }

    #[test]
    fn frames_race_to_the_picture_then_keep_real_time_and_stop_when_paused() {
        let mut s = Session::new(small());
        let wall = Cell::new(0.0);
        // Settling: the frames race ahead of real time (this clock does not even move
        // while stepping; the chunk limit ends each frame). A picture needs 10 s of
        // averaging after the gas has settled: more than the first frames can run.
        for k in 0..3 {
            s.frame(&|| wall.get());
            wall.set(wall.get() + 0.02);
            if k == 0 {
                assert!(s.racing(), "racing from the start");
            }
        }
        assert!(s.a.sim.time() > 1.0, "{} s in 0.06 s", s.a.sim.time());
        s.run_until_picture(300.0).expect("no stall");
        assert_eq!(s.a.phase(), Phase::Converged);
        assert!(!s.racing(), "the picture is ready: the chosen speed again");
        let t0 = s.a.sim.time();
        for _ in 0..10 {
            s.frame(&|| wall.get());
            wall.set(wall.get() + 0.02);
        }
        // 10 gaps of 20 ms at factor 1.
        assert!(
            (s.a.sim.time() - t0 - 0.2).abs() < 1e-9,
            "{}",
            s.a.sim.time() - t0
        );
        s.settings.running = false;
        let t = s.a.sim.time();
        s.frame(&|| wall.get() + 1.0);
        assert_eq!(s.a.sim.time(), t);
        s.step_once();
        assert!((s.a.sim.time() - t - STEP_SECONDS).abs() < 1e-9);
    }

    #[test]
    fn scenes_and_resets() {
        let mut s = Session::new(small());
        s.select_scene("elastic-walls");
        assert_eq!(s.a.sim.params().alpha_w, 1.0);
        s.set(ParamKey::AlphaW, 0.4).expect("valid");
        s.reset_to_scene();
        assert_eq!(s.a.sim.params().alpha_w, 1.0);
        assert_eq!(s.a.sim.time(), 0.0);
        s.select_scene("nowhere");
        assert!(s.notices.iter().any(|n| n.contains("nowhere")));
    }

    /// Both collapse guards off on a dense inelastic pile: it stalls within 0.1 s.
    fn stalling() -> Settings {
        let mut s = Settings::default();
        for (key, value) in [
            ("n", "300"),
            ("lx", "20"),
            ("ly", "60"),
            ("g_eff", "9810"),
            ("alpha", "0.6"),
            ("alpha_w", "0.5"),
            ("base", "elastic"),
            ("tc", "0"),
            ("v_el", "0"),
        ] {
            s.params.set(key, value).expect("valid");
        }
        s
    }

    /// A stall in the app's frames (chunks of events, as the page runs them) is seen:
    /// a notice that names it and offers a restart, `status().stall`, the headless loop
    /// returning the error; the restart runs again from another seed.
    #[test]
    fn a_stall_in_the_frames_is_noticed_and_reported() {
        let mut s = Session::new(stalling());
        let wall = Cell::new(0.0);
        for _ in 0..400 {
            wall.set(wall.get() + 0.02);
            s.frame(&|| wall.get());
            if s.a.sim.stall().is_some() {
                break;
            }
        }
        let stall = s.a.stall().expect("the pile stalls");
        assert!(stall.contains("collapse guards are off"), "{stall}");
        assert!(
            s.notices
                .iter()
                .any(|n| n.contains(STALL_NOTICE) && n.starts_with("A: ")),
            "{:?}",
            s.notices
        );
        assert_eq!(s.status()["stall"], serde_json::json!(stall));
        let err = s.run_until_picture(10.0).expect_err("stalled");
        assert!(err.contains("stalled"), "{err}");
        let seed = s.settings.seed;
        s.restart_after_stall();
        assert_ne!(s.settings.seed, seed);
        assert!(s.a.sim.stall().is_none());
        assert!(!s.notices.iter().any(|n| n.contains(STALL_NOTICE)));
    }

    /// The headless loops stop at a stall instead of running to their end on a frozen
    /// clock: settling returns at once, with the time the clock stopped at.
    #[test]
    fn headless_loops_stop_at_a_stall() {
        let mut s = Session::new(stalling());
        let since = s.a.settle(20.0);
        assert!(since.is_none(), "settled at {since:?}");
        assert!(s.a.sim.time() < 1.0, "ran on to t = {}", s.a.sim.time());
        assert!(s.a.stall().is_some());
    }

    #[test]
    fn status_has_what_the_browser_test_reads() {
        let s = Session::new(small());
        let v = s.status();
        for key in [
            "sim_time",
            "events",
            "n",
            "params",
            "fps",
            "query",
            "messages",
            "sliders",
            "drawer_button",
            "drawer_open",
            "box",
        ] {
            assert!(v.get(key).is_some(), "no {key} in {v}");
        }
        assert_eq!(
            v["sliders"],
            serde_json::json!({}),
            "no frame drew a slider yet"
        );
        assert_eq!(v["n"], 200);
        assert_eq!(v["params"]["alpha_w"], 0.7);
    }
}

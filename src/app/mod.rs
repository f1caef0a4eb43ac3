//! The egui app: a thin layer over [`grainbox_core`].
//!
//! - [`session::Session`] holds the settings and the running simulations; every control
//!   (sliders, keyboard, URL, the `window.grainbox` hook) changes them through it.
//! - Each frame: shortcuts, stepping within the frame budget ([`budget`]), then the
//!   readouts bar, the side panel ([`panel`]), the plots ([`plots`]) and the view
//!   ([`view`]: disks in one mesh, maps as textures, convection overlay).
//! - Settings persist with eframe's storage; on the web the URL's query string sets the
//!   initial state and follows the controls ([`url`]).

pub mod accuracy;
pub mod announce;
pub mod budget;
pub mod compact;
pub mod disks;
pub mod export;
pub mod flow;
#[cfg(target_arch = "wasm32")]
pub mod hook;
pub mod keys;
pub mod lesson;
pub mod lesson_bar;
pub mod maps;
pub mod measure;
pub mod panel;
pub mod places;
pub mod plots;
pub mod present;
pub mod probe;
pub mod readouts;
pub mod reference;
pub mod session;
pub mod speed;
pub mod state;
pub mod tracers;
pub mod transform;
pub mod url;
pub mod view;
#[cfg(target_arch = "wasm32")]
pub mod web;
pub mod world;

#[cfg(test)]
mod classroom_tests;
#[cfg(test)]
mod slider_tests;
#[cfg(test)]
mod small_screen_tests;
#[cfg(test)]
mod tests;

use std::cell::RefCell;
use std::rc::Rc;

use web_time::Instant;

use session::Session;
use state::Settings;

/// The grainbox app shown in the browser and in the native window.
pub struct GrainboxApp {
    session: Rc<RefCell<Session>>,
    view: view::ViewCache,
    ab_value: String,
    shot: Option<export::PendingShot>,
    follower: url::UrlFollower,
    clock: Instant,
    /// In presentation mode or on a compact screen: whether the full panel is open
    /// beside the strip or as the drawer.
    panel_open: bool,
    /// When the live region changes ([`announce::Announcer`]).
    announcer: announce::Announcer,
    /// The panel summary last put on the page for screen readers.
    summary: String,
}

impl GrainboxApp {
    /// Creates the app, restoring saved settings when there are any; on the web the
    /// URL's query string wins over them.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let saved: Settings = cc
            .storage
            .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
            .unwrap_or_default();
        #[cfg(target_arch = "wasm32")]
        let query = web::query();
        #[cfg(not(target_arch = "wasm32"))]
        let query = std::env::var("GRAINBOX_QUERY").unwrap_or_default();
        let app = Self::from_query(&query, saved);
        app.session().graphics = cc.wgpu_render_state.as_ref().map(|rs| {
            let info = rs.adapter.get_info();
            let parts = [info.name, info.driver, info.driver_info];
            session::Graphics {
                backend: info.backend.to_str(),
                adapter: parts
                    .into_iter()
                    .filter(|p| !p.is_empty())
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        });
        let clock = app.clock;
        app.session()
            .head_start(&move || clock.elapsed().as_secs_f64());
        #[cfg(target_arch = "wasm32")]
        hook::install(app.session.clone(), cc.egui_ctx.clone());
        app
    }

    /// The app for `query` (see [`url::settings_from_query`]) over `saved` settings; bad
    /// values are listed in the panel.
    pub fn from_query(query: &str, saved: Settings) -> Self {
        let outcome = url::settings_from_query(query, &saved);
        let mut session = Session::new(outcome.settings);
        session.notices.extend(outcome.messages);
        Self::with_session(session)
    }

    /// The app around `session`.
    pub fn with_session(session: Session) -> Self {
        let ab_value = session.settings.ab.value.to_string();
        Self {
            session: Rc::new(RefCell::new(session)),
            view: view::ViewCache::default(),
            ab_value,
            shot: None,
            follower: url::UrlFollower::default(),
            clock: Instant::now(),
            panel_open: false,
            announcer: announce::Announcer::default(),
            summary: String::new(),
        }
    }

    /// The session (settings and simulations), for tests and embedding.
    pub fn session(&self) -> std::cell::RefMut<'_, Session> {
        self.session.borrow_mut()
    }

    /// Handles finished screenshots and the export buttons.
    fn exports(
        &mut self,
        ctx: &egui::Context,
        session: &mut Session,
        actions: panel::PanelActions,
    ) {
        let scene = session.settings.scene.clone();
        let t = session.a.sim.time();
        if actions.export_png && self.shot.is_none() {
            let name = export::file_name(&scene, t, "png");
            self.shot = Some(export::PendingShot::request(ctx, self.view.rect, name));
        }
        if let Some(shot) = &self.shot {
            if let Some((name, image)) = shot.take() {
                self.shot = None;
                report(session, export::save_png(&name, &image));
            } else {
                ctx.request_repaint();
            }
        }
        if actions.export_csv {
            let worlds: Vec<(&str, &world::World)> = std::iter::once(("A", &session.a))
                .chain(session.b.as_ref().map(|b| ("B", b)))
                .collect();
            let csv = export::fields_csv(&worlds);
            let name = export::file_name(&scene, t, "csv");
            let result = export::save_text(&name, "text/csv", &csv);
            report(session, result);
        }
    }
}

/// Shows the outcome of an export as a notice.
fn report(session: &mut Session, result: Result<String, String>) {
    session.notices.retain(|n| !n.starts_with("export: "));
    session.notices.push(match result {
        Ok(m) | Err(m) => format!("export: {m}"),
    });
}

impl eframe::App for GrainboxApp {
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if let Ok(session) = self.session.try_borrow() {
            eframe::set_value(storage, eframe::APP_KEY, &session.settings);
        }
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.show(ui);
    }
}

impl GrainboxApp {
    /// Draws one frame of the whole app into `ui` (the root): steps the simulations,
    /// then the readouts bar, the side panel, the plots and the view. This is all that
    /// [`eframe::App::ui`] does, so headless renderers (the snapshot tests,
    /// `grainbox snapshot`) call it to draw exactly what the window shows.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        let started = Instant::now();
        let ctx = ui.ctx().clone();
        let shared = self.session.clone();
        let Ok(mut session) = shared.try_borrow_mut() else {
            return;
        };
        keys::handle(&ctx, &mut session);
        session.places.clear();
        let clock = self.clock;
        session.frame(&move || clock.elapsed().as_secs_f64());

        let present = session.settings.present;
        let compact = !present && compact::is_compact(ui.max_rect().size());
        let mut actions = panel::PanelActions::default();
        if compact {
            compact::touch_style(ui.style_mut());
            egui::Panel::top("readouts").show(ui, |ui| {
                compact::bar(ui, &mut session, &mut self.panel_open)
            });
        } else if present {
            egui::Panel::top("readouts").show(ui, |ui| present::readouts(ui, &session));
            egui::Panel::left("strip")
                .exact_size(present::STRIP_W)
                .resizable(false)
                .show(ui, |ui| {
                    present::strip(ui, &mut session, &mut self.panel_open)
                });
        } else {
            egui::Panel::top("readouts").show(ui, |ui| readouts::show(ui, &session));
        }
        if compact && self.panel_open {
            actions = egui::Panel::left("controls")
                .resizable(false)
                .exact_size(compact::DRAWER_W.min(ui.max_rect().width() - 40.0))
                .show(ui, |ui| panel::show(ui, &mut session, &mut self.ab_value))
                .inner;
        } else if !compact && (!present || self.panel_open) {
            actions = egui::Panel::left("controls")
                .resizable(true)
                .default_size(310.0)
                .show(ui, |ui| panel::show(ui, &mut session, &mut self.ab_value))
                .inner;
        }
        if session.settings.lesson.is_some() {
            egui::Panel::bottom("lesson")
                .show(ui, |ui| lesson_bar::show(ui, &mut session, present));
        }
        if session.settings.fields.plots && !present && !compact {
            egui::Panel::bottom("plots")
                .resizable(true)
                .default_size(200.0)
                .show(ui, |ui| plots::show(ui, &session));
        }
        egui::CentralPanel::default().show(ui, |ui| view::show(ui, &session, &mut self.view));
        let r = self.view.rect;
        session.view_rect = Some([r.min.x, r.min.y, r.max.x, r.max.y]);
        session.places.sim_box = self
            .view
            .first_box
            .map(|b| places::css_rect(b, ctx.zoom_factor()));

        self.exports(&ctx, &mut session, actions);
        self.announce(&mut session);
        let query = url::query_from_settings(&session.settings);
        if let Some(q) = self
            .follower
            .update(&query, self.clock.elapsed().as_secs_f64())
        {
            #[cfg(target_arch = "wasm32")]
            web::replace_query(&q);
            #[cfg(not(target_arch = "wasm32"))]
            let _ = q;
        } else if self.follower_pending(&query) {
            ctx.request_repaint_after(std::time::Duration::from_secs_f64(url::URL_WRITE_INTERVAL));
        }
        if session.settings.running {
            ctx.request_repaint();
        }
        let ms = 1e3 * started.elapsed().as_secs_f64();
        let r = &mut session.rates;
        r.frame_cpu_ms = if r.frame_cpu_ms > 0.0 {
            0.9 * r.frame_cpu_ms + 0.1 * ms
        } else {
            ms
        };
    }
}

impl GrainboxApp {
    /// Puts what the view shows and the panel's values on the page for screen readers,
    /// when they changed ([`announce`]; only the web build has a page).
    fn announce(&mut self, session: &mut Session) {
        let live = self.announcer.update(session);
        if let Some(text) = &live {
            session.announced.clone_from(text);
        }
        let summary = announce::panel_summary(session);
        let new_summary = (summary != self.summary).then_some(summary);
        #[cfg(target_arch = "wasm32")]
        web::announce(live.as_deref(), new_summary.as_deref());
        if let Some(summary) = new_summary {
            self.summary = summary;
        }
    }

    /// Whether the URL still has to catch up with `query`.
    fn follower_pending(&self, query: &str) -> bool {
        self.follower.written() != Some(query)
    }
}

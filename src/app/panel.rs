//! The side panel: scene, run controls, live parameter sliders (every change goes to the
//! running simulation through [`Session::set`]), view and field settings with the
//! accuracy presets, the standard-error toggle and the target error, export.

use egui::{Color32, ComboBox, RichText, Slider, SliderClamping, Ui};

use super::accuracy::{Convergence, Estimate, Preset, TARGET_RANGE, estimate};
use super::measure::DT_RANGE;
use super::places::SliderRow;
use super::session::Session;
use super::state::{DEFAULT_TRACERS, Layout, MAX_TRACERS, MapScale};
use grainbox_core::params::{ParamKind, ParamSlider};
use grainbox_core::{BaseModel, Gravity, ParamKey, ParamValue, scenes};

/// What the panel asks the app to do after this frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PanelActions {
    /// Save a PNG of the view.
    pub export_png: bool,
    /// Save the fields as CSV.
    pub export_csv: bool,
}

/// Colour of error messages.
pub const ERROR_COLOUR: Color32 = Color32::from_rgb(255, 110, 100);

/// The whole panel.
pub fn show(ui: &mut Ui, session: &mut Session, ab_value: &mut String) -> PanelActions {
    let mut actions = PanelActions::default();
    egui::ScrollArea::vertical().show(ui, |ui| {
        lesson(ui, session);
        scene(ui, session);
        ui.separator();
        run(ui, session);
        ui.separator();
        notices(ui, session);
        parameters(ui, session);
        ui.separator();
        view(ui, session, ab_value);
        ui.separator();
        fields(ui, session);
        ui.separator();
        ui.horizontal(|ui| {
            ui.label("Export:");
            actions.export_png = ui
                .button("PNG")
                .on_hover_text("save a picture of the view")
                .clicked();
            actions.export_csv = ui
                .button("CSV")
                .on_hover_text("save the fields (ν, u, T and errors per cell)")
                .clicked();
        });
    });
    actions
}

/// Starts or ends the lesson, and presentation mode.
fn lesson(ui: &mut Ui, session: &mut Session) {
    ui.horizontal_wrapped(|ui| {
        if session.settings.lesson.is_some() {
            if ui
                .button("End the lesson")
                .on_hover_text("the simulation goes on as it is")
                .clicked()
            {
                session.settings.lesson = None;
            }
        } else if ui
            .button(format!("Lesson: {}", super::lesson::TITLE))
            .on_hover_text(format!(
                "{} steps through the paper's argument, each with what to look at; \
                 the right and left arrows (or Page Down and Page Up) step through it",
                super::lesson::STEPS.len()
            ))
            .clicked()
        {
            session.lesson_step(0);
        }
        let s = &mut session.settings;
        ui.toggle_value(&mut s.present, "Present").on_hover_text(
            "p: presentation mode, for a projector: large readouts, the panel folded",
        );
    });
    ui.separator();
}

fn scene(ui: &mut Ui, session: &mut Session) {
    let heading = ui.heading("Scene");
    let all = scenes::all();
    let mut chosen = session.settings.scene.clone();
    ComboBox::from_id_salt("scene")
        .selected_text(&chosen)
        .width(ui.available_width() - 8.0)
        .show_ui(ui, |ui| {
            for s in &all {
                ui.selectable_value(&mut chosen, s.name.to_owned(), s.name)
                    .on_hover_text(s.description);
            }
        })
        .response
        .labelled_by(heading.id)
        .on_hover_text(super::keys::scene_keys());
    if chosen != session.settings.scene {
        session.select_scene(&chosen);
    }
    if let Some(s) = all.iter().find(|s| s.name == session.settings.scene) {
        ui.label(RichText::new(s.description).small());
    }
    if ui
        .button("Reset to scene")
        .on_hover_text("put back this scene's parameters and start again")
        .clicked()
    {
        session.reset_to_scene();
    }
}

fn run(ui: &mut Ui, session: &mut Session) {
    ui.horizontal(|ui| {
        let running = session.settings.running;
        if ui
            .button(if running { "Pause" } else { "Play" })
            .on_hover_text("space")
            .clicked()
        {
            session.settings.running = !running;
        }
        if ui.button("Step").on_hover_text("s").clicked() {
            session.settings.running = false;
            session.step_once();
        }
        if ui
            .button("Reset")
            .on_hover_text("r: start again from t = 0 with these parameters")
            .clicked()
        {
            session.restart();
        }
    });
    let speed = &mut session.settings.speed;
    ui.checkbox(&mut speed.max, "as fast as possible")
        .on_hover_text("use the whole frame budget, whatever the simulated time");
    ui.add_enabled(
        !speed.max,
        Slider::new(&mut speed.factor, 0.01..=100.0)
            .logarithmic(true)
            .text("× real time"),
    );
    ui.add(
        Slider::new(&mut speed.budget_ms, 1.0..=30.0)
            .text("ms/frame budget")
            .integer(),
    );
    ui.horizontal(|ui| {
        let mut seed = session.settings.seed;
        let label = ui.label("seed");
        let r = ui
            .add(egui::DragValue::new(&mut seed))
            .labelled_by(label.id);
        if r.changed() && seed != session.settings.seed {
            session.set_seed(seed);
        }
        if ui
            .button("new")
            .on_hover_text("another random start")
            .clicked()
        {
            session.new_seed();
        }
    });
}

fn notices(ui: &mut Ui, session: &mut Session) {
    if let Some(e) = &session.error {
        ui.colored_label(ERROR_COLOUR, format!("! {e}"));
    }
    let mut dismiss = None;
    let mut restart = false;
    for (i, n) in session.notices.iter().enumerate() {
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(ERROR_COLOUR, format!("! {n}"));
            if n.contains(super::session::STALL_NOTICE)
                && ui
                    .small_button("restart")
                    .on_hover_text("start again from another random start (a new seed)")
                    .clicked()
            {
                restart = true;
            }
            if ui.small_button("x").on_hover_text("dismiss").clicked() {
                dismiss = Some(i);
            }
        });
    }
    if restart {
        session.restart_after_stall();
    } else if let Some(i) = dismiss {
        session.notices.remove(i);
    }
}

/// A live slider for `key`, as its row of the table describes it (range, caption,
/// logarithmic, whole numbers for counts); returns whether it changed the simulation. It
/// shows what the key stands for now, derived or not (the tilt that gives a fixed g_eff;
/// a value beyond its ends as it is, not clamped), and only a move by the user sets it.
fn slider(ui: &mut Ui, session: &mut Session, key: ParamKey) -> bool {
    let spec = key.spec();
    let Some(ParamSlider { range, log }) = spec.slider else {
        return false;
    };
    let mut v = session.settings.params.resolved(key).unwrap_or(range.1);
    let count = spec.kind == ParamKind::Count;
    let mut s = Slider::new(&mut v, range.0..=range.1)
        .text(spec.caption())
        .logarithmic(log)
        .clamping(SliderClamping::Edits);
    if count {
        s = s.integer();
    }
    // An id of its own: egui follows a drag by the widget's id, and an automatic id
    // (even under push_id) counts the widgets above it, so a drag that cleared an error
    // line above the sliders (or showed one) would lose its slider after one step.
    let id = ui.scope_id().with(("param-slider", key.name()));
    let mut r = ui
        .scope_builder(egui::UiBuilder::new().scope_id(id), |ui| ui.add(s))
        .inner;
    if let Some(hint) = super::keys::hint(key) {
        r = r.on_hover_text(hint);
    }
    let row = SliderRow {
        key,
        range,
        log,
        integer: count,
        value: v,
    };
    session.places.record_slider(ui, &r, row);
    if r.changed() {
        let value = if count {
            ParamValue::Count(v.round().max(0.0) as usize)
        } else {
            ParamValue::Number(v)
        };
        return session.set(key, value).is_ok();
    }
    false
}

fn parameters(ui: &mut Ui, session: &mut Session) {
    ui.heading("Parameters");
    let p = session.settings.params;
    slider(ui, session, ParamKey::Tilt);
    let gravity = match p.gravity {
        Gravity::Tilt(theta) => format!(
            "θ = {:.2}° · g_eff = {:.0} mm/s²",
            theta.to_degrees(),
            p.g_eff()
        ),
        Gravity::Fixed(g) => format!("g_eff = {g:.0} mm/s², set directly (a tilt takes over)"),
    };
    ui.label(RichText::new(gravity).small());
    slider(ui, session, ParamKey::Freq);
    ui.label(
        RichText::new(format!(
            "v0 = {:.0} mm/s · Γ = A(2πf)²/g_eff = {:.1}",
            p.v0(),
            p.gamma()
        ))
        .small(),
    );
    slider(ui, session, ParamKey::N);
    ui.label(RichText::new(format!("{:.2} layers at rest", p.layers())).small());
    slider(ui, session, ParamKey::AlphaW);

    egui::CollapsingHeader::new("More parameters")
        .default_open(false)
        .show(ui, |ui| {
            for key in [
                ParamKey::GEff,
                ParamKey::Alpha,
                ParamKey::Amp,
                ParamKey::Lx,
                ParamKey::Ly,
                ParamKey::WallAngle,
            ] {
                slider(ui, session, key);
            }
            choice(ui, session, ParamKey::Base);
            if session.settings.params.base == BaseModel::Piston {
                slider(ui, session, ParamKey::AlphaB);
            }
            choice(ui, session, ParamKey::Top);
        });
}

/// A row of buttons for a key with named values (`base`, `top`).
fn choice(ui: &mut Ui, session: &mut Session, key: ParamKey) {
    let spec = key.spec();
    let ParamKind::Choice(options) = spec.kind else {
        return;
    };
    let now = session.settings.params.value(key);
    ui.horizontal(|ui| {
        ui.label(spec.label);
        for &name in options {
            let Ok(value) = key.parse(name) else {
                continue;
            };
            if ui.selectable_label(now == value, name).clicked() && now != value {
                session.set(key, value).ok();
            }
        }
    });
}

fn view(ui: &mut Ui, session: &mut Session, ab_value: &mut String) {
    ui.heading("View");
    let s = &mut session.settings;
    ui.horizontal_wrapped(|ui| {
        ui.checkbox(&mut s.overlays.disks, "disks");
        ui.checkbox(&mut s.overlays.cells, "convection")
            .on_hover_text("mean velocity arrows, stream-function contours, roll centres");
        ui.checkbox(&mut s.overlays.density, "density ν");
        ui.checkbox(&mut s.overlays.temperature, "temperature T");
    });
    ui.horizontal(|ui| {
        let mut on = s.tracers > 0;
        let toggled = ui
            .checkbox(&mut on, "tracers")
            .on_hover_text(
                "follow a few disks, each in its own colour, with a trail of its last 3 s: \
                 watch one sink along a wall and rise in the middle",
            )
            .changed();
        if toggled {
            s.tracers = if on { DEFAULT_TRACERS } else { 0 };
        }
        if s.tracers > 0 {
            ui.add(Slider::new(&mut s.tracers, 1..=MAX_TRACERS).text("followed"));
        }
    });
    ComboBox::from_label("map colours")
        .selected_text(s.scale.label())
        .show_ui(ui, |ui| {
            for scale in MapScale::ALL {
                ui.selectable_value(&mut s.scale, scale, scale.label());
            }
        })
        .response
        .on_hover_text(
            "the colour scale of the density and temperature maps (URL scale=): the \
             paper's, or viridis or cividis, which read the same to colour-blind eyes",
        );
    ui.horizontal(|ui| {
        ui.checkbox(&mut s.colour_by_speed, "colour disks by speed");
        ui.checkbox(&mut s.whole_box, "whole box").on_hover_text(
            "show the whole box; else the view ends just above the gas (the cut is marked)",
        );
    });
    ui.horizontal(|ui| {
        ui.selectable_value(&mut s.layout, Layout::Single, "one box");
        ui.selectable_value(&mut s.layout, Layout::Three, "velocity | T | ν");
    });
    let (mut on, mut key) = (s.ab.on, s.ab.key);
    let mut text = s.ab.value.to_string();
    ui.checkbox(&mut on, "A/B comparison")
        .on_hover_text("run a second simulation B with one parameter changed, side by side");
    ui.horizontal(|ui| {
        let label = ui.label("B has");
        ComboBox::from_id_salt("ab-key")
            .selected_text(key.name())
            .width(80.0)
            .show_ui(ui, |ui| {
                for k in ParamKey::ALL {
                    ui.selectable_value(&mut key, k, k.name());
                }
            })
            .response
            .labelled_by(label.id);
        let label = ui.label("=");
        let r = ui
            .add(egui::TextEdit::singleline(ab_value).desired_width(60.0))
            .labelled_by(label.id)
            .on_hover_text("B's value; Enter to apply");
        if r.lost_focus() {
            text = ab_value.trim().to_owned();
        } else if !r.has_focus() {
            ab_value.clone_from(&text);
        }
    });
    let ab = s.ab;
    if on != ab.on || key != ab.key || text != ab.value.to_string() {
        session.set_ab_text(on, key, &text).ok();
    }
}

fn fields(ui: &mut Ui, session: &mut Session) {
    ui.heading("Fields");
    presets(ui, session);
    let f = &mut session.settings.fields;
    ui.add(Slider::new(&mut f.cell, 2.0..=50.0).text("map cell (mm)"));
    let mut ms = 1e3 * f.dt;
    let (lo, hi) = DT_RANGE;
    if ui
        .add(
            Slider::new(&mut ms, 1e3 * lo..=1e3 * hi)
                .logarithmic(true)
                .text("sample every (ms)"),
        )
        .on_hover_text("simulated time between two field samples")
        .changed()
    {
        f.dt = ms / 1e3;
    }
    let mut window = f.window > 0.0;
    ui.horizontal(|ui| {
        ui.selectable_value(&mut window, false, "cumulative");
        ui.selectable_value(&mut window, true, "window");
    });
    if window && f.window <= 0.0 {
        f.window = 10.0;
    } else if !window {
        f.window = 0.0;
    }
    if window {
        ui.add(
            Slider::new(&mut f.window, 0.5..=200.0)
                .logarithmic(true)
                .text("window (s)"),
        );
    }
    accuracy(ui, session);
    let f = &mut session.settings.fields;
    ui.checkbox(&mut f.plots, "plots");
    if f.plots {
        ui.add(Slider::new(&mut f.cut, 0.0..=1.0).text("cut height (× ly)"));
    }
    if ui
        .button("Restart averages")
        .on_hover_text("forget the samples so far (e.g. after the warm-up)")
        .clicked()
    {
        session.restart_averages();
    }
}

/// The accuracy presets, each with its measured price.
fn presets(ui: &mut Ui, session: &mut Session) {
    let s = &mut session.settings;
    let current = Preset::matching(&s.fields, &s.accuracy);
    ui.label("Accuracy preset:");
    for p in Preset::ALL {
        ui.horizontal(|ui| {
            let r = ui
                .selectable_label(current == Some(p), p.label())
                .on_hover_text(p.describe());
            ui.label(RichText::new(p.price_text()).small())
                .on_hover_text(p.price_details());
            if r.clicked() {
                p.apply(&mut s.fields, &mut s.accuracy);
            }
        });
    }
}

/// The standard-error toggle, the target error and the time it needs.
fn accuracy(ui: &mut Ui, session: &mut Session) {
    let s = &mut session.settings;
    ui.checkbox(&mut s.accuracy.stderr, "maps show standard error")
        .on_hover_text(
            "the density and temperature maps show each cell's relative standard error \
             (SE/value, %) instead of its value",
        );
    let maps_off = !(s.overlays.density || s.overlays.temperature) && s.layout == Layout::Single;
    if s.accuracy.stderr && maps_off {
        ui.label(RichText::new("(turn on density ν or temperature T under View)").small());
    }
    let mut pct = 100.0 * s.accuracy.target;
    let (lo, hi) = TARGET_RANGE;
    if ui
        .add(
            Slider::new(&mut pct, 100.0 * lo..=100.0 * hi)
                .logarithmic(true)
                .text("target error (%)"),
        )
        .changed()
    {
        s.accuracy.target = pct / 100.0;
    }
    let (target, window) = (s.accuracy.target, s.fields.window);
    // A's measured rate serves B too: both step to the same targets.
    let (rate, running) = (session.rates.sim_per_wall, s.running);
    let worlds = std::iter::once(("A", &session.a)).chain(session.b.as_ref().map(|b| ("B", b)));
    for (name, w) in worlds {
        let e = match w.measure.snapshot() {
            Some(snap) => {
                let x = Convergence::of(&snap.fields).overall();
                estimate(snap.fields.span, x, target, window, rate, running)
            }
            None => Estimate::Unknown,
        };
        let prefix = if session.b.is_some() {
            format!("{name}: ")
        } else {
            String::new()
        };
        ui.label(RichText::new(format!("{prefix}{}", e.text(target))).small());
    }
}

//! The central view: the box(es) to scale with disks, walls, piston and overlays. Single
//! layout: one pane per simulation with the chosen overlays; three-panel layout: velocity
//! | temperature | density per simulation (the paper's Fig. 2). A and B sit side by side.

use std::collections::HashMap;

use egui::{Align2, Color32, FontId, Painter, Rect, Ui, vec2};

use super::disks::{disk_mesh, draw_box};
use super::flow::{Segment, draw_flow, psi_contours};
use super::maps::{MapKind, MapTexture, colour_bar, draw_map};
use super::measure::Phase;
use super::session::Session;
use super::state::{Layout, Overlays};
use super::tracers::draw_tracers;
use super::transform::{BoxTransform, extent_to};
use super::world::World;
use crate::map_scale::MapScale;
use grainbox_measure::display::{GAS_FRACTION, cut_label, gas_height, height_of_points, view_top};

/// Height of a pane's title, points.
const TITLE_H: f32 = 18.0;
/// Width of one colour bar with its labels, points.
const BAR_W: f32 = 58.0;
/// Gap between panes, points.
const GAP: f32 = 6.0;
/// The view's cut moves only when the gas height changes by more than this fraction, so
/// that the picture does not twitch with every snapshot.
pub const TOP_HYSTERESIS: f64 = 0.1;
/// A cut this close to the top of the box (fraction of its height) shows the whole box.
pub const WHOLE_BOX_ABOVE: f64 = 0.9;
/// Colour of the cut line and its label.
pub const CUT_COLOUR: Color32 = Color32::from_rgb(150, 160, 175);

/// What one pane shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pane {
    /// Title (after the simulation's letter).
    pub title: &'static str,
    /// Layers.
    pub layers: Overlays,
}

/// The panes of one simulation for `layout`.
pub fn panes(layout: Layout, overlays: Overlays) -> Vec<Pane> {
    match layout {
        Layout::Single => vec![Pane {
            title: "",
            layers: overlays,
        }],
        Layout::Three => {
            let only = |cells, density, temperature| Overlays {
                disks: overlays.disks && cells,
                cells,
                density,
                temperature,
            };
            vec![
                Pane {
                    title: "velocity",
                    layers: only(true, false, false),
                },
                Pane {
                    title: "T/v0²",
                    layers: only(false, false, true),
                },
                Pane {
                    title: "ν",
                    layers: only(false, true, false),
                },
            ]
        }
    }
}

/// How many columns give `count` panes of aspect `aspect` (width/height, extra width
/// `extra` points each) the largest scale in `size`.
pub fn best_columns(count: usize, aspect: f64, extra: f32, size: egui::Vec2) -> usize {
    let mut best = (1, 0.0);
    for cols in 1..=count.max(1) {
        let rows = count.div_ceil(cols);
        let w = (size.x - GAP * (cols as f32 - 1.0)) / cols as f32 - extra;
        let h = (size.y - GAP * (rows as f32 - 1.0)) / rows as f32 - TITLE_H;
        let scale = (f64::from(w.max(1.0)) / aspect).min(f64::from(h.max(1.0)));
        if scale > best.1 {
            best = (cols, scale);
        }
    }
    best.0
}

/// GPU textures of the maps, per (simulation, field).
pub struct ViewCache {
    textures: HashMap<(usize, MapKind), MapTexture>,
    /// ψ contours per simulation, with the snapshot version they belong to.
    contours: HashMap<usize, (u64, Vec<Segment>)>,
    /// Screen rectangle of the whole view last frame (for the PNG export).
    pub rect: Rect,
    /// The maps drawn last frame, as (simulation index, kind) (for tests).
    pub drawn: Vec<(usize, MapKind)>,
    /// Screen rectangle of A's box in the first pane last frame, as shown (walls and
    /// base, up to the cut), points (for `status()`).
    pub first_box: Option<Rect>,
    /// The height the view is cut at, mm (None: the whole box), and the box (lx, ly) it
    /// was found for.
    pub top: Option<(f64, (f64, f64))>,
    /// Where the probe was pinned by a tap or click (it shows there when nothing hovers:
    /// a finger leaves no hover), screen point.
    pub pinned: Option<egui::Pos2>,
}

impl Default for ViewCache {
    fn default() -> Self {
        Self {
            textures: HashMap::new(),
            contours: HashMap::new(),
            rect: Rect::NOTHING,
            drawn: Vec::new(),
            first_box: None,
            top: None,
            pinned: None,
        }
    }
}

/// The height below which [`GAS_FRACTION`] of `world`'s gas sits, mm: from its averaged
/// maps, or from the disks now while there are none.
pub fn world_gas_height(world: &World) -> Option<f64> {
    if let Some(snap) = world.measure.snapshot()
        && let Some(h) = gas_height(&snap.fields, GAS_FRACTION)
    {
        return Some(h);
    }
    let mut ys = Vec::with_capacity(world.sim.len());
    world.sim.for_each_disk(|_, y, _, _| ys.push(y));
    height_of_points(&ys, GAS_FRACTION)
}

/// The height the view is cut at, mm (None: the whole box): just above the gas of the
/// highest of the simulations (A and B share one scale), unless the user asked for the
/// whole box or the gas fills most of it. It follows the gas with [`TOP_HYSTERESIS`].
pub fn cut_height(session: &Session, cache: &mut ViewCache) -> Option<f64> {
    let geom = session.a.sim.geometry();
    if session.settings.whole_box {
        cache.top = None;
        return None;
    }
    let h = std::iter::once(&session.a)
        .chain(session.b.as_ref())
        .filter_map(world_gas_height)
        .fold(f64::NEG_INFINITY, f64::max);
    if !h.is_finite() {
        return None;
    }
    let wanted = view_top(h, geom.ly);
    let key = (geom.lx, geom.ly);
    let top = match cache.top {
        Some((old, k)) if k == key && (wanted - old).abs() <= TOP_HYSTERESIS * old => old,
        _ => wanted,
    };
    cache.top = Some((top, key));
    (top < WHOLE_BOX_ABOVE * geom.ly).then_some(top)
}

/// Draws the view into the rest of `ui`.
pub fn show(ui: &mut Ui, session: &Session, cache: &mut ViewCache) {
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, egui::Sense::click());
    if response.clicked() {
        // A tap pins the probe there; a second tap on the same spot unpins it.
        let at = response.interact_pointer_pos();
        let same = matches!((at, cache.pinned), (Some(a), Some(b)) if a.distance(b) < 4.0);
        cache.pinned = if same { None } else { at };
    }
    let probe_at = response.hover_pos().or(cache.pinned);
    cache.rect = rect;
    cache.drawn.clear();
    cache.first_box = None;
    let s = &session.settings;
    let worlds: Vec<(&str, &World)> = std::iter::once(("A", &session.a))
        .chain(session.b.as_ref().map(|b| ("B", b)))
        .collect();
    let panes = panes(s.layout, s.overlays);
    let count = worlds.len() * panes.len();
    let top = cut_height(session, cache);
    let aspect = BoxTransform::aspect(session.a.sim.geometry(), top);
    let bars = panes
        .iter()
        .map(|p| usize::from(p.layers.density) + usize::from(p.layers.temperature))
        .max()
        .unwrap_or(0);
    let extra = bars as f32 * BAR_W;
    let cols = best_columns(count, aspect, extra, rect.size());
    let rows = count.div_ceil(cols);
    let cell = vec2(
        (rect.width() - GAP * (cols as f32 - 1.0)) / cols as f32,
        (rect.height() - GAP * (rows as f32 - 1.0)) / rows as f32,
    );
    let mut k = 0;
    for (wi, (letter, world)) in worlds.iter().enumerate() {
        for pane in &panes {
            let (col, row) = (k % cols, k / cols);
            let min = rect.min + vec2(col as f32 * (cell.x + GAP), row as f32 * (cell.y + GAP));
            let pane_rect = Rect::from_min_size(min, cell);
            let title = pane_title(letter, world, session, pane);
            let job = PaneJob {
                rect: pane_rect,
                title: &title,
                world_index: wi,
                world,
                pane,
                by_speed: s.colour_by_speed,
                stderr: s.accuracy.stderr,
                bars_w: extra,
                top,
                text: if s.present {
                    super::present::SCALE
                } else {
                    1.0
                },
                scale: s.scale,
                probe_at,
            };
            draw_pane(ui, &job, cache);
            k += 1;
        }
    }
}

/// "A · alpha_w=0.7 · velocity".
fn pane_title(letter: &str, world: &World, session: &Session, pane: &Pane) -> String {
    let mut t = letter.to_owned();
    if session.b.is_some() {
        let key = session.settings.ab.key;
        let v = world.sim.params().value(key);
        t.push_str(&format!(" · {}={v}", key.name()));
    }
    if !pane.title.is_empty() {
        t.push_str(" · ");
        t.push_str(pane.title);
    }
    if session.settings.accuracy.stderr && (pane.layers.density || pane.layers.temperature) {
        t.push_str(" · standard error");
    }
    t
}

/// Everything one pane needs.
struct PaneJob<'a> {
    rect: Rect,
    title: &'a str,
    world_index: usize,
    world: &'a World,
    pane: &'a Pane,
    by_speed: bool,
    /// Show the maps' relative standard errors instead of their values.
    stderr: bool,
    /// Width kept for colour bars, points (the same in every pane, so that all boxes
    /// are drawn at the same scale).
    bars_w: f32,
    /// The height the view is cut at, mm (None: the whole box).
    top: Option<f64>,
    /// How much larger than usual the pane's text is (presentation mode).
    text: f32,
    /// The value maps' colour scale.
    scale: MapScale,
    /// Where the probe looks (the pointer, or where a tap pinned it), screen point.
    probe_at: Option<egui::Pos2>,
}

fn draw_pane(ui: &Ui, job: &PaneJob<'_>, cache: &mut ViewCache) {
    let PaneJob {
        rect,
        title,
        world_index,
        world,
        pane,
        by_speed,
        stderr,
        bars_w,
        top,
        text,
        scale,
        probe_at,
    } = *job;
    let painter = ui.painter_at(rect);
    painter.rect_filled(rect, 4.0, Color32::from_gray(14));
    painter.text(
        rect.left_top() + vec2(6.0, 2.0),
        Align2::LEFT_TOP,
        title,
        FontId::proportional(13.0 * text),
        Color32::from_gray(210),
    );
    let maps: Vec<MapKind> = [
        (pane.layers.density, MapKind::Density),
        (pane.layers.temperature, MapKind::Temperature),
    ]
    .into_iter()
    .filter_map(|(on, k)| on.then_some(k.with_error(stderr)))
    .collect();
    let box_rect = Rect::from_min_max(
        rect.min + vec2(4.0, TITLE_H * text),
        rect.max - vec2(4.0 + bars_w, 4.0),
    );
    let sim = &world.sim;
    let t = BoxTransform::fit_to(box_rect, sim.geometry(), top);
    let snap = world.measure.snapshot();
    // What lies above the cut is not drawn.
    let (x0, x1, y0, y1) = extent_to(sim.geometry(), top);
    let shown = t.rect(x0, x1, y0, y1);
    if world_index == 0 && cache.first_box.is_none() {
        cache.first_box = Some(shown);
    }
    let inside = painter.with_clip_rect(shown.expand(2.0));

    // Maps first; two maps share the box: density left of the middle, temperature right.
    if let Some(snap) = snap {
        let mid = t.to_screen(0.5 * sim.geometry().lx, 0.0).x;
        for (i, &kind) in maps.iter().enumerate() {
            let tex = cache
                .textures
                .entry((world_index, kind))
                .or_default()
                .update(
                    ui.ctx(),
                    &format!("map-{world_index}-{kind:?}"),
                    snap,
                    (kind, scale),
                );
            let clip = if maps.len() == 2 {
                if i == 0 {
                    Rect::from_min_max(box_rect.min, egui::pos2(mid, box_rect.max.y))
                } else {
                    Rect::from_min_max(egui::pos2(mid, box_rect.min.y), box_rect.max)
                }
            } else {
                box_rect
            };
            draw_map(
                &inside.with_clip_rect(clip.intersect(shown)),
                tex,
                &snap.fields,
                &t,
            );
            cache.drawn.push((world_index, kind));
            let bar = Rect::from_min_size(
                egui::pos2(shown.right() + 6.0 + i as f32 * BAR_W, shown.top()),
                vec2(BAR_W - 6.0, shown.height().min(260.0)),
            );
            colour_bar(&painter, bar, (kind, scale), kind.range(&snap.fields));
        }
    }
    draw_box(&inside, sim, &t);
    if pane.layers.disks {
        inside.add(disk_mesh(sim, &t, by_speed));
        draw_tracers(&inside, world, &t);
    }
    if pane.layers.cells
        && let Some(snap) = snap
    {
        let (version, contours) = cache
            .contours
            .entry(world_index)
            .or_insert_with(|| (snap.version, psi_contours(snap)));
        if *version != snap.version {
            *contours = psi_contours(snap);
            *version = snap.version;
        }
        draw_flow(&inside, snap, contours, &t);
    }
    if let Some(top) = top {
        draw_cut(&painter, sim.geometry(), &t, top, 0.5 * (1.0 + text));
    }
    if let Some(snap) = snap
        && (pane.layers.cells || !maps.is_empty())
    {
        let id = ui.scope_id().with(("probe", world_index, pane.title));
        if let Some(at) = probe_at.filter(|p| shown.contains(*p)) {
            super::probe::show(ui, &inside, (&snap.fields, &t), at, id);
        }
    }
    let phase = phase_note(world);
    if !phase.is_empty() {
        note(&painter, shown, &phase, text);
    }
}

/// The cut at height `top`: a dashed line between the walls and what it means.
fn draw_cut(
    painter: &Painter,
    geom: &grainbox_core::geometry::BoxGeometry,
    t: &BoxTransform,
    top: f64,
    scale: f32,
) {
    let (a, b) = (
        t.to_screen(geom.x_left(top), top),
        t.to_screen(geom.x_right(top), top),
    );
    painter.extend(egui::Shape::dashed_line(
        &[a, b],
        egui::Stroke::new(1.0, CUT_COLOUR),
        5.0,
        4.0,
    ));
    // Under the line, inside the box (the dilute top of the gas), on a dark plate.
    let text = cut_label(top, geom.ly);
    let galley = painter.layout(
        text,
        FontId::proportional(10.0 * scale),
        CUT_COLOUR,
        (b.x - a.x - 4.0).max(40.0),
    );
    let pos = egui::pos2(0.5 * (a.x + b.x) - 0.5 * galley.size().x, a.y + 3.0);
    let plate = Rect::from_min_size(pos, galley.size()).expand(2.0);
    painter.rect_filled(plate, 2.0, Color32::from_black_alpha(170));
    painter.galley(pos, galley, CUT_COLOUR);
}

/// What the pane says about the way to a picture ("" once it is ready).
pub fn phase_note(world: &World) -> String {
    match world.phase() {
        Phase::Settling => "settling: the gas forgets its start…".to_owned(),
        Phase::Averaging => match world.measure.snapshot() {
            Some(s) => format!(
                "averaging {:.0} s: flow picture {:.0} % there…",
                s.fields.span,
                100.0 * s.picture.correlation
            ),
            None => "averaging…".to_owned(),
        },
        Phase::Converged => String::new(),
    }
}

/// `text` in the middle of `rect`, wrapped to its width, on a dark plate.
fn note(painter: &Painter, rect: Rect, text: &str, scale: f32) {
    let colour = Color32::from_gray(225);
    let galley = painter.layout(
        text.to_owned(),
        FontId::proportional(12.0 * scale),
        colour,
        (rect.width() - 8.0).max(60.0),
    );
    let pos = rect.center() - 0.5 * galley.size();
    painter.rect_filled(
        Rect::from_min_size(pos, galley.size()).expand(4.0),
        3.0,
        Color32::from_black_alpha(190),
    );
    painter.galley(pos, galley, colour);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tall_boxes_go_side_by_side_wide_ones_stack() {
        let size = vec2(1200.0, 700.0);
        assert_eq!(best_columns(2, 175.0 / 600.0, 0.0, size), 2);
        assert_eq!(best_columns(6, 175.0 / 600.0, 0.0, size), 6);
        assert_eq!(best_columns(2, 1440.0 / 600.0, 0.0, size), 1);
    }

    #[test]
    fn three_panel_layout_splits_the_fields() {
        let p = panes(Layout::Three, Overlays::default());
        assert_eq!(p.len(), 3);
        assert!(p[0].layers.cells && !p[0].layers.density);
        assert!(p[1].layers.temperature && !p[1].layers.cells);
        assert!(p[2].layers.density);
    }
}

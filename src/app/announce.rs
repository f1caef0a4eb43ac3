//! What the page says to a screen reader (the canvas itself says nothing): the view in
//! words, for a hidden ARIA live region that is updated when it changes ("settling",
//! "two convection rolls; the gas sinks along both walls; intensity 27 ± 1 mm/s", "no
//! convection"), and a text summary of the panel's values. Both are plain functions of
//! the session (tested natively); `web::announce` puts them on the page. A live region
//! is read out at every change, so [`Announcer`] changes it only when what it says
//! changes, not when the intensity's last digit does.

use super::measure::Phase;
use super::present::param_text;
use super::session::Session;
use super::world::World;
use grainbox_core::ParamKey;
use grainbox_measure::analysis::SideFlow;

/// The parameters the summary names, in the panel's order.
const SUMMARY_KEYS: [ParamKey; 6] = [
    ParamKey::N,
    ParamKey::Tilt,
    ParamKey::Freq,
    ParamKey::Alpha,
    ParamKey::AlphaW,
    ParamKey::WallAngle,
];

/// A number in words for the small counts of rolls.
fn count_word(n: usize) -> String {
    match n {
        1 => "one".to_owned(),
        2 => "two".to_owned(),
        3 => "three".to_owned(),
        4 => "four".to_owned(),
        n => n.to_string(),
    }
}

/// Where the gas goes along the side walls, in words ("" when neither wall is clear).
fn side_words(left: SideFlow, right: SideFlow) -> &'static str {
    match (left, right) {
        (SideFlow::Down, SideFlow::Down) => "the gas sinks along both walls",
        (SideFlow::Up, SideFlow::Up) => "the gas rises along both walls",
        (SideFlow::Down, SideFlow::Up) => {
            "the gas sinks along the left wall and rises along the right"
        }
        (SideFlow::Up, SideFlow::Down) => {
            "the gas rises along the left wall and sinks along the right"
        }
        _ => "",
    }
}

/// What one simulation's view shows, in words.
pub fn view_words(w: &World) -> String {
    match w.phase() {
        Phase::Settling => return "settling".to_owned(),
        Phase::Averaging => return "averaging the flow".to_owned(),
        Phase::Converged => {}
    }
    let Some(snap) = w.measure.snapshot() else {
        return "averaging the flow".to_owned();
    };
    let c = &snap.convection;
    if c.cells == 0 {
        return "no convection".to_owned();
    }
    let rolls = if c.cells == 1 { "roll" } else { "rolls" };
    let mut parts = vec![format!("{} convection {rolls}", count_word(c.cells))];
    let sides = side_words(c.side_flow_left, c.side_flow_right);
    if !sides.is_empty() {
        parts.push(sides.to_owned());
    }
    if c.intensity.is_finite() {
        let e = if c.intensity_err.is_finite() {
            format!(" ± {:.0}", c.intensity_err.max(1.0))
        } else {
            String::new()
        };
        parts.push(format!("intensity {:.0}{e} mm/s", c.intensity.max(0.0)));
    }
    parts.join("; ")
}

/// The live region's text: A's view in words, and B's after it when it runs.
pub fn live_text(session: &Session) -> String {
    match &session.b {
        None => view_words(&session.a),
        Some(b) => format!("A: {}. B: {}", view_words(&session.a), view_words(b)),
    }
}

/// The part of a live text that decides whether it is read out again: all but the
/// intensity, which keeps moving by a unit or so while the maps average.
fn gist(text: &str) -> &str {
    text.split("; intensity ").next().unwrap_or(text)
}

/// Decides when the live region changes: when the gist of [`live_text`] does (the
/// phase, the rolls, where the gas goes), or B appears or goes; the intensity shown is
/// the one of that moment.
#[derive(Clone, Debug, Default)]
pub struct Announcer {
    said: Option<String>,
}

impl Announcer {
    /// The new text for the live region, when it is to change (else `None`).
    pub fn update(&mut self, session: &Session) -> Option<String> {
        let now = live_text(session);
        if self.said.as_deref().map(gist) == Some(gist(&now)) {
            return None;
        }
        self.said = Some(now.clone());
        Some(now)
    }
}

/// The panel's values in one text: scene, running or paused, the main parameters, the
/// layers shown, the lesson step.
pub fn panel_summary(session: &Session) -> String {
    let s = &session.settings;
    let mut parts = vec![
        format!("scene {}", s.scene),
        if s.running { "running" } else { "paused" }.to_owned(),
    ];
    parts.extend(
        SUMMARY_KEYS
            .iter()
            .filter_map(|&k| param_text(&s.params, k)),
    );
    let o = s.overlays;
    let layers: Vec<&str> = [
        (o.disks, "disks"),
        (o.cells, "convection"),
        (o.density, "density map"),
        (o.temperature, "temperature map"),
        (s.tracers > 0, "tracers"),
    ]
    .into_iter()
    .filter_map(|(on, name)| on.then_some(name))
    .collect();
    parts.push(format!("showing {}", layers.join(", ")));
    if let Some(k) = s.lesson {
        parts.push(format!(
            "lesson step {} of {}: {}",
            k + 1,
            super::lesson::STEPS.len(),
            super::lesson::STEPS[k].title
        ));
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::state::Settings;

    #[test]
    fn the_live_text_follows_the_phases_to_the_rolls() {
        let mut session = Session::new(Settings::default());
        assert_eq!(live_text(&session), "settling");
        session.run_until_picture(200.0).expect("no stall");
        let text = live_text(&session);
        assert!(
            text.starts_with("two convection rolls; the gas sinks along both walls; intensity "),
            "{text}"
        );
        assert!(text.ends_with(" mm/s") && text.contains(" ± "), "{text}");
        // Elastic walls: no rolls once converged.
        session.select_scene("elastic-walls");
        assert_eq!(live_text(&session), "settling");
        session.run_until_picture(200.0).expect("no stall");
        assert_eq!(live_text(&session), "no convection");
    }

    #[test]
    fn the_live_region_changes_with_the_picture_not_with_the_last_digit() {
        let mut session = Session::new(Settings::default());
        let mut announcer = Announcer::default();
        assert_eq!(announcer.update(&session).as_deref(), Some("settling"));
        assert_eq!(announcer.update(&session), None, "nothing new");
        session.run_until_picture(200.0).expect("no stall");
        let said = announcer.update(&session).expect("the rolls are new");
        assert!(said.starts_with("two convection rolls"), "{said}");
        // Averaging on moves the intensity, not what is said.
        for _ in 0..5 {
            let t = session.a.sim.time() + 5.0;
            session.a.advance_to(t);
            session.refresh_measurements(true);
            assert_eq!(announcer.update(&session), None, "{}", live_text(&session));
        }
        session.set(ParamKey::AlphaW, 1.0).expect("valid");
        assert_eq!(announcer.update(&session).as_deref(), Some("settling"));
        assert_eq!(gist("two rolls; intensity 3 ± 1 mm/s"), "two rolls");
    }

    #[test]
    fn the_panel_summary_names_the_values_of_the_controls() {
        let session = Session::new(Settings {
            running: false,
            lesson: Some(0),
            ..Settings::default()
        });
        let text = panel_summary(&session);
        for part in [
            "scene experiment",
            "paused",
            "disks N = 1000",
            "wall restitution α_w = 0.7",
            "frequency f = 45 Hz",
            "showing disks, convection, tracers",
            "lesson step 1 of 6",
        ] {
            assert!(text.contains(part), "{part:?} missing from {text:?}");
        }
    }
}

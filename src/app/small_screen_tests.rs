//! The app on phones and tablets (egui_kittest, headless, paused): at 390 × 844 (phone,
//! portrait), 844 × 390 (landscape) and 768 × 1024 (tablet) the simulation view spans at
//! least 85 % of the screen's width in portrait and of its height in landscape; the
//! panel is a drawer whose controls are all reachable and at least 32 points tall.

use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

use super::GrainboxApp;
use super::compact::TOUCH_HEIGHT;
use super::tests::small_paused;

/// Viewports, points: (width, height).
const SCREENS: [(f32, f32); 3] = [(390.0, 844.0), (844.0, 390.0), (768.0, 1024.0)];

fn harness(w: f32, h: f32) -> egui_kittest::Harness<'static, GrainboxApp> {
    egui_kittest::Harness::builder()
        .with_size(egui::vec2(w, h))
        .build_eframe(move |_cc| GrainboxApp::from_query("", small_paused()))
}

#[test]
fn the_view_fills_a_small_screen_with_the_drawer_closed() {
    for (w, h) in SCREENS {
        let mut app = harness(w, h);
        app.run_steps(3);
        let view = app.state().view.rect;
        let (share, side) = if w < h {
            (view.width() / w, "width")
        } else {
            (view.height() / h, "height")
        };
        assert!(
            share >= 0.85,
            "{w}×{h}: the view spans {:.0} % of the {side} ({view:?})",
            100.0 * share
        );
        assert!(
            app.query_by_label("Parameters").is_none(),
            "{w}×{h}: drawer open"
        );
    }
}

#[test]
fn the_drawer_opens_and_every_control_in_it_is_a_finger_tall() {
    for (w, h) in SCREENS {
        let mut app = harness(w, h);
        app.run_steps(2);
        app.get_by_label("controls").click();
        app.run_steps(3);
        for heading in ["Scene", "Parameters", "View", "Fields"] {
            app.get_by_label(heading);
        }
        app.get_by_role_and_label(Role::Slider, "wall restitution α_w");
        let mut short = Vec::new();
        let mut seen = 0;
        for role in [
            Role::Button,
            Role::CheckBox,
            Role::Slider,
            Role::ComboBox,
            Role::SpinButton,
        ] {
            for node in app.query_all_by_role(role) {
                let r = node.rect();
                seen += 1;
                if r.height() < TOUCH_HEIGHT - 0.5 {
                    short.push(format!(
                        "{role:?} {:?}: {:.0} pt",
                        node.accesskit_node().label(),
                        r.height()
                    ));
                }
            }
        }
        assert!(seen > 20, "{w}×{h}: only {seen} controls");
        assert!(
            short.is_empty(),
            "{w}×{h}: controls under {TOUCH_HEIGHT} pt:\n{}",
            short.join("\n")
        );
        app.get_by_label("close").click();
        app.run_steps(2);
        assert!(app.query_by_label("Parameters").is_none());
    }
}

//! `window.grainbox` (wasm32 only), for the browser tests and for embedding:
//!
//! - `grainbox.status()` → a JSON string: `sim_time`, `events`, `n`, `params` (resolved),
//!   `fps`, `query`, `messages`, `error`, `fields`, `backend` and `adapter` (what wgpu
//!   renders with: "webgpu" or "gl"), `sliders`, `drawer_button`, `drawer_open` and `box`
//!   (where the last frame drew the parameter sliders, the small-screen drawer's button
//!   and A's box, in CSS px: [`super::places::Places`]), `b`, … (see [`Session::status`]).
//! - `grainbox.set(key, value)` → changes a parameter as its slider does (also `scene`
//!   and `seed`, which restart); returns `null`, or the error as a string.
//! - `grainbox.run(bool)` plays or pauses; `grainbox.reset()` starts again from t = 0.
//! - `grainbox.bench(seconds)` → a JSON string: the core's top speed on a copy of the
//!   running simulation for `seconds` (0.1–30) of wall time, unpaced and undrawn
//!   ([`super::speed::core_speed`]: `events_per_s`, `sim_per_wall`, `events`, `wall`,
//!   `n`). The page is busy meanwhile.
//! - `grainbox.reference(json)` → `null` or an error: a converged flow (written by
//!   `grainbox bench picture`) that `status().reference.correlation` then measures A's
//!   flow against (the time-to-picture benchmark).
//!
//! The closures share the app's [`Session`] through an `Rc<RefCell<..>>`: JavaScript
//! runs between frames on the same thread, so the borrow never clashes with the app's.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsValue;
use wasm_bindgen::closure::Closure;

use super::session::Session;

/// Text of a JS value given to `set`: strings as they are, numbers and booleans printed.
fn text(v: &JsValue) -> String {
    if let Some(s) = v.as_string() {
        s
    } else if let Some(x) = v.as_f64() {
        format!("{x}")
    } else if let Some(b) = v.as_bool() {
        b.to_string()
    } else {
        String::new()
    }
}

/// Applies `key = value` as the controls would; `Err` with a readable message.
pub fn apply(session: &mut Session, key: &str, value: &str) -> Result<(), String> {
    match key {
        "scene" => {
            if grainbox_core::scenes::find(value).is_none() {
                return Err(format!(
                    "scene: no scene '{value}' (known: {})",
                    grainbox_core::scenes::names()
                ));
            }
            session.select_scene(value);
            Ok(())
        }
        "seed" => {
            let seed = value
                .trim()
                .parse()
                .map_err(|_| format!("seed: '{value}' is not a whole number ≥ 0"))?;
            session.set_seed(seed);
            Ok(())
        }
        _ => {
            // The text edge: parsed here, once, into a typed setting.
            let s = grainbox_core::Setting::parse(key, value).map_err(|e| e.to_string())?;
            session.set(s.key, s.value).map_err(|e| e.to_string())
        }
    }
}

/// Puts `window.grainbox` on the page. The closures live as long as the page.
pub fn install(session: Rc<RefCell<Session>>, ctx: egui::Context) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let object = js_sys::Object::new();
    let busy = || JsValue::from_str("grainbox is busy (called from inside a frame)");

    let s = session.clone();
    let status = Closure::<dyn Fn() -> JsValue>::new(move || match s.try_borrow() {
        Ok(s) => JsValue::from_str(&s.status().to_string()),
        Err(_) => JsValue::NULL,
    });

    let (s, c) = (session.clone(), ctx.clone());
    let set =
        Closure::<dyn Fn(JsValue, JsValue) -> JsValue>::new(move |key: JsValue, value: JsValue| {
            let Ok(mut s) = s.try_borrow_mut() else {
                return busy();
            };
            c.request_repaint();
            match apply(&mut s, &text(&key), &text(&value)) {
                Ok(()) => JsValue::NULL,
                Err(e) => JsValue::from_str(&e),
            }
        });

    let (s, c) = (session.clone(), ctx.clone());
    let run = Closure::<dyn Fn(JsValue) -> JsValue>::new(move |on: JsValue| {
        let Ok(mut s) = s.try_borrow_mut() else {
            return busy();
        };
        s.settings.running = on.is_truthy();
        c.request_repaint();
        JsValue::NULL
    });

    let s = session.clone();
    let bench = Closure::<dyn Fn(JsValue) -> JsValue>::new(move |seconds: JsValue| {
        let Ok(s) = s.try_borrow() else {
            return busy();
        };
        let seconds = seconds.as_f64().unwrap_or(3.0).clamp(0.1, 30.0);
        let speed = super::speed::core_speed(&s.a.sim, seconds);
        JsValue::from_str(&serde_json::json!(speed).to_string())
    });

    let s = session.clone();
    let reference = Closure::<dyn Fn(JsValue) -> JsValue>::new(move |json: JsValue| {
        let Ok(mut s) = s.try_borrow_mut() else {
            return busy();
        };
        match super::reference::Reference::from_json(&text(&json)) {
            Ok(r) => {
                s.set_reference(r);
                JsValue::NULL
            }
            Err(e) => JsValue::from_str(&e),
        }
    });

    let (s, c) = (session, ctx);
    let reset = Closure::<dyn Fn() -> JsValue>::new(move || {
        let Ok(mut s) = s.try_borrow_mut() else {
            return busy();
        };
        s.restart();
        c.request_repaint();
        JsValue::NULL
    });

    let mut ok = true;
    for (name, f) in [
        ("status", status.as_ref()),
        ("set", set.as_ref()),
        ("run", run.as_ref()),
        ("reset", reset.as_ref()),
        ("bench", bench.as_ref()),
        ("reference", reference.as_ref()),
    ] {
        ok &= js_sys::Reflect::set(&object, &JsValue::from_str(name), f).is_ok();
    }
    ok &= js_sys::Reflect::set(&window, &JsValue::from_str("grainbox"), &object).is_ok();
    if !ok {
        log::warn!("could not install window.grainbox");
    }
    status.forget();
    set.forget();
    run.forget();
    reset.forget();
    bench.forget();
    reference.forget();
}

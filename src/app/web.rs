//! Browser glue (wasm32 only): the page's query string, `history.replaceState`,
//! downloads of exported files, and the hidden text a screen reader reads
//! ([`announce`]).

use egui::ColorImage;
use wasm_bindgen::{JsCast as _, JsValue};

/// The page's query string (`?a=1&…`, or empty).
pub fn query() -> String {
    web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default()
}

/// Replaces the page's query string without reloading or adding a history entry.
pub fn replace_query(query: &str) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let path = window.location().pathname().unwrap_or_default();
    let hash = window.location().hash().unwrap_or_default();
    let url = if query.is_empty() {
        format!("{path}{hash}")
    } else {
        format!("{path}?{query}{hash}")
    };
    if let Ok(history) = window.history()
        && let Err(e) = history.replace_state_with_url(&JsValue::NULL, "", Some(&url))
    {
        log::warn!("history.replaceState failed: {e:?}");
    }
}

/// Makes the browser download `href` as `name`.
fn download(name: &str, href: &str) -> Result<(), String> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let a = document
        .create_element("a")
        .map_err(|e| format!("{e:?}"))?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| "not an anchor")?;
    a.set_href(href);
    a.set_download(name);
    a.click();
    Ok(())
}

/// Offers `text` as a download called `name`.
pub fn save_text(name: &str, mime: &str, text: &str) -> Result<String, String> {
    let encoded: String = js_sys::encode_uri_component(text).into();
    download(name, &format!("data:{mime};charset=utf-8,{encoded}"))?;
    Ok(format!("downloading {name}"))
}

/// Offers `image` as a PNG download called `name` (encoded by the browser's canvas).
pub fn save_png(name: &str, image: &ColorImage) -> Result<String, String> {
    let [w, h] = image.size;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let canvas = document
        .create_element("canvas")
        .map_err(|e| format!("{e:?}"))?
        .dyn_into::<web_sys::HtmlCanvasElement>()
        .map_err(|_| "not a canvas")?;
    canvas.set_width(w as u32);
    canvas.set_height(h as u32);
    let context = canvas
        .get_context("2d")
        .map_err(|e| format!("{e:?}"))?
        .ok_or("no 2d context")?
        .dyn_into::<web_sys::CanvasRenderingContext2d>()
        .map_err(|_| "not a 2d context")?;
    let mut rgba = Vec::with_capacity(w * h * 4);
    for p in &image.pixels {
        rgba.extend_from_slice(&p.to_srgba_unmultiplied());
    }
    let data = web_sys::ImageData::new_with_u8_clamped_array_and_sh(
        wasm_bindgen::Clamped(&rgba),
        w as u32,
        h as u32,
    )
    .map_err(|e| format!("{e:?}"))?;
    context
        .put_image_data(&data, 0.0, 0.0)
        .map_err(|e| format!("{e:?}"))?;
    let url = canvas
        .to_data_url_with_type("image/png")
        .map_err(|e| format!("{e:?}"))?;
    download(name, &url)?;
    Ok(format!("downloading {name}"))
}

/// Id of the hidden live region that says what the view shows.
pub const LIVE_ID: &str = "grainbox-live";
/// Id of the hidden text summary of the panel's values.
pub const SUMMARY_ID: &str = "grainbox-summary";

/// The hidden element `id`, made on first use: off screen but read by screen readers;
/// `live`: a polite ARIA live region (role status), read out whenever it changes.
fn hidden_element(id: &str, live: bool) -> Option<web_sys::Element> {
    let document = web_sys::window()?.document()?;
    if let Some(e) = document.get_element_by_id(id) {
        return Some(e);
    }
    let e = document.create_element("div").ok()?;
    e.set_id(id);
    let style = "position:absolute;left:-10000px;top:auto;width:1px;height:1px;overflow:hidden";
    e.set_attribute("style", style).ok()?;
    if live {
        e.set_attribute("role", "status").ok()?;
        e.set_attribute("aria-live", "polite").ok()?;
        e.set_attribute("aria-atomic", "true").ok()?;
    } else {
        e.set_attribute("aria-label", "the controls' values").ok()?;
    }
    document.body()?.append_child(&e).ok()?;
    Some(e)
}

/// Sets the live region's text to `live` and the summary's to `summary` (the caller
/// passes only texts that changed: every change of the live region is read out).
pub fn announce(live: Option<&str>, summary: Option<&str>) {
    for (id, text, is_live) in [(LIVE_ID, live, true), (SUMMARY_ID, summary, false)] {
        if let Some(text) = text
            && let Some(e) = hidden_element(id, is_live)
        {
            e.set_text_content(Some(text));
        }
    }
}

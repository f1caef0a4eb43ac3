//! The `grainbox` launcher.
//!
//! - Native, no arguments: opens a window running [`grainbox::GrainboxApp`].
//! - Native, with arguments: runs the command line ([`grainbox::cli::main`]).
//! - wasm32 (built by `trunk`, see `index.html`): starts the app on the canvas
//!   `#the_canvas_id`, removes `#loading_text` once running, and shows a readable message
//!   in `#error_text` if the app fails to start or panics later.

/// Native entry point: the GUI without arguments, the command line with any.
#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    if std::env::args_os().len() > 1 {
        return grainbox::cli::main();
    }

    // Log to stderr; `RUST_LOG=debug` for more.
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("info")).init();

    let mut viewport = egui::ViewportBuilder::default()
        .with_title("grainbox")
        .with_app_id("grainbox")
        .with_inner_size([1200.0, 800.0])
        .with_min_inner_size([480.0, 320.0]);
    match eframe::icon_data::from_png_bytes(include_bytes!("../assets/icon-256.png")) {
        Ok(icon) => viewport = viewport.with_icon(icon),
        Err(err) => log::warn!("could not decode the window icon: {err}"),
    }
    let native_options = eframe::NativeOptions {
        viewport,
        ..Default::default()
    };

    match eframe::run_native(
        "grainbox",
        native_options,
        Box::new(|cc| Ok(Box::new(grainbox::GrainboxApp::new(cc)))),
    ) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("grainbox: could not open the window: {err}");
            eprintln!("(to use the command line instead, run `grainbox --help`)");
            std::process::ExitCode::FAILURE
        }
    }
}

/// Web entry point, called by the JavaScript that `trunk` generates.
#[cfg(target_arch = "wasm32")]
fn main() {
    use eframe::wasm_bindgen::JsCast as _;

    // Send `log` records to the browser console. eframe keeps wgpu's own crates at info.
    eframe::WebLogger::init(log::LevelFilter::Debug).ok();

    // Installed before `WebRunner::new`, whose panic handler calls this one after logging
    // the panic to the console.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        show_error(&format!(
            "grainbox has crashed: {info}\n\n             Reload the page to start again. The browser's developer console has the details."
        ));
        default_hook(info);
    }));

    let web_options = eframe::WebOptions::default();

    wasm_bindgen_futures::spawn_local(async {
        let Some(document) = web_sys::window().and_then(|window| window.document()) else {
            show_error("grainbox: no web page document to run in");
            return;
        };
        let Some(canvas) = document
            .get_element_by_id("the_canvas_id")
            .and_then(|element| element.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            show_error("grainbox: the page has no <canvas id=\"the_canvas_id\">");
            return;
        };

        let start_result = eframe::WebRunner::new()
            .start(
                canvas,
                web_options,
                Box::new(|cc| Ok(Box::new(grainbox::GrainboxApp::new(cc)))),
            )
            .await;

        match start_result {
            Ok(()) => {
                if let Some(loading_text) = document.get_element_by_id("loading_text") {
                    loading_text.remove();
                }
            }
            Err(err) => {
                let err = err.as_string().unwrap_or_else(|| format!("{err:?}"));
                log::error!("failed to start eframe: {err}");
                show_error(&format!(
                    "grainbox could not start: {err}\n\n\
                     It needs WebGPU or WebGL2; try an up-to-date Chrome, Edge, Firefox or Safari."
                ));
            }
        }
    });
}

/// Shows `message` on the page in place of the loading text, over the canvas.
#[cfg(target_arch = "wasm32")]
fn show_error(message: &str) {
    let Some(document) = web_sys::window().and_then(|window| window.document()) else {
        return;
    };
    if let Some(loading_text) = document.get_element_by_id("loading_text") {
        loading_text.remove();
    }
    if let Some(error_text) = document.get_element_by_id("error_text") {
        error_text.set_inner_html(&html_escape(message));
        error_text.remove_attribute("hidden").ok();
    }
}

/// Escapes `text` for use as HTML element content.
#[cfg(target_arch = "wasm32")]
fn html_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

//! The viewer in a web browser: the entry point the page calls, downloads, and what the page
//! shows when something goes wrong. Built for `wasm32-unknown-unknown` only (see
//! `crates/viewer/web/build`).
//!
//! The page (`web/index.html`) holds a canvas `#viewer` and a status line `#status`. The app
//! reads two query parameters: `mode=fracture|blast` opens that mode; `log=1` prints, each
//! frame a widget moves, the screen rectangles of the widgets the browser test drives
//! (`viewer: widget NAME at x= y= w= h= px`), and the digest of each simulated animation's
//! `.glb`.

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::app::{Mode, ViewerApp};

/// Shows `text` in the page's status line (under the canvas), or in the console without one.
fn status(text: &str, error: bool) {
    let shown = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("status"))
        .map(|e| {
            e.set_text_content(Some(text));
            if error {
                let _ = e.set_attribute("class", "error");
            }
        })
        .is_some();
    if !shown || error {
        web_sys::console::error_1(&text.into());
    }
}

/// A query parameter of the page's address.
pub fn query(key: &str) -> Option<String> {
    let search = web_sys::window()?.location().search().ok()?;
    web_sys::UrlSearchParams::new_with_str(&search)
        .ok()?
        .get(key)
}

/// Prints `text` to the browser console (the browser test reads it).
pub fn log(text: &str) {
    web_sys::console::log_1(&text.into());
}

/// Starts the viewer in the page's canvas `#viewer`. Called by the page once the module has
/// loaded.
#[wasm_bindgen(start)]
pub fn start() {
    let runner = eframe::WebRunner::new();
    wasm_bindgen_futures::spawn_local(async move {
        let Some(canvas) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id("viewer"))
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            status("the page has no <canvas id=\"viewer\">", true);
            return;
        };
        let mode = query("mode");
        let logging = query("log").is_some();
        let started = runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(move |cc| {
                    let mut app = ViewerApp::from_creation_context(cc);
                    match mode.as_deref() {
                        Some("blast") => app.settings.mode = Mode::Blast,
                        Some("fracture") => app.settings.mode = Mode::Fracture,
                        _ => {}
                    }
                    app.log_widgets = logging;
                    Ok(Box::new(app))
                }),
            )
            .await;
        match started {
            Ok(()) => status("", false),
            Err(e) => status(
                &format!(
                    "the viewer could not start: {} (it needs WebGL2 or WebGPU)",
                    e.as_string().unwrap_or_else(|| format!("{e:?}"))
                ),
                true,
            ),
        }
        // A panic stops the app: say so in the page, not only in the console.
        let watch = runner.clone();
        let tick = Closure::<dyn FnMut()>::new(move || {
            if let Some(p) = watch.panic_summary() {
                status(
                    &format!("the viewer stopped: {} (reload the page)", p.message()),
                    true,
                );
            }
        });
        if let Some(w) = web_sys::window() {
            let _ = w.set_interval_with_callback_and_timeout_and_arguments_0(
                tick.as_ref().unchecked_ref(),
                1000,
            );
        }
        tick.forget();
    });
}

/// Offers `bytes` to the user as a download named `name`.
///
/// # Errors
/// What the browser refused (no document, a blob it cannot make).
pub fn download(name: &str, bytes: &[u8]) -> Result<(), String> {
    let err = |e: JsValue| format!("download of {name}: {e:?}");
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let blob = web_sys::Blob::new_with_u8_array_sequence(&parts).map_err(err)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(err)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| format!("download of {name}: no document"))?;
    let a = document
        .create_element("a")
        .map_err(err)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| format!("download of {name}: no anchor element"))?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url).map_err(err)?;
    Ok(())
}

//! The desktop viewer: `cargo run --release --bin viewer`. (The browser's viewer is the same
//! app started by the page: `crates/viewer/web/build`.)

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    match viewer::app::run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("viewer: {e}");
            std::process::ExitCode::from(1)
        }
    }
}

/// In the browser the page starts the library's entry point; this binary does nothing there.
#[cfg(target_arch = "wasm32")]
fn main() {}

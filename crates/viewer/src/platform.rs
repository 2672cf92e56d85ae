//! What differs between the desktop and the browser, in one place.
//!
//! The browser (`wasm32-unknown-unknown`) has no threads, no file system and no
//! `std::time::Instant`: background jobs run at once on the UI thread, files are saved as
//! downloads, and time comes from the page's clock (the `web-time` crate; `std`'s own on the
//! desktop).

use std::path::Path;

pub use web_time::Instant;

/// Whether this build runs in a web browser.
pub const WEB: bool = cfg!(target_arch = "wasm32");

/// Runs `job` on a background thread named `name` on the desktop; in the browser, which has no
/// threads, at once (the page waits for it).
pub fn spawn(name: &str, job: impl FnOnce() + Send + 'static) {
    #[cfg(not(target_arch = "wasm32"))]
    if let Err(e) = std::thread::Builder::new().name(name.into()).spawn(job) {
        eprintln!("viewer: cannot start the {name} thread: {e}");
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = name;
        job();
    }
}

/// Saves `bytes` as the file `name`: on the desktop into `dir` (created if missing; written
/// atomically); in the browser as a download of that name. Returns what it did, for the status
/// line.
///
/// # Errors
/// A message naming the file (desktop) or what the browser refused.
pub fn save(dir: &Path, name: &str, bytes: &[u8]) -> Result<String, String> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let path = dir.join(name);
        bake::mesh_io::write_atomic(&path, bytes).map_err(|e| e.to_string())?;
        Ok(format!(
            "wrote {} ({} KiB)",
            path.display(),
            bytes.len().div_ceil(1024)
        ))
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = dir;
        crate::web::download(name, bytes)?;
        Ok(format!(
            "downloaded {name} ({} KiB)",
            bytes.len().div_ceil(1024)
        ))
    }
}

//! Shatters a 1 m × 1 m, 6 mm glass pane and prints what came out.
//!
//! `cargo run --release -p blastfx-fracture --example shatter -- [a_c metres] [grid cells]`

use fracture::{FractureParams, Fracturer, Outline, ShatterParams};

fn main() {
    let mut args = std::env::args().skip(1);
    let crack_length = args.next().and_then(|s| s.parse().ok()).unwrap_or(0.02);
    let grid_resolution = args.next().and_then(|s| s.parse().ok()).unwrap_or(2048);
    let pane = Outline::rectangle(1.0, 1.0).expect("a unit square is a valid outline");
    let params = FractureParams {
        crack_length,
        grid_resolution,
        ..FractureParams::DEFAULT
    };
    let mut engine = Fracturer::new();
    let start = std::time::Instant::now();
    let shattered = match engine.shatter(&pane, &params, &ShatterParams::DEFAULT) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let elapsed = start.elapsed();
    let pattern = &shattered.pattern;
    let s = pattern.stats();
    let length: f64 = pattern
        .cracks()
        .iter()
        .map(|c| (c.end - c.start).length())
        .sum();
    let mass: f64 = shattered.shards.iter().map(|s| s.mass.mass).sum();
    let triangles: usize = shattered
        .shards
        .iter()
        .map(|s| s.mesh.surface.len() + s.mesh.interior.len())
        .sum();
    println!(
        "{} shards ({mass:.3} kg, {triangles} render triangles), {} crack edges ({length:.2} m), \
         {} rounds, grid {} tiles / {} KiB, {:.2} ms",
        shattered.shards.len(),
        s.edges,
        s.rounds,
        s.grid.tiles,
        s.grid.bytes / 1024,
        elapsed.as_secs_f64() * 1e3
    );
}

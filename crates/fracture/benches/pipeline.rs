//! The whole pipeline on a 1 m × 1 m pane: crack growth on a 2048² grid with a_c chosen for
//! about 1000 fragments, fragment extraction, and spade triangulation of every fragment.
//!
//! Side by side, in the same process, a peer: a Voronoi shatter of the same pane into the same
//! number of fragments (`voronator`, cells clipped to the pane, then the same spade
//! triangulation, one reused [`Triangulator`] for both), and the same pattern on an 8192²
//! grid. Besides criterion's own report, the bench prints a summary with interleaved medians
//! and the two ratios the README quotes (ours / Voronoi, 8192² / 2048²), then the stage split
//! (growth, fragments, triangulation; voronator's diagram and the triangulation of its cells),
//! each stage timed on its own.
//!
//! Run with `cargo bench -p blastfx-fracture`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::Criterion;
use fracture::triangulate::Triangulator;
use fracture::{FractureParams, Fracturer, Outline};
use glam::DVec2;
use rand_core::Rng as _;
use voronator::VoronoiDiagram;
use voronator::delaunator::Point;

/// Grows, extracts and triangulates; returns (fragments, triangles).
fn ours(
    engine: &mut Fracturer,
    tri: &mut Triangulator,
    outline: &Outline,
    params: &FractureParams,
) -> (usize, usize) {
    let pattern = engine.grow(outline, params).expect("valid parameters");
    let fragments = engine.fragments(&pattern);
    let mut triangles = Vec::new();
    for f in &fragments {
        tri.triangulate_into(&f.polygon, &mut triangles)
            .expect("fragments triangulate");
    }
    (fragments.len(), triangles.len())
}

/// Voronoi shatter of the unit square at `sites`, cells clipped to the square, then the same
/// triangulation; returns (cells, triangles).
fn voronoi(tri: &mut Triangulator, sites: &[(f64, f64)]) -> (usize, usize) {
    let diagram = VoronoiDiagram::<Point>::from_tuple(&(0.0, 0.0), &(1.0, 1.0), sites)
        .expect("a Voronoi diagram exists");
    let mut triangles = Vec::new();
    let mut poly: Vec<DVec2> = Vec::new();
    for cell in diagram.cells() {
        cell_polygon(cell.points(), &mut poly);
        if poly.len() >= 3 {
            tri.triangulate_into(&poly, &mut triangles)
                .expect("cells triangulate");
        }
    }
    (diagram.cells().len(), triangles.len())
}

/// A clipped cell's points as a polygon: clipping can repeat a point, and the triangulation
/// needs distinct vertices.
fn cell_polygon(points: &[Point], poly: &mut Vec<DVec2>) {
    poly.clear();
    for p in points {
        let q = DVec2::new(p.x, p.y);
        if poly
            .last()
            .is_none_or(|&l| (l - q).length_squared() > 1e-24)
        {
            poly.push(q);
        }
    }
    while poly.len() > 1 && (poly[0] - poly[poly.len() - 1]).length_squared() <= 1e-24 {
        poly.pop();
    }
}

fn params(crack_length: f64, grid: u32) -> FractureParams {
    FractureParams {
        crack_length,
        grid_resolution: grid,
        direction_deg: Some(0.0),
        seed: 1,
        ..FractureParams::DEFAULT
    }
}

/// The a_c giving closest to `target` fragments on the 2048² grid (log bisection).
fn calibrate(outline: &Outline, target: usize) -> (f64, usize) {
    let mut engine = Fracturer::new();
    let (mut lo, mut hi) = (2e-4f64, 5e-3f64);
    let mut best = (hi, usize::MAX);
    for _ in 0..14 {
        let mid = (lo * hi).sqrt();
        let pattern = engine.grow(outline, &params(mid, 2048)).unwrap();
        let n = engine.fragments(&pattern).len();
        if n.abs_diff(target) < best.1.abs_diff(target) {
            best = (mid, n);
        }
        if n > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    best
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn main() {
    let mut c = Criterion::default()
        .sample_size(20)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1))
        .configure_from_args();
    let outline = Outline::rectangle(1.0, 1.0).unwrap();
    let (a_c, n) = calibrate(&outline, 1000);
    let mut rng = rand_pcg::Pcg32::new(1, 0x0a02_bdbf_7bb3_c0a7);
    let mut unit = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let sites: Vec<(f64, f64)> = (0..n).map(|_| (unit(), unit())).collect();
    let p2048 = params(a_c, 2048);
    let p8192 = params(a_c, 8192);
    let mut engine = Fracturer::new();
    let mut tri = Triangulator::new();

    c.bench_function("fracture pipeline 2048²", |b| {
        b.iter(|| black_box(ours(&mut engine, &mut tri, &outline, &p2048)))
    });
    c.bench_function("voronoi shatter (voronator + spade)", |b| {
        b.iter(|| black_box(voronoi(&mut tri, &sites)))
    });
    c.bench_function("fracture pipeline 8192²", |b| {
        b.iter(|| black_box(ours(&mut engine, &mut tri, &outline, &p8192)))
    });

    // Interleaved medians, so load drifts hit all three alike.
    let (mut t_ours, mut t_vor, mut t_fine) = (Vec::new(), Vec::new(), Vec::new());
    let mut counts = ((0, 0), (0, 0), (0, 0));
    for _ in 0..41 {
        let t = Instant::now();
        counts.0 = black_box(ours(&mut engine, &mut tri, &outline, &p2048));
        t_ours.push(t.elapsed());
        let t = Instant::now();
        counts.1 = black_box(voronoi(&mut tri, &sites));
        t_vor.push(t.elapsed());
        let t = Instant::now();
        counts.2 = black_box(ours(&mut engine, &mut tri, &outline, &p8192));
        t_fine.push(t.elapsed());
    }
    let (m_ours, m_vor, m_fine) = (median(t_ours), median(t_vor), median(t_fine));
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!();
    println!(
        "== fracture pipeline summary (1 m x 1 m pane, a_c = {a_c:.6} m, interleaved medians of 41) =="
    );
    println!(
        "ours, 2048² grid : {:8.3} ms  ({} fragments, {} triangles)",
        ms(m_ours),
        counts.0.0,
        counts.0.1
    );
    println!(
        "voronoi shatter  : {:8.3} ms  ({} cells, {} triangles)",
        ms(m_vor),
        counts.1.0,
        counts.1.1
    );
    println!(
        "ours, 8192² grid : {:8.3} ms  ({} fragments, {} triangles)",
        ms(m_fine),
        counts.2.0,
        counts.2.1
    );
    println!("ratio ours / voronoi     : {:.3}", ms(m_ours) / ms(m_vor));
    println!("ratio 8192² / 2048²      : {:.3}", ms(m_fine) / ms(m_ours));
    stages(&mut engine, &mut tri, &outline, &p2048, &p8192, &sites);
    c.final_summary();
}

/// The stage split the README quotes: each stage timed on its own, interleaved medians of 41.
fn stages(
    engine: &mut Fracturer,
    tri: &mut Triangulator,
    outline: &Outline,
    p2048: &FractureParams,
    p8192: &FractureParams,
    sites: &[(f64, f64)],
) {
    let pattern = engine.grow(outline, p2048).expect("valid parameters");
    let fragments = engine.fragments(&pattern);
    let diagram = VoronoiDiagram::<Point>::from_tuple(&(0.0, 0.0), &(1.0, 1.0), sites)
        .expect("a Voronoi diagram exists");
    let cells: Vec<Vec<DVec2>> = diagram
        .cells()
        .iter()
        .map(|cell| {
            let mut poly = Vec::new();
            cell_polygon(cell.points(), &mut poly);
            poly
        })
        .filter(|poly| poly.len() >= 3)
        .collect();
    let mut t = [const { Vec::new() }; 6];
    let mut triangles = Vec::new();
    let time = |slot: &mut Vec<Duration>, f: &mut dyn FnMut()| {
        let start = Instant::now();
        f();
        slot.push(start.elapsed());
    };
    for _ in 0..41 {
        let [g, fr, tr, vd, vt, g8] = &mut t;
        time(g, &mut || {
            black_box(engine.grow(outline, p2048).expect("valid parameters"));
        });
        time(fr, &mut || {
            black_box(engine.fragments(&pattern));
        });
        time(tr, &mut || {
            triangles.clear();
            for f in &fragments {
                tri.triangulate_into(&f.polygon, &mut triangles)
                    .expect("fragments triangulate");
            }
        });
        time(vd, &mut || {
            black_box(
                VoronoiDiagram::<Point>::from_tuple(&(0.0, 0.0), &(1.0, 1.0), sites)
                    .expect("a Voronoi diagram exists"),
            );
        });
        time(vt, &mut || {
            triangles.clear();
            for cell in &cells {
                tri.triangulate_into(cell, &mut triangles)
                    .expect("cells triangulate");
            }
        });
        time(g8, &mut || {
            black_box(engine.grow(outline, p8192).expect("valid parameters"));
        });
    }
    let ms = |v: &Vec<Duration>| median(v.clone()).as_secs_f64() * 1e3;
    let vertices: usize = fragments.iter().map(|f| f.polygon.len()).sum();
    let cell_vertices: usize = cells.iter().map(Vec::len).sum();
    println!("stages (interleaved medians of 41):");
    println!(
        "  growth 2048²       : {:8.3} ms  ({} edges, {} rounds)",
        ms(&t[0]),
        pattern.stats().edges,
        pattern.stats().rounds
    );
    println!("  growth 8192²       : {:8.3} ms", ms(&t[5]));
    println!(
        "  fragments          : {:8.3} ms  ({} polygons, {vertices} vertices)",
        ms(&t[1]),
        fragments.len()
    );
    println!("  triangulation      : {:8.3} ms", ms(&t[2]));
    println!("  voronator diagram  : {:8.3} ms", ms(&t[3]));
    println!(
        "  triangulation of its cells: {:8.3} ms  ({} polygons, {cell_vertices} vertices)",
        ms(&t[4]),
        cells.len()
    );
}

//! Property tests of the fragment invariants over many seeds, parameter sets
//! and outlines (rectangles and non-convex polygons), under a time budget: the case count keeps
//! the whole file within a few seconds in a debug build. A failing case prints its inputs.

use fracture::triangulate::triangulate;
use fracture::{ForkChoice, FractureParams, Fracturer, Outline};
use glam::DVec2;
use proptest::prelude::*;

fn signed_area(p: &[DVec2]) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        s += a.x * b.y - a.y * b.x;
    }
    0.5 * s
}

fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Proper crossing: the open segments cross at a single interior point of both.
fn cross_properly(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> bool {
    let d1 = cross(b - a, c - a);
    let d2 = cross(b - a, d - a);
    let d3 = cross(d - c, a - c);
    let d4 = cross(d - c, b - c);
    let scale = (b - a).length() * (d - c).length() * 1e-9;
    ((d1 > scale && d2 < -scale) || (d1 < -scale && d2 > scale))
        && ((d3 > scale && d4 < -scale) || (d3 < -scale && d4 > scale))
}

fn contains(poly: &[DVec2], p: DVec2) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn outline(kind: u8) -> Outline {
    let pts: Vec<DVec2> = match kind {
        0 => vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)],
        1 => vec![(0.0, 0.0), (1.6, 0.0), (1.6, 0.7), (0.0, 0.7)],
        // An L shape.
        2 => vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 0.4),
            (0.4, 0.4),
            (0.4, 1.0),
            (0.0, 1.0),
        ],
        // A non-convex star-ish pentagon with a notch.
        _ => vec![(0.0, 0.0), (1.0, 0.1), (0.55, 0.45), (1.0, 0.9), (0.1, 1.0)],
    }
    .into_iter()
    .map(|(x, y)| DVec2::new(x, y))
    .collect();
    Outline::new(pts).unwrap()
}

#[derive(Debug, Clone)]
struct Case {
    outline: u8,
    params: FractureParams,
}

fn case() -> impl Strategy<Value = Case> {
    (
        0u8..4,
        0.02f64..0.12,
        5.0f64..150.0,
        0.0f64..90.0,
        0.0f64..0.6,
        0.0f64..90.0,
        any::<bool>(),
        any::<u64>(),
        prop::collection::vec((0.05f64..0.95, 0.05f64..0.95), 1..4),
        prop::option::of(-360.0f64..360.0),
        prop::sample::select(vec![128u32, 256, 384, 512]),
    )
        .prop_map(|(o, a, b, v, wp, wa, random, seed, origins, dir, grid)| {
            let ol = outline(o);
            let (lo, hi) = ol.bounds();
            let mut pts: Vec<DVec2> = origins
                .into_iter()
                .map(|(x, y)| lo + (hi - lo) * DVec2::new(x, y))
                .filter(|&p| ol.contains(p))
                .collect();
            if pts.is_empty() {
                pts.push(match o {
                    2 => DVec2::new(0.2, 0.2),
                    3 => DVec2::new(0.3, 0.5),
                    _ => ol.centroid(),
                });
            }
            Case {
                outline: o,
                params: FractureParams {
                    crack_length: a,
                    origins: pts,
                    direction_deg: dir,
                    branch_angle_deg: b,
                    angle_variation_deg: v,
                    wiggle_probability: wp,
                    wiggle_angle_deg: wa,
                    fork_choice: if random {
                        ForkChoice::Random
                    } else {
                        ForkChoice::Fifo
                    },
                    grid_resolution: grid,
                    seed,
                    ..FractureParams::DEFAULT
                },
            }
        })
}

fn check(case: &Case) -> Result<(), TestCaseError> {
    let ol = outline(case.outline);
    let mut engine = Fracturer::new();
    let pattern = engine.grow(&ol, &case.params).unwrap();
    let frags = engine.fragments(&pattern);
    prop_assert!(!frags.is_empty());
    // Areas: positive, counter-clockwise, summing to the outline's.
    let mut sum = 0.0;
    for f in &frags {
        let a = signed_area(&f.polygon);
        prop_assert!(a > 0.0, "fragment not counter-clockwise: {:?}", f.polygon);
        prop_assert!(
            (a - f.area).abs() <= 1e-12 * ol.area(),
            "stored area {} vs {a}",
            f.area
        );
        sum += f.area;
    }
    prop_assert!(
        (sum - ol.area()).abs() <= 1e-9 * ol.area(),
        "areas sum to {sum}, outline {}",
        ol.area()
    );
    // Simple polygons: no two non-adjacent sides cross, no vertex repeats.
    for f in &frags {
        let p = &f.polygon;
        let n = p.len();
        prop_assert!(n >= 3);
        for i in 0..n {
            for j in i + 1..n {
                prop_assert!(p[i] != p[j], "repeated vertex in {:?}", p);
                if j == i + 1 || (i == 0 && j == n - 1) {
                    continue;
                }
                prop_assert!(
                    !cross_properly(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]),
                    "self-crossing fragment {:?}",
                    p
                );
            }
        }
    }
    // Cracks never cross each other (only meet at shared or T-junction points).
    let cracks = pattern.cracks();
    for i in 0..cracks.len() {
        for j in i + 1..cracks.len() {
            let (a, b) = (cracks[i], cracks[j]);
            prop_assert!(
                !cross_properly(a.start, a.end, b.start, b.end),
                "cracks {i} and {j} cross: {a:?} {b:?}"
            );
        }
    }
    // Interior-disjoint and covering: sample points inside the outline lie in exactly one
    // fragment.
    let (lo, hi) = ol.bounds();
    for k in 0..97 {
        let u = (f64::from(k) * 0.618_033_988_749_895).fract();
        let v = (f64::from(k) * 0.754_877_666_246_693 + 0.1).fract();
        let p = lo + (hi - lo) * DVec2::new(u, v);
        if !ol.contains(p) {
            continue;
        }
        let n = frags.iter().filter(|f| contains(&f.polygon, p)).count();
        prop_assert_eq!(n, 1, "point {} lies in {} fragments", p, n);
    }
    // Triangulation: counter-clockwise triangles of the polygon's own vertices, same area.
    for f in &frags {
        let tris = triangulate(&f.polygon).unwrap();
        let mut a = 0.0;
        for t in &tris {
            let tri = t.map(|i| f.polygon[i as usize]);
            let ta = signed_area(&tri);
            prop_assert!(ta >= 0.0, "clockwise triangle {t:?}");
            a += ta;
        }
        // Relative 1e-9, plus rounding of coordinates of order 1 m for micrometre slivers.
        let tol = 1e-9 * f.area + 1e-15 * ol.area();
        prop_assert!((a - f.area).abs() <= tol, "triangles {a} vs {}", f.area);
    }
    Ok(())
}

proptest! {
    // 48 cases keep the test at about two seconds in a debug build; set PROPTEST_CASES for a
    // longer soak (e.g. `PROPTEST_CASES=5000 cargo test --release -p blastfx-fracture --test invariants`).
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(48),
        max_shrink_iters: 64,
        ..ProptestConfig::default()
    })]
    #[test]
    fn fragments_tile_the_outline(c in case()) {
        check(&c)?;
    }
}

//! Scenarios for the fracture crate: closed-form cases and the paper's qualitative results
//! (Neff & Fiume 1999, §3.4).

use fracture::{FractureParams, Fracturer, Fragment, Outline};
use glam::DVec2;

fn grow(outline: &Outline, params: &FractureParams) -> Vec<Fragment> {
    let mut engine = Fracturer::new();
    let pattern = engine.grow(outline, params).unwrap();
    engine.fragments(&pattern)
}

/// A micro-crack longer than the pane is one straight cut through the origin: the two halves'
/// areas follow from the line alone.
#[test]
fn one_straight_cut_splits_the_pane_by_its_line() {
    let pane = Outline::rectangle(1.0, 1.0).unwrap();
    for (origin, direction, expected) in [
        (DVec2::new(0.25, 0.5), 90.0, [0.25, 0.75]),
        (DVec2::new(0.5, 0.3), 0.0, [0.3, 0.7]),
        // 45° through (0.5, 0.25): corner triangle below the line x − y = 0.25.
        (DVec2::new(0.5, 0.25), 45.0, [0.28125, 0.71875]),
    ] {
        let p = FractureParams {
            crack_length: 5.0,
            origins: vec![origin],
            direction_deg: Some(direction),
            ..FractureParams::DEFAULT
        };
        let mut areas: Vec<f64> = grow(&pane, &p).iter().map(|f| f.area).collect();
        areas.sort_by(f64::total_cmp);
        assert_eq!(areas.len(), 2, "{origin} {direction}: {areas:?}");
        for (a, e) in areas.iter().zip(expected) {
            assert!(
                (a - e).abs() < 1e-12,
                "{origin} {direction}: {areas:?} vs {expected:?}"
            );
        }
    }
}

/// Eigenvalue ratio (≥ 1) of a polygon's second-moment tensor about its centroid: 1 for a
/// round or square fragment, large for a long narrow shard.
fn elongation(p: &[DVec2]) -> f64 {
    let n = p.len();
    let (mut a2, mut cx, mut cy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let o = p[0];
    for i in 0..n {
        let (a, b) = (p[i] - o, p[(i + 1) % n] - o);
        let w = a.x * b.y - a.y * b.x;
        a2 += w;
        cx += (a.x + b.x) * w;
        cy += (a.y + b.y) * w;
        sxx += (a.x * a.x + a.x * b.x + b.x * b.x) * w;
        syy += (a.y * a.y + a.y * b.y + b.y * b.y) * w;
        sxy += (a.x * b.y + 2.0 * a.x * a.y + 2.0 * b.x * b.y + b.x * a.y) * w;
    }
    let area = 0.5 * a2;
    let (cx, cy) = (cx / (3.0 * a2), cy / (3.0 * a2));
    let jxx = sxx / 12.0 - area * cx * cx;
    let jyy = syy / 12.0 - area * cy * cy;
    let jxy = sxy / 24.0 - area * cx * cy;
    let mean = 0.5 * (jxx + jyy);
    let dev = (0.25 * (jxx - jyy).powi(2) + jxy * jxy).sqrt();
    (mean + dev) / (mean - dev).max(1e-300)
}

/// Area-weighted mean elongation over seeds.
fn mean_elongation(branch_angle_deg: f64) -> f64 {
    let pane = Outline::rectangle(1.0, 1.0).unwrap();
    let (mut num, mut den) = (0.0, 0.0);
    for seed in 1..=4 {
        let p = FractureParams {
            crack_length: 0.01,
            branch_angle_deg,
            grid_resolution: 1024,
            seed,
            ..FractureParams::DEFAULT
        };
        for f in grow(&pane, &p) {
            num += f.area * elongation(&f.polygon);
            den += f.area;
        }
    }
    num / den
}

/// §3.4: "fragments are more shard like, being long and narrow, with a smaller propagation
/// angle. As the propagation angle increases, they become more round." Base algorithm, 25°
/// against 35°.
#[test]
fn smaller_branch_angle_gives_more_elongated_fragments() {
    let e25 = mean_elongation(25.0);
    let e35 = mean_elongation(35.0);
    eprintln!("mean elongation: 25° {e25:.2}, 35° {e35:.2}");
    assert!(e25 > 1.1 * e35, "25°: {e25}, 35°: {e35}");
}

/// A smaller critical crack length forks more often per metre of crack: more, smaller
/// fragments.
#[test]
fn smaller_crack_length_gives_more_smaller_fragments() {
    let pane = Outline::rectangle(1.0, 1.0).unwrap();
    let mut prev: Option<(usize, f64)> = None;
    for a_c in [0.04, 0.02, 0.01] {
        let (mut count, mut area) = (0usize, 0.0);
        for seed in 1..=3 {
            let p = FractureParams {
                crack_length: a_c,
                seed,
                grid_resolution: 1024,
                ..FractureParams::DEFAULT
            };
            let f = grow(&pane, &p);
            count += f.len();
            area += f.iter().map(|f| f.area).sum::<f64>() / f.len() as f64;
        }
        eprintln!(
            "a_c {a_c}: {count} fragments over 3 seeds, mean area {:.5} m²",
            area / 3.0
        );
        if let Some((c, a)) = prev {
            assert!(
                count > c,
                "a_c {a_c}: {count} fragments, larger a_c gave {c}"
            );
            assert!(area / 3.0 < a, "a_c {a_c}: mean area {} vs {a}", area / 3.0);
        }
        prev = Some((count, area / 3.0));
    }
}

/// Several origins: trees stop on each other's cracks, and the fragments still tile the pane.
#[test]
fn several_crack_trees_tile_the_pane() {
    let pane = Outline::rectangle(2.0, 1.0).unwrap();
    let p = FractureParams {
        crack_length: 0.03,
        origins: vec![DVec2::new(0.5, 0.5), DVec2::new(1.5, 0.4)],
        grid_resolution: 1024,
        ..FractureParams::DEFAULT
    };
    let mut engine = Fracturer::new();
    let pattern = engine.grow(&pane, &p).unwrap();
    let trees: std::collections::BTreeSet<u32> = pattern.cracks().iter().map(|c| c.tree).collect();
    assert_eq!(trees.len(), 2);
    let across = pattern.cracks().iter().any(|c| {
        matches!(c.ended, fracture::CrackEnd::HitCrack(h) if pattern.cracks()[h as usize].tree != c.tree)
    });
    assert!(across, "no crack of one tree stopped on the other tree");
    let sum: f64 = engine.fragments(&pattern).iter().map(|f| f.area).sum();
    assert!((sum - 2.0).abs() < 2e-9, "{sum}");
}

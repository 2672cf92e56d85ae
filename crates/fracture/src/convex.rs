//! Convex pieces of a fragment, for physics engines: Hertel–Mehlhorn on its triangulation.
//!
//! Engines collide convex shapes. A fragment is in general not convex, and one triangular prism
//! per triangle of its triangulation is exact but gives an engine many small pieces.
//! [`convex_pieces`] merges the triangles back into convex polygons: it walks the
//! triangulation's internal diagonals, longest first, and removes each one whose removal leaves
//! both merged corners convex (Hertel and Mehlhorn, 1983). The pieces tile the fragment exactly
//! (they are unions of its triangles), and there are at most four times as many as in the
//! fewest convex pieces possible. Extrude each into a prism (a convex polyhedron) and the
//! compound is the shard's exact shape.
//!
//! `max_vertices` caps a piece's corners: some engines' convex–plane contacts are fragile with
//! many-sided prisms. With rapier 0.36, prisms of six or more sides sink through its half-space;
//! the `rapier_window` example uses a cap of 4, which rests best of those it measured.
//!
//! ```
//! use fracture::convex::convex_pieces;
//! use fracture::glam::DVec2;
//!
//! // An L: two convex pieces, whatever its triangulation.
//! let l = [
//!     DVec2::new(0.0, 0.0),
//!     DVec2::new(2.0, 0.0),
//!     DVec2::new(2.0, 1.0),
//!     DVec2::new(1.0, 1.0),
//!     DVec2::new(1.0, 2.0),
//!     DVec2::new(0.0, 2.0),
//! ];
//! let triangles = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]];
//! let pieces = convex_pieces(&l, &triangles, 8)?;
//! assert_eq!(pieces.len(), 2);
//! # Ok::<(), fracture::convex::ConvexError>(())
//! ```

use alloc::collections::BTreeMap;
use alloc::vec::Vec;
use core::fmt;

use glam::DVec2;

/// Why [`convex_pieces`] refused its input.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ConvexError {
    /// Fewer than 3 vertices, or a vertex that is not finite.
    Polygon {
        /// What is wrong.
        reason: &'static str,
        /// The vertex, where there is one.
        index: Option<usize>,
    },
    /// A triangle names a vertex that does not exist, or repeats one.
    Triangle {
        /// The triangle's index.
        index: usize,
        /// Its corners as given.
        corners: [u32; 3],
        /// The polygon's vertex count.
        vertices: usize,
    },
    /// `max_vertices` below 3.
    MaxVertices {
        /// The value given.
        value: usize,
    },
}

impl fmt::Display for ConvexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Polygon {
                reason,
                index: Some(i),
            } => write!(f, "invalid polygon: {reason} (vertex {i})"),
            Self::Polygon {
                reason,
                index: None,
            } => write!(f, "invalid polygon: {reason}"),
            Self::Triangle {
                index,
                corners,
                vertices,
            } => write!(
                f,
                "invalid triangles[{index}]: {corners:?} (expected three different indices below {vertices})"
            ),
            Self::MaxVertices { value } => {
                write!(f, "invalid max_vertices: {value} (expected at least 3)")
            }
        }
    }
}

impl core::error::Error for ConvexError {}

/// Twice the signed area of triangle `abc` (positive counter-clockwise).
fn cross(a: DVec2, b: DVec2, c: DVec2) -> f64 {
    (b - a).perp_dot(c - a)
}

/// The convex pieces of `polygon` from its triangulation `triangles` (indices into `polygon`,
/// either orientation), each a counter-clockwise cycle of vertex indices with at most
/// `max_vertices` corners. See the module docs.
///
/// A corner counts as convex when the turn there is not clockwise by more than a rounding
/// error (collinear corners are kept). Pieces come in a deterministic order.
///
/// # Errors
/// [`ConvexError`] naming the bad vertex, triangle or `max_vertices`.
pub fn convex_pieces(
    polygon: &[DVec2],
    triangles: &[[u32; 3]],
    max_vertices: usize,
) -> Result<Vec<Vec<u32>>, ConvexError> {
    if polygon.len() < 3 {
        return Err(ConvexError::Polygon {
            reason: "fewer than 3 vertices",
            index: None,
        });
    }
    if let Some(i) = polygon.iter().position(|p| !p.is_finite()) {
        return Err(ConvexError::Polygon {
            reason: "a vertex is not finite",
            index: Some(i),
        });
    }
    if max_vertices < 3 {
        return Err(ConvexError::MaxVertices {
            value: max_vertices,
        });
    }
    let n = polygon.len();
    let mut pieces: Vec<Vec<u32>> = Vec::with_capacity(triangles.len());
    for (index, &t) in triangles.iter().enumerate() {
        let bad =
            t.iter().any(|&k| k as usize >= n) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
        if bad {
            return Err(ConvexError::Triangle {
                index,
                corners: t,
                vertices: n,
            });
        }
        let [a, b, c] = t.map(|k| polygon[k as usize]);
        pieces.push(if cross(a, b, c) >= 0.0 {
            t.to_vec()
        } else {
            alloc::vec![t[0], t[2], t[1]]
        });
    }
    // Directed edge → the piece it bounds.
    let mut owner: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    for (p, piece) in pieces.iter().enumerate() {
        for k in 0..3 {
            owner.insert((piece[k], piece[(k + 1) % 3]), p);
        }
    }
    // Internal diagonals (both directions present), longest first; ties by index.
    let mut diagonals: Vec<(u32, u32)> = owner
        .keys()
        .filter(|&&(a, b)| a < b && owner.contains_key(&(b, a)))
        .copied()
        .collect();
    let length = |&(a, b): &(u32, u32)| polygon[a as usize].distance_squared(polygon[b as usize]);
    diagonals.sort_by(|x, y| length(y).total_cmp(&length(x)).then(x.cmp(y)));
    // The tolerance for "not clockwise": a rounding error of the cross product's size.
    let scale = polygon
        .iter()
        .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()))
        .max(f64::MIN_POSITIVE);
    let eps = 1e-12 * scale * scale;
    let mut alive = alloc::vec![true; pieces.len()];
    for (a, b) in diagonals {
        let (Some(&p), Some(&q)) = (owner.get(&(a, b)), owner.get(&(b, a))) else {
            continue;
        };
        if p == q || !alive[p] || !alive[q] {
            continue;
        }
        let merged = merge(&pieces[p], &pieces[q], a, b);
        if merged.len() > max_vertices
            || !convex_at(polygon, &merged, a, eps)
            || !convex_at(polygon, &merged, b, eps)
        {
            continue;
        }
        for k in 0..pieces[q].len() {
            let e = (pieces[q][k], pieces[q][(k + 1) % pieces[q].len()]);
            if e != (b, a) {
                owner.insert(e, p);
            }
        }
        owner.remove(&(a, b));
        owner.remove(&(b, a));
        pieces[p] = merged;
        alive[q] = false;
    }
    Ok(pieces
        .into_iter()
        .zip(alive)
        .filter_map(|(piece, alive)| alive.then_some(piece))
        .collect())
}

/// The vertices of `polygon` (a simple closed outline, either orientation) to keep so that the
/// outline through them stays within `tolerance` of every dropped vertex: Douglas–Peucker on
/// the closed outline, indices in order. For an engine's collision shape: a fragment's outline
/// follows its cracks vertex by vertex, many nearly in line, and every vertex a convex piece
/// keeps costs the engine's contact tests; [`convex_pieces`] of the simplified outline gives
/// far fewer pieces.
///
/// The simplified outline is kept only if it is still simple (no two edges cross, no vertex
/// on a non-adjacent edge) and turns the same way; otherwise the tolerance is halved, up to
/// eight times, and at the last all vertices are kept. So the result is always a simple
/// outline at most `tolerance` from the original, with at least three vertices. Deterministic.
///
/// A `tolerance` that is not finite and positive keeps every vertex.
pub fn simplify_outline(polygon: &[DVec2], tolerance: f64) -> Vec<u32> {
    let n = polygon.len();
    let all: Vec<u32> = (0..n as u32).collect();
    if n <= 3 || !(tolerance.is_finite() && tolerance > 0.0) {
        return all;
    }
    let area = signed_area(polygon, &all);
    let mut tol = tolerance;
    for _ in 0..8 {
        let kept = douglas_peucker_closed(polygon, tol * tol);
        if kept.len() >= 3
            && kept.len() < n
            && signed_area(polygon, &kept) * area > 0.0
            && is_simple(polygon, &kept)
        {
            return kept;
        }
        if kept.len() == n {
            break;
        }
        tol *= 0.5;
    }
    all
}

/// Twice the signed area of the cycle `cycle` of `polygon`'s vertices.
fn signed_area(polygon: &[DVec2], cycle: &[u32]) -> f64 {
    let m = cycle.len();
    (0..m)
        .map(|i| polygon[cycle[i] as usize].perp_dot(polygon[cycle[(i + 1) % m] as usize]))
        .sum()
}

/// Squared distance from `p` to the segment `[a, b]`.
fn distance_squared_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance_squared(a + ab * t)
}

/// Douglas–Peucker on a closed outline: anchored at vertex 0 and the vertex farthest from it,
/// each of the two chains simplified, `tol2` the squared tolerance.
fn douglas_peucker_closed(polygon: &[DVec2], tol2: f64) -> Vec<u32> {
    let n = polygon.len();
    let far = (1..n)
        .max_by(|&i, &j| {
            polygon[0]
                .distance_squared(polygon[i])
                .total_cmp(&polygon[0].distance_squared(polygon[j]))
                .then(j.cmp(&i))
        })
        .unwrap_or(1);
    let mut keep = alloc::vec![false; n];
    keep[0] = true;
    keep[far] = true;
    // Chains as (start, end) with end possibly n (= vertex 0 again); an explicit stack.
    let mut stack = alloc::vec![(0usize, far), (far, n)];
    while let Some((s, e)) = stack.pop() {
        if e <= s + 1 {
            continue;
        }
        let (a, b) = (polygon[s], polygon[e % n]);
        let (mut worst, mut at) = (-1.0f64, s);
        for (k, &p) in polygon.iter().enumerate().take(e).skip(s + 1) {
            let d = distance_squared_to_segment(p, a, b);
            if d > worst {
                (worst, at) = (d, k);
            }
        }
        if worst > tol2 {
            keep[at] = true;
            stack.push((s, at));
            stack.push((at, e));
        }
    }
    (0..n as u32).filter(|&i| keep[i as usize]).collect()
}

/// Whether the cycle `cycle` of `polygon`'s vertices is a simple outline: no two edges share a
/// point except adjacent edges at their common corner.
fn is_simple(polygon: &[DVec2], cycle: &[u32]) -> bool {
    let m = cycle.len();
    let at = |i: usize| polygon[cycle[i % m] as usize];
    for i in 0..m {
        for j in i + 1..m {
            let adjacent = j == i + 1 || (i == 0 && j == m - 1);
            if adjacent {
                continue;
            }
            if crate::geom::segments_intersect(at(i), at(i + 1), at(j), at(j + 1)) {
                return false;
            }
        }
    }
    // Adjacent edges that fold back onto each other (a spike of zero width).
    (0..m).all(|i| {
        let (a, b, c) = (at(i), at(i + 1), at(i + 2));
        cross(a, b, c) != 0.0 || (b - a).dot(c - b) > 0.0
    })
}

/// `p` (with edge `a → b`) and `q` (with edge `b → a`) joined along that edge, counter-clockwise.
fn merge(p: &[u32], q: &[u32], a: u32, b: u32) -> Vec<u32> {
    let rotate = |cycle: &[u32], start: u32| -> Vec<u32> {
        let s = cycle.iter().position(|&v| v == start).unwrap_or(0);
        cycle[s..].iter().chain(&cycle[..s]).copied().collect()
    };
    // p from b round to a, then q from a round to b, without repeating a and b.
    let mut out = rotate(p, b);
    let from_a = rotate(q, a);
    out.extend_from_slice(&from_a[1..from_a.len() - 1]);
    out
}

/// Whether the corner at vertex `v` of the cycle `piece` does not turn clockwise.
fn convex_at(polygon: &[DVec2], piece: &[u32], v: u32, eps: f64) -> bool {
    let m = piece.len();
    let Some(k) = piece.iter().position(|&x| x == v) else {
        return false;
    };
    let at = |i: usize| polygon[piece[i] as usize];
    cross(at((k + m - 1) % m), at(k), at((k + 1) % m)) >= -eps
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(polygon: &[DVec2], cycle: &[u32]) -> f64 {
        let m = cycle.len();
        (0..m)
            .map(|i| polygon[cycle[i] as usize].perp_dot(polygon[cycle[(i + 1) % m] as usize]))
            .sum::<f64>()
            * 0.5
    }

    fn assert_convex(polygon: &[DVec2], piece: &[u32]) {
        let m = piece.len();
        for k in 0..m {
            let [a, b, c] = [k, (k + 1) % m, (k + 2) % m].map(|i| polygon[piece[i] as usize]);
            assert!(
                cross(a, b, c) >= -1e-12,
                "not convex at {}: {piece:?}",
                piece[(k + 1) % m]
            );
        }
    }

    /// Distance from `p` to the closed outline through `cycle`.
    fn distance_to_outline(polygon: &[DVec2], cycle: &[u32], p: DVec2) -> f64 {
        let m = cycle.len();
        (0..m)
            .map(|i| {
                let (a, b) = (
                    polygon[cycle[i] as usize],
                    polygon[cycle[(i + 1) % m] as usize],
                );
                let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                p.distance(a + (b - a) * t)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether two non-adjacent edges of the outline through `cycle` cross or touch (checked
    /// by sampling, independently of the module's predicate).
    fn self_touches(polygon: &[DVec2], cycle: &[u32]) -> bool {
        let m = cycle.len();
        let edge = |i: usize| {
            (
                polygon[cycle[i % m] as usize],
                polygon[cycle[(i + 1) % m] as usize],
            )
        };
        for i in 0..m {
            for j in i + 2..m {
                if i == 0 && j == m - 1 {
                    continue;
                }
                let ((a, b), (c, d)) = (edge(i), edge(j));
                // Solve a + s (b - a) = c + t (d - c).
                let den = (b - a).perp_dot(d - c);
                if den == 0.0 {
                    continue;
                }
                let s = (c - a).perp_dot(d - c) / den;
                let t = (c - a).perp_dot(b - a) / den;
                if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t) {
                    return true;
                }
            }
        }
        false
    }

    #[test]
    fn collinear_vertices_are_dropped_and_corners_kept() {
        // A 2 x 1 rectangle with 10 vertices on every edge.
        let mut square = Vec::new();
        for (from, to) in [
            (DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0)),
            (DVec2::new(2.0, 0.0), DVec2::new(2.0, 1.0)),
            (DVec2::new(2.0, 1.0), DVec2::new(0.0, 1.0)),
            (DVec2::new(0.0, 1.0), DVec2::new(0.0, 0.0)),
        ] {
            for k in 0..10 {
                square.push(from.lerp(to, f64::from(k) / 10.0));
            }
        }
        let kept = simplify_outline(&square, 1e-6);
        assert_eq!(kept, [0, 10, 20, 30]);
        assert!((area(&square, &kept) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_rough_outline_stays_within_tolerance_simple_and_turning_the_same_way() {
        // A circle of radius 0.05 m with 400 vertices and 0.3 mm of deterministic roughness.
        let n = 400;
        let rough: Vec<DVec2> = (0..n)
            .map(|i| {
                let t = core::f64::consts::TAU * f64::from(i) / f64::from(n);
                let r = 0.05 + 3e-4 * crate::math::sin(f64::from(i) * 2.7);
                DVec2::new(r * crate::math::cos(t), r * crate::math::sin(t))
            })
            .collect();
        for tolerance in [1e-4, 1e-3, 5e-3] {
            let kept = simplify_outline(&rough, tolerance);
            // Below the roughness most vertices stay; above it, few.
            let most = if tolerance < 3e-4 {
                rough.len()
            } else {
                rough.len() / 4
            };
            assert!(kept.len() >= 3 && kept.len() < most, "{}", kept.len());
            assert!(kept.windows(2).all(|w| w[0] < w[1]), "in order");
            for p in &rough {
                let d = distance_to_outline(&rough, &kept, *p);
                assert!(d <= tolerance * (1.0 + 1e-9), "{d} > {tolerance}");
            }
            assert!(!self_touches(&rough, &kept));
            assert!(area(&rough, &kept) > 0.0);
        }
        // Clockwise input stays clockwise.
        let reversed: Vec<DVec2> = rough.iter().rev().copied().collect();
        let kept = simplify_outline(&reversed, 1e-3);
        assert!(area(&reversed, &kept) < 0.0);
    }

    #[test]
    fn a_simplification_that_would_cross_itself_is_refined() {
        // A shallow V along the bottom, 0.1 deep, and a slot from the top whose end comes
        // within 5 cm of the V's flanks. At a tolerance of 0.12 Douglas-Peucker drops the V's
        // corner, and the straightened bottom edge crosses the slot.
        let slot = [
            DVec2::new(0.0, 0.1),
            DVec2::new(0.5, 0.0),
            DVec2::new(1.0, 0.1),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.52, 1.0),
            DVec2::new(0.52, 0.05),
            DVec2::new(0.48, 0.05),
            DVec2::new(0.48, 1.0),
            DVec2::new(0.0, 1.0),
        ];
        let all: Vec<u32> = (0..slot.len() as u32).collect();
        assert!(!self_touches(&slot, &all));
        let plain = douglas_peucker_closed(&slot, 0.12 * 0.12);
        assert!(
            !plain.contains(&1) && self_touches(&slot, &plain),
            "{plain:?}"
        );
        let kept = simplify_outline(&slot, 0.12);
        assert!(!self_touches(&slot, &kept), "{kept:?}");
        assert!(kept.contains(&1));
        assert!(area(&slot, &kept) > 0.0);
    }

    #[test]
    fn no_usable_tolerance_keeps_every_vertex() {
        let triangle = [DVec2::ZERO, DVec2::X, DVec2::Y];
        assert_eq!(simplify_outline(&triangle, 1.0), [0, 1, 2]);
        let square = [
            DVec2::ZERO,
            DVec2::new(0.5, 0.0),
            DVec2::X,
            DVec2::ONE,
            DVec2::Y,
        ];
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert_eq!(simplify_outline(&square, bad), [0, 1, 2, 3, 4]);
        }
        assert_eq!(simplify_outline(&square, 1e-9), [0, 2, 3, 4]);
    }

    #[test]
    fn a_convex_polygon_is_one_piece() {
        let hexagon: Vec<DVec2> = (0..6)
            .map(|i| {
                let t = core::f64::consts::TAU * f64::from(i) / 6.0;
                DVec2::new(crate::math::cos(t), crate::math::sin(t))
            })
            .collect();
        let fan: Vec<[u32; 3]> = (1..5).map(|k| [0, k, k + 1]).collect();
        let pieces = convex_pieces(&hexagon, &fan, 8).unwrap();
        assert_eq!(pieces.len(), 1);
        assert_eq!(pieces[0].len(), 6);
        // Capped at 4 corners: a hexagon needs at least two pieces of ≤ 4.
        let capped = convex_pieces(&hexagon, &fan, 4).unwrap();
        assert!(capped.len() >= 2 && capped.iter().all(|p| p.len() <= 4));
        let total: f64 = capped.iter().map(|p| area(&hexagon, p)).sum();
        assert!((total - area(&hexagon, &[0, 1, 2, 3, 4, 5])).abs() < 1e-12);
    }

    #[test]
    fn a_star_becomes_convex_pieces_that_tile_it() {
        // A 7-pointed star, clockwise, fan-triangulated from its centre vertex 0.
        let mut star = alloc::vec![DVec2::ZERO];
        for i in 0..14 {
            let t = -core::f64::consts::TAU * f64::from(i) / 14.0;
            let r = if i % 2 == 0 { 1.0 } else { 0.4 };
            star.push(DVec2::new(r * crate::math::cos(t), r * crate::math::sin(t)));
        }
        // (Vertex 0 is interior: the triangulation of the star with a Steiner centre.)
        let tris: Vec<[u32; 3]> = (1..=14).map(|k| [0, k, k % 14 + 1]).collect();
        let pieces = convex_pieces(&star, &tris, 16).unwrap();
        let want: f64 = tris.iter().map(|t| area(&star, t).abs()).sum();
        let got: f64 = pieces.iter().map(|p| area(&star, p)).sum();
        assert!((got - want).abs() < 1e-12 * want, "{got} against {want}");
        for p in &pieces {
            assert!(area(&star, p) > 0.0, "counter-clockwise");
            assert_convex(&star, p);
        }
        // Each spike needs a piece of its own: 7 at best, at most 4× that (Hertel–Mehlhorn).
        assert!((7..=14).contains(&pieces.len()), "{}", pieces.len());
        assert!(pieces.len() < tris.len());
    }

    #[test]
    fn bad_input_is_an_error_naming_it() {
        let sq = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
        let t = [[0, 1, 2], [0, 2, 3]];
        assert_eq!(convex_pieces(&sq, &t, 8).unwrap().len(), 1);
        assert!(matches!(
            convex_pieces(&sq, &[[0, 1, 9]], 8),
            Err(ConvexError::Triangle { index: 0, .. })
        ));
        assert!(matches!(
            convex_pieces(&sq, &[[0, 1, 1]], 8),
            Err(ConvexError::Triangle { .. })
        ));
        assert!(matches!(
            convex_pieces(&sq, &t, 2),
            Err(ConvexError::MaxVertices { value: 2 })
        ));
        let mut nan = sq;
        nan[2].y = f64::NAN;
        assert!(matches!(
            convex_pieces(&nan, &t, 8),
            Err(ConvexError::Polygon { index: Some(2), .. })
        ));
        assert!(convex_pieces(&sq[..2], &[], 8).is_err());
        let e = convex_pieces(&sq, &t, 2).unwrap_err();
        assert_eq!(
            alloc::format!("{e}"),
            "invalid max_vertices: 2 (expected at least 3)"
        );
    }

    /// Every fragment of a grown pattern: convex pieces that tile it, far fewer than its
    /// triangles.
    #[cfg(feature = "triangulation")]
    #[test]
    fn the_fragments_of_a_pattern_split_into_few_convex_pieces() {
        use crate::{FractureParams, Outline};
        let outline = Outline::rectangle(1.1, 0.9).unwrap();
        let params = FractureParams {
            crack_length: 0.008,
            origins: alloc::vec![DVec2::new(0.5, 0.4)],
            angle_variation_deg: 20.0,
            wiggle_probability: 0.3,
            wiggle_angle_deg: 20.0,
            grid_resolution: 1024,
            ..FractureParams::DEFAULT
        };
        let pattern = crate::grow(&outline, &params).unwrap();
        let (mut triangles, mut pieces, mut capped) = (0, 0, 0);
        let fragments = pattern.fragments();
        for f in &fragments {
            let tris = crate::triangulate::triangulate(&f.polygon).unwrap();
            for cap in [usize::MAX, 5] {
                let p = convex_pieces(&f.polygon, &tris, cap).unwrap();
                let total: f64 = p.iter().map(|c| area(&f.polygon, c)).sum();
                // (Shoelace sums of metre coordinates: rounding of order 1e-16 m² per term.)
                assert!(
                    (total - f.area).abs() <= 1e-9 * f.area + 1e-14,
                    "{total} against {}",
                    f.area
                );
                for c in &p {
                    assert!(c.len() <= cap);
                    assert_convex(&f.polygon, c);
                }
                if cap == 5 {
                    capped += p.len();
                } else {
                    pieces += p.len();
                }
            }
            triangles += tris.len();
        }
        let n = fragments.len();
        assert!(n > 50, "{n} fragments");
        // Measured: 284 fragments, 3112 triangles, 1089 pieces, 1499 with at most 5 corners.
        std::println!("{n} fragments: {triangles} triangles, {pieces} pieces, {capped} capped");
        assert!(
            pieces * 2 < triangles,
            "{pieces} pieces from {triangles} triangles"
        );
        assert!(
            capped * 3 < triangles * 2,
            "{capped} capped pieces from {triangles} triangles"
        );
    }
}

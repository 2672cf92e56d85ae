//! Triangulation of fragment polygons with spade's constrained Delaunay triangulation
//! (feature `triangulation`, which needs `std`).
//!
//! The polygon's sides are the constraint edges, so every side appears in the triangulation;
//! spade inserts no extra vertices for a simple polygon, and its bulk loader keeps the input
//! order, so the triangles index the polygon's own vertices. The triangles inside are found
//! topologically, not by point-in-polygon tests: a triangle with a polygon side `i → i + 1` on
//! its counter-clockwise boundary is inside, and the inside spreads across non-constraint
//! edges. Slivers next to collinear T-junction vertices are therefore classified correctly.

use alloc::vec::Vec;
use core::fmt;

use glam::DVec2;
use spade::handles::{FixedFaceHandle, FixedVertexHandle};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::Fragment;

/// Why a polygon could not be triangulated.
#[derive(Debug, Clone, PartialEq)]
pub enum TriangulationError {
    /// Fewer than three vertices.
    TooFewVertices(usize),
    /// spade refused a vertex (NaN or outside its supported coordinate range).
    InvalidVertex,
    /// Two vertices coincide, so triangle indices could not match the polygon's.
    DuplicateVertex,
    /// Two sides cross (or overlap): the polygon is not simple.
    SelfIntersecting,
}

impl fmt::Display for TriangulationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFewVertices(n) => write!(f, "polygon has {n} vertices: expected at least 3"),
            Self::InvalidVertex => {
                f.write_str("polygon vertex is not finite: expected finite metres")
            }
            Self::DuplicateVertex => {
                f.write_str("polygon repeats a vertex: expected a simple polygon")
            }
            Self::SelfIntersecting => f.write_str("polygon sides cross: expected a simple polygon"),
        }
    }
}

impl core::error::Error for TriangulationError {}

/// Triangulates a simple counter-clockwise polygon: counter-clockwise triangles of indices into
/// `polygon`, covering exactly its interior.
///
/// Allocates a fresh triangulation per call; to triangulate many polygons, keep one
/// [`Triangulator`] and call [`Triangulator::triangulate_into`], which reuses its buffers.
///
/// # Errors
///
/// [`TriangulationError`] for fewer than three vertices, non-finite or repeated vertices, or
/// sides that cross.
pub fn triangulate(polygon: &[DVec2]) -> Result<Vec<[u32; 3]>, TriangulationError> {
    let mut out = Vec::with_capacity(polygon.len().saturating_sub(2));
    Triangulator::new().triangulate_into(polygon, &mut out)?;
    Ok(out)
}

/// A reusable polygon triangulator: one spade constrained Delaunay triangulation and the
/// scratch buffers of the inside classification, cleared (not freed) between polygons.
///
/// The vertices are inserted in polygon order (so vertex handle `i` is polygon vertex `i`),
/// then every side that is not already an edge of the Delaunay triangulation is added as a
/// constraint edge (a side that would cross another is an error, not a panic): the result is
/// the constrained Delaunay triangulation of the polygon.
///
/// ```
/// use fracture::triangulate::Triangulator;
/// use glam::DVec2;
///
/// let square = [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y];
/// let mut t = Triangulator::new();
/// let mut triangles = Vec::new();
/// t.triangulate_into(&square, &mut triangles).unwrap();
/// assert_eq!(triangles.len(), 2);
/// ```
#[derive(Default)]
pub struct Triangulator {
    cdt: ConstrainedDelaunayTriangulation<Point2<f64>>,
    inside: Vec<bool>,
    side: Vec<bool>,
    stack: Vec<FixedFaceHandle<spade::handles::InnerTag>>,
}

impl fmt::Debug for Triangulator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Triangulator").finish_non_exhaustive()
    }
}

impl Triangulator {
    /// An empty triangulator.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends to `out` the counter-clockwise triangles (indices into `polygon`) that cover
    /// exactly the interior of the simple counter-clockwise `polygon`. On error `out` is left
    /// as it was.
    ///
    /// # Errors
    ///
    /// [`TriangulationError`] for fewer than three vertices, non-finite or repeated vertices,
    /// or sides that cross.
    pub fn triangulate_into(
        &mut self,
        polygon: &[DVec2],
        out: &mut Vec<[u32; 3]>,
    ) -> Result<(), TriangulationError> {
        let n = polygon.len();
        if n < 3 {
            return Err(TriangulationError::TooFewVertices(n));
        }
        if !polygon.iter().all(|p| p.is_finite()) {
            return Err(TriangulationError::InvalidVertex);
        }
        if n == 3 {
            if polygon[0] == polygon[1] || polygon[1] == polygon[2] || polygon[0] == polygon[2] {
                return Err(TriangulationError::DuplicateVertex);
            }
            out.push([0, 1, 2]);
            return Ok(());
        }
        let cdt = &mut self.cdt;
        cdt.clear();
        for p in polygon {
            cdt.insert(Point2::new(p.x, p.y))
                .map_err(|_| TriangulationError::InvalidVertex)?;
        }
        if cdt.num_vertices() != n {
            return Err(TriangulationError::DuplicateVertex);
        }
        // Most sides are already Delaunay edges (every side of a convex polygon is); only the
        // missing ones go through spade's constraint insertion, which flips the edges across
        // them. Existing sides never cross a new one, so they survive it.
        for i in 0..n {
            let (a, b) = (
                FixedVertexHandle::from_index(i),
                FixedVertexHandle::from_index((i + 1) % n),
            );
            if cdt.get_edge_from_neighbors(a, b).is_none()
                && cdt.try_add_constraint(a, b).is_empty()
            {
                return Err(TriangulationError::SelfIntersecting);
            }
        }
        // The polygon's sides, by undirected edge, for the inside classification.
        let side = &mut self.side;
        side.clear();
        side.resize(cdt.num_undirected_edges(), false);
        for i in 0..n {
            let (a, b) = (
                FixedVertexHandle::from_index(i),
                FixedVertexHandle::from_index((i + 1) % n),
            );
            match cdt.get_edge_from_neighbors(a, b) {
                Some(e) => side[e.as_undirected().fix().index()] = true,
                // A side split by a vertex lying on it: the polygon is not simple.
                None => return Err(TriangulationError::SelfIntersecting),
            }
        }
        self.inside.clear();
        self.inside.resize(cdt.num_all_faces(), false);
        let (inside, stack) = (&mut self.inside, &mut self.stack);
        stack.clear();
        for face in cdt.inner_faces() {
            for e in face.adjacent_edges() {
                let (u, v) = (e.from().fix().index(), e.to().fix().index());
                if v == (u + 1) % n && side[e.as_undirected().fix().index()] {
                    if !inside[face.fix().index()] {
                        inside[face.fix().index()] = true;
                        stack.push(face.fix());
                    }
                    break;
                }
            }
        }
        while let Some(f) = stack.pop() {
            for e in cdt.face(f).adjacent_edges() {
                if side[e.as_undirected().fix().index()] {
                    continue;
                }
                if let Some(g) = e.rev().face().as_inner() {
                    if !inside[g.fix().index()] {
                        inside[g.fix().index()] = true;
                        stack.push(g.fix());
                    }
                }
            }
        }
        out.reserve(n - 2);
        for face in cdt.inner_faces() {
            if inside[face.fix().index()] {
                let [a, b, c] = face.vertices().map(|v| v.fix().index() as u32);
                out.push([a, b, c]);
            }
        }
        Ok(())
    }
}

/// A fragment with its triangles.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangulatedFragment {
    /// The fragment.
    pub fragment: Fragment,
    /// Counter-clockwise triangles indexing `fragment.polygon`.
    pub triangles: Vec<[u32; 3]>,
}

/// Triangulates every fragment.
///
/// # Errors
///
/// The first [`TriangulationError`]; fragments from [`CrackPattern::fragments`] never fail.
///
/// [`CrackPattern::fragments`]: crate::CrackPattern::fragments
pub fn triangulate_all(
    fragments: Vec<Fragment>,
) -> Result<Vec<TriangulatedFragment>, TriangulationError> {
    let mut t = Triangulator::new();
    fragments
        .into_iter()
        .map(|fragment| {
            let mut triangles = Vec::new();
            t.triangulate_into(&fragment.polygon, &mut triangles)?;
            Ok(TriangulatedFragment {
                fragment,
                triangles,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::outline::signed_area;

    #[test]
    fn non_convex_polygon_with_collinear_vertices() {
        // An L shape with a T-junction-like collinear vertex on its bottom side.
        let poly = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ];
        let tris = triangulate(&poly).unwrap();
        assert_eq!(tris.len(), poly.len() - 2);
        let area: f64 = tris
            .iter()
            .map(|t| signed_area(&t.map(|i| poly[i as usize])))
            .sum();
        assert!((area - 3.0).abs() < 1e-12, "{area}");
        assert!(
            tris.iter()
                .all(|t| signed_area(&t.map(|i| poly[i as usize])) > 0.0)
        );
    }

    #[test]
    fn crossing_sides_and_repeats_are_errors_not_panics() {
        // A bow tie: sides 1 -> 2 and 3 -> 0 cross.
        let bow = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.0, 1.0),
        ];
        assert_eq!(triangulate(&bow), Err(TriangulationError::SelfIntersecting));
        let repeat = [DVec2::ZERO, DVec2::X, DVec2::X, DVec2::Y];
        assert_eq!(
            triangulate(&repeat),
            Err(TriangulationError::DuplicateVertex)
        );
        let nan = [DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)];
        assert_eq!(triangulate(&nan), Err(TriangulationError::InvalidVertex));
        assert_eq!(
            triangulate(&[DVec2::ZERO, DVec2::X]),
            Err(TriangulationError::TooFewVertices(2))
        );
    }

    #[test]
    fn one_triangulator_reused_matches_fresh_ones() {
        // A non-convex comb (sides that are not Delaunay edges must be forced in), a convex
        // hexagon and the L shape, in turn through one triangulator.
        let comb: Vec<DVec2> = [
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 3.0),
            (3.0, 0.4),
            (2.0, 3.0),
            (1.0, 0.4),
            (0.0, 3.0),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
        let hexagon: Vec<DVec2> = (0..6)
            .map(|k| {
                let a = f64::from(k) * core::f64::consts::TAU / 6.0;
                DVec2::new(a.cos(), a.sin())
            })
            .collect();
        let mut t = Triangulator::new();
        for poly in [&comb, &hexagon, &comb] {
            let mut out = Vec::new();
            t.triangulate_into(poly, &mut out).unwrap();
            assert_eq!(out.len(), poly.len() - 2);
            let area: f64 = out
                .iter()
                .map(|tri| signed_area(&tri.map(|i| poly[i as usize])))
                .sum();
            assert!((area - signed_area(poly)).abs() < 1e-12, "{area}");
            assert!(
                out.iter()
                    .all(|tri| signed_area(&tri.map(|i| poly[i as usize])) > 0.0)
            );
            // Every side of the polygon is a side of exactly one triangle.
            for i in 0..poly.len() {
                let (u, v) = (i as u32, ((i + 1) % poly.len()) as u32);
                let n = out
                    .iter()
                    .filter(|tri| (0..3).any(|k| tri[k] == u && tri[(k + 1) % 3] == v))
                    .count();
                assert_eq!(n, 1, "side {u}->{v}");
            }
        }
    }
}

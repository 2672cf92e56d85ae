//! Colliders: a shard's exact shape as a compound of convex prisms, and the [`Shape`] of any
//! body as rapier's [`SharedShape`].
//!
//! A crack-grown fragment's outline follows its cracks vertex by vertex, many nearly in line,
//! and every corner costs rapier contact tests. [`shard_pieces`] simplifies the outline to
//! within [`COLLIDER_TOLERANCE`] ([`fracture::convex::simplify_outline`]), cuts it into convex
//! pieces of at most [`MAX_PIECE_CORNERS`] corners (Hertel–Mehlhorn on its triangulation,
//! [`fracture::convex::convex_pieces`]) and extrudes each to the pane's thickness. On a
//! blown-in 1.1 m × 0.9 m window that is 1,201 pieces for 269 shards (4,477 unsimplified), and
//! a simulation 4 times faster. The body's mass properties stay the exact fragment's, whatever
//! the collider.

use blast_core::glam::{DVec2, DVec3};
use fracture::PaneShard;
use fracture::convex::{convex_pieces, simplify_outline};
use fracture::triangulate::triangulate;
use rapier3d_f64::geometry::SharedShape;
use rapier3d_f64::math::{Pose as RapierPose, Vector};

use crate::convert::to_rapier;
use crate::error::{ColliderError, PiecesError};

/// How far a shard's collision outline may stray from its outline, m: the outline is
/// simplified ([`fracture::convex::simplify_outline`]) before it is cut into convex pieces.
pub const COLLIDER_TOLERANCE: f64 = 1e-3;

/// The most corners of a convex piece of a shard's collider. Measured on a blown-in window
/// with rapier 0.36: the deepest dip of any shard into the floor on landing is 4 mm with four
/// corners, 16 mm with six and 21 mm uncapped (which is twice as fast); the hull of a
/// non-convex shard, or any prism of six or more sides, sinks through rapier's half-space.
pub const MAX_PIECE_CORNERS: usize = 4;

/// Fragments smaller than this, m² (1 mm²), are glass dust, best left out of the simulation:
/// the fracture crate's rule ([`fracture::SPECK_AREA`], whose docs say why).
pub use fracture::SPECK_AREA;

/// Whether `shard` is glass dust: [`PaneShard::is_speck`], the fracture crate's rule.
pub fn is_speck(shard: &PaneShard) -> bool {
    shard.is_speck()
}

/// A shard's collider pieces with the crate's settings ([`COLLIDER_TOLERANCE`],
/// [`MAX_PIECE_CORNERS`]); see [`shard_pieces_with`].
///
/// # Errors
/// As [`shard_pieces_with`].
pub fn shard_pieces(
    polygon: &[DVec2],
    triangles: &[[u32; 3]],
    centre: DVec2,
    thickness: f64,
) -> Result<Vec<Vec<DVec3>>, PiecesError> {
    shard_pieces_with(
        polygon,
        triangles,
        centre,
        thickness,
        COLLIDER_TOLERANCE,
        MAX_PIECE_CORNERS,
    )
}

/// A shard's exact shape as convex prisms, in its frame: the fragment `polygon` (pane
/// coordinates, m) simplified to within `tolerance` m, cut into convex pieces of at most
/// `max_corners` corners, and each piece's corners on both faces, `z = ±thickness/2`, less
/// `centre` (the shard frame's origin in the pane, [`PaneShard::position`]).
///
/// `triangles` is the polygon's triangulation (a [`PaneShard`]'s own): it is used as it is
/// when simplification keeps every vertex, and the simplified outline is triangulated again
/// otherwise. A `tolerance` of 0 keeps the outline as it is: the pieces then tile the fragment
/// exactly.
///
/// # Errors
/// [`PiecesError`] when the simplified outline cannot be triangulated or its pieces cut (an
/// outline that is not simple, `max_corners` under 3).
pub fn shard_pieces_with(
    polygon: &[DVec2],
    triangles: &[[u32; 3]],
    centre: DVec2,
    thickness: f64,
    tolerance: f64,
    max_corners: usize,
) -> Result<Vec<Vec<DVec3>>, PiecesError> {
    let h = 0.5 * thickness;
    let kept = simplify_outline(polygon, tolerance);
    let outline: Vec<DVec2> = kept.iter().map(|&i| polygon[i as usize]).collect();
    let retriangulated;
    let triangles = if kept.len() == polygon.len() {
        triangles
    } else {
        retriangulated = triangulate(&outline)?;
        &retriangulated
    };
    Ok(convex_pieces(&outline, triangles, max_corners)?
        .iter()
        .map(|piece| {
            piece
                .iter()
                .flat_map(|&i| {
                    let p = outline[i as usize] - centre;
                    [DVec3::new(p.x, p.y, h), DVec3::new(p.x, p.y, -h)]
                })
                .collect()
        })
        .collect())
}

/// A [`PaneShard`]'s collider pieces ([`shard_pieces`]) for a pane `thickness` m thick.
///
/// # Errors
/// As [`shard_pieces`].
pub fn pane_shard_pieces(
    shard: &PaneShard,
    thickness: f64,
) -> Result<Vec<Vec<DVec3>>, PiecesError> {
    shard_pieces(
        &shard.fragment.polygon,
        &shard.triangles,
        shard.position.truncate(),
        thickness,
    )
}

/// A body's collider, in its own frame (metres).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box: its centre and half extents (bricks, boxes, whole panes).
    Cuboid {
        /// Centre, body frame.
        centre: DVec3,
        /// Half extents.
        half: DVec3,
    },
    /// Convex pieces, each given by its corners: a shard ([`shard_pieces`]). A shard whose
    /// box in its plane is smaller than [`crate::ContactParams::sliver_area`] collides as
    /// that box.
    Pieces(Vec<Vec<DVec3>>),
    /// The convex hull of these points (a mesh far from convex collides as its hull, which
    /// is larger).
    Hull(Vec<DVec3>),
    /// A triangle mesh: vertices and counter-clockwise triangles (fixed bodies only).
    TriMesh(Vec<DVec3>, Vec<[u32; 3]>),
}

/// The corners' bounding box, in the body frame.
fn bounds(pieces: &[Vec<DVec3>]) -> (DVec3, DVec3) {
    pieces.iter().flatten().fold(
        (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    )
}

/// Whether pieces make a sliver: a box in the xy plane under `sliver_area` m².
fn is_sliver(pieces: &[Vec<DVec3>], sliver_area: f64) -> bool {
    let (lo, hi) = bounds(pieces);
    (hi.x - lo.x) * (hi.y - lo.y) < sliver_area
}

impl Shape {
    /// The axis-aligned box of `points` (body frame) as a [`Shape::Cuboid`]: a cheap collider
    /// for debris. No points give an empty box at the origin.
    pub fn bounding_box(points: &[DVec3]) -> Shape {
        if points.is_empty() {
            return Shape::Cuboid {
                centre: DVec3::ZERO,
                half: DVec3::ZERO,
            };
        }
        let (lo, hi) = points.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        );
        Shape::Cuboid {
            centre: 0.5 * (lo + hi),
            half: 0.5 * (hi - lo),
        }
    }

    /// Rapier's shape for this one, as a collider takes it: the shape in its own frame and
    /// that frame's pose in the body's. The same solid as [`Self::to_shared_shape`], without
    /// a compound where one shape will do: an off-centre cuboid (a debris box, a sliver's
    /// box) is a cuboid posed at its centre, and a shard of one convex piece is that piece's
    /// hull. A compound costs rapier a traversal of its parts and their boxes at every step.
    ///
    /// # Errors
    /// As [`Self::to_shared_shape`].
    pub fn to_collider_shape(
        &self,
        sliver_area: f64,
    ) -> Result<(SharedShape, RapierPose), ColliderError> {
        let boxed = |lo: DVec3, hi: DVec3| {
            let half = 0.5 * (hi - lo);
            (
                SharedShape::cuboid(half.x, half.y, half.z),
                RapierPose::from_translation(to_rapier(0.5 * (lo + hi))),
            )
        };
        Ok(match self {
            Shape::Cuboid { centre, half } => boxed(*centre - *half, *centre + *half),
            Shape::Pieces(pieces) if is_sliver(pieces, sliver_area) => {
                let (lo, hi) = bounds(pieces);
                boxed(lo, hi)
            }
            Shape::Pieces(pieces) if pieces.len() == 1 => {
                let points: Vec<Vector> = pieces[0].iter().map(|&p| to_rapier(p)).collect();
                let hull = SharedShape::convex_hull(&points)
                    .ok_or(ColliderError::PieceHull { piece: 0 })?;
                (hull, RapierPose::IDENTITY)
            }
            _ => (self.to_shared_shape(sliver_area)?, RapierPose::IDENTITY),
        })
    }

    /// Rapier's shape for this one: a cuboid (a compound of one when off-centre), a compound
    /// of convex hulls (one per piece; a sliver under `sliver_area` m² as its box), a convex
    /// hull, or a triangle mesh.
    ///
    /// # Errors
    /// [`ColliderError`] for a piece or hull with no convex hull, no pieces, or a triangle
    /// mesh that rapier refuses.
    pub fn to_shared_shape(&self, sliver_area: f64) -> Result<SharedShape, ColliderError> {
        Ok(match self {
            Shape::Cuboid { centre, half } => {
                let cuboid = SharedShape::cuboid(half.x, half.y, half.z);
                if *centre == DVec3::ZERO {
                    cuboid
                } else {
                    SharedShape::compound(vec![(
                        RapierPose::from_translation(to_rapier(*centre)),
                        cuboid,
                    )])
                }
            }
            Shape::Pieces(pieces) if is_sliver(pieces, sliver_area) => {
                let (lo, hi) = bounds(pieces);
                let half = 0.5 * (hi - lo);
                SharedShape::compound(vec![(
                    RapierPose::from_translation(to_rapier(0.5 * (lo + hi))),
                    SharedShape::cuboid(half.x, half.y, half.z),
                )])
            }
            Shape::Pieces(pieces) => {
                let mut parts = Vec::with_capacity(pieces.len());
                for (k, piece) in pieces.iter().enumerate() {
                    let points: Vec<Vector> = piece.iter().map(|&p| to_rapier(p)).collect();
                    let hull = SharedShape::convex_hull(&points)
                        .ok_or(ColliderError::PieceHull { piece: k })?;
                    parts.push((RapierPose::IDENTITY, hull));
                }
                if parts.is_empty() {
                    return Err(ColliderError::NoPieces);
                }
                SharedShape::compound(parts)
            }
            Shape::Hull(points) => {
                let points: Vec<Vector> = points.iter().map(|&p| to_rapier(p)).collect();
                SharedShape::convex_hull(&points).ok_or(ColliderError::Hull)?
            }
            Shape::TriMesh(vertices, triangles) => SharedShape::trimesh(
                vertices.iter().map(|&p| to_rapier(p)).collect(),
                triangles.clone(),
            )
            .map_err(ColliderError::TriMesh)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L-shaped fragment, 2 cm on a side.
    fn l_shape() -> (Vec<DVec2>, Vec<[u32; 3]>) {
        let l = [
            (0.0, 0.0),
            (0.02, 0.0),
            (0.02, 0.01),
            (0.01, 0.01),
            (0.01, 0.02),
            (0.0, 0.02),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec();
        (l, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]])
    }

    #[test]
    fn an_l_is_two_prisms_on_both_faces_about_its_centre() {
        let (l, t) = l_shape();
        let centre = DVec2::new(0.01, 0.01);
        let pieces = shard_pieces(&l, &t, centre, 0.006).unwrap();
        assert_eq!(pieces.len(), 2);
        for piece in &pieces {
            assert!(piece.len() <= 2 * MAX_PIECE_CORNERS);
            assert!(piece.iter().all(|p| (p.z.abs() - 0.003).abs() < 1e-15));
            assert!(piece.iter().all(|p| p.x.abs() <= 0.01 && p.y.abs() <= 0.01));
        }
        let shape = Shape::Pieces(pieces).to_shared_shape(0.0).unwrap();
        assert!(shape.as_compound().is_some_and(|c| c.shapes().len() == 2));
    }

    #[test]
    fn a_sliver_collides_as_its_box_and_empty_pieces_are_refused() {
        let (l, t) = l_shape();
        let pieces = shard_pieces(&l, &t, DVec2::ZERO, 0.006).unwrap();
        let shape = Shape::Pieces(pieces).to_shared_shape(SLIVER).unwrap();
        let parts = shape.as_compound().unwrap().shapes();
        assert_eq!(parts.len(), 1);
        assert!(parts[0].1.as_cuboid().is_some());
        assert_eq!(
            Shape::Pieces(Vec::new())
                .to_shared_shape(0.0)
                .unwrap_err()
                .to_string(),
            "no convex pieces"
        );
    }

    /// More than the L's box (4 cm²).
    const SLIVER: f64 = 5e-4;
}

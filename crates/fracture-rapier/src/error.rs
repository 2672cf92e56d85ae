//! The crate's errors: one enum per area, each naming what the caller can change.

use core::fmt;

use blast_core::BlastError;
use fracture::convex::ConvexError;
use fracture::triangulate::TriangulationError;
use rapier3d_f64::parry::shape::TriMeshBuilderError;

/// Why a shard's outline gave no convex pieces ([`crate::shard_pieces`]). The message is the
/// underlying error's.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum PiecesError {
    /// The simplified outline could not be triangulated.
    Triangulation(TriangulationError),
    /// The outline or its triangles are invalid for [`fracture::convex::convex_pieces`].
    Convex(ConvexError),
}

impl fmt::Display for PiecesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Triangulation(e) => e.fmt(f),
            Self::Convex(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for PiecesError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Self::Triangulation(e) => Some(e),
            Self::Convex(e) => Some(e),
        }
    }
}

impl From<TriangulationError> for PiecesError {
    fn from(e: TriangulationError) -> Self {
        Self::Triangulation(e)
    }
}

impl From<ConvexError> for PiecesError {
    fn from(e: ConvexError) -> Self {
        Self::Convex(e)
    }
}

/// Why a [`crate::Shape`] gave rapier no collider.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum ColliderError {
    /// A convex piece's corners have no convex hull (fewer than four points off one plane).
    PieceHull {
        /// The piece, by index.
        piece: usize,
    },
    /// [`crate::Shape::Pieces`] with no pieces.
    NoPieces,
    /// [`crate::Shape::Hull`] whose points have no convex hull.
    Hull,
    /// [`crate::Shape::TriMesh`] that rapier refused.
    TriMesh(TriMeshBuilderError),
}

impl fmt::Display for ColliderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::PieceHull { .. } => f.write_str("a convex piece has no hull"),
            Self::NoPieces => f.write_str("no convex pieces"),
            Self::Hull => f.write_str("its vertices have no convex hull"),
            Self::TriMesh(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for ColliderError {}

/// What can go wrong in a [`crate::ContactWorld`].
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum ContactError {
    /// A parameter of [`crate::ContactParams`] or [`crate::Ground`] is out of range.
    InvalidParameter {
        /// The field.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The accepted range.
        expected: &'static str,
    },
    /// Body `body`'s shape gave no collider.
    Collider {
        /// The body, by index (the order of [`crate::ContactWorld::add_body`]).
        body: usize,
        /// Why.
        reason: ColliderError,
    },
    /// The blast world or loader refused a call (an unknown body, a bad step).
    Blast(BlastError),
    /// A body index that the world does not have.
    UnknownBody {
        /// The index given.
        index: usize,
        /// How many bodies there are.
        len: usize,
    },
}

impl fmt::Display for ContactError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameter {
                name,
                value,
                expected,
            } => write!(f, "invalid {name}: {value} (expected {expected})"),
            Self::Collider { body, reason } => write!(f, "body {body}: {reason}"),
            Self::Blast(e) => e.fmt(f),
            Self::UnknownBody { index, len } => {
                write!(f, "no body {index} (there are {len})")
            }
        }
    }
}

impl core::error::Error for ContactError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            Self::Collider { reason, .. } => Some(reason),
            Self::Blast(e) => Some(e),
            _ => None,
        }
    }
}

impl From<BlastError> for ContactError {
    fn from(e: BlastError) -> Self {
        Self::Blast(e)
    }
}

//! The panel outline: a simple polygon in metres, stored counter-clockwise.

use alloc::vec::Vec;
use core::fmt;

use glam::DVec2;

use crate::geom::{cross, segments_intersect};

/// Why a list of points is not a usable outline.
#[derive(Debug, Clone, PartialEq)]
pub enum OutlineError {
    /// Fewer than three vertices.
    TooFewVertices {
        /// How many were given.
        count: usize,
    },
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// The vertex index.
        index: usize,
    },
    /// A coordinate is larger in magnitude than [`MAX_COORDINATE`].
    TooLarge {
        /// The vertex index.
        index: usize,
        /// The coordinate, metres.
        value: f64,
    },
    /// Two consecutive vertices coincide.
    DuplicateVertex {
        /// The index of the second of the two.
        index: usize,
    },
    /// The polygon encloses no area (all points collinear).
    ZeroArea,
    /// Two non-adjacent sides touch or cross: the polygon is not simple.
    SelfIntersecting {
        /// The index of the first side (from vertex `first` to `first + 1`).
        first: usize,
        /// The index of the second side.
        second: usize,
    },
}

impl fmt::Display for OutlineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::TooFewVertices { count } => {
                write!(f, "outline has {count} vertices: expected at least 3")
            }
            Self::NonFinite { index } => {
                write!(
                    f,
                    "outline vertex {index} is not finite: expected finite metres"
                )
            }
            Self::TooLarge { index, value } => write!(
                f,
                "outline vertex {index} has a coordinate of {value:e} m: expected |x| and |y| <= {MAX_COORDINATE:e} m"
            ),
            Self::DuplicateVertex { index } => write!(
                f,
                "outline vertex {index} repeats the previous one: expected distinct consecutive vertices"
            ),
            Self::ZeroArea => {
                f.write_str("outline encloses no area: expected a polygon with area > 0")
            }
            Self::SelfIntersecting { first, second } => write!(
                f,
                "outline sides {first} and {second} intersect: expected a simple polygon"
            ),
        }
    }
}

impl core::error::Error for OutlineError {}

/// The largest coordinate magnitude an outline accepts, metres: far beyond any pane, and small
/// enough that every squared distance, area and crack length computed from the outline stays
/// finite (√`f64::MAX` ≈ 1.3·10¹⁵⁴). A larger outline overflowed lengths to infinity, which
/// growth took for a crack still propagating.
pub const MAX_COORDINATE: f64 = 1e150;

/// A panel outline: a simple polygon in metres, counter-clockwise (interior on the left).
///
/// [`Outline::new`] accepts either orientation and reverses a clockwise input, so vertex `0`
/// stays vertex `0` only for counter-clockwise input. Non-convex outlines are fine; holes are not
/// supported.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    pub(crate) points: Vec<DVec2>,
    pub(crate) area: f64,
}

impl Outline {
    /// Checks `points` (metres) and stores them counter-clockwise.
    ///
    /// # Errors
    ///
    /// [`OutlineError`] when there are fewer than three vertices, a coordinate is not finite or
    /// larger in magnitude than [`MAX_COORDINATE`], consecutive vertices repeat, the area is
    /// zero or two sides intersect. The simplicity check is O(n²), fine for panel outlines of
    /// up to a few thousand vertices.
    pub fn new(mut points: Vec<DVec2>) -> Result<Self, OutlineError> {
        let n = points.len();
        if n < 3 {
            return Err(OutlineError::TooFewVertices { count: n });
        }
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(OutlineError::NonFinite { index });
        }
        if let Some((index, p)) = points
            .iter()
            .enumerate()
            .find(|(_, p)| p.abs().max_element() > MAX_COORDINATE)
        {
            let value = if p.x.abs() > MAX_COORDINATE { p.x } else { p.y };
            return Err(OutlineError::TooLarge { index, value });
        }
        for i in 0..n {
            if points[i] == points[(i + 1) % n] {
                return Err(OutlineError::DuplicateVertex { index: (i + 1) % n });
            }
        }
        let area = signed_area(&points);
        if area == 0.0 {
            return Err(OutlineError::ZeroArea);
        }
        for i in 0..n {
            let (a, b) = (points[i], points[(i + 1) % n]);
            for j in i + 1..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                if adjacent {
                    // Adjacent sides share one vertex; they may not fold back onto each other.
                    let (c, d) = (points[j], points[(j + 1) % n]);
                    let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                    if cross(p - shared, q - shared) == 0.0 && (p - shared).dot(q - shared) > 0.0 {
                        return Err(OutlineError::SelfIntersecting {
                            first: i,
                            second: j,
                        });
                    }
                    continue;
                }
                if segments_intersect(a, b, points[j], points[(j + 1) % n]) {
                    return Err(OutlineError::SelfIntersecting {
                        first: i,
                        second: j,
                    });
                }
            }
        }
        if area < 0.0 {
            points.reverse();
        }
        Ok(Self {
            points,
            area: area.abs(),
        })
    }

    /// The rectangle `[0, width] × [0, height]` (metres), vertices `(0,0), (w,0), (w,h), (0,h)`.
    ///
    /// # Errors
    ///
    /// [`OutlineError::ZeroArea`] or [`OutlineError::NonFinite`] when a side is not a finite
    /// positive length, [`OutlineError::TooLarge`] when it exceeds [`MAX_COORDINATE`].
    pub fn rectangle(width: f64, height: f64) -> Result<Self, OutlineError> {
        if !(width.is_finite() && height.is_finite()) {
            return Err(OutlineError::NonFinite { index: 2 });
        }
        if width <= 0.0 || height <= 0.0 {
            return Err(OutlineError::ZeroArea);
        }
        Self::new(alloc::vec![
            DVec2::ZERO,
            DVec2::new(width, 0.0),
            DVec2::new(width, height),
            DVec2::new(0.0, height),
        ])
    }

    /// The vertices, counter-clockwise, in metres.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// The enclosed area in m².
    pub fn area(&self) -> f64 {
        self.area
    }

    /// The area centroid in metres (may lie outside a non-convex outline).
    pub fn centroid(&self) -> DVec2 {
        polygon_centroid(&self.points, self.area)
    }

    /// The axis-aligned bounding box `(min, max)` in metres.
    pub fn bounds(&self) -> (DVec2, DVec2) {
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        for &p in &self.points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (lo, hi)
    }

    /// Whether `p` lies strictly inside (points on the outline count as outside).
    pub fn contains(&self, p: DVec2) -> bool {
        let n = self.points.len();
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (self.points[i], self.points[(i + 1) % n]);
            let e = b - a;
            let w = p - a;
            // On the boundary?
            if cross(e, w) == 0.0 && w.dot(e) >= 0.0 && w.dot(e) <= e.length_squared() {
                return false;
            }
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        inside
    }
}

/// Twice-free signed area of a closed polygon (positive when counter-clockwise), in m².
pub fn signed_area(points: &[DVec2]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    // Shoelace about the first vertex, which keeps the sum well conditioned far from the origin.
    let o = points[0];
    let mut twice = 0.0;
    for i in 1..n - 1 {
        twice += cross(points[i] - o, points[i + 1] - o);
    }
    0.5 * twice
}

/// The area centroid of a polygon with (absolute) area `area`.
pub(crate) fn polygon_centroid(points: &[DVec2], area: f64) -> DVec2 {
    let o = points[0];
    let mut c = DVec2::ZERO;
    let mut twice = 0.0;
    for i in 1..points.len() - 1 {
        let (a, b) = (points[i] - o, points[i + 1] - o);
        let w = cross(a, b);
        twice += w;
        c += (a + b) * w;
    }
    if twice == 0.0 || area == 0.0 {
        return o;
    }
    o + c / (3.0 * twice)
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn clockwise_input_is_reversed() {
        let cw = vec![
            DVec2::ZERO,
            DVec2::new(0.0, 1.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(2.0, 0.0),
        ];
        let o = Outline::new(cw).unwrap();
        assert!(signed_area(o.points()) > 0.0);
        assert_eq!(o.area(), 2.0);
        assert_eq!(o.centroid(), DVec2::new(1.0, 0.5));
    }

    #[test]
    fn bow_tie_is_refused() {
        let bow = vec![
            DVec2::ZERO,
            DVec2::new(2.0, 2.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(0.0, 1.0),
        ];
        assert!(matches!(
            Outline::new(bow),
            Err(OutlineError::SelfIntersecting { .. })
        ));
    }

    #[test]
    fn contains_excludes_the_boundary() {
        let o = Outline::rectangle(1.0, 1.0).unwrap();
        assert!(o.contains(DVec2::new(0.5, 0.5)));
        assert!(!o.contains(DVec2::new(1.0, 0.5)));
        assert!(!o.contains(DVec2::new(0.0, 0.0)));
        assert!(!o.contains(DVec2::new(1.5, 0.5)));
    }
}

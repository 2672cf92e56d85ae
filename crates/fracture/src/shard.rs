//! 3D shards: fragments extruded to the panel's thickness, with exact mass properties.
//!
//! Panel coordinates: the fragment polygon lies in the `xy` plane (metres, counter-clockwise
//! seen from +z); the shard spans `z ∈ [−t/2, t/2]`. The front cap (`z = +t/2`) faces +z, the
//! back cap faces −z, and the side walls face outwards. Front and back UVs are panel
//! coordinates normalised by a caller-given rectangle (usually the outline's bounding box), so a
//! texture stays continuous across shards; the side walls use a separate interior material,
//! `u` running along the perimeter in metres and `v` across the thickness from 0 to 1.
//!
//! The side walls are flat-shaded: each side quad has its own four vertices, so normals are
//! exact per face. Mass properties are computed in closed form for the prism (not from the
//! mesh), so they are exact for any simple polygon.

use alloc::vec::Vec;

use blast_core::BlastError;
use blast_core::mesh::{MassProperties, Mesh};
use glam::{DMat3, DVec2, DVec3};

use crate::geom::cross;

/// Which material a triangle uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShardMaterial {
    /// Front and back caps: the panel's surface, textured in panel coordinates.
    Surface,
    /// Side walls: the freshly broken interior.
    Interior,
}

/// The UV mapping of the caps: `uv = (p − origin) / size`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvRect {
    /// Panel point mapped to `uv = (0, 0)`, metres.
    pub origin: DVec2,
    /// Panel extent mapped to `uv = (1, 1)`, metres (both components > 0).
    pub size: DVec2,
}

/// A triangle mesh of one shard. Vertex attributes are parallel arrays.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ShardMesh {
    /// Positions, metres: in panel coordinates as [`extrude`] makes them, in the shard frame
    /// (origin at the centre of mass) in [`PaneShard::mesh`](crate::PaneShard::mesh).
    pub positions: Vec<DVec3>,
    /// Unit normals.
    pub normals: Vec<DVec3>,
    /// Texture coordinates.
    pub uvs: Vec<DVec2>,
    /// Counter-clockwise (seen from outside) triangles of [`ShardMaterial::Surface`]: front
    /// and back caps.
    pub surface: Vec<[u32; 3]>,
    /// Triangles of [`ShardMaterial::Interior`]: the side walls.
    pub interior: Vec<[u32; 3]>,
}

/// A fragment extruded to a 3D shard.
#[derive(Debug, Clone, PartialEq)]
pub struct Shard {
    /// The render mesh.
    pub mesh: ShardMesh,
    /// Exact mass properties for a rigid body, in panel coordinates: the centre of mass is
    /// the fragment's area centroid at `z = 0` (mid-thickness), the inertia tensor is about
    /// it, along the panel's axes.
    pub mass: MassProperties,
}

/// Mass properties of the prism over `polygon` (counter-clockwise, metres) with `thickness`
/// (m) and `density` (kg/m³), in closed form (Green's theorem over the polygon, exact
/// integration through the thickness): the mass, the centre of mass in panel coordinates
/// (`z = 0`, mid-thickness) and the inertia tensor about it along the panel's axes. The volume
/// is `mass / density`.
///
/// The result is not validated: a degenerate polygon gives a zero mass or a singular tensor,
/// which [`MassProperties::new`] would refuse.
///
/// # Panics
///
/// If `polygon` is empty.
pub fn prism_mass_properties(polygon: &[DVec2], thickness: f64, density: f64) -> MassProperties {
    // Area moments about a local origin (the first vertex, for conditioning), by Green's theorem.
    let o = polygon[0];
    let n = polygon.len();
    let (mut a2, mut cx6, mut cy6) = (0.0, 0.0, 0.0);
    let (mut ixx12, mut iyy12, mut ixy24) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let p = polygon[i] - o;
        let q = polygon[(i + 1) % n] - o;
        let w = cross(p, q);
        a2 += w;
        cx6 += (p.x + q.x) * w;
        cy6 += (p.y + q.y) * w;
        // ∫ y² dA, ∫ x² dA, ∫ x y dA
        ixx12 += (p.y * p.y + p.y * q.y + q.y * q.y) * w;
        iyy12 += (p.x * p.x + p.x * q.x + q.x * q.x) * w;
        ixy24 += (p.x * q.y + 2.0 * p.x * p.y + 2.0 * q.x * q.y + q.x * p.y) * w;
    }
    let area = 0.5 * a2;
    let c = DVec2::new(cx6 / (3.0 * a2), cy6 / (3.0 * a2));
    // Parallel-axis shift to the centroid.
    let jxx = ixx12 / 12.0 - area * c.y * c.y; // ∫ y'² dA
    let jyy = iyy12 / 12.0 - area * c.x * c.x; // ∫ x'² dA
    let jxy = ixy24 / 24.0 - area * c.x * c.y; // ∫ x'y' dA
    let t = thickness;
    let rho = density;
    let volume = area * t;
    let mass = rho * volume;
    let z2 = area * t * t * t / 12.0; // ∫ z² dV over the thickness, per unit density
    let ixx = rho * (t * jxx + z2);
    let iyy = rho * (t * jyy + z2);
    let izz = rho * t * (jxx + jyy);
    let ixy = -rho * t * jxy;
    MassProperties {
        mass,
        center_of_mass: (o + c).extend(0.0),
        inertia: DMat3::from_cols(
            DVec3::new(ixx, ixy, 0.0),
            DVec3::new(ixy, iyy, 0.0),
            DVec3::new(0.0, 0.0, izz),
        ),
    }
}

/// Extrudes `polygon` (counter-clockwise, metres) with its `triangles` (from
/// [`triangulate`](crate::triangulate::triangulate) or any other source) to `thickness`
/// metres, with `density` kg/m³ and cap UVs from `uv`.
///
/// # Panics
///
/// If `polygon` is empty.
pub fn extrude(
    polygon: &[DVec2],
    triangles: &[[u32; 3]],
    thickness: f64,
    density: f64,
    uv: UvRect,
) -> Shard {
    let n = polygon.len() as u32;
    let h = 0.5 * thickness;
    let mut m = ShardMesh::default();
    let cap_uv = |p: DVec2| (p - uv.origin) / uv.size;
    // Front cap: vertices 0..n.
    for &p in polygon {
        m.positions.push(p.extend(h));
        m.normals.push(DVec3::Z);
        m.uvs.push(cap_uv(p));
    }
    // Back cap: vertices n..2n.
    for &p in polygon {
        m.positions.push(p.extend(-h));
        m.normals.push(DVec3::NEG_Z);
        m.uvs.push(cap_uv(p));
    }
    for t in triangles {
        m.surface.push(*t);
        m.surface.push([t[0] + n, t[2] + n, t[1] + n]);
    }
    // Side walls: one quad (four own vertices) per polygon side.
    let mut along = 0.0;
    for i in 0..polygon.len() {
        let (p, q) = (polygon[i], polygon[(i + 1) % polygon.len()]);
        let d = q - p;
        let len = d.length();
        let normal = DVec3::new(d.y, -d.x, 0.0) / len;
        let base = m.positions.len() as u32;
        for (pt, z, u, v) in [
            (p, -h, along, 0.0),
            (q, -h, along + len, 0.0),
            (q, h, along + len, 1.0),
            (p, h, along, 1.0),
        ] {
            m.positions.push(pt.extend(z));
            m.normals.push(normal);
            m.uvs.push(DVec2::new(u, v));
        }
        m.interior.push([base, base + 1, base + 2]);
        m.interior.push([base, base + 2, base + 3]);
        along += len;
    }
    Shard {
        mesh: m,
        mass: prism_mass_properties(polygon, thickness, density),
    }
}

/// The closed prism of a counter-clockwise `polygon` with its `triangles`, extruded to
/// `thickness` metres about `z = 0`, as blast-core's [`Mesh`] (shared vertices, outward
/// triangles): the front cap at `z = +t/2` facing +z (vertices `0..n`), the back cap at
/// `−t/2` (vertices `n..2n`), two triangles per side. It is the collider or blast panel of a
/// shard; [`extrude`] makes the render mesh.
///
/// # Errors
///
/// [`BlastError::InvalidMesh`] when the prism is not a closed, non-degenerate mesh (a
/// triangle index out of range, a zero-area triangle, ...).
pub fn prism_mesh(
    polygon: &[DVec2],
    triangles: &[[u32; 3]],
    thickness: f64,
) -> Result<Mesh, BlastError> {
    let n = polygon.len() as u32;
    let h = 0.5 * thickness;
    let mut vertices: Vec<DVec3> = polygon.iter().map(|p| p.extend(h)).collect();
    vertices.extend(polygon.iter().map(|p| p.extend(-h)));
    let mut tris = Vec::with_capacity(2 * triangles.len() + 2 * polygon.len());
    for t in triangles {
        tris.push(*t);
        tris.push([t[0] + n, t[2] + n, t[1] + n]);
    }
    for i in 0..n {
        let j = (i + 1) % n;
        tris.push([n + i, n + j, j]);
        tris.push([n + i, j, i]);
    }
    Mesh::new(vertices, tris)
}

/// The volume enclosed by a closed mesh (divergence theorem), m³: a check on [`extrude`].
pub fn mesh_volume(mesh: &ShardMesh) -> f64 {
    let mut v6 = 0.0;
    for t in mesh.surface.iter().chain(&mesh.interior) {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        v6 += a.dot(b.cross(c));
    }
    v6 / 6.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_mass_properties_match_closed_form() {
        // A 2 × 1 rectangle, 0.1 thick, density 1000: a box.
        let poly = [
            DVec2::new(1.0, 1.0),
            DVec2::new(3.0, 1.0),
            DVec2::new(3.0, 2.0),
            DVec2::new(1.0, 2.0),
        ];
        let (a, b, c, rho) = (2.0, 1.0, 0.1, 1000.0);
        let m = prism_mass_properties(&poly, c, rho);
        let mass = rho * a * b * c;
        assert!((m.mass - mass).abs() < 1e-9);
        assert!((m.center_of_mass - DVec3::new(2.0, 1.5, 0.0)).length() < 1e-12);
        let ixx = mass * (b * b + c * c) / 12.0;
        let iyy = mass * (a * a + c * c) / 12.0;
        let izz = mass * (a * a + b * b) / 12.0;
        let i = m.inertia;
        assert!((i.x_axis.x - ixx).abs() < 1e-9 * ixx);
        assert!((i.y_axis.y - iyy).abs() < 1e-9 * iyy);
        assert!((i.z_axis.z - izz).abs() < 1e-9 * izz);
        assert!(i.x_axis.y.abs() < 1e-9);
    }

    #[test]
    fn right_triangle_product_of_inertia() {
        // Right triangle legs a (x) and b (y): ∫x'y' dA about the centroid = −a²b²/72.
        let (a, b) = (3.0, 2.0);
        let poly = [DVec2::ZERO, DVec2::new(a, 0.0), DVec2::new(0.0, b)];
        let m = prism_mass_properties(&poly, 1.0, 1.0);
        let jxy = -a * a * b * b / 72.0;
        assert!((m.inertia.x_axis.y - (-jxy)).abs() < 1e-12);
    }

    #[test]
    fn extruded_mesh_is_closed_with_the_right_volume() {
        let poly = [
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 0.5),
            DVec2::new(0.0, 1.0),
        ];
        let tris = [[0, 1, 3], [1, 2, 3], [0, 3, 4]];
        let s = extrude(
            &poly,
            &tris,
            0.01,
            2500.0,
            UvRect {
                origin: DVec2::ZERO,
                size: DVec2::ONE,
            },
        );
        let v = mesh_volume(&s.mesh);
        let volume = s.mass.mass / 2500.0;
        assert!((v - volume).abs() < 1e-15, "{v} {volume}");
        assert!((volume - 1.5 * 0.01).abs() < 1e-15);
    }

    #[cfg(feature = "triangulation")]
    #[test]
    fn prism_mass_matches_the_fracture_crates_closed_form() {
        // An L-shaped (non-convex) fragment: two independent computations of mass properties,
        // blast-core's polyhedral integration of the prism mesh and the closed-form prism,
        // must agree.
        let poly = alloc::vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(0.3, 0.0),
            DVec2::new(0.3, 0.1),
            DVec2::new(0.1, 0.1),
            DVec2::new(0.1, 0.25),
            DVec2::new(0.0, 0.25),
        ];
        let tris = crate::triangulate::triangulate(&poly).unwrap();
        let closed = extrude(
            &poly,
            &tris,
            0.006,
            2500.0,
            UvRect {
                origin: DVec2::ZERO,
                size: DVec2::ONE,
            },
        )
        .mass;
        let c = DVec2::new(closed.center_of_mass.x, closed.center_of_mass.y);
        let local: Vec<DVec2> = poly.iter().map(|&p| p - c).collect();
        let mesh = prism_mesh(&local, &tris, 0.006).unwrap();
        let poly_mass = MassProperties::from_mesh(&mesh, 2500.0).unwrap();
        assert!((poly_mass.mass - closed.mass).abs() < 1e-12 * closed.mass);
        assert!(poly_mass.center_of_mass.length() < 1e-12);
        for i in 0..3 {
            for j in 0..3 {
                let (a, b) = (poly_mass.inertia.col(i)[j], closed.inertia.col(i)[j]);
                assert!(
                    (a - b).abs() < 1e-9 * closed.inertia.col(2).z,
                    "I[{i}][{j}]: {a} vs {b}"
                );
            }
        }
    }
}

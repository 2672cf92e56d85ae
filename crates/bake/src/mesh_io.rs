//! Reading triangle meshes from glTF files, and writing output files atomically.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use glam::{DMat4, DVec3};

use crate::error::BakeError;

/// An indexed triangle mesh in metres, counter-clockwise seen from outside.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, m.
    pub positions: Vec<DVec3>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// Loads every triangle primitive of every node of the default scene of a `.gltf` or `.glb`
/// file, with node transforms applied and `scale` on top, and welds coincident vertices (to
/// 1 µm) so that a closed surface split by normals or UV seams reads as closed.
///
/// # Errors
/// [`BakeError::MeshFile`] naming the file: unreadable, not glTF, no triangles, non-finite
/// positions.
pub fn load_gltf(path: &Path, scale: f64) -> Result<TriMesh, BakeError> {
    let imported = gltf::import(path);
    triangles_of(imported, path, scale)
}

/// [`load_gltf`] for a `.glb` or `.gltf` file already in memory, such as one received over a
/// network or embedded in a binary; `name` names it in errors. Buffers and images must be
/// inside the file (the GLB binary chunk or `data:` URIs): there is no directory to resolve
/// other URIs against.
///
/// # Errors
/// As [`load_gltf`], naming `name`.
pub fn load_gltf_slice(bytes: &[u8], name: &Path, scale: f64) -> Result<TriMesh, BakeError> {
    triangles_of(gltf::import_slice(bytes), name, scale)
}

/// The welded triangles of an imported glTF file (see [`load_gltf`]).
fn triangles_of(
    imported: gltf::Result<(gltf::Document, Vec<gltf::buffer::Data>, Vec<gltf::image::Data>)>,
    path: &Path,
    scale: f64,
) -> Result<TriMesh, BakeError> {
    let fail = |problem: String| BakeError::MeshFile {
        path: path.to_path_buf(),
        problem,
    };
    let (doc, buffers, _) = imported
        .map_err(|e| fail(format!("cannot read glTF: {}", first_line(&e.to_string()))))?;
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or_else(|| fail("the glTF file has no scene".into()))?;
    let mut out = TriMesh::default();
    let mut weld: BTreeMap<[i64; 3], u32> = BTreeMap::new();
    let mut stack: Vec<(gltf::Node, DMat4)> = scene
        .nodes()
        .map(|n| (n, DMat4::from_scale(DVec3::splat(scale))))
        .collect();
    while let Some((node, parent)) = stack.pop() {
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let Some(positions) = reader.read_positions() else {
                    continue;
                };
                let mut remap = Vec::new();
                for p in positions {
                    let q =
                        world.transform_point3(DVec3::new(p[0].into(), p[1].into(), p[2].into()));
                    if !q.is_finite() {
                        return Err(fail(format!(
                            "mesh '{}' has a non-finite vertex position",
                            mesh.name().unwrap_or("unnamed")
                        )));
                    }
                    let key = (q * 1e6).round().to_array().map(|x| x as i64);
                    let next = out.positions.len() as u32;
                    let id = *weld.entry(key).or_insert_with(|| {
                        out.positions.push(q);
                        next
                    });
                    remap.push(id);
                }
                let indices: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..remap.len() as u32).collect(),
                };
                // A mirroring transform flips the winding.
                let flip = world.determinant() < 0.0;
                for t in indices.chunks_exact(3) {
                    let get = |k: u32| {
                        remap
                            .get(k as usize)
                            .copied()
                            .ok_or_else(|| fail("a triangle index is out of range".into()))
                    };
                    let (a, b, c) = (get(t[0])?, get(t[1])?, get(t[2])?);
                    if a == b || b == c || a == c {
                        continue;
                    }
                    out.triangles.push(if flip { [a, c, b] } else { [a, b, c] });
                }
            }
        }
        stack.extend(node.children().map(|c| (c, world)));
    }
    if out.triangles.is_empty() {
        return Err(fail("the glTF file has no triangles".into()));
    }
    Ok(out)
}

fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or(s)
}

/// Writes `bytes` to `path` atomically: into a temporary file in the same directory, flushed,
/// then renamed over `path`. An interrupted write leaves any earlier file untouched and no
/// truncated output.
///
/// # Errors
/// [`BakeError::Write`] naming the file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), BakeError> {
    write_all_atomic(&[(path, bytes)])
}

/// Writes several files so that either all of them are replaced or, if any temporary file
/// cannot be written, none is: every file is first written in full to a temporary file next to
/// it, and only then are the temporary files renamed into place.
///
/// # Errors
/// [`BakeError::Write`] naming the file at fault.
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> Result<(), BakeError> {
    let fail = |path: &Path, action, error| BakeError::Write {
        path: path.to_path_buf(),
        action,
        error,
    };
    let mut staged = Vec::with_capacity(files.len());
    for &(path, bytes) in files {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut builder = tempfile::Builder::new();
        builder.prefix(".bake-").suffix(".tmp");
        // Ordinary file permissions (tempfile's default is owner-only).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o644));
        }
        let mut tmp = builder
            .tempfile_in(dir)
            .map_err(|e| fail(dir, "cannot create a temporary file", e))?;
        tmp.write_all(bytes)
            .and_then(|()| tmp.as_file().sync_all())
            .map_err(|e| fail(path, "cannot write", e))?;
        staged.push((tmp, path));
    }
    for (tmp, path) in staged {
        tmp.persist(path)
            .map_err(|e| fail(path, "cannot replace the file", e.error))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_only_on_success() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.bin");
        write_atomic(&p, b"first").unwrap();
        write_atomic(&p, b"second").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"second");
        // Writing into a directory that does not exist fails and creates nothing.
        let q = dir.path().join("missing").join("b.bin");
        assert!(write_atomic(&q, b"x").is_err());
        assert!(!q.exists());
        let leftovers: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(Result::ok)
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(leftovers.is_empty());
    }

    #[test]
    fn corrupt_and_missing_gltf_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("bad.glb");
        std::fs::write(&p, b"not a gltf file at all").unwrap();
        let e = load_gltf(&p, 1.0).unwrap_err().to_string();
        assert!(e.contains("bad.glb") && !e.contains('\n'), "{e}");
        let e = load_gltf(&dir.path().join("none.glb"), 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("none.glb"), "{e}");
    }
}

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
    let bytes = std::fs::read(path).map_err(|e| BakeError::MeshFile {
        path: path.to_path_buf(),
        problem: format!("cannot read glTF: {e}"),
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    triangles_of(&bytes, Some(base), path, scale)
}

/// [`load_gltf`] for a `.glb` or `.gltf` file already in memory, such as one received over a
/// network or embedded in a binary; `name` names it in errors. Buffers must be inside the file
/// (the GLB binary chunk or `data:` URIs): there is no directory to resolve other URIs against.
///
/// # Errors
/// As [`load_gltf`], naming `name`.
pub fn load_gltf_slice(bytes: &[u8], name: &Path, scale: f64) -> Result<TriMesh, BakeError> {
    triangles_of(bytes, None, name, scale)
}

/// The welded triangles of the glTF file `bytes` (see [`load_gltf`]); `base` resolves relative
/// buffer URIs, `path` names the file in errors. Images are not read: only the geometry is used.
fn triangles_of(
    bytes: &[u8],
    base: Option<&Path>,
    path: &Path,
    scale: f64,
) -> Result<TriMesh, BakeError> {
    let fail = |problem: String| BakeError::MeshFile {
        path: path.to_path_buf(),
        problem,
    };
    let gltf_error =
        |e: gltf::Error| fail(format!("cannot read glTF: {}", first_line(&e.to_string())));
    // The `gltf` crate subtracts the 12-byte header from the GLB length field unchecked.
    if let Some(length) = bytes.strip_prefix(b"glTF").and_then(|b| b.get(4..8)) {
        let length = u32::from_le_bytes([length[0], length[1], length[2], length[3]]);
        if length < 12 {
            return Err(fail(format!(
                "GLB header gives a file length of {length} bytes: expected at least 12"
            )));
        }
    }
    let gltf::Gltf { document, blob } =
        gltf::Gltf::from_slice_without_validation(bytes).map_err(gltf_error)?;
    // `gltf`'s validation looks up each primitive's POSITION accessor unchecked: check first.
    let json = document.as_json();
    let positions = gltf::json::validation::Checked::Valid(gltf::Semantic::Positions);
    for (m, mesh) in json.meshes.iter().enumerate() {
        for p in &mesh.primitives {
            if let Some(a) = p.attributes.get(&positions)
                && a.value() >= json.accessors.len()
            {
                return Err(fail(format!(
                    "mesh {m}: POSITION accessor {} does not exist: expected one of the {} accessors",
                    a.value(),
                    json.accessors.len()
                )));
            }
        }
    }
    let doc = gltf::Document::from_json(document.into_json()).map_err(gltf_error)?;
    // `gltf` percent-decodes a relative buffer URI and unwraps the result as UTF-8.
    for b in doc.buffers() {
        if let gltf::buffer::Source::Uri(uri) = b.source()
            && !uri.contains(':')
            && urlencoding::decode(uri).is_err()
        {
            return Err(fail(format!(
                "buffer {}: URI {uri:?} percent-decodes to invalid UTF-8: expected a file name",
                b.index()
            )));
        }
    }
    let buffers = gltf::import_buffers(&doc, base, blob).map_err(gltf_error)?;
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
    // The node hierarchy must be a tree (glTF 2.0 §3.5.3); a node reached twice would loop
    // forever (a cycle) or multiply the work (a node shared by several parents).
    let mut visited = vec![false; doc.nodes().len()];
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(fail(format!(
                "node {} appears more than once in the scene's hierarchy: expected a tree",
                node.index()
            )));
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                let name = mesh.name().unwrap_or("unnamed");
                if let Some(a) = prim.get(&gltf::Semantic::Positions) {
                    let float3 = a.data_type() == gltf::accessor::DataType::F32
                        && a.dimensions() == gltf::accessor::Dimensions::Vec3;
                    check_accessor(&a, float3, "VEC3 of FLOAT", &buffers)
                        .map_err(|p| fail(format!("mesh '{name}': POSITION accessor {p}")))?;
                }
                if let Some(a) = prim.indices() {
                    use gltf::accessor::DataType::{U8, U16, U32};
                    let integers = matches!(a.data_type(), U8 | U16 | U32)
                        && a.dimensions() == gltf::accessor::Dimensions::Scalar;
                    check_accessor(&a, integers, "SCALAR of unsigned integers", &buffers)
                        .map_err(|p| fail(format!("mesh '{name}': index accessor {p}")))?;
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
                            "mesh '{name}' has a non-finite vertex position"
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

/// Most elements an accessor without a buffer view (a sparse one over zeros) may have: its
/// size is not bounded by the file's.
pub const MAX_VIEWLESS_COUNT: usize = 1 << 24;

/// Checks what the `gltf` crate's readers take for granted but its validation does not check
/// (they panic or overflow otherwise): the accessor's type (`type_ok`, described by
/// `expected`), a count of at least 1, strides of at least one element, every byte range
/// inside its buffer view and buffer, sparse parts included. Returns the problem after the
/// accessor's index, for the caller to prefix.
fn check_accessor(
    a: &gltf::Accessor<'_>,
    type_ok: bool,
    expected: &str,
    buffers: &[gltf::buffer::Data],
) -> Result<(), String> {
    let at = a.index();
    if !type_ok {
        return Err(format!(
            "{at} is {:?} of {:?}: expected {expected}",
            a.dimensions(),
            a.data_type()
        ));
    }
    // `count` elements of `size` bytes from `offset` in `view`, `stride` apart.
    let fits = |what: &str, view: gltf::buffer::View<'_>, offset: usize, count: usize, size| {
        if count == 0 {
            return Err(format!("{at}: {what} count is 0: expected at least 1"));
        }
        let stride = view.stride().unwrap_or(size);
        if stride < size {
            return Err(format!(
                "{at}: {what} byte stride {stride} is less than its element size: expected at least {size}"
            ));
        }
        let data = buffers.get(view.buffer().index()).map_or(0, |d| d.len());
        if view
            .offset()
            .checked_add(view.length())
            .is_none_or(|end| end > data)
        {
            return Err(format!(
                "{at}: buffer view {} (bytes {} + {}) is outside its buffer of {data} bytes",
                view.index(),
                view.offset(),
                view.length()
            ));
        }
        let end = stride
            .checked_mul(count - 1)
            .and_then(|x| x.checked_add(offset))
            .and_then(|x| x.checked_add(size));
        if end.is_none_or(|end| end > view.length()) {
            return Err(format!(
                "{at}: {what} {count} elements from byte {offset} do not fit in buffer view {} of {} bytes",
                view.index(),
                view.length()
            ));
        }
        Ok(())
    };
    match a.view() {
        Some(view) => fits("element", view, a.offset(), a.count(), a.size())?,
        None if a.count() > MAX_VIEWLESS_COUNT => {
            return Err(format!(
                "{at} has {} elements and no buffer view: expected at most {MAX_VIEWLESS_COUNT}",
                a.count()
            ));
        }
        None if a.count() == 0 => {
            return Err(format!("{at}: element count is 0: expected at least 1"));
        }
        None => {}
    }
    if let Some(sparse) = a.sparse() {
        let (indices, values) = (sparse.indices(), sparse.values());
        let n = sparse.count();
        let size = indices.index_type().size();
        fits("sparse index", indices.view(), indices.offset(), n, size)?;
        fits("sparse value", values.view(), values.offset(), n, a.size())?;
    }
    Ok(())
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

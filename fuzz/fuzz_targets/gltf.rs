//! glTF mesh input: malformed files, huge and non-finite coordinates, open meshes, bad indices,
//! through `bake::mesh_io::load_gltf_slice` and on into blast-core's closed-mesh check, mass
//! properties and panels (what a scene's `kind = "gltf"` object goes through). Every refusal
//! must be a typed error, never a panic.
#![no_main]

mod common;

use std::fmt::Write as _;
use std::path::Path;

use arbitrary::{Arbitrary, Unstructured};
use bake::mesh_io::load_gltf_slice;
use blast_core::mesh::{MassProperties, Mesh};
use blast_core::panel::{PanelGranularity, panels_from_mesh};
use common::{Num, base64};
use libfuzzer_sys::fuzz_target;

/// Indices as glTF stores them.
#[derive(Arbitrary, Debug)]
enum Indices {
    None,
    U8(Vec<u8>),
    U16(Vec<u16>),
    U32(Vec<u32>),
}

/// A node transform.
#[derive(Arbitrary, Debug)]
enum Transform {
    None,
    Matrix([Num; 16]),
    Trs {
        translation: [Num; 3],
        rotation: [Num; 4],
        scale: [Num; 3],
    },
}

/// A small glTF document: one mesh primitive, instanced by a chain of nodes.
#[derive(Arbitrary, Debug)]
struct Doc {
    positions: Vec<[Num; 3]>,
    indices: Indices,
    /// The primitive's mode (4 is triangles); `None` leaves it out (triangles).
    mode: Option<u8>,
    /// Accessor counts that disagree with the buffers.
    position_count: Option<u32>,
    index_count: Option<u32>,
    transforms: Vec<Transform>,
    /// A second root node with the same mesh.
    twice: bool,
    /// GLB (binary chunk) or `.gltf` JSON with a base64 `data:` URI.
    glb: bool,
    scale: Num,
}

/// A JSON number: JSON has no NaN or infinity, so those become 0 (the binary buffer keeps
/// them).
fn json(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        "0".into()
    }
}

fn build(d: &Doc) -> Vec<u8> {
    let mut bin = Vec::new();
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for p in &d.positions {
        for (k, n) in p.iter().enumerate() {
            let x = n.get() as f32;
            bin.extend_from_slice(&x.to_le_bytes());
            lo[k] = lo[k].min(x);
            hi[k] = hi[k].max(x);
        }
    }
    let position_bytes = bin.len();
    let (index_type, index_len) = match &d.indices {
        Indices::None => (0, 0),
        Indices::U8(v) => {
            bin.extend_from_slice(v);
            (5121, v.len())
        }
        Indices::U16(v) => {
            v.iter()
                .for_each(|i| bin.extend_from_slice(&i.to_le_bytes()));
            (5123, v.len())
        }
        Indices::U32(v) => {
            v.iter()
                .for_each(|i| bin.extend_from_slice(&i.to_le_bytes()));
            (5125, v.len())
        }
    };
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let n = d.positions.len();
    let mut j = String::from(r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0"#);
    let chain = d.transforms.len().max(1);
    if d.twice {
        let _ = write!(j, ",{chain}");
    }
    j.push_str("]}],\"nodes\":[");
    for k in 0..chain {
        let mut node = String::from("{");
        match d.transforms.get(k).unwrap_or(&Transform::None) {
            Transform::None => {}
            Transform::Matrix(m) => {
                let v: Vec<String> = m.iter().map(|x| json(x.get())).collect();
                let _ = write!(node, "\"matrix\":[{}],", v.join(","));
            }
            Transform::Trs {
                translation,
                rotation,
                scale,
            } => {
                let f = |v: &[Num]| {
                    v.iter()
                        .map(|x| json(x.get()))
                        .collect::<Vec<_>>()
                        .join(",")
                };
                let _ = write!(
                    node,
                    "\"translation\":[{}],\"rotation\":[{}],\"scale\":[{}],",
                    f(translation),
                    f(rotation),
                    f(scale)
                );
            }
        }
        if k + 1 < chain {
            let _ = write!(node, "\"children\":[{}]}}", k + 1);
        } else {
            node.push_str("\"mesh\":0}");
        }
        let _ = write!(j, "{node},");
    }
    j.push_str(if d.twice { "{\"mesh\":0}" } else { "{}" });
    j.push_str("],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}");
    if index_type != 0 {
        j.push_str(",\"indices\":1");
    }
    if let Some(m) = d.mode {
        let _ = write!(j, ",\"mode\":{}", m % 8);
    }
    j.push_str("}]}],\"buffers\":[{");
    if !d.glb {
        let _ = write!(
            j,
            "\"uri\":\"data:application/octet-stream;base64,{}\",",
            base64(&bin)
        );
    }
    let _ = write!(j, "\"byteLength\":{}}}],\"bufferViews\":[", bin.len());
    let _ = write!(
        j,
        "{{\"buffer\":0,\"byteOffset\":0,\"byteLength\":{position_bytes}}}"
    );
    if index_type != 0 {
        let width = match index_type {
            5121 => 1,
            5123 => 2,
            _ => 4,
        };
        let _ = write!(
            j,
            ",{{\"buffer\":0,\"byteOffset\":{position_bytes},\"byteLength\":{}}}",
            index_len * width
        );
    }
    let bounds = |v: [f32; 3]| {
        v.iter()
            .map(|&x| json(f64::from(x)))
            .collect::<Vec<_>>()
            .join(",")
    };
    let _ = write!(
        j,
        "],\"accessors\":[{{\"bufferView\":0,\"componentType\":5126,\"count\":{},\"type\":\"VEC3\",\"min\":[{}],\"max\":[{}]}}",
        d.position_count.map_or(n, |c| c as usize),
        bounds(lo),
        bounds(hi)
    );
    if index_type != 0 {
        let _ = write!(
            j,
            ",{{\"bufferView\":1,\"componentType\":{index_type},\"count\":{},\"type\":\"SCALAR\"}}",
            d.index_count.map_or(index_len, |c| c as usize)
        );
    }
    j.push_str("]}");
    if !d.glb {
        return j.into_bytes();
    }
    let mut json_chunk = j.into_bytes();
    while json_chunk.len() % 4 != 0 {
        json_chunk.push(b' ');
    }
    let total = 12 + 8 + json_chunk.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json_chunk.len() as u32).to_le_bytes());
    out.extend_from_slice(&0x4E4F_534Au32.to_le_bytes());
    out.extend_from_slice(&json_chunk);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(&0x004E_4942u32.to_le_bytes());
    out.extend_from_slice(&bin);
    out
}

fn run(bytes: &[u8], scale: f64) {
    // `FUZZ_DUMP=file`: write the file the library sees (for a regression test's data).
    if let Some(path) = std::env::var_os("FUZZ_DUMP") {
        std::fs::write(path, bytes).expect("the dump file");
        eprintln!("scale {scale:?}");
    }
    let name = Path::new("fuzz.glb");
    let tri = match load_gltf_slice(bytes, name, scale) {
        Ok(tri) => tri,
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with("fuzz.glb: ") && !message.contains('\n'),
                "a mesh error is one line naming the file: {message:?}"
            );
            return;
        }
    };
    assert!(!tri.triangles.is_empty());
    assert!(tri.positions.iter().all(|p| p.is_finite()));
    // What the bake does with it: blast-core's closed-mesh check, then mass and panels.
    let Ok(mesh) = Mesh::new(tri.positions, tri.triangles) else {
        return;
    };
    let _ = MassProperties::from_mesh(&mesh, 2500.0);
    let _ = panels_from_mesh(&mesh, PanelGranularity::MERGE_COPLANAR, 0);
    let _ = panels_from_mesh(&mesh, PanelGranularity::PerTriangle, 0);
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if mode & 1 == 0 {
        // Raw bytes: whatever the fuzzer makes of the seed files.
        run(rest, 1.0);
    } else if let Ok(doc) = Doc::arbitrary_take_rest(Unstructured::new(rest)) {
        run(&build(&doc), doc.scale.get());
    }
});

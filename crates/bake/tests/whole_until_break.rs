//! The window's pane is whole until the blast breaks it: one node of the whole pane, shown
//! until the blast first strikes one of its shards, and the shards hidden until then, in the
//! document and in the written `.glb` (scale channels with `STEP` interpolation), read back by
//! the `gltf` crate. And the glass is written as Khronos recommends for transmission.

use bake::glb::Document;
use bake::pipeline::{Baked, rest_document};
use bake::scene::LoadedScene;
use blast_core::loading::LoadingStatus;

/// The window baked for 0.1 s (the wave arrives after a few milliseconds).
fn window() -> (LoadedScene, Baked) {
    let scene = LoadedScene::open("window").unwrap();
    let overrides = bake::Overrides {
        duration: Some(0.1),
        ..Default::default()
    };
    let baked = bake::pipeline::simulate(&scene, &overrides, |_| {}).unwrap();
    (scene, baked)
}

/// The JSON chunk of a `.glb`.
fn json_of(glb: &[u8]) -> serde_json::Value {
    let len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    assert_eq!(&glb[16..20], b"JSON");
    serde_json::from_slice(&glb[20..20 + len]).unwrap()
}

#[test]
fn the_pane_is_whole_until_the_blast_first_strikes_a_shard() {
    let (scene, baked) = window();
    let panes = baked.broken_panes();
    assert_eq!(panes.len(), 1, "{panes:?}");
    let pane = &panes[0];
    assert_eq!(pane.name, "pane");
    assert!(pane.shards.len() > 20, "{} shards", pane.shards.len());
    assert!(
        pane.shards
            .iter()
            .all(|&i| baked.bodies[i].name.starts_with("pane-shard-"))
    );
    let break_time = pane.break_time.expect("the blast broke the pane");
    assert!(break_time > 0.0, "{break_time}");

    // Independently, from the world at the end of the bake: the earliest first strike on any
    // of the shards' panels.
    let earliest = pane
        .shards
        .iter()
        .filter_map(|&i| {
            let id = baked.bodies[i].world_index?;
            match baked.world.loading_status(id).ok()? {
                LoadingStatus::Waiting => None,
                LoadingStatus::Loading { since } => Some(since),
                LoadingStatus::Finished { since, .. } => since,
            }
        })
        .fold(f64::INFINITY, f64::min);
    assert_eq!(break_time, earliest);
    // And from the poses: the shards are held until struck, so the pane breaks after the last
    // sample at which every shard is where it started and before the first at which one moved.
    let moved = |k: usize| {
        pane.shards.iter().any(|&i| {
            let p = &baked.bodies[i].poses;
            p[k].position != p[0].position || p[k].rotation != p[0].rotation
        })
    };
    let first_moved = (0..baked.times.len())
        .find(|&k| moved(k))
        .expect("the shards fly");
    assert!(first_moved >= 1);
    let (rest, flying) = (baked.times[first_moved - 1], baked.times[first_moved]);
    assert!(
        rest <= break_time && break_time < flying,
        "{rest} ≤ {break_time} < {flying}"
    );

    // The document: the whole pane as the preview draws it, at its rest pose, shown until the
    // break; each shard from then on.
    let doc = baked.to_document();
    let rest_doc = rest_document(&scene).unwrap();
    let at_rest = rest_doc.nodes.iter().find(|n| n.name == "pane").unwrap();
    let whole: Vec<usize> = (0..doc.nodes.len())
        .filter(|&i| doc.nodes[i].name == "pane")
        .collect();
    assert_eq!(whole.len(), 1);
    let node = &doc.nodes[whole[0]];
    assert_eq!(
        doc.meshes[node.mesh.unwrap()],
        rest_doc.meshes[at_rest.mesh.unwrap()]
    );
    assert_eq!(
        (node.translation, node.rotation),
        (at_rest.translation, at_rest.rotation)
    );
    let t = break_time as f32;
    assert_eq!(doc.visibility.len(), pane.shards.len() + 1);
    for v in &doc.visibility {
        let want = if v.node == whole[0] {
            vec![(0.0, true), (t, false)]
        } else {
            assert!(pane.shards.contains(&v.node), "{}", v.node);
            vec![(0.0, false), (t, true)]
        };
        assert_eq!(v.keys, want, "{}", doc.nodes[v.node].name);
    }
    // The animation's first frame shows the whole pane and no shard; the first frame after the
    // break, the shards and not the pane.
    let shown = |node: usize, t: f32| {
        doc.visibility
            .iter()
            .find(|v| v.node == node)
            .unwrap()
            .shown_at(t)
    };
    assert!(shown(whole[0], 0.0) && !shown(pane.shards[0], 0.0));
    assert!(!shown(whole[0], flying as f32) && shown(pane.shards[0], flying as f32));

    written_as_step_scale_channels(&doc, whole[0], &pane.shards, t);
}

/// The `.glb` of `doc`, read by the `gltf` crate: one `STEP` scale channel per shown-or-hidden
/// node (the whole pane `pane`, its `shards`), key times 0 and `t`, scale 1 then 0 for the
/// pane and 0 then 1 for the shards; every node's own scale the default.
fn written_as_step_scale_channels(doc: &Document, pane: usize, shards: &[usize], t: f32) {
    use gltf::animation::util::ReadOutputs;
    use gltf::animation::{Interpolation, Property};
    let bytes = doc.to_glb().unwrap();
    let g = gltf::Gltf::from_slice(&bytes).unwrap();
    let blob = g.blob.as_deref().unwrap();
    let anim = g.animations().next().unwrap();
    let mut seen = Vec::new();
    for c in anim.channels() {
        if c.target().property() != Property::Scale {
            assert_eq!(c.sampler().interpolation(), Interpolation::Linear);
            continue;
        }
        let node = c.target().node();
        assert_eq!(c.sampler().interpolation(), Interpolation::Step);
        let r = c.reader(|_| Some(blob));
        let times: Vec<f32> = r.read_inputs().unwrap().collect();
        assert_eq!(times, [0.0, t]);
        let Some(ReadOutputs::Scales(s)) = r.read_outputs() else {
            panic!("a scale channel reads back as scales");
        };
        let scales: Vec<[f32; 3]> = s.collect();
        let want = if node.index() == pane {
            assert_eq!(node.name(), Some("pane"));
            [[1.0; 3], [0.0; 3]]
        } else {
            assert!(shards.contains(&node.index()), "{:?}", node.name());
            [[0.0; 3], [1.0; 3]]
        };
        assert_eq!(scales, want, "{:?}", node.name());
        seen.push(node.index());
    }
    seen.sort_unstable();
    let mut want: Vec<usize> = shards.iter().copied().chain([pane]).collect();
    want.sort_unstable();
    assert_eq!(seen, want);
    // The nodes' own scale stays glTF's default: no "scale" in the JSON.
    for n in g.nodes() {
        assert_eq!(n.transform().decomposed().2, [1.0; 3]);
    }
    let json = json_of(&bytes);
    assert!(
        json["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .all(|n| n.get("scale").is_none())
    );
}

#[test]
fn glass_is_opaque_with_transmission_volume_and_ior() {
    // The materials of any bake: a scene's document at rest has them all.
    let scene = LoadedScene::open("window").unwrap();
    let mut doc = rest_document(&scene).unwrap();
    doc.animations.clear();
    let json = json_of(&doc.to_glb().unwrap());
    let used: Vec<&str> = json["extensionsUsed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        used,
        [
            "KHR_materials_ior",
            "KHR_materials_transmission",
            "KHR_materials_volume"
        ]
    );
    assert!(json.get("extensionsRequired").is_none());
    let material = |name: &str| {
        json["materials"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("no {name}"))
            .clone()
    };
    for name in ["glass", "glass-interior"] {
        let m = material(name);
        // OPAQUE is glTF's default: written as no alphaMode at all.
        assert!(
            m.get("alphaMode").is_none_or(|a| a == "OPAQUE"),
            "{name}: {m}"
        );
        let base = m["pbrMetallicRoughness"]["baseColorFactor"]
            .as_array()
            .unwrap();
        assert_eq!(base[3], 1.0, "{name}");
        // Pale blue-green where a viewer without the extensions draws it opaque: light, with
        // more green and blue than red.
        let rgb: Vec<f64> = base[..3].iter().map(|c| c.as_f64().unwrap()).collect();
        assert!(
            rgb[1] > rgb[0] && rgb[2] > rgb[0] && rgb[0] > 0.5,
            "{name}: {rgb:?}"
        );
        let ext = &m["extensions"];
        let transmission = ext["KHR_materials_transmission"]["transmissionFactor"]
            .as_f64()
            .unwrap();
        assert!(transmission > 0.0 && transmission <= 1.0, "{name}");
        assert_eq!(ext["KHR_materials_ior"]["ior"], 1.52, "{name}");
        let volume = &ext["KHR_materials_volume"];
        assert!(volume["thicknessFactor"].as_f64().unwrap() > 0.0, "{name}");
        assert!(
            volume["attenuationDistance"].as_f64().unwrap() > 0.0,
            "{name}"
        );
        let c: Vec<f64> = volume["attenuationColor"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_f64().unwrap())
            .collect();
        assert!(
            c[1] > c[0] && c[1] > c[2],
            "{name}: green passes best: {c:?}"
        );
    }
    let glass = material("glass");
    let ext = &glass["extensions"];
    assert_eq!(ext["KHR_materials_transmission"]["transmissionFactor"], 1.0);
    // The panes of the built-in scenes are 6 mm thick.
    assert_eq!(ext["KHR_materials_volume"]["thicknessFactor"], 0.006);
    // Other materials have no extensions.
    assert!(material("brick").get("extensions").is_none());
}

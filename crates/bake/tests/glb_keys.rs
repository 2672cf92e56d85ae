//! The baked glTF against the bake's own poses: every node's animation, read back with the
//! `gltf` crate and interpolated linearly between the keys the writer kept (slerp, and a
//! normalized component blend, for rotations), at every sample time of the bake.

use std::collections::BTreeMap;

use bake::glb::{ROTATION_TOLERANCE, TRANSLATION_TOLERANCE};
use bake::scene::LoadedScene;
use bake::{BakeReport, Overrides};

/// A channel as read: key times and values.
type Keys<const N: usize> = (Vec<f64>, Vec<[f64; N]>);

/// Every node's translation and rotation keys in the file's first animation, as the `gltf`
/// crate reads them (rotations from normalized integers to floats), and the animation's
/// `extras.sampleInterval`.
fn read_keys(bytes: &[u8]) -> (BTreeMap<usize, (Keys<3>, Keys<4>)>, f64) {
    use gltf::animation::util::ReadOutputs;
    let g = gltf::Gltf::from_slice(bytes).unwrap();
    let blob = g.blob.as_deref().unwrap();
    let anim = g.animations().next().unwrap();
    let length = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let json: serde_json::Value = serde_json::from_slice(&bytes[20..20 + length]).unwrap();
    let mut out: BTreeMap<usize, (Keys<3>, Keys<4>)> = BTreeMap::new();
    for c in anim.channels() {
        // Whether a node is shown (a pane whole until it breaks): `tests/whole_until_break.rs`.
        if c.target().property() == gltf::animation::Property::Scale {
            continue;
        }
        assert_eq!(
            c.sampler().interpolation(),
            gltf::animation::Interpolation::Linear
        );
        let r = c.reader(|_| Some(blob));
        let times: Vec<f64> = r.read_inputs().unwrap().map(f64::from).collect();
        let e = out.entry(c.target().node().index()).or_default();
        match r.read_outputs().unwrap() {
            ReadOutputs::Translations(v) => e.0 = (times, v.map(|x| x.map(f64::from)).collect()),
            ReadOutputs::Rotations(v) => {
                e.1 = (times, v.into_f32().map(|x| x.map(f64::from)).collect());
            }
            _ => panic!("only translations and rotations"),
        }
    }
    let interval = json["animations"][0]["extras"]["sampleInterval"].as_f64();
    (out, interval.unwrap())
}

/// The keys either side of `t` and how far between them `t` is (clamped to the ends).
fn between(times: &[f64], t: f64) -> (usize, usize, f64) {
    let b = times.partition_point(|&s| s <= t).min(times.len() - 1);
    let a = b.saturating_sub(1);
    if b == a || t >= times[b] {
        return (b, b, 0.0);
    }
    (a, b, (t - times[a]) / (times[b] - times[a]))
}

fn lerp<const N: usize>(a: [f64; N], b: [f64; N], s: f64) -> [f64; N] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s)
}

fn dot(a: [f64; 4], b: [f64; 4]) -> f64 {
    (0..4).map(|i| a[i] * b[i]).sum()
}

fn unit(q: [f64; 4]) -> [f64; 4] {
    let n = dot(q, q).sqrt();
    q.map(|x| x / n)
}

/// glTF's slerp, the short way round, written out.
fn slerp(a: [f64; 4], b: [f64; 4], s: f64) -> [f64; 4] {
    let (a, mut b) = (unit(a), unit(b));
    let mut d = dot(a, b);
    if d < 0.0 {
        b = b.map(|x| -x);
        d = -d;
    }
    if d > 1.0 - 1e-12 {
        return unit(lerp(a, b, s));
    }
    let th = d.acos();
    let (wa, wb) = (((1.0 - s) * th).sin() / th.sin(), (s * th).sin() / th.sin());
    std::array::from_fn(|i| wa * a[i] + wb * b[i])
}

/// The angle of the rotation between two quaternions, radians.
fn angle(a: [f64; 4], b: [f64; 4]) -> f64 {
    let (a, b) = (unit(a), unit(b));
    let b = if dot(a, b) < 0.0 { b.map(|x| -x) } else { b };
    let diff = (0..4).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt();
    let sum = (0..4).map(|i| (a[i] + b[i]).powi(2)).sum::<f64>().sqrt();
    4.0 * diff.atan2(sum)
}

/// Compares the file of `report` with its bake's poses at every sample time; returns the keys
/// written and the samples of the document's tracks (two channels each).
fn compare(name: &str, report: &BakeReport) -> (usize, usize) {
    let b = &report.baked;
    let bytes = std::fs::read(&report.files[0]).unwrap();
    let (keys, interval) = read_keys(&bytes);
    let fps = 1.0 / (b.times[1] - b.times[0]);
    assert!(
        (interval * fps - 1.0).abs() < 1e-6,
        "{name}: interval {interval}"
    );
    let g = gltf::Gltf::from_slice(&bytes).unwrap();
    let nodes: Vec<gltf::Node> = g.nodes().collect();
    let doc = b.to_document();
    let samples: usize = doc.animations[0]
        .tracks
        .iter()
        .map(|t| 2 * t.translations.len())
        .sum();
    let mut written = 0;
    let (mut worst_t, mut worst_r) = (0.0_f64, 0.0_f64);
    for (i, body) in b.bodies.iter().enumerate() {
        assert_eq!(nodes[i].name(), Some(body.name.as_str()), "{name}");
        let Some(((tt, tv), (rt, rv))) = keys.get(&i) else {
            assert!(
                body.fixed,
                "{name}: {} moves but has no channels",
                body.name
            );
            continue;
        };
        assert!(!body.fixed, "{name}: {} is fixed", body.name);
        written += tt.len() + rt.len();
        for (k, pose) in body.poses.iter().enumerate() {
            // The file's times are f32.
            let t = f64::from(b.times[k] as f32);
            let (i0, i1, s) = between(tt, t);
            let p = lerp(tv[i0], tv[i1], s);
            let want = pose.position.to_array();
            let d = (0..3).map(|j| (p[j] - want[j]).powi(2)).sum::<f64>().sqrt();
            // Plus the rounding of the bake's position to f32.
            let slack = want.iter().fold(0.0_f64, |m, x| m.max(x.abs())) * 1e-7;
            assert!(
                d <= f64::from(TRANSLATION_TOLERANCE) + slack,
                "{name}: {} at {t} s is {d} m from the bake's position",
                body.name
            );
            let (i0, i1, s) = between(rt, t);
            let want = pose.rotation.normalize().to_array();
            for (how, q) in [
                ("slerp", slerp(rv[i0], rv[i1], s)),
                ("blend", lerp(rv[i0], rv[i1], s)),
            ] {
                let a = angle(q, want);
                assert!(
                    a <= f64::from(ROTATION_TOLERANCE) * (1.0 + 1e-4),
                    "{name}: {} at {t} s is {a} rad ({how}) from the bake's rotation",
                    body.name
                );
                worst_r = worst_r.max(a);
            }
            worst_t = worst_t.max(d);
        }
    }
    println!(
        "{name}: {written} keys for the {samples} samples of the tracks ({:.0} %), {} bytes; \
         largest errors {:.4} mm, {:.4}°",
        100.0 * written as f64 / samples as f64,
        bytes.len(),
        worst_t * 1e3,
        worst_r.to_degrees()
    );
    (written, samples)
}

#[test]
fn the_default_window_reads_back_within_the_tolerances() {
    let scene = LoadedScene::open("window").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let report = bake::bake(&scene, &Overrides::default(), dir.path(), |_| {}).unwrap();
    let (written, samples) = compare("window", &report);
    assert!(written < samples, "{written} {samples}");
}

#[test]
fn the_brick_wall_reads_back_within_the_tolerances() {
    // Bricks that stand on the ground from the start, are blown down and come to rest.
    let scene = LoadedScene::open("brick-wall").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let report = bake::bake(&scene, &Overrides::default(), dir.path(), |_| {}).unwrap();
    let (written, samples) = compare("brick-wall", &report);
    assert!(written < samples, "{written} {samples}");
}

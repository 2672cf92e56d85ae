//! `bake fracture` end to end: the JSON schema, byte-identical reruns, and refusals (exit 2,
//! one line, nothing written).

use std::path::Path;
use std::process::{Command, Output};

fn bake(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bake"))
        .arg("fracture")
        .args(args)
        .output()
        .expect("bake runs")
}

fn json_of(dir: &Path, extra: &[&str]) -> (Vec<u8>, serde_json::Value) {
    let path = dir.join("p.json");
    let mut args = vec!["--json", path.to_str().unwrap(), "--grid", "512"];
    args.extend_from_slice(extra);
    let out = bake(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&path).unwrap();
    let v = serde_json::from_slice(&bytes).expect("valid JSON");
    (bytes, v)
}

fn xy(v: &serde_json::Value) -> (f64, f64) {
    let a = v.as_array().expect("a point is [x, y]");
    assert_eq!(a.len(), 2);
    (a[0].as_f64().unwrap(), a[1].as_f64().unwrap())
}

#[test]
fn json_has_the_documented_schema() {
    let dir = tempfile::tempdir().unwrap();
    let (_, v) = json_of(
        dir.path(),
        &[
            "--width",
            "1.5",
            "--height",
            "0.75",
            "--crack-length",
            "0.05",
        ],
    );
    let outline: Vec<(f64, f64)> = v["outline"].as_array().unwrap().iter().map(xy).collect();
    assert_eq!(outline, [(0.0, 0.0), (1.5, 0.0), (1.5, 0.75), (0.0, 0.75)]);
    let fragments = v["fragments"].as_array().unwrap();
    assert!(fragments.len() > 3);
    let mut total = 0.0;
    for f in fragments {
        let poly: Vec<(f64, f64)> = f["polygon"].as_array().unwrap().iter().map(xy).collect();
        let area = f["area"].as_f64().unwrap();
        total += area;
        let tris = f["triangles"].as_array().unwrap();
        assert_eq!(
            tris.len(),
            poly.len() - 2,
            "a simple polygon has n − 2 triangles"
        );
        let mut tri_area = 0.0;
        for t in tris {
            let idx: Vec<usize> = t
                .as_array()
                .unwrap()
                .iter()
                .map(|i| i.as_u64().unwrap() as usize)
                .collect();
            assert_eq!(idx.len(), 3);
            let [a, b, c] = [poly[idx[0]], poly[idx[1]], poly[idx[2]]];
            tri_area += 0.5 * ((b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0));
        }
        assert!(
            (tri_area - area).abs() < 1e-9 * area.max(1e-9),
            "{tri_area} vs {area}"
        );
    }
    assert!((total - 1.125).abs() < 1e-9, "{total}");
    let cracks = v["cracks"].as_array().unwrap();
    for c in cracks {
        let ends = c.as_array().unwrap();
        assert_eq!(ends.len(), 2);
        xy(&ends[0]);
        xy(&ends[1]);
    }
    let stats = &v["stats"];
    assert_eq!(
        stats["fragments"].as_u64().unwrap() as usize,
        fragments.len()
    );
    assert_eq!(stats["edges"].as_u64().unwrap() as usize, cracks.len());
    assert!(stats["rounds"].as_u64().unwrap() > 0);
}

#[test]
fn reruns_are_byte_identical_and_seeds_differ() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "--crack-length",
        "0.04",
        "--angle-variation",
        "20",
        "--wiggle-prob",
        "0.3",
        "--wiggle-angle",
        "15",
    ];
    let (a, _) = json_of(dir.path(), &args);
    let (b, _) = json_of(dir.path(), &args);
    assert!(a == b, "two runs with the same arguments differ");
    let mut other = args.to_vec();
    other.extend_from_slice(&["--seed", "2"]);
    let (c, _) = json_of(dir.path(), &other);
    assert!(a != c, "a different seed gave the same pattern");
}

#[test]
fn png_and_svg_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("p.png");
    let svg = dir.path().join("p.svg");
    let out = bake(&[
        "--grid",
        "512",
        "--crack-length",
        "0.05",
        "--png",
        png.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert!(text.contains("<polygon"));
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "no temporary files left: {names:?}");
}

#[test]
fn without_outputs_a_summary_goes_to_stdout() {
    let out = bake(&["--grid", "256", "--crack-length", "0.08"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(text.contains("fragments"), "{text}");
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let cases: &[&[&str]] = &[
        &["--width", "NaN"],
        &["--width", "0"],
        &["--height", "-1"],
        &["--crack-length", "nan"],
        &["--crack-length", "-0.01"],
        &["--crack-length", "0"],
        &["--branch-angle", "0"],
        &["--branch-angle", "180"],
        &["--branch-angle", "NaN"],
        &["--angle-variation", "-5"],
        &["--angle-variation", "181"],
        &["--wiggle-angle", "200"],
        &["--wiggle-prob", "1.5"],
        &["--wiggle-prob", "-0.1"],
        &["--grid", "15"],
        &["--grid", "65537"],
        &["--grid", "abc"],
        &["--origin", "2,0.5"],
        &["--origin", "0,0.5"],
        &["--origin", "0.5"],
        &["--origin", "x,y"],
        &["--direction", "400"],
        &["--direction", "inf"],
        &["--fork", "lifo"],
        &["--seed", "-1"],
    ];
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("out.json");
    let png = dir.path().join("out.png");
    for case in cases {
        let mut args = case.to_vec();
        args.extend_from_slice(&[
            "--json",
            json.to_str().unwrap(),
            "--png",
            png.to_str().unwrap(),
        ]);
        let out = bake(&args);
        assert_eq!(out.status.code(), Some(2), "{case:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(err.lines().count(), 1, "{case:?}: {err}");
        assert!(
            err.contains(case[0]),
            "{case:?}: message does not name the argument: {err}"
        );
        let left = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(left, 0, "{case:?} left files behind");
    }
}

#[test]
fn an_unwritable_second_file_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("ok.json");
    let png = dir.path().join("missing-dir").join("p.png");
    let out = bake(&[
        "--grid",
        "256",
        "--crack-length",
        "0.08",
        "--json",
        json.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8(out.stderr)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with("fracture: grown"))
            .count(),
        1
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "the JSON was written although the PNG failed"
    );
}

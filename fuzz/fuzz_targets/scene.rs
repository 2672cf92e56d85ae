//! Scene files: TOML text, raw or generated from structured input, through the parser and
//! `LoadedScene::check`. Every refusal must be a one-line `SceneError`, never a panic.
#![no_main]

mod common;

use std::fmt::Write as _;
use std::path::Path;

use arbitrary::{Arbitrary, Unstructured};
use bake::scene::LoadedScene;
use common::Num;
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
enum Name {
    Plain,
    Any(String),
}

#[derive(Arbitrary, Debug)]
enum Explosive {
    Named(u8),
    AnyName(String),
    Factor(Num),
}

#[derive(Arbitrary, Debug)]
struct Charge {
    position: Option<[Num; 3]>,
    mass: Option<Num>,
    explosive: Option<Explosive>,
    burst: Option<u8>,
    detonation_time: Option<Num>,
}

#[derive(Arbitrary, Debug)]
enum Shape {
    Box([Num; 3]),
    Pane(Num, Num, Num),
    Gltf(String, Option<Num>),
    Unknown(String),
}

#[derive(Arbitrary, Debug)]
enum Fracture {
    None,
    Coupled {
        angles: [Option<Num>; 4],
        crack_scale: Option<Num>,
        steering: Option<Num>,
        spacing: Option<String>,
        arrest: Option<bool>,
    },
    Manual {
        crack_length: Option<Num>,
        angles: [Option<Num>; 4],
        origin: Option<[Num; 2]>,
    },
    Mode(String),
}

#[derive(Arbitrary, Debug)]
struct Array {
    count: [i64; 2],
    spacing: [Num; 2],
    running_bond: Option<bool>,
}

#[derive(Arbitrary, Debug)]
struct Object {
    name: u8,
    shape: Shape,
    position: Option<[Num; 3]>,
    rotation_deg: Option<[Num; 3]>,
    material: Option<String>,
    density: Option<Num>,
    fixed: Option<bool>,
    fracture: Option<Fracture>,
    array: Option<Array>,
}

#[derive(Arbitrary, Debug)]
struct Simulation {
    dt: Option<Num>,
    ballistic_dt: Option<Num>,
    contact_dt: Option<Num>,
    contacts: Option<Contacts>,
    duration: Option<Num>,
    gravity: Option<[Num; 3]>,
    air_density: Option<Num>,
    damping: Option<Num>,
    occlusion: Option<bool>,
    seed: Option<i64>,
}

#[derive(Arbitrary, Debug)]
enum Contacts {
    Named(u8),
    Any(String),
}

#[derive(Arbitrary, Debug)]
struct Ground {
    height: Option<Num>,
    friction: Option<Num>,
    restitution: Option<Num>,
}

#[derive(Arbitrary, Debug)]
struct Scene {
    name: Option<Name>,
    charges: Vec<Charge>,
    objects: Vec<Object>,
    simulation: Option<Simulation>,
    ground: Option<Ground>,
    fps: Option<Num>,
    pattern_png: Option<bool>,
    unknown_field: Option<String>,
}

/// A TOML float: `nan`, `inf` and `-inf` are TOML too.
fn float(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:?}")
    }
}

/// A TOML basic string.
fn string(s: &str) -> String {
    let mut out = String::from('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn array(v: &[Num]) -> String {
    let items: Vec<String> = v.iter().map(|n| float(n.get())).collect();
    format!("[{}]", items.join(", "))
}

fn field(out: &mut String, key: &str, value: Option<String>) {
    if let Some(v) = value {
        let _ = writeln!(out, "{key} = {v}");
    }
}

const EXPLOSIVES: [&str; 9] = [
    "tnt",
    "c4",
    "comp-b",
    "petn",
    "pentolite",
    "h6",
    "tritonal",
    "anfo",
    "TNT",
];
const BURSTS: [&str; 3] = ["free-air", "surface", "sideways"];
const CONTACTS: [&str; 4] = ["full", "ground", "none", "Full"];
const ANGLES: [&str; 4] = [
    "branch_angle_deg",
    "angle_variation_deg",
    "wiggle_probability",
    "wiggle_angle_deg",
];

fn angles(out: &mut String, a: &[Option<Num>; 4]) {
    for (k, v) in ANGLES.iter().zip(a) {
        field(out, k, v.map(|n| float(n.get())));
    }
}

fn render(s: &Scene) -> String {
    let mut t = String::new();
    match &s.name {
        Some(Name::Plain) => t.push_str("name = \"fuzz\"\n"),
        Some(Name::Any(n)) => field(&mut t, "name", Some(string(n))),
        None => {}
    }
    field(&mut t, "frobnicate", s.unknown_field.as_deref().map(string));
    for c in &s.charges {
        t.push_str("[[charges]]\n");
        field(&mut t, "position", c.position.map(|p| array(&p)));
        field(&mut t, "mass", c.mass.map(|m| float(m.get())));
        field(
            &mut t,
            "explosive",
            c.explosive.as_ref().map(|e| match e {
                Explosive::Named(k) => string(EXPLOSIVES[usize::from(*k) % EXPLOSIVES.len()]),
                Explosive::AnyName(n) => string(n),
                Explosive::Factor(f) => float(f.get()),
            }),
        );
        field(
            &mut t,
            "burst",
            c.burst
                .map(|b| string(BURSTS[usize::from(b) % BURSTS.len()])),
        );
        field(
            &mut t,
            "detonation_time",
            c.detonation_time.map(|n| float(n.get())),
        );
    }
    for o in &s.objects {
        t.push_str("[[objects]]\n");
        let _ = writeln!(t, "name = \"o{}\"", o.name % 8);
        field(&mut t, "position", o.position.map(|p| array(&p)));
        field(&mut t, "rotation_deg", o.rotation_deg.map(|p| array(&p)));
        field(&mut t, "material", o.material.as_deref().map(string));
        field(&mut t, "density", o.density.map(|d| float(d.get())));
        field(&mut t, "static", o.fixed.map(|b| b.to_string()));
        let shape = match &o.shape {
            Shape::Box(size) => format!("{{ kind = \"box\", size = {} }}", array(size)),
            Shape::Pane(w, h, th) => format!(
                "{{ kind = \"pane\", width = {}, height = {}, thickness = {} }}",
                float(w.get()),
                float(h.get()),
                float(th.get())
            ),
            Shape::Gltf(path, scale) => match scale {
                Some(k) => format!(
                    "{{ kind = \"gltf\", path = {}, scale = {} }}",
                    string(path),
                    float(k.get())
                ),
                None => format!("{{ kind = \"gltf\", path = {} }}", string(path)),
            },
            Shape::Unknown(kind) => format!("{{ kind = {} }}", string(kind)),
        };
        let _ = writeln!(t, "shape = {shape}");
        if let Some(a) = &o.array {
            let _ = writeln!(
                t,
                "array = {{ count = [{}, {}], spacing = {}{} }}",
                a.count[0],
                a.count[1],
                array(&a.spacing),
                a.running_bond
                    .map(|b| format!(", running_bond = {b}"))
                    .unwrap_or_default()
            );
        }
        if let Some(f) = &o.fracture {
            t.push_str("[objects.fracture]\n");
            match f {
                Fracture::None => t.push_str("mode = \"none\"\n"),
                Fracture::Coupled {
                    angles: a,
                    crack_scale,
                    steering,
                    spacing,
                    arrest,
                } => {
                    t.push_str("mode = \"coupled\"\n");
                    angles(&mut t, a);
                    field(&mut t, "crack_scale", crack_scale.map(|n| float(n.get())));
                    field(&mut t, "steering", steering.map(|n| float(n.get())));
                    if let Some(sp) = spacing {
                        t.push_str(&format!("spacing = {sp:?}\n"));
                    }
                    if let Some(a) = arrest {
                        t.push_str(&format!("arrest = {a}\n"));
                    }
                }
                Fracture::Manual {
                    crack_length,
                    angles: a,
                    origin,
                } => {
                    t.push_str("mode = \"manual\"\n");
                    field(&mut t, "crack_length", crack_length.map(|n| float(n.get())));
                    angles(&mut t, a);
                    field(&mut t, "origin", origin.map(|p| array(&p)));
                }
                Fracture::Mode(m) => field(&mut t, "mode", Some(string(m))),
            }
        }
    }
    if let Some(sim) = &s.simulation {
        t.push_str("[simulation]\n");
        field(&mut t, "dt", sim.dt.map(|n| float(n.get())));
        field(
            &mut t,
            "ballistic_dt",
            sim.ballistic_dt.map(|n| float(n.get())),
        );
        field(&mut t, "contact_dt", sim.contact_dt.map(|n| float(n.get())));
        field(
            &mut t,
            "contacts",
            sim.contacts.as_ref().map(|c| match c {
                Contacts::Named(k) => string(CONTACTS[usize::from(*k) % CONTACTS.len()]),
                Contacts::Any(n) => string(n),
            }),
        );
        field(&mut t, "duration", sim.duration.map(|n| float(n.get())));
        field(&mut t, "gravity", sim.gravity.map(|p| array(&p)));
        field(
            &mut t,
            "air_density",
            sim.air_density.map(|n| float(n.get())),
        );
        field(&mut t, "damping", sim.damping.map(|n| float(n.get())));
        field(&mut t, "occlusion", sim.occlusion.map(|b| b.to_string()));
        field(&mut t, "seed", sim.seed.map(|n| n.to_string()));
    }
    if let Some(g) = &s.ground {
        t.push_str("[ground]\n");
        field(&mut t, "height", g.height.map(|n| float(n.get())));
        field(&mut t, "friction", g.friction.map(|n| float(n.get())));
        field(&mut t, "restitution", g.restitution.map(|n| float(n.get())));
    }
    if s.fps.is_some() || s.pattern_png.is_some() {
        t.push_str("[output]\n");
        field(&mut t, "fps", s.fps.map(|n| float(n.get())));
        field(&mut t, "pattern_png", s.pattern_png.map(|b| b.to_string()));
    }
    t
}

fn run(text: &str) {
    match LoadedScene::from_toml(text, "fuzz.toml", Path::new(".")) {
        Ok(loaded) => {
            // A scene that loaded is valid, and stays valid when checked again.
            loaded.check().expect("a loaded scene passes its own check");
        }
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with("fuzz.toml: ") && !message.contains('\n'),
                "a scene error is one line naming the file: {message:?}"
            );
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    if mode & 1 == 0 {
        // Raw text: the parser on whatever the fuzzer makes of the seed scenes.
        if let Ok(text) = std::str::from_utf8(rest) {
            run(text);
        }
    } else if let Ok(scene) = Scene::arbitrary_take_rest(Unstructured::new(rest)) {
        // Well-formed TOML with every field of the format, any values: the validation.
        run(&render(&scene));
    }
});

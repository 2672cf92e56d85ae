//! The `bake` command line: `bake::cli::main_with_args` on any argument list (known flags,
//! subcommands and scene names mixed with arbitrary text and non-UTF-8 bytes). Every bad
//! argument must end with exit status 2 and a message, never a panic.
//!
//! Sandbox: the process works in a temporary directory of its own, arguments that could name a
//! path outside it (containing `/`, `\` or `..`) are dropped, and everything the run writes is
//! deleted after it, so the target can write nothing outside that directory. Run it with
//! `-close_fd_mask=3`: `--help` and the error messages go to stdout and stderr.
//!
//! Work limits (not validity limits): a bake of a built-in scene (seconds each), a
//! `--duration` above 0.05 s, and a `bake fracture` with more than 1024 grid cells or a pane
//! more than 40 crack lengths across are skipped after parsing; their argument checks are the
//! same code paths as the cheap ones.
#![no_main]

mod common;

use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::OnceLock;

use arbitrary::Arbitrary;
use bake::cli::{Cli, Command, main_with_args};
use blast_core::glam::DVec3;
use blast_core::mesh::Mesh;
use clap::Parser;
use common::{Num, base64};
use libfuzzer_sys::fuzz_target;

const WORDS: &[&str] = &[
    "fracture",
    "curves",
    "reflect",
    "help",
    "--out",
    "--scene",
    "--list-scenes",
    "--seed",
    "--fps",
    "--duration",
    "--quiet",
    "--timings",
    "--frames",
    "--view",
    "--help",
    "-h",
    "--version",
    "-V",
    "--width",
    "--height",
    "--grid",
    "--crack-length",
    "--branch-angle",
    "--angle-variation",
    "--wiggle-prob",
    "--wiggle-angle",
    "--origin",
    "--direction",
    "--fork",
    "--json",
    "--png",
    "--svg",
    "--z",
    "--burst",
    "--ps",
    "--angle",
    "--load",
    "--tnt",
    "--standoff",
    "--charge-at",
    "--thickness",
    "--steering",
    "--spacing",
    "--arrest",
    "--contacts",
    "blast",
    "local",
    "uniform",
    "on",
    "off",
    "griffith",
    "full",
    "ground",
    "none",
    "tiny.toml",
    "mesh.toml",
    "bad.toml",
    "missing.toml",
    "window",
    "brick-wall",
    "fifo",
    "random",
    "front",
    "side",
    "back",
    "perspective",
    "free-air",
    "surface",
    "out",
    "p.json",
    "p.png",
    "p.svg",
    "0.01",
    "1",
    "64",
    "0.5,0.5",
    "--",
    "-",
    "",
];

#[derive(Arbitrary, Debug)]
enum Token {
    Word(u8),
    Number(Num),
    Text(String),
    Bytes(Vec<u8>),
}

/// The files the sandbox starts with (kept between runs): two small valid scenes, one with a
/// glTF mesh, and an invalid one.
const TINY: &str = r#"name = "tiny"
[[charges]]
position = [0.0, 0.5, 2.0]
mass = 1.0
[[objects]]
name = "pane"
shape = { kind = "pane", width = 0.3, height = 0.2, thickness = 0.006 }
position = [0.0, 0.5, 0.0]
fracture = { mode = "manual", crack_length = 0.05 }
[[objects]]
name = "brick"
shape = { kind = "box", size = [0.2, 0.1, 0.1] }
position = [0.4, 0.5, 0.0]
[simulation]
duration = 0.02
ballistic_dt = 0.005
"#;
const MESH: &str = r#"name = "mesh"
[[charges]]
position = [0.0, 0.0, 2.0]
mass = 0.5
[[objects]]
name = "cube"
shape = { kind = "gltf", path = "cube.gltf", scale = 0.5 }
[simulation]
duration = 0.02
ballistic_dt = 0.005
"#;
const BAD: &str = "name = \"../escape\"\n[[charges]]\nposition = [0, 0, 1]\nmass = -1\n";
const KEEP: &[&str] = &["tiny.toml", "mesh.toml", "bad.toml", "cube.gltf"];

/// A closed cube as a `.gltf` file with its buffer in a `data:` URI.
fn cube_gltf() -> String {
    let cube = Mesh::cuboid(DVec3::splat(0.2)).expect("a cube");
    let mut bin = Vec::new();
    for v in cube.vertices() {
        for x in v.to_array() {
            bin.extend_from_slice(&(x as f32).to_le_bytes());
        }
    }
    let p = bin.len();
    for t in cube.triangles() {
        for &i in t {
            bin.extend_from_slice(&(i as u16).to_le_bytes());
        }
    }
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{}"}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{p}}},{{"buffer":0,"byteOffset":{p},"byteLength":{}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{},"type":"VEC3","min":[-0.1,-0.1,-0.1],"max":[0.1,0.1,0.1]}},
{{"bufferView":1,"componentType":5123,"count":{},"type":"SCALAR"}}]}}"#,
        bin.len(),
        base64(&bin),
        bin.len() - p,
        cube.vertices().len(),
        3 * cube.triangles().len()
    )
}

/// Moves the process into its sandbox directory (once) and returns it.
fn sandbox() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = tempfile::Builder::new()
            .prefix("bake-fuzz-cli-")
            .tempdir()
            .expect("a temporary directory")
            .keep();
        std::env::set_current_dir(&dir).expect("into the sandbox");
        for (name, text) in [
            ("tiny.toml", TINY.to_string()),
            ("mesh.toml", MESH.into()),
            ("bad.toml", BAD.into()),
            ("cube.gltf", cube_gltf()),
        ] {
            std::fs::write(dir.join(name), text).expect("a sandbox file");
        }
        dir
    })
}

/// Deletes whatever the last run wrote into the sandbox.
fn clean(dir: &PathBuf) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        if KEEP.iter().any(|k| name == *k) {
            continue;
        }
        let path = e.path();
        let _ = if path.is_dir() {
            std::fs::remove_dir_all(&path)
        } else {
            std::fs::remove_file(&path)
        };
    }
}

/// Whether this argument list would run for more than a few milliseconds.
fn expensive(args: &[OsString]) -> bool {
    let Ok(cli) = Cli::try_parse_from(args) else {
        return false;
    };
    let num = |s: &str| s.trim().parse::<f64>().ok();
    match cli.command {
        None => {
            let b = &cli.bake;
            !b.list_scenes
                && (bake::scene::built_in_source(&b.scene).is_some()
                    || b.duration.is_some_and(|d| d > 0.05))
        }
        Some(Command::Fracture(f)) => {
            let grid = f.grid.trim().parse::<u32>().unwrap_or(0);
            let size = num(&f.width)
                .unwrap_or(0.0)
                .max(num(&f.height).unwrap_or(0.0));
            let a = num(&f.crack_length).unwrap_or(f64::INFINITY);
            grid > 1024 || !(size / a <= 40.0)
        }
        Some(_) => false,
    }
}

fuzz_target!(|tokens: Vec<Token>| {
    let dir = sandbox();
    let mut args: Vec<OsString> = vec!["bake".into()];
    for t in tokens.iter().take(24) {
        let a: OsString = match t {
            Token::Word(k) => WORDS[usize::from(*k) % WORDS.len()].into(),
            Token::Number(n) => n.get().to_string().into(),
            Token::Text(s) => s.into(),
            Token::Bytes(b) => OsString::from_vec(b.clone()),
        };
        let bytes = a.as_encoded_bytes();
        let escapes =
            bytes.contains(&b'/') || bytes.contains(&b'\\') || bytes.windows(2).any(|w| w == b"..");
        if !escapes {
            args.push(a);
        }
    }
    if expensive(&args) {
        return;
    }
    let code = main_with_args(args.clone(), &mut std::io::sink());
    assert!(
        code == ExitCode::SUCCESS || code == ExitCode::from(2),
        "exit status 0 or 2: {code:?} for {args:?}"
    );
    clean(dir);
});

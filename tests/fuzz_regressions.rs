//! Every input the fuzz targets in `fuzz/` crashed or hung on, replayed exactly: each must
//! now be refused with a typed error that names the problem (the project's rule: bad input
//! never panics). The file names say what broke; `fuzz/README.md` says how they were found.
//!
//! The glTF inputs are the bytes the `gltf` fuzz target handed to
//! `bake::mesh_io::load_gltf_slice` (in `tests/fuzz_inputs/`). Without the checks in
//! `mesh_io`, the `gltf` crate panics on them: integer overflow (in debug builds, such as
//! these tests) or an out-of-range index (in every build).

use std::path::Path;
use std::time::Instant;

use bake::BakeError;
use bake::mesh_io::load_gltf_slice;
use blast_core::BlastError;
use blast_core::body::Pose;
use blast_core::curves::{Burst, Charge};
use blast_core::glam::{DQuat, DVec3};
use blast_core::loading::{
    BlastLoader, BodyShape, LoadingModel, LoadingParams, MIN_FRONT_STEP, PulseShape,
};
use blast_core::mesh::{MassProperties, Mesh};
use blast_core::panel::PanelGranularity;

/// The one-line message of a refused mesh file, which must name the file.
fn mesh_error(bytes: &[u8]) -> String {
    match load_gltf_slice(bytes, Path::new("fuzz.glb"), 1.0) {
        Err(e @ BakeError::MeshFile { .. }) => {
            let message = e.to_string();
            assert!(message.starts_with("fuzz.glb: "), "{message}");
            assert!(!message.contains('\n'), "{message}");
            message
        }
        other => panic!("expected a mesh-file error, got {other:?}"),
    }
}

/// An accessor with `"count": 0`: `gltf` computed `count - 1` and overflowed.
#[test]
fn gltf_accessor_with_count_zero_is_refused() {
    let bytes = include_bytes!("fuzz_inputs/gltf-accessor-count-zero.gltf");
    let e = mesh_error(bytes);
    assert!(
        e.contains("POSITION accessor 0") && e.contains("count is 0"),
        "{e}"
    );
}

/// A GLB whose header gives a total length of 0: `gltf` subtracted the 12-byte header from it
/// and overflowed.
#[test]
fn glb_length_below_its_header_is_refused() {
    let bytes = include_bytes!("fuzz_inputs/glb-length-below-header.glb");
    let e = mesh_error(bytes);
    assert!(e.contains("file length of 0 bytes"), "{e}");
}

/// A GLB whose `accessors` key is misspelt, so POSITION names an accessor that does not
/// exist: `gltf`'s own validation indexed the accessor list with it and panicked.
#[test]
fn glb_position_naming_a_missing_accessor_is_refused() {
    let bytes = include_bytes!("fuzz_inputs/glb-position-accessor-missing.glb");
    let e = mesh_error(bytes);
    assert!(e.contains("POSITION accessor 0 does not exist"), "{e}");
}

/// A relative buffer URI whose `%BA` percent-decodes to a byte that is not UTF-8: `gltf`
/// unwrapped the decoding and panicked.
#[test]
fn gltf_buffer_uri_decoding_to_invalid_utf8_is_refused() {
    let bytes = include_bytes!("fuzz_inputs/gltf-buffer-uri-invalid-utf8.gltf");
    let e = mesh_error(bytes);
    assert!(e.contains("buffer 0") && e.contains("invalid UTF-8"), "{e}");
}

/// The cube the fuzz seeds start from still loads, through the same checks, as a closed mesh.
#[test]
fn a_valid_glb_still_loads() {
    let cube = Mesh::cuboid(DVec3::splat(0.2)).unwrap();
    let mut bin = Vec::new();
    for v in cube.vertices() {
        for x in v.to_array() {
            bin.extend_from_slice(&(x as f32).to_le_bytes());
        }
    }
    let p = bin.len();
    for &i in cube.triangles().iter().flatten() {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"buffers":[{{"byteLength":{}}}],
"bufferViews":[{{"buffer":0,"byteLength":{p}}},{{"buffer":0,"byteOffset":{p},"byteLength":{}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":8,"type":"VEC3","min":[-0.1,-0.1,-0.1],"max":[0.1,0.1,0.1]}},
{{"bufferView":1,"componentType":5125,"count":36,"type":"SCALAR"}}]}}"#,
        bin.len(),
        bin.len() - p
    );
    let mut json = json.into_bytes();
    while json.len() % 4 != 0 {
        json.push(b' ');
    }
    let total = (12 + 8 + json.len() + 8 + bin.len()) as u32;
    let mut glb = b"glTF".to_vec();
    for word in [2, total, json.len() as u32, 0x4E4F_534A] {
        glb.extend_from_slice(&word.to_le_bytes());
    }
    glb.extend_from_slice(&json);
    for word in [bin.len() as u32, 0x004E_4942] {
        glb.extend_from_slice(&word.to_le_bytes());
    }
    glb.extend_from_slice(&bin);
    let tri = load_gltf_slice(&glb, Path::new("cube.glb"), 2.0).unwrap();
    let mesh = Mesh::new(tri.positions, tri.triangles).unwrap();
    let m = MassProperties::from_mesh(&mesh, 1000.0).unwrap();
    // A 0.4 m cube of 1000 kg/m³, to f32 precision.
    assert!((m.mass - 64.0).abs() < 1e-4, "{}", m.mass);
}

/// The `loader` target's hang: `max_front_step` = the smallest positive `f64` (which `> 0`
/// accepted) made the front's sub-steps underflow, so a 197 s step never ended. The exact
/// input, up to the step that hung.
#[test]
fn loader_front_step_too_small_to_advance_is_refused() {
    let charge = Charge {
        position: DVec3::ZERO,
        tnt_mass: 182.34,
        burst: Burst::Surface,
    };
    let mut params = LoadingParams::DEFAULT;
    params.model = LoadingModel::QuasiStatic;
    params.pulse_shape = PulseShape::Friedlander {
        negative_phase: false,
    };
    params.drag_coefficient = 720.062266;
    params.shadow_factor = 0.0;
    params.max_front_step = f64::MIN_POSITIVE;
    match BlastLoader::new(charge, params) {
        Err(BlastError::InvalidParameter {
            parameter, value, ..
        }) => {
            assert_eq!(parameter, "max_front_step");
            assert_eq!(value, f64::MIN_POSITIVE);
        }
        other => panic!("expected max_front_step to be refused, got {other:?}"),
    }
    let e = BlastLoader::new(charge, params).unwrap_err().to_string();
    assert!(e.contains("max_front_step") && e.contains(">= 1e-3"), "{e}");
}

/// The smallest accepted `max_front_step` with a very long step (11 days) still finishes, and
/// quickly: about `ln(t_1 / t_0) / MIN_FRONT_STEP` ≈ 21 000 sub-steps once the front has slowed
/// to the speed of sound (the longest finite step takes about 700 000).
#[test]
fn loader_smallest_front_step_finishes_a_long_step() {
    let charge = Charge::new(DVec3::ZERO, 182.34, Burst::Surface).unwrap();
    let mut params = LoadingParams::DEFAULT;
    params.max_front_step = MIN_FRONT_STEP;
    let mut loader = BlastLoader::new(charge, params).unwrap();
    let mesh = Mesh::cuboid(DVec3::splat(0.5)).unwrap();
    let shape = BodyShape::from_mesh(&mesh, DVec3::ZERO, PanelGranularity::MERGE_COPLANAR).unwrap();
    let pose = Pose::new(DVec3::new(0.0, 0.0, 10.0), DQuat::IDENTITY);
    let body = loader.add_body(shape, &pose).unwrap();
    let started = Instant::now();
    let mut loads = Vec::new();
    loader.step(1e6, |_| pose, &mut loads).unwrap();
    let seconds = started.elapsed().as_secs_f64();
    println!("a step of 1e6 s at max_front_step = {MIN_FRONT_STEP}: {seconds:.3} s");
    assert!(seconds < 30.0, "{seconds} s");
    assert_eq!(loads.len(), 1);
    assert_eq!(loads[0].0, body);
    assert!(loads[0].1.impulse.z > 0.0, "{:?}", loads[0].1);
}

/// The `loader` target's crash: after a step that loaded a body, the body was removed and a
/// step with an invalid `dt` (−0.21 s) returned its error before clearing `out`, which still
/// held the removed body's load (the docs promise that `out` is cleared). The exact input.
#[test]
fn loader_step_with_invalid_dt_clears_the_previous_loads() {
    let charge = Charge {
        position: DVec3::new(92e-6, 0.0, 1.0),
        tnt_mass: 854.336492,
        burst: Burst::FreeAir,
    };
    let mut params = LoadingParams::DEFAULT;
    params.model = LoadingModel::QuasiStatic;
    params.pulse_shape = PulseShape::TriangularPeriod;
    params.clearing = false;
    params.drag_coefficient = 0.0;
    params.shadow_factor = 0.0;
    params.max_front_step = f64::MAX;
    let mut loader = BlastLoader::new(charge, params).unwrap();
    let mesh = Mesh::cuboid(DVec3::splat(156.77)).unwrap();
    let com = DVec3::new(156.77, f64::MAX, 120.31);
    let mut shape =
        BodyShape::from_mesh(&mesh, com, PanelGranularity::Subdivide { max_area: 156.77 }).unwrap();
    shape.front_half_size = Some(0.0);
    let pose = Pose::new(
        DVec3::new(17.92, 27.95, 236.44),
        DQuat::from_xyzw(f64::EPSILON, -53.66, -48.65, 156.77),
    );
    let body = loader.add_body(shape, &pose).unwrap();
    let moved = Pose::new(
        DVec3::new(156.77, 156.77, 158.05),
        DQuat::from_xyzw(156.77, 0.61, 0.0, f64::EPSILON),
    );
    let mut loads = Vec::new();
    loader.step(156.77, |_| moved, &mut loads).unwrap();
    assert_eq!(
        loads.first().map(|l| l.0),
        Some(body),
        "the body was loaded"
    );
    loader.remove_body(body).unwrap();
    let e = loader.step(-0.21, |_| moved, &mut loads).unwrap_err();
    assert!(
        matches!(
            e,
            BlastError::InvalidParameter {
                parameter: "dt_s",
                ..
            }
        ),
        "{e}"
    );
    assert!(loads.is_empty(), "stale loads: {loads:?}");
}

/// A crack length of 1e300 m (valid: finite and positive) on a thin triangle: the first
/// stretch of each crack ran some 1e300 m past the grid, the grid split it into at most 2^20
/// pieces of far more than the 240 cells its rasteriser handles, and a cell index ran off the
/// grid. Long stretches are now clipped to the grid first. (Found by the `fracture` target;
/// the three corners and parameters are the ones a random search replayed it with.)
#[test]
fn crack_length_of_many_panes_grows_without_panicking() {
    use fracture::glam::DVec2;
    use fracture::{ForkChoice, FractureParams, Outline, ShatterParams, shatter};
    let cases = [
        (
            [(8.56, 0.0), (0.133646, 0.159839), (0.88, 0.0)],
            ForkChoice::Fifo,
            211,
            9_061_126_709_240_210_848,
            235,
            253,
        ),
        (
            [(125.05, 4.59), (-64.69, 0.0), (0.0, 0.08025)],
            ForkChoice::Random,
            71,
            9_898_841_172_868_672_493,
            294,
            232,
        ),
    ];
    for (corners, fork_choice, grid_resolution, seed, max_edges, max_rounds) in cases {
        let outline = Outline::new(corners.iter().map(|&(x, y)| DVec2::new(x, y)).collect())
            .expect("a simple triangle");
        let params = FractureParams {
            crack_length: 1e300,
            origins: vec![],
            direction_deg: None,
            branch_angle_deg: 1.0,
            angle_variation_deg: 1.0,
            wiggle_probability: 1e-300,
            wiggle_angle_deg: 0.0,
            fork_choice,
            grid_resolution,
            seed,
            max_edges,
            max_rounds,
        };
        let slab = ShatterParams {
            thickness: 1.0,
            density: 1.0,
            uv: None,
        };
        // No fork before the cracks reach the outline: the first round's rays cut the
        // triangle into pieces whose areas add up to the triangle's.
        let shattered = shatter(&outline, &params, &slab).expect("valid parameters");
        let area: f64 = shattered.shards.iter().map(|s| s.fragment.area).sum();
        let expected = outline.area();
        assert!(
            (area - expected).abs() <= 1e-9 * expected,
            "fragments cover {area} m² of {expected} m²"
        );
    }
}

/// The `fracture` target's input `fuzz_inputs/fracture-branch-stopped-twice.bin`, decoded as
/// the target decodes it (`cargo +nightly fuzz fmt fracture <file>` prints it): a
/// 1e300 m × 1e300 m rectangle, crack length 1e300 m, eight origins (one at 2.5e229 m), random
/// forks of 0.01°, a 53-cell grid, at most 18 edges and 45 rounds.
fn branch_stopped_twice_input() -> (
    f64,
    fracture::FractureParams,
    fracture::ShatterParams,
    Vec<fracture::glam::DVec2>,
) {
    use fracture::glam::DVec2;
    use fracture::{ForkChoice, FractureParams, ShatterParams};
    let micro = f64::from(1_869_573_999_i32) * 1e-6;
    let centi = f64::from(3855_i16) / 100.0;
    let origins = vec![
        DVec2::new(centi, centi),
        DVec2::new(centi, micro),
        DVec2::new(micro, micro),
        DVec2::new(2.511_426_325_780_558e229, micro),
        DVec2::new(micro, micro),
        DVec2::new(micro, micro),
        DVec2::new(micro, micro),
        DVec2::new(micro, centi),
    ];
    let params = FractureParams {
        crack_length: 1e300,
        origins: origins.clone(),
        direction_deg: None,
        branch_angle_deg: 0.01,
        angle_variation_deg: 1e-300,
        wiggle_probability: 0.0,
        wiggle_angle_deg: 0.0,
        fork_choice: ForkChoice::Random,
        // 51,967 folded below 257 by the target.
        grid_resolution: 51_967 % 257,
        seed: 574_341_877_437_244_413,
        max_edges: 18,
        max_rounds: 45,
    };
    // Thickness 1e300 and density 1e-300 (the target's specials 61 and 203).
    let slab = ShatterParams {
        thickness: 1e300,
        density: 1e-300,
        uv: None,
    };
    (1e300, params, slab, origins)
}

/// The `fracture` target's crash: `live -= 1` underflowed (in release it wrapped round and
/// growth went on with a wrong count). On a 1e300 m pane the squared length of a crack that
/// ended on another overflowed, so its final length was +∞, which growth took for "still
/// propagating": the next collision stopped the same edge a second time. An outline's
/// coordinates are now at most `MAX_COORDINATE` (1e150 m, where squared lengths stay finite),
/// and the growth keeps whether an edge propagates as a flag of its own, cleared once. The
/// exact input is refused, naming the vertex and the accepted range.
#[test]
fn fracture_branch_stopped_twice_is_refused_as_an_outline_too_large() {
    use fracture::{MAX_COORDINATE, Outline, OutlineError};
    let (side, _, _, _) = branch_stopped_twice_input();
    let e = Outline::rectangle(side, side).expect_err("a 1e300 m pane");
    assert_eq!(
        e,
        OutlineError::TooLarge {
            index: 1,
            value: 1e300
        }
    );
    let message = e.to_string();
    assert!(
        message.contains("vertex 1") && message.contains("1e300") && message.contains("1e150"),
        "{message}"
    );
    assert!(Outline::rectangle(MAX_COORDINATE, MAX_COORDINATE).is_ok());
}

/// The same growth on the largest pane accepted (1e150 m square; the origin beyond it left out):
/// every crack ends once, and the pattern's bookkeeping adds up: each crack's end is of one
/// kind, and growth ended because nothing propagated or at a cap, never with a count that
/// wrapped round.
#[test]
fn fracture_branch_stopped_twice_grows_once_on_the_largest_pane() {
    use fracture::{CrackEnd, MAX_COORDINATE, Outline, shatter};
    let (_, mut params, slab, origins) = branch_stopped_twice_input();
    let outline = Outline::rectangle(MAX_COORDINATE, MAX_COORDINATE).expect("the largest pane");
    params.origins = origins
        .into_iter()
        .filter(|&o| outline.contains(o))
        .collect();
    assert_eq!(params.origins.len(), 7);
    let pattern = fracture::Fracturer::new()
        .grow(&outline, &params)
        .expect("valid parameters");
    let stats = pattern.stats();
    assert!(stats.edges <= params.max_edges, "{stats:?}");
    assert!(stats.rounds <= params.max_rounds, "{stats:?}");
    let mut ends = [0usize; 3];
    for c in pattern.cracks() {
        assert!(c.start.is_finite() && c.end.is_finite(), "{c:?}");
        assert!(c.end_round >= c.born_round, "{c:?}");
        match c.ended {
            CrackEnd::HitCrack(_) | CrackEnd::HitOutline(_) => ends[0] += 1,
            CrackEnd::Forked | CrackEnd::Extended => ends[1] += 1,
            CrackEnd::Capped | CrackEnd::Arrested => ends[2] += 1,
        }
    }
    // Each collision ended exactly one crack; each fork ended one and started two.
    assert_eq!(ends[0], stats.collisions, "{stats:?}");
    assert_eq!(ends[1], stats.forks, "{stats:?}");
    assert_eq!(
        pattern.cracks().len(),
        2 * params.origins.len() + 2 * stats.forks,
        "{stats:?}"
    );
    // Dangling tips only where growth was capped.
    assert!(ends[2] == 0 || stats.capped, "{stats:?}");
    // The whole pipeline refuses or succeeds; it never panics.
    match shatter(&outline, &params, &slab) {
        Ok(s) => assert!(s.shards.iter().all(|p| p.mass.mass.is_finite())),
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
}

/// The `fracture` target's hang (over 10 s under AddressSanitizer,
/// `fuzz_inputs/fracture-crack-length-below-a-cell.bin`): a crack length of `f64::MIN_POSITIVE`
/// (2.2e-308 m, the target's special 49) on a 1 m pane with a 207-cell grid, every edge
/// wiggling each round, up to 3,919 edges. Every crack shared the origin's cell (the lengths
/// were zero to rounding), so each new edge was tested against all the others. A crack length
/// is now at least 1/64 of a grid cell, and the error says so and how to fix it.
#[test]
fn fracture_crack_length_below_a_cell_is_refused() {
    use fracture::{
        ForkChoice, FractureError, FractureParams, Fracturer, MIN_CRACK_PER_CELL, Outline,
        ParamError,
    };
    let outline = Outline::rectangle(1.0, 1.0).expect("a 1 m pane");
    let params = FractureParams {
        crack_length: f64::MIN_POSITIVE,
        origins: vec![],
        direction_deg: None,
        branch_angle_deg: 1.0,
        angle_variation_deg: 1.0,
        wiggle_probability: 1.0,
        wiggle_angle_deg: 1.0,
        fork_choice: ForkChoice::Random,
        // 464 folded below 257 by the target; 28,527 below 4096.
        grid_resolution: 464 % 257,
        seed: 8_068_199_750_928_728_064,
        max_edges: 28_527 % 4096,
        max_rounds: 28_527 % 4096,
    };
    let e = Fracturer::new()
        .grow(&outline, &params)
        .expect_err("a crack length far below a cell");
    let cell = 1.0 / 207.0;
    assert_eq!(
        e,
        FractureError::Param(ParamError::CrackLengthBelowCell {
            crack_length: f64::MIN_POSITIVE,
            cell,
            grid_resolution: 207,
        })
    );
    let message = e.to_string();
    assert!(
        message.contains("crack_length") && message.contains("grid_resolution 207"),
        "{message}"
    );
    assert!(!message.contains('\n'), "{message}");
    // The shortest accepted length grows to its caps (about 0.3 s in a release build; the
    // bound here is for a debug build on a busy machine).
    let shortest = FractureParams {
        crack_length: MIN_CRACK_PER_CELL * cell,
        ..params
    };
    let started = std::time::Instant::now();
    let pattern = Fracturer::new()
        .grow(&outline, &shortest)
        .expect("1/64 of a cell is accepted");
    assert!(pattern.stats().edges <= shortest.max_edges);
    assert!(
        started.elapsed().as_secs_f64() < 60.0,
        "{:?}",
        started.elapsed()
    );
}

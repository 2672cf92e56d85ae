//! A glazing hazard rating from where the glass lands: the test cubicle of the GSA and ISO
//! standards, simulated (`bake hazard`).
//!
//! Blast engineers rate a window by what its glass does in a test: the specimen is mounted in
//! the front wall of a closed reaction structure, a charge goes off outside, and the rating
//! follows from where the fragments land inside. This module builds that test as a scene
//! ([`HazardTest::cubicle`]), simulates it with the bake's own pipeline (the coupled
//! fracture of the pane, the blast loading, rigid-body contacts until everything rests; see
//! [`crate::pipeline`]) and classifies the result ([`rate`]).
//!
//! **This is an estimate from a visual model, not a certified assessment.** The fracture and
//! the flight of the shards are those of an animation tool (a simply supported plate, a
//! Griffith crack length, rigid shards, a rigid frame); a rating for a real building comes from
//! an arena or shock-tube test, or from an engineer with validated software.
//!
//! # The performance conditions
//!
//! After U.S. General Services Administration, *Standard Test Method for Glazing and Window
//! Systems Subject to Dynamic Overpressure Loadings*, GSA-TS01-2003, and the Interagency
//! Security Committee's *ISC Security Design Criteria*:
//!
//! | GSA | ISO 16933 | What the glass does |
//! |-----|-----------|---------------------|
//! | 1   | A, no break | The glazing does not break. |
//! | 2   | B, no hazard | It cracks, and the fragments are retained by the frame. |
//! | 3a  | C, minimal hazard | Fragments enter the space and land on the floor no further than 1 m (3.3 ft) from the window. |
//! | 3b  | D, very low hazard | They land no further than 3 m (10 ft) from the window. |
//! | 4   | E, low hazard | They impact a vertical witness panel 3 m behind the window no higher than 0.6 m (2 ft) above the floor. |
//! | 5   | F, high hazard | They impact the witness panel higher than 0.6 m. |
//!
//! ISO 16933 (*Glass in building — Explosion-resistant security glazing — Test and
//! classification for arena air-blast loading*) rates A to F in the same order, but its own
//! witness-panel height is 0.5 m, not 0.6 m; the report applies the GSA geometry (3 m, 0.6 m)
//! to both ratings, so its ISO letter is the GSA condition's counterpart, not an ISO test.
//!
//! # The cubicle
//!
//! World axes as in every scene (Y up, the pane facing +Z, towards the charge); the glazing
//! plane (the pane's mid-plane) is z = 0 and the room lies at z < 0. Everything but the glass
//! is fixed (`static = true`); contacts are `"full"`, on a `[ground]` floor at y = 0.
//!
//! - **The specimen**: a W × H × T pane of annealed glass (`"glass"`, 2500 kg/m³; default
//!   1.2 m × 1.5 m × 6 mm) with the scene's default coupled fracture, its lower edge (the
//!   sill) [`SILL_HEIGHT_M`] = 0.6 m above the floor, centred across the front wall.
//! - **The frame**: the pane sits in an opening [`EDGE_CLEARANCE_M`] (5 mm) larger than it
//!   on every side, between glazing stops on both faces that overlap its edges by
//!   [`BITE_M`] (10 mm, a common glazing bite) and stand [`STOP_DEPTH_M`] (10 mm) proud of
//!   each face. The stops hold a pane that does not break, and whatever edge shards they catch.
//! - **The front wall**: [`FRONT_WALL_DEPTH_M`] = 0.2 m of concrete, centred on the glazing
//!   plane (z from −0.1 to 0.1 m), round the opening.
//! - **The room**: [`MIN_ROOM_WIDTH_M`] = 3 m wide (at least the pane's width + 1 m),
//!   [`MIN_ROOM_HEIGHT_M`] = 2.7 m high (at least the pane's top + 0.5 m), closed by two side
//!   walls, a ceiling and the back wall, all [`WALL_THICKNESS_M`] = 0.2 m thick.
//! - **The witness panel**: the back wall's inner face, vertical, [`WITNESS_DISTANCE_M`] = 3 m
//!   behind the glazing plane (z = −3 m), across the whole room.
//! - **The charge**: a free-air burst of `mass` kilograms of the explosive (converted to its
//!   TNT equivalent by the pressure factor, as in every scene) on the pane's normal through
//!   its centre, `standoff` metres in front of its outer face: at (0, 0.6 m + H/2,
//!   T/2 + standoff). The front wall shadows the room from the blast except through the
//!   window.
//!
//! The simulation samples the poses at [`FPS`] = 240 per second, for up to
//! [`DURATION_S`] = 8 s, and ends once everything is at rest
//! ([`crate::ContactSummary::rest_time`]).
//!
//! # What is measured
//!
//! Every shard is judged by its last pose (where it rests):
//!
//! - **Retained**: its centre lies in the opening band, the opening (the pane's outline
//!   widened by the edge clearance) across the front wall's whole depth (|z| ≤ 0.1 m).
//! - **Outside**: its centre lies in front of the front wall (z > 0.1 m): it fell or bounced
//!   out of the building, towards the charge. It does not enter the space.
//! - **Entered**: any other shard. Its landing distance is the horizontal distance from the
//!   glazing plane to its farthest point into the room, so "within 1 m" means the whole
//!   shard.
//!
//! The masses: `mass_within_1m_kg` holds the retained and outside shards, the dust specks the
//! fracture left out of the scene ([`crate::PaneReport::specks`]), a pane that did not break
//! and every entered shard that lands within 1 m; `mass_1_to_3m_kg` the entered shards that
//! land beyond 1 m but short of the witness panel; `mass_beyond_3m_kg` those that rest against
//! it or at its foot (within [`WITNESS_TOLERANCE_M`] of its face: the room ends there). They
//! sum to the pane's mass ρ·W·H·T up to rounding.
//!
//! A **witness hit** is a shard that reaches the witness panel: at some sample its nearest
//! point (of its mesh, at its pose) comes within [`WITNESS_TOLERANCE_M`] (2 cm) of the panel's
//! face, or it moves towards the face fast enough to reach it before the next sample and moves
//! away at the next one (a bounce between samples). The hit's height is that of the shard's
//! centre at that sample, the first one of the hit; for a shard already past the face there
//! (a fast one), its height where its nearest point crossed the face, linear between the two
//! samples. `witness_max_hit_height_m` is the highest hit's, `null` when there is none.
//!
//! The condition is then: 1 when the pane does not break; else 5 when a hit is higher than
//! 0.6 m, 4 when there is a hit; else 2 when no shard entered the space; else 3a when every
//! entered shard lands within 1 m, else 3b.
//!
//! # Limits
//!
//! The contacts start once the blast has finished loading every shard; until then the shards
//! fly freely (see [`crate::contacts`]). Under an extreme load (hundreds of metres per second,
//! a charge a few tens of centimetres away) a shard can pass through the cubicle's walls in
//! that time, or later through a 0.2 m wall that rapier's soft CCD misses; it counts where it
//! ends, and one that crosses the witness panel's plane counts as a hit. Such loads rate 5
//! whatever the details. The simulation may also end with a few shards still turning on the
//! spot (`rest_time_s` is then `null`); they are judged where they are.

use std::fmt::Write as _;
use std::path::PathBuf;

use blast_core::body::Pose;
use blast_core::explosive::Explosive;
use glam::DVec3;

use crate::error::BakeError;
use crate::pipeline::{Baked, Overrides, simulate};
use crate::scene::{
    BurstSpec, ChargeSpec, Contacts, ExplosiveSpec, FractureSpec, GroundSpec, LoadedScene,
    ObjectSpec, OutputSpec, Scene, ShapeSpec, SimulationSpec,
};

/// Height of the pane's lower edge (the sill) above the floor, m.
pub const SILL_HEIGHT_M: f64 = 0.6;
/// Depth of the front wall, m, centred on the glazing plane.
pub const FRONT_WALL_DEPTH_M: f64 = 0.2;
/// Thickness of the side walls, the ceiling and the back wall, m.
pub const WALL_THICKNESS_M: f64 = 0.2;
/// Distance from the glazing plane to the witness panel's face, m (GSA TS01: 10 ft).
pub const WITNESS_DISTANCE_M: f64 = 3.0;
/// Highest witness hit of condition 4, m above the floor (GSA TS01: 2 ft).
pub const WITNESS_HEIGHT_M: f64 = 0.6;
/// Farthest landing of condition 3a, m from the glazing plane (GSA TS01: 3.3 ft).
pub const NEAR_DISTANCE_M: f64 = 1.0;
/// The room's least inner width, m; it is at least the pane's width + 1 m.
pub const MIN_ROOM_WIDTH_M: f64 = 3.0;
/// The room's least inner height, m; it is at least the pane's top + 0.5 m.
pub const MIN_ROOM_HEIGHT_M: f64 = 2.7;
/// Gap between the pane's edges and the opening, m.
pub const EDGE_CLEARANCE_M: f64 = 0.005;
/// How far the glazing stops overlap the pane's edges, m.
pub const BITE_M: f64 = 0.01;
/// How far the glazing stops stand proud of the pane's faces, m.
pub const STOP_DEPTH_M: f64 = 0.01;
/// How close to the witness panel's face a shard's nearest point must come to hit it, m.
pub const WITNESS_TOLERANCE_M: f64 = 0.02;
/// Samples per second of the simulation.
pub const FPS: f64 = 240.0;
/// Longest simulation, s (it ends earlier once everything is at rest).
pub const DURATION_S: f64 = 8.0;
/// Density of the annealed glass, kg/m³ (the bake's `glass`).
pub const GLASS_DENSITY: f64 = 2500.0;
/// The scene's name: the glTF is `hazard.glb`.
pub const SCENE_NAME: &str = "hazard";

/// The specimen's size, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaneSize {
    /// Width, along x, m. Default 1.2.
    pub width: f64,
    /// Height, along y, m. Default 1.5.
    pub height: f64,
    /// Thickness, m. Default 0.006.
    pub thickness: f64,
}

impl PaneSize {
    /// 1.2 m × 1.5 m × 6 mm.
    pub const DEFAULT: Self = Self {
        width: 1.2,
        height: 1.5,
        thickness: 0.006,
    };

    /// The pane's mass, kg: ρ·W·H·T with ρ = [`GLASS_DENSITY`].
    pub fn mass(&self) -> f64 {
        GLASS_DENSITY * self.width * self.height * self.thickness
    }
}

impl Default for PaneSize {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// One test: the charge and the specimen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HazardTest {
    /// Mass of the explosive, kg (of TNT unless `explosive` says otherwise).
    pub mass_kg: f64,
    /// Distance from the pane's outer face to the charge's centre, m.
    pub standoff_m: f64,
    /// The explosive.
    pub explosive: Explosive,
    /// The specimen.
    pub pane: PaneSize,
    /// Crack-pattern seed (`None`: the scene's default, 1).
    pub seed: Option<u64>,
}

impl HazardTest {
    /// The explosive as the report names it: its key (`tnt`, `c4`), or a custom
    /// TNT-equivalence factor as a number in text (`"1.3"`).
    pub fn explosive_name(&self) -> String {
        match self.explosive {
            Explosive::Custom(f) => format!("{f}"),
            e => e.key().into(),
        }
    }

    /// The charge's TNT-equivalent mass, kg (by the pressure factor).
    pub fn tnt_equivalent_kg(&self) -> f64 {
        self.explosive.tnt_equivalent_mass(self.mass_kg)
    }

    /// The test cubicle as a scene (see the [module docs](self#the-cubicle)): the pane, the
    /// charge, the fixed walls, the witness panel and the glazing stops, the floor, and the
    /// simulation's settings.
    pub fn cubicle(&self) -> Scene {
        let PaneSize {
            width: w,
            height: h,
            thickness: t,
        } = self.pane;
        let sill = SILL_HEIGHT_M;
        let charge = ChargeSpec {
            position: [0.0, sill + 0.5 * h, 0.5 * t + self.standoff_m],
            mass: self.mass_kg,
            explosive: match self.explosive {
                Explosive::Custom(f) => ExplosiveSpec::Factor(f),
                e => ExplosiveSpec::Name(e.key().into()),
            },
            burst: BurstSpec::FreeAir,
            detonation_time: 0.0,
        };
        let pane = ObjectSpec {
            name: "pane".into(),
            shape: ShapeSpec::Pane {
                width: w,
                height: h,
                thickness: t,
            },
            position: [0.0, sill + 0.5 * h, 0.0],
            rotation_deg: [0.0; 3],
            material: Some("glass".into()),
            density: None,
            fixed: false,
            fracture: Some(FractureSpec::default_coupled()),
            array: None,
        };
        let mut objects = vec![pane];
        objects.extend(self.walls());
        objects.extend(self.stops());
        Scene {
            name: SCENE_NAME.into(),
            charges: vec![charge],
            objects,
            ground: Some(GroundSpec {
                height: 0.0,
                friction: 0.6,
                restitution: 0.1,
            }),
            simulation: SimulationSpec {
                contacts: Contacts::Full,
                duration: Some(DURATION_S),
                seed: self.seed.unwrap_or(1),
                ..SimulationSpec::default()
            },
            output: OutputSpec {
                fps: FPS,
                ..OutputSpec::default()
            },
        }
    }

    /// The room's inner width and height, m.
    fn room(&self) -> (f64, f64) {
        (
            MIN_ROOM_WIDTH_M.max(self.pane.width + 1.0),
            MIN_ROOM_HEIGHT_M.max(SILL_HEIGHT_M + self.pane.height + 0.5),
        )
    }

    /// The opening's half width and its bottom and top, m.
    fn opening(&self) -> (f64, f64, f64) {
        let c = EDGE_CLEARANCE_M;
        let (w, h) = (self.pane.width, self.pane.height);
        (0.5 * w + c, SILL_HEIGHT_M - c, SILL_HEIGHT_M + h + c)
    }

    /// The front wall round the opening, the side walls, the ceiling and the back wall (the
    /// witness panel), all concrete but the panel's wood.
    fn walls(&self) -> Vec<ObjectSpec> {
        let d = 0.5 * FRONT_WALL_DEPTH_M;
        let (room_w, room_h) = self.room();
        let x_out = 0.5 * room_w + WALL_THICKNESS_M;
        let top = room_h + WALL_THICKNESS_M;
        let back = -WITNESS_DISTANCE_M;
        let side_back = back - WALL_THICKNESS_M;
        let (ox, oy0, oy1) = self.opening();
        let concrete = |name, lo, hi| fixed_box(name, lo, hi, "concrete");
        vec![
            concrete("front-left", [-x_out, 0.0, -d], [-ox, top, d]),
            concrete("front-right", [ox, 0.0, -d], [x_out, top, d]),
            concrete("front-below", [-ox, 0.0, -d], [ox, oy0, d]),
            concrete("front-above", [-ox, oy1, -d], [ox, top, d]),
            concrete(
                "side-left",
                [-x_out, 0.0, side_back],
                [-0.5 * room_w, top, -d],
            ),
            concrete(
                "side-right",
                [0.5 * room_w, 0.0, side_back],
                [x_out, top, -d],
            ),
            concrete(
                "ceiling",
                [-0.5 * room_w, room_h, back],
                [0.5 * room_w, top, -d],
            ),
            fixed_box(
                "witness-panel",
                [-0.5 * room_w, 0.0, side_back],
                [0.5 * room_w, room_h, back],
                "wood",
            ),
        ]
    }

    /// The glazing stops: from the opening's edge to [`BITE_M`] over the pane, on both faces,
    /// in steel.
    fn stops(&self) -> Vec<ObjectSpec> {
        let PaneSize {
            width: w,
            height: h,
            thickness: t,
        } = self.pane;
        let sill = SILL_HEIGHT_M;
        let (ox, oy0, oy1) = self.opening();
        let inner = BITE_M;
        let mut out = Vec::new();
        for (face, z0, z1) in [
            ("outer", 0.5 * t, 0.5 * t + STOP_DEPTH_M),
            ("inner", -0.5 * t - STOP_DEPTH_M, -0.5 * t),
        ] {
            let (x0, x1) = (-0.5 * w + inner, 0.5 * w - inner);
            let (y0, y1) = (sill + inner, sill + h - inner);
            let stop =
                |name: &str, lo, hi| fixed_box(&format!("stop-{face}-{name}"), lo, hi, "steel");
            out.push(stop("top", [-ox, y1, z0], [ox, oy1, z1]));
            out.push(stop("bottom", [-ox, oy0, z0], [ox, y0, z1]));
            out.push(stop("left", [-ox, y0, z0], [x0, y1, z1]));
            out.push(stop("right", [x1, y0, z0], [ox, y1, z1]));
        }
        out
    }

    /// The cubicle as a checked scene.
    ///
    /// # Errors
    /// A [`BakeError`] when the scene's checks refuse a value (an explosive factor that is not
    /// finite, a non-finite size).
    pub fn scene(&self) -> Result<LoadedScene, BakeError> {
        let scene = LoadedScene {
            scene: self.cubicle(),
            base_dir: PathBuf::from("."),
            source: "hazard test cubicle".into(),
        };
        scene.check()?;
        Ok(scene)
    }

    /// Builds the cubicle, simulates it until everything rests and rates it.
    ///
    /// # Errors
    /// A [`BakeError`] from the scene or the simulation (a charge the blast curves refuse).
    pub fn run(&self) -> Result<(Baked, HazardReport), BakeError> {
        let scene = self.scene()?;
        let overrides = Overrides {
            seed: self.seed,
            fps: Some(FPS),
            duration: Some(DURATION_S),
            ..Overrides::default()
        };
        let baked = simulate(&scene, &overrides, |_| {})?;
        let report = rate(self, &baked);
        Ok((baked, report))
    }
}

/// A fixed box of `material` from corner `lo` to corner `hi` (world axes, m).
fn fixed_box(name: &str, lo: [f64; 3], hi: [f64; 3], material: &str) -> ObjectSpec {
    ObjectSpec {
        name: name.into(),
        shape: ShapeSpec::Box {
            size: [0, 1, 2].map(|i| hi[i] - lo[i]),
        },
        position: [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i])),
        rotation_deg: [0.0; 3],
        material: Some(material.into()),
        density: None,
        fixed: true,
        fracture: None,
        array: None,
    }
}

/// A GSA TS01 performance condition, in order of hazard.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Condition {
    /// 1: the glazing does not break.
    One,
    /// 2: it cracks and the fragments are retained by the frame.
    Two,
    /// 3a: fragments land on the floor no further than 1 m from the window.
    ThreeA,
    /// 3b: no further than 3 m.
    ThreeB,
    /// 4: fragments hit the witness panel no higher than 0.6 m.
    Four,
    /// 5: they hit it higher.
    Five,
}

impl Condition {
    /// The condition's number, 1 to 5 (3 for 3a and 3b).
    pub fn number(self) -> u8 {
        match self {
            Self::One => 1,
            Self::Two => 2,
            Self::ThreeA | Self::ThreeB => 3,
            Self::Four => 4,
            Self::Five => 5,
        }
    }

    /// The condition's label: `"1"`, `"2"`, `"3a"`, `"3b"`, `"4"` or `"5"`.
    pub fn label(self) -> &'static str {
        match self {
            Self::One => "1",
            Self::Two => "2",
            Self::ThreeA => "3a",
            Self::ThreeB => "3b",
            Self::Four => "4",
            Self::Five => "5",
        }
    }

    /// The ISO 16933 rating it corresponds to, `'A'` to `'F'`.
    pub fn iso16933(self) -> char {
        match self {
            Self::One => 'A',
            Self::Two => 'B',
            Self::ThreeA => 'C',
            Self::ThreeB => 'D',
            Self::Four => 'E',
            Self::Five => 'F',
        }
    }

    /// The ISO 16933 rating's words (`"no break"`, `"no hazard"`, … `"high hazard"`).
    pub fn iso16933_hazard(self) -> &'static str {
        match self {
            Self::One => "no break",
            Self::Two => "no hazard",
            Self::ThreeA => "minimal hazard",
            Self::ThreeB => "very low hazard",
            Self::Four => "low hazard",
            Self::Five => "high hazard",
        }
    }
}

/// What the test gave ([`rate`]).
#[derive(Clone, Debug, PartialEq)]
pub struct HazardReport {
    /// The pane's probability of breakage under the charge (glass failure prediction model
    /// over its stress history), 0 to 1.
    pub probability_of_breakage: f64,
    /// The GSA condition.
    pub condition: Condition,
    /// Whether the pane broke.
    pub breaks: bool,
    /// Fragments of the pattern (1 when whole), dust specks included.
    pub fragments: usize,
    /// The pane's mass ρ·W·H·T, kg.
    pub glass_mass_kg: f64,
    /// Glass within 1 m of the glazing plane (see the [module docs](self#what-is-measured)), kg.
    pub mass_within_1m_kg: f64,
    /// Glass landing beyond 1 m, short of the witness panel, kg.
    pub mass_1_to_3m_kg: f64,
    /// Glass at rest against or at the foot of the witness panel, kg.
    pub mass_beyond_3m_kg: f64,
    /// Shards retained in the opening band.
    pub retained: usize,
    /// Shards that entered the space.
    pub entered: usize,
    /// Shards that ended outside, in front of the front wall.
    pub outside: usize,
    /// Dust specks left out of the scene: count and mass, kg.
    pub dust: (usize, f64),
    /// Farthest landing of an entered shard from the glazing plane, m (0 when none entered).
    pub max_landing_distance_m: f64,
    /// Shards that hit the witness panel.
    pub witness_hits: usize,
    /// Height of the highest witness hit, m (`None` when there is none).
    pub witness_max_hit_height_m: Option<f64>,
    /// When everything had come to rest, s (`None`: still moving at [`DURATION_S`]; the
    /// shards are then judged where they are).
    pub rest_time_s: Option<f64>,
}

/// A shard's points (its render mesh's vertices, in its own frame) and the largest distance
/// of one from its origin, m.
struct ShardPoints {
    points: Vec<DVec3>,
    radius: f64,
}

impl ShardPoints {
    fn of(baked: &Baked, mesh: usize) -> Self {
        let points: Vec<DVec3> = baked.meshes.get(mesh).map_or_else(Vec::new, |m| {
            m.vertices
                .iter()
                .map(|v| DVec3::from_array(v.position.map(f64::from)))
                .collect()
        });
        let radius = points.iter().map(|p| p.length()).fold(0.0, f64::max);
        Self { points, radius }
    }

    /// The depth into the room (−z) of the shard's farthest point at `pose`, m.
    fn reach(&self, pose: &Pose) -> f64 {
        self.points
            .iter()
            .map(|&p| -pose.transform_point(p).z)
            .fold(-pose.position.z, f64::max)
    }
}

/// The height of the shard's first witness hit over its `poses` (see the
/// [module docs](self#what-is-measured)), m; `None` when it does not reach the panel.
fn witness_hit(shard: &ShardPoints, poses: &[Pose]) -> Option<f64> {
    // Depth into the room of the panel's face; a point's depth is −z.
    let face = WITNESS_DISTANCE_M;
    for (k, pose) in poses.iter().enumerate() {
        let depth = -pose.position.z;
        let previous = k.checked_sub(1).map(|j| -poses[j].position.z);
        let step = previous.map_or(0.0, |p| depth - p);
        if depth + shard.radius + step.max(0.0) < face - WITNESS_TOLERANCE_M {
            continue;
        }
        let gap = face - shard.reach(pose);
        let close = gap <= WITNESS_TOLERANCE_M;
        // Moving towards the face fast enough to reach it before the next sample, and
        // moving away at the next one: it bounced off the panel in between.
        let bounced = step > 0.0
            && gap < step
            && poses
                .get(k + 1)
                .is_some_and(|next| -next.position.z < depth);
        if close || bounced {
            let mut height = pose.position.y;
            // Past the face at this sample and short of it at the one before (a fast
            // shard, or one that went through the panel): where it crossed the face.
            if let Some(before) = k.checked_sub(1).map(|j| &poses[j])
                && gap < 0.0
            {
                let gap_before = face - shard.reach(before);
                if gap_before > 0.0 {
                    let f = gap_before / (gap_before - gap);
                    height = before.position.y + f * (pose.position.y - before.position.y);
                }
            }
            return Some(height);
        }
    }
    None
}

/// Rates a simulated cubicle (`baked` from [`HazardTest::run`], or [`simulate`] of
/// [`HazardTest::scene`]) by the rules of the [module docs](self#what-is-measured).
pub fn rate(test: &HazardTest, baked: &Baked) -> HazardReport {
    let pane_report = baked.panes.first();
    let breaks = pane_report.is_some_and(|p| p.crack_length.is_some());
    let dust = pane_report.map_or((0, 0.0), |p| p.specks);
    let mut report = HazardReport {
        condition: Condition::One,
        breaks,
        probability_of_breakage: pane_report
            .and_then(|p| p.probability_of_breakage)
            .unwrap_or(if breaks { 1.0 } else { 0.0 }),
        fragments: pane_report.map_or(1, |p| p.fragments),
        glass_mass_kg: test.pane.mass(),
        mass_within_1m_kg: dust.1,
        mass_1_to_3m_kg: 0.0,
        mass_beyond_3m_kg: 0.0,
        retained: 0,
        entered: 0,
        outside: 0,
        dust,
        max_landing_distance_m: 0.0,
        witness_hits: 0,
        witness_max_hit_height_m: None,
        rest_time_s: baked.contacts.as_ref().and_then(|c| c.rest_time),
    };
    for body in baked.bodies.iter().filter(|b| !b.fixed) {
        let Some(rest) = body.poses.last() else {
            continue;
        };
        let shard = ShardPoints::of(baked, body.mesh);
        if !breaks {
            // A pane that holds, in its stops: all the glass (its mesh's mass is ρ·W·H·T up
            // to rounding).
            report.mass_within_1m_kg = report.glass_mass_kg;
            continue;
        }
        if let Some(height) = witness_hit(&shard, &body.poses) {
            report.witness_hits += 1;
            report.witness_max_hit_height_m = Some(
                report
                    .witness_max_hit_height_m
                    .map_or(height, |h| h.max(height)),
            );
        }
        report.land(&test.pane, &shard, rest, body.mass);
    }
    report.condition = report.condition();
    report
}

impl HazardReport {
    /// Counts a shard of `mass` kg resting at `rest`: retained, outside, or entered and landed
    /// at its reach into the room.
    fn land(&mut self, pane: &PaneSize, shard: &ShardPoints, rest: &Pose, mass: f64) {
        let half_wall = 0.5 * FRONT_WALL_DEPTH_M;
        let c = EDGE_CLEARANCE_M;
        let centre = rest.position;
        let in_band = centre.x.abs() <= 0.5 * pane.width + c
            && centre.y >= SILL_HEIGHT_M - c
            && centre.y <= SILL_HEIGHT_M + pane.height + c
            && centre.z.abs() <= half_wall;
        if in_band {
            self.retained += 1;
            self.mass_within_1m_kg += mass;
        } else if centre.z > half_wall {
            self.outside += 1;
            self.mass_within_1m_kg += mass;
        } else {
            self.entered += 1;
            let distance = shard.reach(rest).max(0.0);
            self.max_landing_distance_m = self.max_landing_distance_m.max(distance);
            if distance <= NEAR_DISTANCE_M {
                self.mass_within_1m_kg += mass;
            } else if distance < WITNESS_DISTANCE_M - WITNESS_TOLERANCE_M {
                self.mass_1_to_3m_kg += mass;
            } else {
                self.mass_beyond_3m_kg += mass;
            }
        }
    }

    /// The condition the counts give (see the [module docs](self#what-is-measured)).
    fn condition(&self) -> Condition {
        if !self.breaks {
            Condition::One
        } else if let Some(h) = self.witness_max_hit_height_m {
            if h > WITNESS_HEIGHT_M {
                Condition::Five
            } else {
                Condition::Four
            }
        } else if self.entered == 0 {
            Condition::Two
        } else if self.max_landing_distance_m <= NEAR_DISTANCE_M {
            Condition::ThreeA
        } else {
            Condition::ThreeB
        }
    }
}

/// A JSON number: Rust's shortest round trip, `null` when not finite.
fn json_f64(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".into()
    }
}

impl HazardReport {
    /// The JSON report of `test`: the keys in this order, numbers in Rust's shortest
    /// round-trip form, so the same inputs give the same bytes.
    ///
    /// `gsa_condition` (1–5), `gsa_subcondition` (`"1"`, `"2"`, `"3a"`, `"3b"`, `"4"`, `"5"`),
    /// `iso16933_rating` (`"A"`–`"F"`), `iso16933_hazard` (its words), `breaks`,
    /// `probability_of_breakage` (the pane's, 0 to 1, over its flaws; whether this seed's
    /// flaws break it is `breaks`), `fragments`, `glass_mass_kg`, `mass_within_1m_kg`, `mass_1_to_3m_kg`,
    /// `mass_beyond_3m_kg`, `witness_hits`, `witness_max_hit_height_m` (`null` when none),
    /// `max_landing_distance_m`, `shards` (`retained`, `entered`, `outside`), `dust`
    /// (`count`, `mass_kg`), `rest_time_s` (`null`: still moving at the end), then the inputs:
    /// `tnt_kg` (the mass of the explosive), `explosive`, `tnt_equivalent_kg`, `standoff_m`,
    /// `pane` (`width_m`, `height_m`, `thickness_m`), `seed`.
    pub fn json(&self, test: &HazardTest) -> String {
        let c = self.condition;
        let opt = |v: Option<f64>| v.map_or_else(|| "null".into(), json_f64);
        let mut s = String::from("{\n");
        let mut field = |key: &str, value: String| {
            let _ = writeln!(s, "  \"{key}\": {value},");
        };
        field("gsa_condition", c.number().to_string());
        field("gsa_subcondition", format!("\"{}\"", c.label()));
        field("iso16933_rating", format!("\"{}\"", c.iso16933()));
        field("iso16933_hazard", format!("\"{}\"", c.iso16933_hazard()));
        field("breaks", self.breaks.to_string());
        field(
            "probability_of_breakage",
            json_f64(self.probability_of_breakage),
        );
        field("fragments", self.fragments.to_string());
        field("glass_mass_kg", json_f64(self.glass_mass_kg));
        field("mass_within_1m_kg", json_f64(self.mass_within_1m_kg));
        field("mass_1_to_3m_kg", json_f64(self.mass_1_to_3m_kg));
        field("mass_beyond_3m_kg", json_f64(self.mass_beyond_3m_kg));
        field("witness_hits", self.witness_hits.to_string());
        field(
            "witness_max_hit_height_m",
            opt(self.witness_max_hit_height_m),
        );
        field(
            "max_landing_distance_m",
            json_f64(self.max_landing_distance_m),
        );
        field(
            "shards",
            format!(
                "{{\"retained\": {}, \"entered\": {}, \"outside\": {}}}",
                self.retained, self.entered, self.outside
            ),
        );
        field(
            "dust",
            format!(
                "{{\"count\": {}, \"mass_kg\": {}}}",
                self.dust.0,
                json_f64(self.dust.1)
            ),
        );
        field("rest_time_s", opt(self.rest_time_s));
        field("tnt_kg", json_f64(test.mass_kg));
        // Keys and custom factors are plain ASCII: no escaping needed.
        field("explosive", format!("\"{}\"", test.explosive_name()));
        field("tnt_equivalent_kg", json_f64(test.tnt_equivalent_kg()));
        field("standoff_m", json_f64(test.standoff_m));
        field(
            "pane",
            format!(
                "{{\"width_m\": {}, \"height_m\": {}, \"thickness_m\": {}}}",
                json_f64(test.pane.width),
                json_f64(test.pane.height),
                json_f64(test.pane.thickness)
            ),
        );
        let _ = writeln!(s, "  \"seed\": {}\n}}", test.seed.unwrap_or(1));
        s
    }

    /// The one-line summary `bake hazard` prints.
    pub fn summary(&self, test: &HazardTest) -> String {
        let c = self.condition;
        let p = test.pane;
        let explosive = match test.explosive {
            Explosive::Custom(f) => format!("explosive (TNT factor {f})"),
            e => e.key().into(),
        };
        let mut line = format!(
            "hazard: GSA condition {} (ISO 16933 {}, {}): {} kg {explosive} at {} m on a {} m x {} m x {} m pane",
            c.label(),
            c.iso16933(),
            c.iso16933_hazard(),
            test.mass_kg,
            test.standoff_m,
            p.width,
            p.height,
            p.thickness
        );
        if !self.breaks {
            line += "; it does not break";
            return line;
        }
        let _ = write!(
            line,
            "; {} fragments, {:.2} kg of glass: {:.3} kg within 1 m, {:.3} kg 1-3 m, {:.3} kg at the witness panel",
            self.fragments,
            self.glass_mass_kg,
            self.mass_within_1m_kg,
            self.mass_1_to_3m_kg,
            self.mass_beyond_3m_kg
        );
        match self.witness_max_hit_height_m {
            Some(h) => {
                let _ = write!(
                    line,
                    "; {} witness hits, the highest at {h:.2} m",
                    self.witness_hits
                );
            }
            None => line += "; no witness hits",
        }
        if self.rest_time_s.is_none() {
            let _ = write!(line, " (not all at rest after {DURATION_S} s)");
        }
        line
    }
}

/// The pane's breakage threshold as CSV: the header `impulse_kpa_ms,pressure_kpa`, then up
/// to `points` rows of [`fracture::coupling::Pane::breakage_curve`] for the pane in
/// weathered annealed glass ([`fracture::coupling::Material::GLASS`], simply supported, large
/// deflection), the uniform triangular pulses whose probability of breakage is
/// `probability`, impulse ascending, in kPa·ms (= Pa·s) and kPa, in Rust's shortest
/// round-trip form. Pulses above and to the right of the curve break the pane more often.
///
/// # Errors
/// [`BakeError::Argument`] naming `--pane` when the fracture crate refuses the pane, or
/// `--pi-curve` for a point count out of its range.
pub fn pi_curve_csv(pane: &PaneSize, points: usize, probability: f64) -> Result<String, BakeError> {
    let plate = fracture::coupling::Pane {
        width: pane.width,
        height: pane.height,
        thickness: pane.thickness,
        material: fracture::coupling::Material::GLASS,
    };
    let coupling = fracture::coupling::FieldCoupling {
        stress_cells: PI_STRESS_CELLS,
        ..fracture::coupling::FieldCoupling::DEFAULT
    };
    let curve = plate
        .breakage_curve(probability, points, &coupling)
        .map_err(|e| {
            BakeError::argument(
                "--pane",
                format!("{}x{}x{}", pane.width, pane.height, pane.thickness),
                &format!("a pane the P-I curve can be computed for ({e})"),
            )
        })?;
    let mut csv = String::from("impulse_kpa_ms,pressure_kpa\n");
    for p in curve {
        // Pa·s is kPa·ms.
        let _ = writeln!(csv, "{},{}", p.impulse, p.pressure / 1e3);
    }
    Ok(csv)
}

/// Stress cells along the longer side for [`pi_curve_csv`] (each point is a few dozen
/// stress histories).
pub const PI_STRESS_CELLS: usize = 12;

#[cfg(test)]
mod tests {
    use super::*;

    fn test_of(pane: PaneSize) -> HazardTest {
        HazardTest {
            mass_kg: 1.0,
            standoff_m: 10.0,
            explosive: Explosive::Tnt,
            pane,
            seed: None,
        }
    }

    #[test]
    fn the_cubicle_is_a_valid_scene() {
        let scene = test_of(PaneSize::DEFAULT).scene().unwrap();
        let s = &scene.scene;
        assert_eq!(s.name, SCENE_NAME);
        assert_eq!(s.charges[0].position, [0.0, 1.35, 10.003]);
        assert!(s.objects.iter().any(|o| o.name == "witness-panel"));
        assert!(
            s.objects
                .iter()
                .filter(|o| o.name != "pane")
                .all(|o| o.fixed)
        );
    }

    /// The object called `name`: its lower and upper corners (boxes) or its centre (the pane).
    fn corners(scene: &Scene, name: &str) -> ([f64; 3], [f64; 3]) {
        let o = scene.objects.iter().find(|o| o.name == name).unwrap();
        let ShapeSpec::Box { size } = o.shape else {
            return (o.position, o.position);
        };
        (
            [0, 1, 2].map(|i| o.position[i] - 0.5 * size[i]),
            [0, 1, 2].map(|i| o.position[i] + 0.5 * size[i]),
        )
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn the_cubicle_is_built_to_the_module_docs() {
        // The default pane, 1.2 m × 1.5 m × 6 mm: the room is 3 m wide (the minimum) and
        // 2.7 m high (the minimum: the pane's top is at 2.1 m); the walls are 0.2 m thick.
        let s = test_of(PaneSize::DEFAULT).cubicle();
        assert_eq!(s.objects.len(), 1 + 8 + 8);
        let pane = &s.objects[0];
        assert_eq!(pane.name, "pane");
        assert_eq!(pane.position, [0.0, 0.6 + 0.75, 0.0]);
        assert_eq!(pane.material.as_deref(), Some("glass"));
        assert_eq!(pane.fracture, Some(FractureSpec::default_coupled()));
        assert!(!pane.fixed);
        // The front wall: 3.4 m wide, 2.9 m high, z from −0.1 to 0.1 m, round the opening
        // (the pane's outline and 5 mm).
        let (lo, hi) = corners(&s, "front-left");
        assert!(
            close(lo, [-1.7, 0.0, -0.1]) && close(hi, [-0.605, 2.9, 0.1]),
            "{lo:?} {hi:?}"
        );
        let (lo, hi) = corners(&s, "front-above");
        assert!(
            close(lo, [-0.605, 2.105, -0.1]) && close(hi, [0.605, 2.9, 0.1]),
            "{lo:?} {hi:?}"
        );
        let (lo, hi) = corners(&s, "front-below");
        assert!(
            close(lo, [-0.605, 0.0, -0.1]) && close(hi, [0.605, 0.595, 0.1]),
            "{lo:?} {hi:?}"
        );
        // Its four parts cover the wall but the opening: 3.4 × 2.9 − 1.21 × 1.51 m².
        let area: f64 = ["front-left", "front-right", "front-below", "front-above"]
            .iter()
            .map(|n| {
                let (lo, hi) = corners(&s, n);
                (hi[0] - lo[0]) * (hi[1] - lo[1])
            })
            .sum();
        assert!((area - (3.4 * 2.9 - 1.21 * 1.51)).abs() < 1e-12, "{area}");
        // The witness panel's face 3 m behind the glazing plane, across the room; the room
        // closed by the side walls and the ceiling.
        let (lo, hi) = corners(&s, "witness-panel");
        assert!(
            close(lo, [-1.5, 0.0, -3.2]) && close(hi, [1.5, 2.7, -3.0]),
            "{lo:?} {hi:?}"
        );
        let (lo, hi) = corners(&s, "side-right");
        assert!(
            close(lo, [1.5, 0.0, -3.2]) && close(hi, [1.7, 2.9, -0.1]),
            "{lo:?} {hi:?}"
        );
        let (lo, hi) = corners(&s, "ceiling");
        assert!(
            close(lo, [-1.5, 2.7, -3.0]) && close(hi, [1.5, 2.9, -0.1]),
            "{lo:?} {hi:?}"
        );
        // The stops overlap the pane's edges by 10 mm and stand 10 mm proud of its faces.
        let (lo, hi) = corners(&s, "stop-outer-top");
        assert!(
            close(lo, [-0.605, 2.09, 0.003]) && close(hi, [0.605, 2.105, 0.013]),
            "{lo:?} {hi:?}"
        );
        let (lo, hi) = corners(&s, "stop-inner-left");
        assert!(
            close(lo, [-0.605, 0.61, -0.013]) && close(hi, [-0.59, 2.09, -0.003]),
            "{lo:?} {hi:?}"
        );
        // Materials: concrete walls, a wooden witness panel, steel stops.
        for o in &s.objects[1..] {
            let want = match o.name.as_str() {
                "witness-panel" => "wood",
                n if n.starts_with("stop-") => "steel",
                _ => "concrete",
            };
            assert_eq!(o.material.as_deref(), Some(want), "{}", o.name);
            assert!(o.fixed && o.fracture.is_none(), "{}", o.name);
        }
    }

    #[test]
    fn the_room_grows_with_a_large_pane() {
        // 2.5 m × 2.4 m: the room is the pane's width + 1 m wide and its top + 0.5 m high.
        let s = test_of(PaneSize {
            width: 2.5,
            height: 2.4,
            thickness: 0.01,
        })
        .cubicle();
        let (lo, hi) = corners(&s, "witness-panel");
        assert!(
            close(lo, [-1.75, 0.0, -3.2]) && close(hi, [1.75, 3.5, -3.0]),
            "{lo:?} {hi:?}"
        );
        assert!(test_of(PaneSize::DEFAULT).scene().is_ok());
    }

    #[test]
    fn the_cubicles_settings_are_the_tests() {
        let mut t = test_of(PaneSize::DEFAULT);
        t.seed = Some(42);
        t.explosive = "c4".parse().unwrap();
        let s = t.cubicle();
        let c = &s.charges[0];
        assert_eq!(c.explosive, ExplosiveSpec::Name("c4".into()));
        assert_eq!(
            (c.mass, c.burst, c.detonation_time),
            (1.0, BurstSpec::FreeAir, 0.0)
        );
        assert_eq!(s.ground, Some(GroundSpec::default()));
        assert_eq!(s.simulation.contacts, Contacts::Full);
        assert_eq!(s.simulation.duration, Some(DURATION_S));
        assert_eq!(s.simulation.seed, 42);
        assert_eq!(s.output.fps, FPS);
        assert_eq!(test_of(PaneSize::DEFAULT).cubicle().simulation.seed, 1);
        // A factor that is not finite is refused by the scene's checks.
        t.explosive = Explosive::Custom(f64::INFINITY);
        let e = t.scene().unwrap_err().to_string();
        assert!(e.contains("charges[0].explosive"), "{e}");
    }

    #[test]
    fn a_custom_factor_and_an_odd_pane_make_valid_scenes() {
        let mut t = test_of(PaneSize {
            width: 5.0,
            height: 5.0,
            thickness: 0.002,
        });
        t.explosive = Explosive::Custom(1.3);
        let scene = t.scene().unwrap();
        assert_eq!(scene.scene.charges[0].tnt_mass().unwrap(), 1.3);
    }

    /// A point-like shard (no mesh) at these (y, z) samples.
    fn path(samples: &[(f64, f64)]) -> Vec<Pose> {
        samples
            .iter()
            .map(|&(y, z)| Pose::new(DVec3::new(0.0, y, z), glam::DQuat::IDENTITY))
            .collect()
    }

    #[test]
    fn witness_hits_near_through_and_bouncing_off_the_panel() {
        let point = ShardPoints {
            points: Vec::new(),
            radius: 0.0,
        };
        // Never within 2 cm of the face at z = −3 m.
        assert_eq!(
            witness_hit(&point, &path(&[(1.0, -1.0), (0.9, -2.0), (0.8, -2.97)])),
            None
        );
        // Within 2 cm at the third sample: the height there.
        assert_eq!(
            witness_hit(&point, &path(&[(1.0, -1.0), (0.9, -2.0), (0.8, -2.99)])),
            Some(0.8)
        );
        // Past the face at the second sample, 0.1 m short of it at the first: where it
        // crossed, half way.
        let h = witness_hit(&point, &path(&[(1.2, -2.9), (1.0, -3.1)])).unwrap();
        assert!((h - 1.1).abs() < 1e-12, "{h}");
        // 0.1 m short after a 0.4 m step, and back at the next sample: it bounced.
        let bounce = path(&[(1.0, -2.5), (0.7, -2.9), (0.6, -2.6)]);
        assert_eq!(witness_hit(&point, &bounce), Some(0.7));
        // The same without the way back is no hit.
        assert_eq!(witness_hit(&point, &bounce[..2]), None);
        // A shard's reach is its farthest point's: 0.5 m behind its centre, turned.
        let rod = ShardPoints {
            points: vec![DVec3::new(0.5, 0.0, 0.0), DVec3::new(-0.5, 0.0, 0.0)],
            radius: 0.5,
        };
        let turned = Pose::new(
            DVec3::new(0.0, 1.0, -2.0),
            glam::DQuat::from_rotation_y(90f64.to_radians()),
        );
        assert!((rod.reach(&turned) - 2.5).abs() < 1e-12);
        assert_eq!(witness_hit(&rod, &[turned]), None);
        let closer = Pose::new(DVec3::new(0.0, 1.0, -2.49), turned.rotation);
        assert_eq!(witness_hit(&rod, &[closer]), Some(1.0));
    }

    #[test]
    fn landings_count_where_each_shard_rests() {
        let mut report = rate(&test_of(PaneSize::DEFAULT), &empty_bake());
        assert_eq!(report.condition, Condition::One);
        report.breaks = true;
        let point = ShardPoints {
            points: Vec::new(),
            radius: 0.0,
        };
        let at = |x: f64, y: f64, z: f64| Pose::new(DVec3::new(x, y, z), glam::DQuat::IDENTITY);
        let pane = PaneSize::DEFAULT;
        // In the opening band; outside, in front of the wall; 0.8 m, 2 m and 2.99 m in.
        report.land(&pane, &point, &at(0.3, 1.0, 0.0), 1.0);
        report.land(&pane, &point, &at(0.0, 0.0, 0.5), 2.0);
        assert_eq!((report.retained, report.outside, report.entered), (1, 1, 0));
        assert_eq!(report.condition(), Condition::Two);
        report.land(&pane, &point, &at(0.0, 0.0, -0.8), 4.0);
        assert_eq!(report.condition(), Condition::ThreeA);
        report.land(&pane, &point, &at(0.0, 0.0, -2.0), 8.0);
        assert_eq!(report.condition(), Condition::ThreeB);
        report.land(&pane, &point, &at(0.0, 0.0, -2.99), 16.0);
        assert_eq!(report.entered, 3);
        assert_eq!(report.max_landing_distance_m, 2.99);
        assert_eq!(
            (
                report.mass_within_1m_kg,
                report.mass_1_to_3m_kg,
                report.mass_beyond_3m_kg
            ),
            (7.0, 8.0, 16.0)
        );
        report.witness_max_hit_height_m = Some(0.6);
        assert_eq!(report.condition(), Condition::Four);
        report.witness_max_hit_height_m = Some(0.61);
        assert_eq!(report.condition(), Condition::Five);
    }

    /// A bake of the cubicle with no bodies and no panes, as if nothing had been simulated.
    fn empty_bake() -> Baked {
        let scene = test_of(PaneSize::DEFAULT).scene().unwrap();
        let charge =
            blast_core::curves::Charge::new(DVec3::ZERO, 1.0, blast_core::curves::Burst::FreeAir)
                .unwrap();
        Baked {
            scene,
            times: vec![0.0],
            bodies: Vec::new(),
            meshes: Vec::new(),
            materials: Vec::new(),
            panes: Vec::new(),
            world: blast_core::sim::World::new(charge, blast_core::sim::SimParams::DEFAULT)
                .unwrap(),
            timings: crate::Timings::default(),
            contacts: None,
        }
    }

    #[test]
    fn conditions_are_ordered_and_labelled() {
        use Condition::*;
        let all = [One, Two, ThreeA, ThreeB, Four, Five];
        assert!(all.windows(2).all(|w| w[0] < w[1]));
        let labels: String = all.iter().map(|c| c.iso16933()).collect();
        assert_eq!(labels, "ABCDEF");
        assert_eq!(ThreeB.number(), 3);
        assert_eq!(ThreeB.label(), "3b");
    }
}

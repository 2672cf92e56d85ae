//! A glazing hazard rating from where the glass lands: the test cubicle of the GSA and ISO
//! standards, simulated (`bake hazard`).
//!
//! Blast engineers rate a window by what its glass does in a test: the specimen is mounted in
//! the front wall of a closed reaction structure, a charge goes off outside, and the rating
//! follows from where the fragments land inside. This module builds that test as a scene
//! ([`HazardTest::cubicle_toml`]), simulates it with the bake's own pipeline (the coupled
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
use std::path::Path;

use blast_core::explosive::Explosive;
use glam::DVec3;

use crate::error::BakeError;
use crate::pipeline::{Baked, Overrides, simulate};
use crate::scene::LoadedScene;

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

/// The scene's numbers in TOML: Rust's shortest round trip, always with a `.` or an
/// exponent, so that TOML reads a float.
fn toml_f64(x: f64) -> String {
    format!("{x:?}")
}

impl HazardTest {
    /// The explosive as a scene's `explosive` field: its key, or a custom factor.
    fn explosive_toml(&self) -> String {
        match self.explosive {
            Explosive::Custom(f) => toml_f64(f),
            e => format!("\"{}\"", e.key()),
        }
    }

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

    /// The test cubicle as scene TOML (see the [module docs](self#the-cubicle)); `bake --scene`
    /// bakes it as it is.
    pub fn cubicle_toml(&self) -> String {
        let PaneSize {
            width: w,
            height: h,
            thickness: t,
        } = self.pane;
        let f = toml_f64;
        let sill = SILL_HEIGHT_M;
        let d = 0.5 * FRONT_WALL_DEPTH_M;
        let room_w = MIN_ROOM_WIDTH_M.max(w + 1.0);
        let room_h = MIN_ROOM_HEIGHT_M.max(sill + h + 0.5);
        let x_out = 0.5 * room_w + WALL_THICKNESS_M;
        let top = room_h + WALL_THICKNESS_M;
        let back = -WITNESS_DISTANCE_M;
        let c = EDGE_CLEARANCE_M;
        // The opening.
        let (ox, oy0, oy1) = (0.5 * w + c, sill - c, sill + h + c);
        let mut s = String::new();
        let _ = writeln!(
            s,
            "# bake hazard: the GSA TS01 / ISO 16933 test cubicle (see bake::hazard).\n\
             name = \"{SCENE_NAME}\"\n\n\
             [[charges]]\n\
             position = [0.0, {}, {}]\n\
             mass = {}\n\
             explosive = {}\n\
             burst = \"free-air\"\n\n\
             [[objects]]\n\
             name = \"pane\"\n\
             shape = {{ kind = \"pane\", width = {}, height = {}, thickness = {} }}\n\
             position = [0.0, {}, 0.0]\n\
             material = \"glass\"\n\
             fracture = {{ mode = \"coupled\" }}\n",
            f(sill + 0.5 * h),
            f(0.5 * t + self.standoff_m),
            f(self.mass_kg),
            self.explosive_toml(),
            f(w),
            f(h),
            f(t),
            f(sill + 0.5 * h),
        );
        let mut boxed = |name: &str, lo: [f64; 3], hi: [f64; 3], material: &str| {
            let centre = [0, 1, 2].map(|i| f(0.5 * (lo[i] + hi[i])));
            let size = [0, 1, 2].map(|i| f(hi[i] - lo[i]));
            let _ = writeln!(
                s,
                "[[objects]]\n\
                 name = \"{name}\"\n\
                 shape = {{ kind = \"box\", size = [{}] }}\n\
                 position = [{}]\n\
                 material = \"{material}\"\n\
                 static = true\n",
                size.join(", "),
                centre.join(", "),
            );
        };
        boxed("front-left", [-x_out, 0.0, -d], [-ox, top, d], "concrete");
        boxed("front-right", [ox, 0.0, -d], [x_out, top, d], "concrete");
        boxed("front-below", [-ox, 0.0, -d], [ox, oy0, d], "concrete");
        boxed("front-above", [-ox, oy1, -d], [ox, top, d], "concrete");
        let side_back = back - WALL_THICKNESS_M;
        boxed(
            "side-left",
            [-x_out, 0.0, side_back],
            [-0.5 * room_w, top, -d],
            "concrete",
        );
        boxed(
            "side-right",
            [0.5 * room_w, 0.0, side_back],
            [x_out, top, -d],
            "concrete",
        );
        boxed(
            "ceiling",
            [-0.5 * room_w, room_h, back],
            [0.5 * room_w, top, -d],
            "concrete",
        );
        boxed(
            "witness-panel",
            [-0.5 * room_w, 0.0, side_back],
            [0.5 * room_w, room_h, back],
            "wood",
        );
        // The glazing stops: from the opening's edge to BITE_M over the pane, on both faces.
        let inner = BITE_M;
        for (face, z0, z1) in [
            ("outer", 0.5 * t, 0.5 * t + STOP_DEPTH_M),
            ("inner", -0.5 * t - STOP_DEPTH_M, -0.5 * t),
        ] {
            let (x0, x1) = (-0.5 * w + inner, 0.5 * w - inner);
            let (y0, y1) = (sill + inner, sill + h - inner);
            let stop = |name: &str| format!("stop-{face}-{name}");
            boxed(&stop("top"), [-ox, y1, z0], [ox, oy1, z1], "steel");
            boxed(&stop("bottom"), [-ox, oy0, z0], [ox, y0, z1], "steel");
            boxed(&stop("left"), [-ox, y0, z0], [x0, y1, z1], "steel");
            boxed(&stop("right"), [x1, y0, z0], [ox, y1, z1], "steel");
        }
        let _ = write!(
            s,
            "[ground]\n\
             height = 0.0\n\
             friction = 0.6\n\
             restitution = 0.1\n\n\
             [simulation]\n\
             contacts = \"full\"\n\
             duration = {}\n\
             seed = {}\n\n\
             [output]\n\
             fps = {}\n",
            f(DURATION_S),
            self.seed.unwrap_or(1),
            f(FPS),
        );
        s
    }

    /// The cubicle as a checked scene.
    ///
    /// # Errors
    /// A [`BakeError`] when the scene's checks refuse a value (an explosive factor that is not
    /// finite, a non-finite size).
    pub fn scene(&self) -> Result<LoadedScene, BakeError> {
        Ok(LoadedScene::from_toml(
            &self.cubicle_toml(),
            "hazard test cubicle",
            Path::new("."),
        )?)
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
        };
        let baked = simulate(&scene, &overrides, |_| {})?;
        let report = rate(self, &baked);
        Ok((baked, report))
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

/// A shard's world-space points: its render mesh's vertices.
fn local_points(baked: &Baked, mesh: usize) -> Vec<DVec3> {
    baked.meshes.get(mesh).map_or_else(Vec::new, |m| {
        m.vertices
            .iter()
            .map(|v| DVec3::from_array(v.position.map(f64::from)))
            .collect()
    })
}

/// Rates a simulated cubicle (`baked` from [`HazardTest::run`], or [`simulate`] of
/// [`HazardTest::scene`]) by the rules of the [module docs](self#what-is-measured).
pub fn rate(test: &HazardTest, baked: &Baked) -> HazardReport {
    let pane = test.pane;
    let pane_report = baked.panes.first();
    let breaks = pane_report.is_some_and(|p| p.crack_length.is_some());
    let dust = pane_report.map_or((0, 0.0), |p| p.specks);
    let mut report = HazardReport {
        condition: Condition::One,
        breaks,
        fragments: pane_report.map_or(1, |p| p.fragments),
        glass_mass_kg: pane.mass(),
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
    let half_wall = 0.5 * FRONT_WALL_DEPTH_M;
    let c = EDGE_CLEARANCE_M;
    let in_band = |p: DVec3| {
        p.x.abs() <= 0.5 * pane.width + c
            && p.y >= SILL_HEIGHT_M - c
            && p.y <= SILL_HEIGHT_M + pane.height + c
            && p.z.abs() <= half_wall
    };
    // Depth into the room of the panel's face; a point's depth is −z.
    let face = WITNESS_DISTANCE_M;
    for body in baked.bodies.iter().filter(|b| !b.fixed) {
        let Some(rest) = body.poses.last() else {
            continue;
        };
        let points = local_points(baked, body.mesh);
        let radius = points.iter().map(|p| p.length()).fold(0.0, f64::max);
        // The depth of the body's farthest point into the room at a pose.
        let reach = |pose: &blast_core::body::Pose| {
            points
                .iter()
                .map(|&p| -pose.transform_point(p).z)
                .fold(-pose.position.z, f64::max)
        };
        if !breaks {
            // A pane that holds, in its stops: all the glass (its mesh's mass is ρ·W·H·T up
            // to rounding).
            report.mass_within_1m_kg = report.glass_mass_kg;
            continue;
        }
        // Witness hits.
        let mut hit: Option<f64> = None;
        for (k, pose) in body.poses.iter().enumerate() {
            let depth = -pose.position.z;
            let previous = k.checked_sub(1).map(|j| -body.poses[j].position.z);
            let step = previous.map_or(0.0, |p| depth - p);
            if depth + radius + step.max(0.0) < face - WITNESS_TOLERANCE_M {
                continue;
            }
            let gap = face - reach(pose);
            let close = gap <= WITNESS_TOLERANCE_M;
            // Moving towards the face fast enough to reach it before the next sample, and
            // moving away at the next one: it bounced off the panel in between.
            let bounced = step > 0.0
                && gap < step
                && body
                    .poses
                    .get(k + 1)
                    .is_some_and(|next| -next.position.z < depth);
            if close || bounced {
                let mut height = pose.position.y;
                // Past the face at this sample and short of it at the one before (a fast
                // shard, or one that went through the panel): where it crossed the face.
                if let Some(before) = k.checked_sub(1).map(|j| &body.poses[j])
                    && gap < 0.0
                {
                    let gap_before = face - reach(before);
                    if gap_before > 0.0 {
                        let f = gap_before / (gap_before - gap);
                        height = before.position.y + f * (pose.position.y - before.position.y);
                    }
                }
                hit = Some(height);
                break;
            }
        }
        if let Some(height) = hit {
            report.witness_hits += 1;
            report.witness_max_hit_height_m = Some(
                report
                    .witness_max_hit_height_m
                    .map_or(height, |h| h.max(height)),
            );
        }
        let centre = rest.position;
        if in_band(centre) {
            report.retained += 1;
            report.mass_within_1m_kg += body.mass;
        } else if centre.z > half_wall {
            report.outside += 1;
            report.mass_within_1m_kg += body.mass;
        } else {
            report.entered += 1;
            let distance = reach(rest).max(0.0);
            report.max_landing_distance_m = report.max_landing_distance_m.max(distance);
            if distance <= NEAR_DISTANCE_M {
                report.mass_within_1m_kg += body.mass;
            } else if distance < face - WITNESS_TOLERANCE_M {
                report.mass_1_to_3m_kg += body.mass;
            } else {
                report.mass_beyond_3m_kg += body.mass;
            }
        }
    }
    report.condition = if !breaks {
        Condition::One
    } else if let Some(h) = report.witness_max_hit_height_m {
        if h > WITNESS_HEIGHT_M {
            Condition::Five
        } else {
            Condition::Four
        }
    } else if report.entered == 0 {
        Condition::Two
    } else if report.max_landing_distance_m <= NEAR_DISTANCE_M {
        Condition::ThreeA
    } else {
        Condition::ThreeB
    };
    report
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
    /// `fragments`, `glass_mass_kg`, `mass_within_1m_kg`, `mass_1_to_3m_kg`,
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

/// The pane's breakage threshold as CSV: the header `impulse_kpa_ms,pressure_kpa`, then
/// `points` rows of [`fracture::stress::pressure_impulse_curve`] for the pane in annealed
/// glass ([`fracture::coupling::Material::GLASS`], simply supported), impulse ascending, in
/// kPa·ms (= Pa·s) and kPa, in Rust's shortest round-trip form. Pulses above and to the right
/// of the curve break the pane.
///
/// # Errors
/// [`BakeError::Argument`] naming `--pane` when the fracture crate refuses the pane, or
/// `--pi-curve` for a point count out of its range.
pub fn pi_curve_csv(pane: &PaneSize, points: usize) -> Result<String, BakeError> {
    let plate = fracture::coupling::Pane {
        width: pane.width,
        height: pane.height,
        thickness: pane.thickness,
        material: fracture::coupling::Material::GLASS,
    };
    let curve = fracture::stress::pressure_impulse_curve(&plate, points).map_err(|e| {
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

//! Scene descriptions: the built-in scenes and user scene files (TOML).
//!
//! A scene is charges, objects and settings. Units are SI (metres, kilograms, seconds); angles in
//! degrees where a field name ends in `_deg`. The world is Y-up, like glTF. Every table refuses
//! fields it does not know (the error names the field); optional fields take the defaults
//! documented on each field. See `assets/example-scene.toml` for a commented example.

use blast_core::explosive::{Explosive, UnknownExplosive};
use std::path::{Path, PathBuf};

use serde::Deserialize;

pub use crate::error::SceneError;

/// A whole scene.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Name; output files are called `<name>.glb` and `<name>-pattern.png`. Default `"scene"`.
    #[serde(default = "default_name")]
    pub name: String,
    /// One or more charges.
    pub charges: Vec<ChargeSpec>,
    /// The objects.
    pub objects: Vec<ObjectSpec>,
    /// The ground: a horizontal plane things land on (`[ground]`), drawn in the glTF as a
    /// floor. `None`: no ground.
    #[serde(default)]
    pub ground: Option<GroundSpec>,
    /// Simulation settings.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// Output settings.
    #[serde(default)]
    pub output: OutputSpec,
}

fn default_name() -> String {
    "scene".into()
}

/// An explosive charge.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ChargeSpec {
    /// Centre of the charge, m.
    pub position: [f64; 3],
    /// Mass of explosive, kg (converted to TNT-equivalent mass by `explosive`).
    pub mass: f64,
    /// Explosive name: `tnt` (default), `comp-a3`, `comp-b`, `c4`, `cyclotol`, `hbx-1`,
    /// `hbx-3`, `h6`, `minol-ii`, `octol`, `petn`, `pentolite`, `tetryl`, `tetrytol`, `tnetb`,
    /// `tritonal`, `anfo` (the common names and spellings work too: `C-4`, `Composition B`),
    /// or a number (a custom TNT-equivalence factor). See [`blast_core::explosive`].
    #[serde(default = "default_explosive")]
    pub explosive: ExplosiveSpec,
    /// `free-air` (spherical, default) or `surface` (hemispherical, on the ground).
    #[serde(default)]
    pub burst: BurstSpec,
    /// When the charge goes off, s after the start (default 0). With several charges each
    /// front strikes each panel at its own time and their pulses add.
    #[serde(default)]
    pub detonation_time: f64,
}

impl ChargeSpec {
    /// The explosive, parsed by [`blast_core::explosive::Explosive`]'s one `FromStr`.
    ///
    /// # Errors
    /// The name is not one blast-core knows.
    pub fn explosive(&self) -> Result<Explosive, UnknownExplosive> {
        match &self.explosive {
            ExplosiveSpec::Factor(f) => Ok(Explosive::Custom(*f)),
            ExplosiveSpec::Name(n) => n.parse(),
        }
    }

    /// The TNT-equivalent mass, kg, by the pressure factor (what the bake simulates with).
    ///
    /// # Errors
    /// The name is not one blast-core knows.
    pub fn tnt_mass(&self) -> Result<f64, UnknownExplosive> {
        Ok(self.explosive()?.tnt_equivalent_mass(self.mass))
    }
}

fn default_explosive() -> ExplosiveSpec {
    ExplosiveSpec::Name("tnt".into())
}

/// An explosive, by name or by TNT-equivalence factor.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum ExplosiveSpec {
    /// A named explosive.
    Name(String),
    /// A custom TNT-equivalence factor.
    Factor(f64),
}

/// Burst geometry.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum BurstSpec {
    /// Spherical free-air burst.
    #[default]
    FreeAir,
    /// Hemispherical surface burst.
    Surface,
}

/// An object in the scene.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Name, used for glTF node names.
    pub name: String,
    /// The geometry.
    pub shape: ShapeSpec,
    /// Position of the object's origin, m. Default `[0, 0, 0]`.
    #[serde(default)]
    pub position: [f64; 3],
    /// Rotation as XYZ Euler angles in degrees (applied X, then Y, then Z). Default none.
    #[serde(default)]
    pub rotation_deg: [f64; 3],
    /// Material: `glass`, `brick`, `concrete`, `wood`, `steel` or `frame`. Default `glass` for
    /// panes, `concrete` otherwise.
    #[serde(default)]
    pub material: Option<String>,
    /// Density, kg/m³. Default: the material's.
    #[serde(default)]
    pub density: Option<f64>,
    /// A fixed object (a wall, a frame) does not move; it still casts blast shadows.
    /// Default `false`.
    #[serde(default, rename = "static")]
    pub fixed: bool,
    /// How a pane breaks. Only for `shape.kind = "pane"`; default `coupled` for panes.
    #[serde(default)]
    pub fracture: Option<FractureSpec>,
    /// Repeat the object on a grid (bricks in a wall). Default: one copy.
    #[serde(default)]
    pub array: Option<ArraySpec>,
}

/// A grid of copies of an object in its XY plane: `count[0]` columns along x by `count[1]`
/// rows along y, starting at the object's position. Copies are named `<name>-<row>-<column>`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ArraySpec {
    /// Columns and rows, each 1 to 1000.
    pub count: [u32; 2],
    /// Centre-to-centre spacing along x and y, m.
    pub spacing: [f64; 2],
    /// Shift every other row by half a spacing and drop its last column (stretcher bond, as
    /// bricks are laid). Default false.
    #[serde(default)]
    pub running_bond: bool,
}

/// Geometry of an object.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// A box centred on the object's origin.
    Box {
        /// Full extents along x, y, z, m.
        size: [f64; 3],
    },
    /// A thin rectangular pane in the object's XY plane, centred on its origin, facing +Z.
    Pane {
        /// Width along x, m.
        width: f64,
        /// Height along y, m.
        height: f64,
        /// Thickness along z, m.
        thickness: f64,
    },
    /// A closed triangle mesh from a `.gltf` or `.glb` file (every mesh primitive of the file,
    /// with node transforms applied). A relative path is relative to the scene file.
    Gltf {
        /// The file.
        path: PathBuf,
        /// Uniform scale applied to the file's coordinates. Default 1.
        #[serde(default = "one")]
        scale: f64,
    },
}

fn one() -> f64 {
    1.0
}

/// How a pane fractures.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(tag = "mode", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FractureSpec {
    /// The pane stays whole and is pushed as one body.
    None,
    /// The pane's flaws under its large-deflection stress history decide whether it breaks
    /// (it does with its probability of breakage); the cracks start where the flaws fail, the
    /// Griffith length at the largest stress it breaks under sets the crack length, and the
    /// cracks grow steered in the stress each point breaks under (see the fracture crate's
    /// `coupling` docs).
    Coupled {
        /// Branch angle between the two children of a fork, degrees. Default 35.
        #[serde(default = "default_branch")]
        branch_angle_deg: f64,
        /// Angle variation, degrees. Default 20.
        #[serde(default = "default_variation")]
        angle_variation_deg: f64,
        /// Wiggle probability, 0 to 1. Default 0.3.
        #[serde(default = "default_wiggle_prob")]
        wiggle_probability: f64,
        /// Maximum wiggle angle, degrees. Default 20.
        #[serde(default = "default_wiggle")]
        wiggle_angle_deg: f64,
        /// Pattern crack length per metre of Griffith flaw length at the largest stress the
        /// pane breaks under. Default 3.5e3.
        #[serde(default = "default_crack_scale")]
        crack_scale: f64,
        /// How far each crack extension turns towards the direction across the local σ1, 0
        /// to 1 (0: the paper's directions). Default 1.
        #[serde(default = "one")]
        steering: f64,
        /// The crack length: `"local"`, a_c · (σ1_peak / σ1)², so fragments are smaller
        /// where the stress is higher, or `"uniform"`, a_c everywhere (the paper's). Default
        /// `"local"`.
        #[serde(default)]
        spacing: Spacing,
        /// Whether a crack tip stops where its running crack's stress intensity falls below
        /// the glass's fracture toughness. Default true.
        #[serde(default = "yes")]
        arrest: bool,
        /// How the shards clear the reflected pressure: `"pane"`, over the whole window's
        /// size (its pieces lie edge to edge in its plane when the wave strikes), or
        /// `"fragment"`, each over its own size (the paper's eq. 3, which makes larger pieces
        /// faster, Fig. 14). Default `"pane"`.
        #[serde(default)]
        clearing: Clearing,
    },
    /// The animator's parameters (the paper's uncoupled mode of section 4).
    Manual {
        /// Crack length a_c, m.
        crack_length: f64,
        /// Branch angle between the two children of a fork, degrees. Default 35.
        #[serde(default = "default_branch")]
        branch_angle_deg: f64,
        /// Angle variation, degrees. Default 20.
        #[serde(default = "default_variation")]
        angle_variation_deg: f64,
        /// Wiggle probability, 0 to 1. Default 0.3.
        #[serde(default = "default_wiggle_prob")]
        wiggle_probability: f64,
        /// Maximum wiggle angle, degrees. Default 20.
        #[serde(default = "default_wiggle")]
        wiggle_angle_deg: f64,
        /// Crack origin in pane coordinates (m from the pane's lower-left corner). Default: the
        /// point nearest the charge.
        #[serde(default)]
        origin: Option<[f64; 2]>,
    },
}

/// The crack length of the coupled mode ([`FractureSpec::Coupled`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Spacing {
    /// a_c · (σ1_peak / σ1)²: fine where the stress is high, coarse where it is low.
    #[default]
    Local,
    /// a_c everywhere.
    Uniform,
}

/// How a broken pane's shards clear the reflected pressure ([`FractureSpec::Coupled`]).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Clearing {
    /// Over the pane's size: half its smaller side.
    #[default]
    Pane,
    /// Over each fragment's own size (the paper's).
    Fragment,
}

fn yes() -> bool {
    true
}

fn default_crack_scale() -> f64 {
    fracture::coupling::DEFAULT_FIELD_CRACK_SCALE
}
fn default_branch() -> f64 {
    35.0
}
fn default_variation() -> f64 {
    20.0
}
fn default_wiggle_prob() -> f64 {
    0.3
}
fn default_wiggle() -> f64 {
    20.0
}

/// The look of a crack pattern, whatever sets its size: the fields of a [`FractureSpec`] that
/// become the fracture crate's [`FractureParams`](fracture::FractureParams) of the same names.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternShape {
    /// Angle between the two children of a fork, degrees.
    pub branch_angle_deg: f64,
    /// Random variation of the branch angle, degrees.
    pub angle_variation_deg: f64,
    /// Probability that a straight extension wiggles.
    pub wiggle_probability: f64,
    /// Largest wiggle, degrees.
    pub wiggle_angle_deg: f64,
}

impl FractureSpec {
    /// The pattern's angles and wiggle; `None` for [`FractureSpec::None`].
    pub fn pattern_shape(&self) -> Option<PatternShape> {
        match *self {
            Self::None => None,
            Self::Coupled {
                branch_angle_deg,
                angle_variation_deg,
                wiggle_probability,
                wiggle_angle_deg,
                ..
            }
            | Self::Manual {
                branch_angle_deg,
                angle_variation_deg,
                wiggle_probability,
                wiggle_angle_deg,
                ..
            } => Some(PatternShape {
                branch_angle_deg,
                angle_variation_deg,
                wiggle_probability,
                wiggle_angle_deg,
            }),
        }
    }

    /// The coupled mode with every default: what a pane without a `fracture` table gets.
    pub fn default_coupled() -> Self {
        Self::Coupled {
            branch_angle_deg: default_branch(),
            angle_variation_deg: default_variation(),
            wiggle_probability: default_wiggle_prob(),
            wiggle_angle_deg: default_wiggle(),
            crack_scale: default_crack_scale(),
            steering: 1.0,
            spacing: Spacing::Local,
            arrest: true,
            clearing: Clearing::Pane,
        }
    }
}

/// Simulation settings.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Time step during the loading phase, s. Default 2e-5.
    pub dt: f64,
    /// Time step once every body is ballistic, s, without contacts. Default 1e-3.
    pub ballistic_dt: f64,
    /// Time step of the contact solver once every body has finished loading, s (rapier's
    /// narrow phase runs once a step). Default 1/320 with 2 [`Self::substeps`]: no shard of
    /// the default window dips more than 9 mm into the floor on landing (four seeds), for
    /// 0.6 of the cost of 1/480 with 4; at 1/240 they dip up to 12 mm, at 1/120 up to 4 cm
    /// (the README's table of steps).
    pub contact_dt: f64,
    /// Solver substeps in each contact step, 1 to 64 (rapier solves and integrates the
    /// step's contacts this many times; the narrow phase runs once a step). Default 2.
    pub substeps: u32,
    /// What moving bodies collide with. Default [`Contacts::Full`].
    pub contacts: Contacts,
    /// Longest animation, s. With contacts the animation ends earlier, once every moving body
    /// has come to rest. Default 5 with contacts, 1 without.
    pub duration: Option<f64>,
    /// Gravity, m/s². Default `[0, -9.81, 0]`.
    pub gravity: [f64; 3],
    /// Air density, kg/m³. Default 1.225.
    pub air_density: f64,
    /// Air-resistance multiplier (the paper's over-damped demo uses 1000). Default 1.
    pub damping: f64,
    /// Blast shadows behind other objects. Default true.
    pub occlusion: bool,
    /// Random seed for the crack patterns. Default 1.
    pub seed: u64,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            dt: 2e-5,
            ballistic_dt: 1e-3,
            contact_dt: 1.0 / 320.0,
            substeps: 2,
            contacts: Contacts::Full,
            duration: None,
            gravity: [0.0, -9.81, 0.0],
            air_density: 1.225,
            damping: 1.0,
            occlusion: true,
            seed: 1,
        }
    }
}

impl SimulationSpec {
    /// The longest animation: `duration`, or its default (6 s with contacts: the fastest
    /// shards of the default window leave at about 40 m/s and slide a while once they land;
    /// 1 s without).
    pub fn max_duration(&self) -> f64 {
        self.duration.unwrap_or(match self.contacts {
            Contacts::None => 1.0,
            Contacts::Full | Contacts::Ground => 6.0,
        })
    }
}

/// What the moving bodies collide with once the blast has set them moving (`[simulation]
/// contacts`). The blast loading is the same in every mode.
///
/// The default is `"full"`. `"none"` is the paper's ballistic flight, about 10 times cheaper
/// (the default window: 0.4 s against about 5 s, which includes the 2.1 s the shards take to
/// settle). `crate::contacts` has the details.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Contacts {
    /// Everything: the ground, the fixed objects and each other (rapier3d).
    #[default]
    Full,
    /// The ground only: bodies pass through the fixed objects and each other.
    Ground,
    /// Nothing: the paper's ballistic flight (blast-core's own integrator; the no_std
    /// reference), through the ground too.
    None,
}

/// The ground (`[ground]`): the plane y = `height`, solid below.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct GroundSpec {
    /// Height of the ground plane, m. Default 0.
    pub height: f64,
    /// Coulomb friction coefficient, in [0, 2]. Default 0.6.
    pub friction: f64,
    /// Restitution, in [0, 1]. Default 0.1.
    pub restitution: f64,
}

impl Default for GroundSpec {
    fn default() -> Self {
        Self {
            height: 0.0,
            friction: 0.6,
            restitution: 0.1,
        }
    }
}

/// Output settings.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// Animation samples per second. Default 60.
    pub fps: f64,
    /// Write the crack patterns: `<name>-pattern.png` for the first fractured pane,
    /// `<name>-<pane>-pattern.png` for every other. Default true.
    pub pattern_png: bool,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            fps: 60.0,
            pattern_png: true,
        }
    }
}

/// The built-in scenes: name and one-line description.
pub const BUILT_IN: &[(&str, &str)] = &[
    (
        "window",
        "a glass pane in a frame in a wall, broken by the blast pressure it feels; the shards land on the floor, pile up and come to rest (default)",
    ),
    (
        "window-manual",
        "the same window with the animator's crack parameters (the paper's uncoupled mode)",
    ),
    (
        "window-overdamped",
        "the window with air resistance x1000 (the paper's Fig. 15)",
    ),
    (
        "two-charges",
        "the window with two charges, the second 4 ms after the first: their pulses add",
    ),
    (
        "brick-wall",
        "a wall of individual bricks blown apart, blast shadows on (the paper's Fig. 7)",
    ),
    (
        "facade",
        "a building front: 12 windows and 1,368 loose bricks, 100 kg of TNT 12 m away on the street",
    ),
];

/// The TOML text of a built-in scene.
pub fn built_in_source(name: &str) -> Option<&'static str> {
    match name {
        "window" => Some(include_str!("../../../assets/scenes/window.toml")),
        "window-manual" => Some(include_str!("../../../assets/scenes/window-manual.toml")),
        "window-overdamped" => Some(include_str!(
            "../../../assets/scenes/window-overdamped.toml"
        )),
        "brick-wall" => Some(include_str!("../../../assets/scenes/brick-wall.toml")),
        "two-charges" => Some(include_str!("../../../assets/scenes/two-charges.toml")),
        "facade" => Some(include_str!("../../../assets/scenes/facade.toml")),
        _ => None,
    }
}

/// A scene together with the directory relative paths in it are resolved against.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// The scene.
    pub scene: Scene,
    /// Directory for relative paths (the scene file's directory, or the working directory).
    pub base_dir: PathBuf,
    /// Where it came from, for messages.
    pub source: String,
}

impl LoadedScene {
    /// Parses scene TOML `text`; `source` names it in errors.
    ///
    /// # Errors
    /// A [`SceneError`] naming `source` and the problem (unknown field, missing field, bad value).
    pub fn from_toml(text: &str, source: &str, base_dir: &Path) -> Result<Self, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| SceneError::Parse {
            scene: source.into(),
            message: one_line(&e.to_string()),
        })?;
        let loaded = Self {
            scene,
            base_dir: base_dir.to_path_buf(),
            source: source.into(),
        };
        loaded.check()?;
        Ok(loaded)
    }

    /// A built-in scene by name, or a scene file by path.
    ///
    /// # Errors
    /// Unknown names, unreadable files and invalid contents, as a [`SceneError`].
    pub fn open(name_or_path: &str) -> Result<Self, SceneError> {
        if let Some(text) = built_in_source(name_or_path) {
            return Self::from_toml(
                text,
                &format!("built-in scene '{name_or_path}'"),
                Path::new("."),
            );
        }
        let path = Path::new(name_or_path);
        let looks_like_file = path.extension().is_some() || name_or_path.contains(['/', '\\']);
        if !looks_like_file {
            let names: Vec<&str> = BUILT_IN.iter().map(|(n, _)| *n).collect();
            return Err(SceneError::Unknown {
                name: name_or_path.into(),
                known: names.join(", "),
            });
        }
        let text = std::fs::read_to_string(path).map_err(|error| SceneError::Read {
            path: path.to_path_buf(),
            error,
        })?;
        let base = path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        Self::from_toml(&text, &path.display().to_string(), &base)
    }

    fn fail<T>(&self, problem: String) -> Result<T, SceneError> {
        Err(SceneError::Invalid {
            scene: self.source.clone(),
            problem,
        })
    }

    /// Checks values serde cannot: ranges, finiteness, duplicate names, a scene name that is
    /// a plain file name. [`Self::from_toml`] and [`Self::open`] call it; call it yourself on a
    /// scene built or changed in code ([`crate::simulate`] does).
    ///
    /// # Errors
    /// A [`SceneError::Invalid`] naming the field, its value and the accepted range.
    pub fn check(&self) -> Result<(), SceneError> {
        let s = &self.scene;
        self.check_name()?;
        if s.charges.is_empty() {
            return self.fail("the scene needs at least one [[charges]] entry".into());
        }
        if s.objects.is_empty() {
            return self.fail("the scene needs at least one [[objects]] entry".into());
        }
        for (i, c) in s.charges.iter().enumerate() {
            self.check_charge(i, c)?;
        }
        let mut names = std::collections::BTreeSet::new();
        for (i, o) in s.objects.iter().enumerate() {
            let at = format!("objects[{i}] ('{}')", o.name);
            if !names.insert(o.name.as_str()) {
                return self.fail(format!("{at}: duplicate object name"));
            }
            self.check_object(&at, o)?;
        }
        self.check_time_steps(&s.simulation)?;
        if let Some(g) = &s.ground {
            self.check_ground(g)?;
        }
        self.check_motion(&s.simulation)?;
        let fps = s.output.fps;
        if !(fps.is_finite() && (1.0..=1000.0).contains(&fps)) {
            return self.fail(format!("output.fps must be in [1, 1000], got {fps}"));
        }
        Ok(())
    }

    /// The name becomes `<name>.glb` in the output directory: a plain file stem only.
    fn check_name(&self) -> Result<(), SceneError> {
        let name = &self.scene.name;
        let plain = !name.is_empty()
            && !name.starts_with('.')
            && name.chars().all(|c| {
                !c.is_control()
                    && !matches!(c, '/' | '\\' | ':' | '*' | '?' | '"' | '<' | '>' | '|')
            });
        if !plain {
            return self.fail(format!(
                "name must be a plain file name (no path separators, not starting with '.'), got {name:?}"
            ));
        }
        Ok(())
    }

    /// `charges[i]`: a finite position, a mass > 0, an explosive blast-core knows, a
    /// detonation time ≥ 0.
    fn check_charge(&self, i: usize, c: &ChargeSpec) -> Result<(), SceneError> {
        if !finite3(&c.position) {
            return self.fail(format!(
                "charges[{i}].position must be finite, got {:?}",
                c.position
            ));
        }
        if !(c.mass.is_finite() && c.mass > 0.0) {
            return self.fail(format!(
                "charges[{i}].mass must be a finite number > 0 kg, got {}",
                c.mass
            ));
        }
        if let ExplosiveSpec::Factor(f) = c.explosive
            && !(f.is_finite() && f > 0.0)
        {
            return self.fail(format!(
                "charges[{i}].explosive factor must be > 0, got {f}"
            ));
        }
        if let Err(e) = c.explosive() {
            return self.fail(format!("charges[{i}].explosive: {e}"));
        }
        if !(c.detonation_time.is_finite() && c.detonation_time >= 0.0) {
            return self.fail(format!(
                "charges[{i}].detonation_time must be a finite number ≥ 0 s, got {}",
                c.detonation_time
            ));
        }
        Ok(())
    }

    /// One object, `at` naming it: a finite pose, a density > 0, its shape, its array and its
    /// fracture.
    fn check_object(&self, at: &str, o: &ObjectSpec) -> Result<(), SceneError> {
        if !finite3(&o.position) || !finite3(&o.rotation_deg) {
            return self.fail(format!("{at}: position and rotation_deg must be finite"));
        }
        if let Some(d) = o.density
            && !(d.is_finite() && d > 0.0)
        {
            return self.fail(format!(
                "{at}: density must be a finite number > 0 kg/m^3, got {d}"
            ));
        }
        self.check_shape(at, &o.shape)?;
        if let Some(a) = &o.array {
            self.check_array(at, a)?;
        }
        if o.fracture.is_some() && !matches!(o.shape, ShapeSpec::Pane { .. }) {
            return self.fail(format!(
                "{at}: only panes can fracture (shape.kind = \"pane\")"
            ));
        }
        if let Some(f) = &o.fracture {
            self.check_fracture(at, f)?;
        }
        Ok(())
    }

    /// An object's shape: sizes finite and > 0 m, a glTF scale > 0.
    fn check_shape(&self, at: &str, shape: &ShapeSpec) -> Result<(), SceneError> {
        let positive = |what: &str, v: f64| -> Result<(), SceneError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                self.fail(format!(
                    "{at}: {what} must be a finite number > 0 m, got {v}"
                ))
            }
        };
        match shape {
            ShapeSpec::Box { size } => {
                for v in size {
                    positive("shape.size", *v)?;
                }
            }
            ShapeSpec::Pane {
                width,
                height,
                thickness,
            } => {
                positive("shape.width", *width)?;
                positive("shape.height", *height)?;
                positive("shape.thickness", *thickness)?;
            }
            ShapeSpec::Gltf { scale, .. } => {
                if !(scale.is_finite() && *scale > 0.0) {
                    return self.fail(format!("{at}: shape.scale must be > 0, got {scale}"));
                }
            }
        }
        Ok(())
    }

    /// An object's array: 1 to 1000 columns and rows, spacings finite and > 0 m.
    fn check_array(&self, at: &str, a: &ArraySpec) -> Result<(), SceneError> {
        if a.count.iter().any(|&c| !(1..=1000).contains(&c)) {
            return self.fail(format!(
                "{at}: array.count entries must be in [1, 1000], got {:?}",
                a.count
            ));
        }
        if a.spacing.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
            return self.fail(format!(
                "{at}: array.spacing entries must be finite numbers > 0 m, got {:?}",
                a.spacing
            ));
        }
        Ok(())
    }

    /// A pane's fracture: the mode's own fields, then the pattern's angles and wiggle.
    fn check_fracture(&self, at: &str, f: &FractureSpec) -> Result<(), SceneError> {
        match f {
            FractureSpec::Coupled { crack_scale, .. }
                if !(crack_scale.is_finite() && *crack_scale > 0.0) =>
            {
                return self.fail(format!(
                    "{at}: fracture.crack_scale must be a finite number > 0, got {crack_scale}"
                ));
            }
            FractureSpec::Coupled { steering, .. } if !(0.0..=1.0).contains(steering) => {
                return self.fail(format!(
                    "{at}: fracture.steering must be in [0, 1], got {steering}"
                ));
            }
            FractureSpec::Manual { crack_length, .. }
                if !(crack_length.is_finite() && *crack_length > 0.0) =>
            {
                return self.fail(format!(
                    "{at}: fracture.crack_length must be a finite number > 0 m, got {crack_length}"
                ));
            }
            _ => {}
        }
        let (b, v, p, w) = f.pattern_shape().map_or((35.0, 0.0, 0.0, 0.0), |s| {
            (
                s.branch_angle_deg,
                s.angle_variation_deg,
                s.wiggle_probability,
                s.wiggle_angle_deg,
            )
        });
        if !(b.is_finite() && b > 0.0 && b < 180.0) {
            return self.fail(format!(
                "{at}: fracture.branch_angle_deg must be in (0, 180), got {b}"
            ));
        }
        let angle_ok = |x: f64| (0.0..=180.0).contains(&x);
        if !angle_ok(v) || !angle_ok(w) {
            return self.fail(format!(
                "{at}: fracture angle variation and wiggle angle must be in [0, 180] degrees"
            ));
        }
        if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
            return self.fail(format!(
                "{at}: fracture.wiggle_probability must be in [0, 1], got {p}"
            ));
        }
        Ok(())
    }

    /// The time steps: each finite and > 0 s, and the contact step in [dt, 0.02] s.
    fn check_time_steps(&self, sim: &SimulationSpec) -> Result<(), SceneError> {
        for (what, v) in [
            ("simulation.dt", sim.dt),
            ("simulation.ballistic_dt", sim.ballistic_dt),
            ("simulation.contact_dt", sim.contact_dt),
            ("simulation.duration", sim.max_duration()),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return self.fail(format!("{what} must be a finite number > 0 s, got {v}"));
            }
        }
        if sim.contact_dt > 0.02 || sim.dt > sim.contact_dt {
            return self.fail(format!(
                "simulation.contact_dt must be in [simulation.dt, 0.02] s, got {}",
                sim.contact_dt
            ));
        }
        if !(1..=64).contains(&sim.substeps) {
            return self.fail(format!(
                "simulation.substeps must be an integer in [1, 64], got {}",
                sim.substeps
            ));
        }
        Ok(())
    }

    /// The ground: a finite height, friction in [0, 2], restitution in [0, 1], every charge
    /// above it.
    fn check_ground(&self, g: &GroundSpec) -> Result<(), SceneError> {
        if !g.height.is_finite() {
            return self.fail(format!("ground.height must be finite, got {}", g.height));
        }
        if !(0.0..=2.0).contains(&g.friction) {
            return self.fail(format!(
                "ground.friction must be in [0, 2], got {}",
                g.friction
            ));
        }
        if !(0.0..=1.0).contains(&g.restitution) {
            return self.fail(format!(
                "ground.restitution must be in [0, 1], got {}",
                g.restitution
            ));
        }
        for (i, c) in self.scene.charges.iter().enumerate() {
            if c.position[1] < g.height {
                return self.fail(format!(
                    "charges[{i}] is below the ground: position y = {} m, ground.height = {} m",
                    c.position[1], g.height
                ));
            }
        }
        Ok(())
    }

    /// What moves the bodies: the loading step no longer than the ballistic one, finite
    /// gravity, air density and damping finite and ≥ 0.
    fn check_motion(&self, sim: &SimulationSpec) -> Result<(), SceneError> {
        if sim.dt > sim.ballistic_dt {
            return self.fail(format!(
                "simulation.dt ({}) must not exceed simulation.ballistic_dt ({})",
                sim.dt, sim.ballistic_dt
            ));
        }
        if !finite3(&sim.gravity) {
            return self.fail("simulation.gravity must be finite".into());
        }
        if !(sim.air_density.is_finite() && sim.air_density >= 0.0) {
            return self.fail(format!(
                "simulation.air_density must be a finite number >= 0 kg/m^3, got {}",
                sim.air_density
            ));
        }
        if !(sim.damping.is_finite() && sim.damping >= 0.0) {
            return self.fail(format!(
                "simulation.damping must be a finite number >= 0, got {}",
                sim.damping
            ));
        }
        Ok(())
    }
}

/// Whether every coordinate is finite.
fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The first line of a (possibly multi-line) parser message, trimmed.
fn one_line(text: &str) -> String {
    let mut lines = text.lines().map(str::trim).filter(|l| {
        !l.is_empty() && !l.starts_with('|') && !l.chars().all(|c| c == '^' || c == ' ')
    });
    let first = lines.next().unwrap_or("invalid scene").to_string();
    // toml puts "TOML parse error at line L, column C" first and the reason after it.
    match lines.find(|l| !l.chars().next().is_some_and(|c| c.is_ascii_digit())) {
        Some(reason) if first.starts_with("TOML parse error") => format!(
            "{}: {reason}",
            first.trim_start_matches("TOML parse error at ")
        ),
        _ => first,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_scene_parses() {
        for (name, _) in BUILT_IN {
            LoadedScene::open(name).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn the_commented_example_parses() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/example-scene.toml"
        );
        let s = LoadedScene::open(path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.scene.name, "shed-window");
        assert_eq!(s.scene.objects.len(), 3);
    }

    #[test]
    fn unknown_fields_are_named() {
        let text = "[[charges]]\nposition=[0,0,0]\nmass=1\nfrobnicate=2\n[[objects]]\nname='a'\nshape={kind='box',size=[1,1,1]}\n";
        let e = LoadedScene::from_toml(text, "x.toml", Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.toml") && e.contains("frobnicate"), "{e}");
        assert!(!e.contains('\n'), "{e}");
    }

    #[test]
    fn bad_values_are_refused() {
        let base = "[[objects]]\nname='a'\nshape={kind='box',size=[1,1,1]}\n";
        for (charge, needle) in [
            ("position=[0,0,0]\nmass=0", "mass"),
            ("position=[0,0,0]\nmass=-1", "mass"),
            ("position=[0,0,0]\nmass=1\nburst='sideways'", "sideways"),
        ] {
            let text = format!("[[charges]]\n{charge}\n{base}");
            let e = LoadedScene::from_toml(&text, "x.toml", Path::new("."))
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{e}");
        }
        // The coupled mode's steering, spacing and arrest.
        let pane = "[[charges]]\nposition=[0,0,3]\nmass=1\n[[objects]]\nname='p'\n\
                    shape={kind='pane',width=1,height=1,thickness=0.006}\n";
        for (fracture, needle) in [
            ("{mode='coupled', steering=1.5}", "fracture.steering"),
            ("{mode='coupled', steering=-0.1}", "fracture.steering"),
            ("{mode='coupled', spacing='even'}", "even"),
            ("{mode='coupled', arrest=1}", "expected a boolean"),
            ("{mode='coupled', clearing='edge'}", "edge"),
        ] {
            let text = format!("{pane}fracture = {fracture}\n");
            let e = LoadedScene::from_toml(&text, "x.toml", Path::new("."))
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{fracture}: {e}");
        }
        let text = format!(
            "{pane}fracture = {{mode='coupled', steering=0.5, spacing='uniform', arrest=false, clearing='fragment'}}\n"
        );
        let ok = LoadedScene::from_toml(&text, "x.toml", Path::new(".")).unwrap();
        assert!(matches!(
            ok.scene.objects[0].fracture,
            Some(FractureSpec::Coupled {
                steering: 0.5,
                spacing: Spacing::Uniform,
                arrest: false,
                ..
            })
        ));
        let e = LoadedScene::open("no-such-scene").unwrap_err().to_string();
        assert!(
            e.contains("unknown scene") && e.contains("brick-wall"),
            "{e}"
        );
        let e = LoadedScene::open("missing/file.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("missing/file.toml"), "{e}");
    }

    /// A valid scene built in code: a charge, a pane, an array of boxes and a glTF mesh, on
    /// the ground.
    fn valid() -> LoadedScene {
        let object = |name: &str, shape: ShapeSpec| ObjectSpec {
            name: name.into(),
            shape,
            position: [0.0, 1.0, 0.0],
            rotation_deg: [0.0; 3],
            material: None,
            density: None,
            fixed: false,
            fracture: None,
            array: None,
        };
        let mut pane = object(
            "pane",
            ShapeSpec::Pane {
                width: 1.0,
                height: 1.0,
                thickness: 0.006,
            },
        );
        pane.fracture = Some(FractureSpec::default_coupled());
        let mut bricks = object(
            "bricks",
            ShapeSpec::Box {
                size: [0.2, 0.1, 0.1],
            },
        );
        bricks.array = Some(ArraySpec {
            count: [4, 3],
            spacing: [0.25, 0.125],
            running_bond: true,
        });
        let mesh = object(
            "statue",
            ShapeSpec::Gltf {
                path: "statue.glb".into(),
                scale: 1.0,
            },
        );
        LoadedScene {
            scene: Scene {
                name: "valid".into(),
                charges: vec![ChargeSpec {
                    position: [0.0, 1.0, 3.0],
                    mass: 1.0,
                    explosive: default_explosive(),
                    burst: BurstSpec::FreeAir,
                    detonation_time: 0.0,
                }],
                objects: vec![pane, bricks, mesh],
                ground: Some(GroundSpec::default()),
                simulation: SimulationSpec::default(),
                output: OutputSpec::default(),
            },
            base_dir: PathBuf::from("."),
            source: "code".into(),
        }
    }

    type Change = fn(&mut Scene);

    /// The pane's coupled fields, to change one.
    fn coupled(s: &mut Scene) -> (&mut f64, &mut f64, &mut f64, &mut f64, &mut f64, &mut f64) {
        match s.objects[0].fracture.as_mut() {
            Some(FractureSpec::Coupled {
                branch_angle_deg,
                angle_variation_deg,
                wiggle_probability,
                wiggle_angle_deg,
                crack_scale,
                steering,
                ..
            }) => (
                branch_angle_deg,
                angle_variation_deg,
                wiggle_probability,
                wiggle_angle_deg,
                crack_scale,
                steering,
            ),
            _ => unreachable!(),
        }
    }

    /// Every bad value, the field its message must name and the accepted range it must give.
    const BAD: &[(Change, &str, &str)] = &[
        (|s| s.name = "../up".into(), "name", "plain file name"),
        (|s| s.charges.clear(), "[[charges]]", "at least one"),
        (|s| s.objects.clear(), "[[objects]]", "at least one"),
        (
            |s| s.charges[0].position[2] = f64::NAN,
            "charges[0].position",
            "finite",
        ),
        (|s| s.charges[0].mass = 0.0, "charges[0].mass", "> 0 kg"),
        (
            |s| s.charges[0].mass = f64::INFINITY,
            "charges[0].mass",
            "> 0 kg",
        ),
        (
            |s| s.charges[0].explosive = ExplosiveSpec::Factor(-1.0),
            "charges[0].explosive",
            "> 0",
        ),
        (
            |s| s.charges[0].explosive = ExplosiveSpec::Name("cheese".into()),
            "charges[0].explosive",
            "cheese",
        ),
        (
            |s| s.charges[0].detonation_time = -1e-3,
            "charges[0].detonation_time",
            "≥ 0 s",
        ),
        (
            |s| s.objects[2].name = "pane".into(),
            "objects[2] ('pane')",
            "duplicate object name",
        ),
        (
            |s| s.objects[0].position[0] = f64::INFINITY,
            "position and rotation_deg",
            "finite",
        ),
        (
            |s| s.objects[0].rotation_deg[1] = f64::NAN,
            "position and rotation_deg",
            "finite",
        ),
        (
            |s| s.objects[1].density = Some(0.0),
            "objects[1] ('bricks'): density",
            "> 0 kg/m^3",
        ),
        (
            |s| {
                s.objects[1].shape = ShapeSpec::Box {
                    size: [0.2, -0.1, 0.1],
                }
            },
            "shape.size",
            "> 0 m",
        ),
        (
            |s| {
                s.objects[0].shape = ShapeSpec::Pane {
                    width: 0.0,
                    height: 1.0,
                    thickness: 0.006,
                }
            },
            "shape.width",
            "> 0 m",
        ),
        (
            |s| {
                s.objects[0].shape = ShapeSpec::Pane {
                    width: 1.0,
                    height: f64::NAN,
                    thickness: 0.006,
                }
            },
            "shape.height",
            "> 0 m",
        ),
        (
            |s| {
                s.objects[0].shape = ShapeSpec::Pane {
                    width: 1.0,
                    height: 1.0,
                    thickness: f64::INFINITY,
                }
            },
            "shape.thickness",
            "> 0 m",
        ),
        (
            |s| {
                s.objects[2].shape = ShapeSpec::Gltf {
                    path: "statue.glb".into(),
                    scale: 0.0,
                }
            },
            "shape.scale",
            "> 0",
        ),
        (
            |s| s.objects[1].array.as_mut().unwrap().count = [0, 3],
            "array.count",
            "[1, 1000]",
        ),
        (
            |s| s.objects[1].array.as_mut().unwrap().count = [4, 1001],
            "array.count",
            "[1, 1000]",
        ),
        (
            |s| s.objects[1].array.as_mut().unwrap().spacing = [0.25, -0.1],
            "array.spacing",
            "> 0 m",
        ),
        (
            |s| s.objects[1].fracture = Some(FractureSpec::None),
            "objects[1] ('bricks')",
            "only panes can fracture",
        ),
        (|s| *coupled(s).4 = 0.0, "fracture.crack_scale", "> 0"),
        (|s| *coupled(s).5 = 1.5, "fracture.steering", "[0, 1]"),
        (|s| *coupled(s).5 = -0.1, "fracture.steering", "[0, 1]"),
        (
            |s| *coupled(s).0 = 180.0,
            "fracture.branch_angle_deg",
            "(0, 180)",
        ),
        (
            |s| *coupled(s).0 = 0.0,
            "fracture.branch_angle_deg",
            "(0, 180)",
        ),
        (
            |s| *coupled(s).1 = 181.0,
            "angle variation",
            "[0, 180] degrees",
        ),
        (|s| *coupled(s).3 = -1.0, "wiggle angle", "[0, 180] degrees"),
        (
            |s| *coupled(s).2 = 1.5,
            "fracture.wiggle_probability",
            "[0, 1]",
        ),
        (
            |s| {
                s.objects[0].fracture = Some(FractureSpec::Manual {
                    crack_length: 0.0,
                    branch_angle_deg: 35.0,
                    angle_variation_deg: 20.0,
                    wiggle_probability: 0.3,
                    wiggle_angle_deg: 20.0,
                    origin: None,
                })
            },
            "fracture.crack_length",
            "> 0 m",
        ),
        (|s| s.simulation.dt = 0.0, "simulation.dt", "> 0 s"),
        (
            |s| s.simulation.ballistic_dt = f64::NAN,
            "simulation.ballistic_dt",
            "> 0 s",
        ),
        (
            |s| s.simulation.contact_dt = -1.0,
            "simulation.contact_dt",
            "> 0 s",
        ),
        (
            |s| s.simulation.duration = Some(0.0),
            "simulation.duration",
            "> 0 s",
        ),
        (
            |s| s.simulation.contact_dt = 0.03,
            "simulation.contact_dt",
            "[simulation.dt, 0.02] s",
        ),
        (
            |s| s.simulation.contact_dt = 1e-5,
            "simulation.contact_dt",
            "[simulation.dt, 0.02] s",
        ),
        (
            |s| s.ground.as_mut().unwrap().height = f64::NAN,
            "ground.height",
            "finite",
        ),
        (
            |s| s.ground.as_mut().unwrap().friction = 2.5,
            "ground.friction",
            "[0, 2]",
        ),
        (
            |s| s.ground.as_mut().unwrap().restitution = -0.1,
            "ground.restitution",
            "[0, 1]",
        ),
        (
            |s| s.ground.as_mut().unwrap().height = 1.5,
            "charges[0] is below the ground",
            "ground.height = 1.5 m",
        ),
        (
            |s| {
                s.simulation.dt = 2e-3;
                s.simulation.contact_dt = 4e-3;
            },
            "simulation.dt (0.002)",
            "must not exceed simulation.ballistic_dt (0.001)",
        ),
        (
            |s| s.simulation.gravity[1] = f64::NEG_INFINITY,
            "simulation.gravity",
            "finite",
        ),
        (
            |s| s.simulation.air_density = -1.0,
            "simulation.air_density",
            ">= 0 kg/m^3",
        ),
        (
            |s| s.simulation.damping = f64::NAN,
            "simulation.damping",
            ">= 0",
        ),
        (|s| s.output.fps = 0.5, "output.fps", "[1, 1000]"),
        (|s| s.output.fps = 1000.5, "output.fps", "[1, 1000]"),
    ];

    #[test]
    fn check_refuses_each_bad_value_naming_the_field_and_its_range() {
        valid().check().unwrap_or_else(|e| panic!("{e}"));
        for (k, (change, field, range)) in BAD.iter().enumerate() {
            let mut scene = valid();
            change(&mut scene.scene);
            let e = scene
                .check()
                .map(|()| "accepted".to_string())
                .unwrap_or_else(|e| e.to_string());
            assert!(
                e.starts_with("code: ") && e.contains(field) && e.contains(range),
                "case {k} ({field}): {e}"
            );
            assert!(!e.contains('\n'), "{e}");
        }
    }

    #[test]
    fn check_accepts_the_ends_of_each_closed_range() {
        let ends: &[Change] = &[
            |s| *coupled(s).5 = 0.0,
            |s| *coupled(s).5 = 1.0,
            |s| *coupled(s).2 = 1.0,
            |s| *coupled(s).1 = 180.0,
            |s| s.objects[1].array.as_mut().unwrap().count = [1, 1000],
            |s| s.ground.as_mut().unwrap().friction = 2.0,
            |s| s.ground.as_mut().unwrap().restitution = 1.0,
            |s| s.ground.as_mut().unwrap().height = 1.0,
            |s| s.simulation.contact_dt = 0.02,
            |s| s.simulation.contact_dt = s.simulation.dt,
            |s| s.simulation.air_density = 0.0,
            |s| s.output.fps = 1.0,
            |s| s.output.fps = 1000.0,
            |s| s.charges[0].detonation_time = 0.0,
            |s| s.ground = None,
        ];
        for (k, change) in ends.iter().enumerate() {
            let mut scene = valid();
            change(&mut scene.scene);
            assert!(scene.check().is_ok(), "case {k}: {:?}", scene.check());
        }
    }

    /// The first problem found is reported: the charges before the objects, the objects in
    /// order, the simulation after them.
    #[test]
    fn check_reports_the_first_problem() {
        let mut scene = valid();
        scene.scene.output.fps = 0.0;
        scene.scene.simulation.damping = -1.0;
        scene.scene.objects[2].density = Some(-1.0);
        scene.scene.objects[1].density = Some(-1.0);
        scene.scene.charges[0].mass = -1.0;
        let mut seen = Vec::new();
        for needle in [
            "charges[0].mass",
            "objects[1]",
            "objects[2]",
            "simulation.damping",
            "output.fps",
        ] {
            let e = scene.check().unwrap_err().to_string();
            assert!(e.contains(needle), "{needle}: {e}");
            seen.push(e);
            match needle {
                "charges[0].mass" => scene.scene.charges[0].mass = 1.0,
                "objects[1]" => scene.scene.objects[1].density = None,
                "objects[2]" => scene.scene.objects[2].density = None,
                "simulation.damping" => scene.scene.simulation.damping = 1.0,
                _ => scene.scene.output.fps = 60.0,
            }
        }
        assert!(scene.check().is_ok());
    }

    #[test]
    fn a_scene_name_cannot_leave_the_output_directory() {
        let body = "[[charges]]\nposition=[0,0,3]\nmass=1\n[[objects]]\nname='a'\nshape={kind='box',size=[1,1,1]}\n";
        for name in ["../up", "/abs", "a/b", "a\\\\b", "", ".hidden", "c:d"] {
            let text = format!("name = {name:?}\n{body}");
            let e = LoadedScene::from_toml(&text, "x.toml", Path::new("."))
                .unwrap_err()
                .to_string();
            assert!(e.contains("plain file name"), "{name:?}: {e}");
        }
        let ok = LoadedScene::from_toml(
            &format!("name = \"my-window_2\"\n{body}"),
            "x.toml",
            Path::new("."),
        );
        assert!(ok.is_ok(), "{ok:?}");
        // A scene changed in code is checked again before it is simulated.
        let mut scene = ok.unwrap();
        scene.scene.name = "../escape".into();
        let e = crate::simulate(&scene, &crate::Overrides::default(), |_| {}).unwrap_err();
        assert!(e.to_string().contains("plain file name"), "{e}");
    }
}

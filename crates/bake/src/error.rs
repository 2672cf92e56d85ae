//! The errors of the bake: every one names the file, scene, object or argument at fault and
//! the problem, in one line. The `bake` command prints it and exits with status 2; nothing is
//! written.

use std::path::PathBuf;

use blast_core::BlastError;

/// Why a scene could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// Neither a built-in scene nor a file name.
    #[error("{name}: unknown scene; built-in scenes are {known} (or give a .toml file)")]
    Unknown {
        /// The name given.
        name: String,
        /// The built-in scenes, comma-separated.
        known: String,
    },
    /// The scene file cannot be read.
    #[error("{}: cannot read the scene file: {error}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        error: std::io::Error,
    },
    /// Not valid scene TOML: a syntax error, an unknown or missing field, a wrong type.
    #[error("{scene}: {message}")]
    Parse {
        /// The file or built-in scene.
        scene: String,
        /// The parser's message, one line.
        message: String,
    },
    /// A value out of its range (the message names the field, the value and the range).
    #[error("{scene}: {problem}")]
    Invalid {
        /// The file or built-in scene.
        scene: String,
        /// The field, its value and the accepted range.
        problem: String,
    },
}

/// What went wrong in a bake, `bake fracture`, `bake curves` or `bake reflect`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BakeError {
    /// A command-line argument out of range.
    #[error("invalid {arg} value '{value}': expected {expected}")]
    Argument {
        /// The argument, such as `--fps`.
        arg: String,
        /// The value given.
        value: String,
        /// The accepted range, in words.
        expected: String,
    },
    /// The scene could not be read.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The scene has an explosive the bake does not know.
    #[error("{scene}: charges[{index}].explosive: {error}")]
    UnknownExplosive {
        /// The scene.
        scene: String,
        /// Which charge.
        index: usize,
        /// The name given, and the names that would have been accepted.
        error: blast_core::explosive::UnknownExplosive,
    },
    /// More charges than the simulation takes ([`crate::pipeline::MAX_CHARGES`]).
    #[error("{scene}: the simulation takes at most 16 charges; this scene has {count}")]
    TooManyCharges {
        /// The scene.
        scene: String,
        /// Charges in the scene.
        count: usize,
    },
    /// A charge inside an object.
    #[error("{scene}: the charge at {position:?} is inside object '{object}'")]
    ChargeInside {
        /// The scene.
        scene: String,
        /// The charge's position, m.
        position: [f64; 3],
        /// The object.
        object: String,
    },
    /// An object with a material the bake does not know.
    #[error("{scene}: object '{object}': unknown material '{material}' (known: {known})")]
    UnknownMaterial {
        /// The scene.
        scene: String,
        /// The object.
        object: String,
        /// The material given.
        material: String,
        /// The known materials, comma-separated.
        known: String,
    },
    /// blast-core refused something of the scene: `at` says what (`charges[0]`,
    /// `object 'pane'`, `object 'pane' shard 3`, `simulation`).
    #[error("{scene}: {at}: {error}")]
    Blast {
        /// The scene.
        scene: String,
        /// The part of the scene.
        at: String,
        /// blast-core's error (it names the parameter, value and range).
        #[source]
        error: BlastError,
    },
    /// The fracture of a pane failed.
    #[error("{scene}: object '{object}': {error}")]
    Fracture {
        /// The scene.
        scene: String,
        /// The pane.
        object: String,
        /// The fracture crate's error.
        #[source]
        error: fracture::shatter::ShatterError,
    },
    /// A body's collider for the contact simulation could not be built (a shard whose pieces
    /// have no convex hull, a degenerate mesh).
    #[error("{scene}: {at}: no collider for the contact simulation: {reason}")]
    Collider {
        /// The scene.
        scene: String,
        /// The object or shard.
        at: String,
        /// What is wrong.
        reason: String,
    },
    /// The glTF document is invalid (a bug: the bake builds it).
    #[error("{scene}: {error}")]
    Gltf {
        /// The scene.
        scene: String,
        /// What is wrong with the document.
        #[source]
        error: crate::glb::GlbError,
    },
    /// The coupling of a pane to the charge failed (a pane too narrow for the grid, a charge
    /// on the pane).
    #[error("{scene}: object '{object}': {error}")]
    Coupling {
        /// The scene.
        scene: String,
        /// The pane.
        object: String,
        /// The fracture crate's error.
        #[source]
        error: fracture::coupling::CouplingError,
    },
    /// `bake fracture` could not grow or triangulate the pattern.
    #[error("{0}")]
    Pattern(#[source] fracture::shatter::ShatterError),
    /// A glTF mesh file that cannot be used.
    #[error("{}: {problem}", path.display())]
    MeshFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        problem: String,
    },
    /// A file that cannot be written (nothing was replaced).
    #[error("{}: {action}: {error}", path.display())]
    Write {
        /// The file or directory.
        path: PathBuf,
        /// What failed, such as `cannot write`.
        action: &'static str,
        /// The operating system's error.
        #[source]
        error: std::io::Error,
    },
    /// Standard output cannot be written.
    #[error("cannot write the output: {0}")]
    Output(#[from] std::io::Error),
    /// An image cannot be encoded.
    #[error("cannot encode the {what}: {message}")]
    Encode {
        /// PNG or the contact sheet.
        what: &'static str,
        /// The encoder's message.
        message: String,
    },
    /// `--frames` with a `bake` that has no renderer.
    #[error("--frames needs the GPU renderer, which this build of bake leaves out; run: {command}")]
    NoRenderer {
        /// The command that has it, with the same arguments.
        command: String,
    },
    /// The renderer failed.
    #[error("--frames: {0}")]
    Render(String),
}

impl BakeError {
    /// [`BakeError::Argument`] for `arg` with the offending `value` and the `expected` range.
    pub fn argument(arg: &str, value: impl std::fmt::Display, expected: &str) -> Self {
        Self::Argument {
            arg: arg.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// [`BakeError::Blast`] for `error` at `at` in `scene`.
    pub(crate) fn blast(scene: &str, at: impl Into<String>, error: BlastError) -> Self {
        Self::Blast {
            scene: scene.into(),
            at: at.into(),
            error,
        }
    }
}

//! Blast mode: opening scenes, scene files and glTF meshes; exporting the animation.

use super::*;

impl BlastMode {
    /// Loads the built-in scene or scene file `name_or_path`.
    ///
    /// # Errors
    /// The scene loader's message (file, field, problem).
    pub fn open_scene(&mut self, name_or_path: &str) -> Result<String, String> {
        if crate::platform::WEB
            && !bake::scene::BUILT_IN
                .iter()
                .any(|(n, _)| *n == name_or_path)
        {
            return Err(format!(
                "{name_or_path}: the browser cannot open files by path; drop the file on the \
                 page instead, or pick a built-in scene"
            ));
        }
        let loaded = LoadedScene::open(name_or_path).map_err(|e| e.to_string())?;
        self.open_loaded(loaded)
    }

    /// Shows `loaded`, still, with the knobs set to its values.
    fn open_loaded(&mut self, loaded: LoadedScene) -> Result<String, String> {
        let doc = preview::scene_document(&loaded)?;
        let c = &loaded.scene.charges[0];
        let standoff = DVec3::from_array(c.position).distance(target_point(&loaded));
        self.knobs = Some(Knobs {
            charge_mass: c.mass,
            standoff,
            damping: loaded.scene.simulation.damping,
            gravity: -loaded.scene.simulation.gravity[1],
            contacts: loaded.scene.simulation.contacts,
        });
        let msg = format!(
            "loaded {} ({} objects, {} nodes)",
            loaded.source,
            loaded.scene.objects.len(),
            doc.nodes.len()
        );
        self.loaded = Some(loaded);
        self.show(doc, false);
        Ok(msg)
    }

    /// Plays the animated document `doc` read from the file `name` (no scene behind it, so no
    /// knobs); returns the status line.
    fn play(&mut self, doc: Document, name: &str) -> String {
        self.loaded = None;
        self.knobs = None;
        let n = doc.nodes.len();
        let d = doc.animations[0].times.last().copied().unwrap_or(0.0);
        self.show(doc, true);
        format!("playing {name}: {n} nodes, {d:.2} s")
    }

    /// Opens a file dropped on the page from its bytes (the browser gives no path): a scene
    /// (`.toml`; the meshes it names by path cannot be read there) or a glTF (`.glb`/`.gltf`,
    /// embedded buffers only), as [`Self::open_path`].
    ///
    /// # Errors
    /// A message naming the file and the problem; the current scene stays.
    pub fn open_bytes(
        &mut self,
        settings: &mut BlastSettings,
        name: &str,
        bytes: &[u8],
    ) -> Result<String, String> {
        let ext = Path::new(name)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        let msg = match ext.as_str() {
            "toml" => {
                let text = std::str::from_utf8(bytes)
                    .map_err(|_| format!("{name}: not a text (UTF-8) scene file"))?;
                let loaded = LoadedScene::from_toml(text, name, Path::new("."))
                    .map_err(|e| e.to_string())?;
                self.open_loaded(loaded)?
            }
            "glb" | "gltf" => {
                let doc = preview::read_animated_gltf_bytes(name, bytes)?;
                if doc.animations.is_empty() {
                    return Err(format!(
                        "{name}: a still mesh needs its file on disk to simulate; in the \
                         browser, drop a baked (animated) .glb or a scene (.toml)"
                    ));
                }
                self.play(doc, name)
            }
            _ => {
                return Err(format!(
                    "{name}: not a scene (.toml) or glTF (.glb, .gltf) file"
                ));
            }
        };
        settings.scene = name.into();
        Ok(msg)
    }

    /// Opens a dropped or typed file: a scene (`.toml`), or a glTF (`.glb`/`.gltf`) — an animated
    /// one (a bake's output) plays back; a still mesh is put 3 m in front of a 1 kg charge.
    ///
    /// # Errors
    /// A message naming the file and the problem; the current scene stays.
    pub fn open_path(
        &mut self,
        ctx: &egui::Context,
        settings: &mut BlastSettings,
        path: &Path,
    ) -> Result<String, String> {
        let _ = ctx;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .unwrap_or_default();
        let text = path.display().to_string();
        let msg = match ext.as_str() {
            "toml" => self.open_scene(&text)?,
            "glb" | "gltf" => {
                let doc = preview::read_animated_gltf(path)?;
                if doc.animations.is_empty() {
                    self.open_mesh(path)?
                } else {
                    self.play(doc, &text)
                }
            }
            _ => {
                return Err(format!(
                    "{text}: not a scene (.toml) or glTF (.glb, .gltf) file"
                ));
            }
        };
        settings.scene = text;
        Ok(msg)
    }

    pub(super) fn open_mesh(&mut self, path: &Path) -> Result<String, String> {
        use bake::scene::{ChargeSpec, ObjectSpec, OutputSpec, Scene, SimulationSpec};
        let object = ObjectSpec {
            name: path
                .file_stem()
                .and_then(|s| s.to_str())
                .unwrap_or("mesh")
                .into(),
            shape: ShapeSpec::Gltf {
                path: path.to_path_buf(),
                scale: 1.0,
            },
            position: [0.0, 1.0, 0.0],
            rotation_deg: [0.0; 3],
            material: None,
            density: None,
            fixed: false,
            fracture: None,
            array: None,
        };
        let scene = Scene {
            name: object.name.clone(),
            charges: vec![ChargeSpec {
                position: [0.0, 1.0, 3.0],
                mass: 1.0,
                explosive: bake::scene::ExplosiveSpec::Name("tnt".into()),
                burst: BurstSpec::FreeAir,
                detonation_time: 0.0,
            }],
            objects: vec![object],
            ground: Some(bake::scene::GroundSpec::default()),
            simulation: SimulationSpec::default(),
            output: OutputSpec::default(),
        };
        let loaded = LoadedScene {
            scene,
            base_dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
            source: path.display().to_string(),
        };
        let doc = preview::scene_document(&loaded)?;
        self.knobs = Some(Knobs {
            charge_mass: 1.0,
            standoff: 2.0,
            damping: 1.0,
            gravity: 9.81,
            contacts: bake::scene::Contacts::Full,
        });
        self.loaded = Some(loaded);
        self.show(doc, false);
        Ok(format!("loaded mesh {}", path.display()))
    }

    /// Writes the shown animation as `<name>.glb` into `dir` (atomically; in the browser, a
    /// download), the bytes `bake` writes for the same scene.
    ///
    /// # Errors
    /// A message naming the file.
    pub fn export_glb(&self, dir: &Path) -> Result<String, String> {
        let doc = self.doc.as_ref().ok_or("nothing to export")?;
        if !self.animated {
            return Err("simulate first: the still scene has no animation to export".into());
        }
        let name = self
            .loaded
            .as_ref()
            .map_or("animation".to_string(), |s| s.scene.name.clone());
        let bytes = doc.to_glb().map_err(|e| e.to_string())?;
        crate::platform::save(dir, &format!("{name}.glb"), &bytes)
    }
}

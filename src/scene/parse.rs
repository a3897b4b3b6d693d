//! Reading a scene: RON text to a [`Scene`], `--set key=value` overrides, and the parser's
//! errors turned into ones that name the field and its allowed range.

use super::*;

impl Scene {
    /// Parse and validate a scene from RON text.
    pub fn from_ron(text: &str) -> Result<Scene, SceneError> {
        // A UTF-8 byte order mark (as some editors write) is not part of the scene.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let scene: Scene = ron_options()
            .from_str(text)
            .map_err(|e| parse_error(text, &e))?;
        scene.validate()?;
        Ok(scene)
    }

    /// Read a scene file; relative packing file paths are resolved against its folder.
    /// The packing it names is not read here: `run::prepare` reads and checks it.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = crate::io::input::read_text(path, "scene file").map_err(SceneError::File)?;
        let mut scene = Scene::from_ron(&text).map_err(|e| match e {
            SceneError::Parse(m) => SceneError::Parse(format!("{}:{m}", path.display())),
            other => other,
        })?;
        scene.absolute_packing_path(path.parent().unwrap_or(Path::new(".")));
        Ok(scene)
    }

    /// Make the packing file path of an off-lattice scene (`initial: File` or `Import`)
    /// absolute: a relative one is taken from `base`, then canonicalised where it exists,
    /// so that the resolved scene written to a run directory loads from anywhere. Returns
    /// whether the scene names a packing file.
    pub fn absolute_packing_path(&mut self, base: &Path) -> bool {
        let Scene::OffLattice(s) = self else {
            return false;
        };
        let p = match &mut s.initial {
            InitialPacking::File(p) => p,
            InitialPacking::Import(i) => &mut i.path,
            _ => return false,
        };
        if p.is_relative() {
            *p = base.join(&*p);
        }
        if let Ok(abs) = std::fs::canonicalize(&*p) {
            *p = abs;
        }
        true
    }

    pub fn default_scene() -> Scene {
        Scene::from_ron(DEFAULT_SCENE).expect("the embedded default scene is valid")
    }

    /// A scene crumble wrote itself (a run's `scene.ron`). A lattice scene written before
    /// the lattice's default offset became `Random` leaves `mesh_offset` out for the mesh
    /// fixed at the origin, then the default; today every written lattice scene names its
    /// offset, so a crumble-written lattice scene without the field is read as
    /// `Fixed(0, 0)`, the run it records, and never as a run of today's default.
    pub fn from_recorded_ron(text: &str) -> Result<Scene, SceneError> {
        let mut scene = Scene::from_ron(text)?;
        if let Scene::Lattice(l) = &mut scene {
            if Scene::recorded_before_lattice_offsets(text) {
                l.mesh_offset = MeshOffset::Fixed(0, 0);
            }
        }
        Ok(scene)
    }

    /// Does a lattice scene (or sweep) text crumble wrote leave the mesh offset out, as
    /// every one did while the fixed mesh was the lattice's default?
    pub fn recorded_before_lattice_offsets(text: &str) -> bool {
        !text.contains("mesh_offset")
    }

    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::default().extensions(
            ron::extensions::Extensions::IMPLICIT_SOME
                | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
        );
        ron_options()
            .to_string_pretty(self, config)
            .expect("a scene serialises")
    }

    pub fn generations(&self) -> u32 {
        match self {
            Scene::OffLattice(s) => s.generations,
            Scene::Lattice(s) => s.generations,
        }
    }

    pub fn seed(&self) -> u64 {
        match self {
            Scene::OffLattice(s) => s.seed,
            Scene::Lattice(s) => s.seed,
        }
    }

    pub fn output(&self) -> &OutputOptions {
        match self {
            Scene::OffLattice(s) => &s.output,
            Scene::Lattice(s) => &s.output,
        }
    }

    pub fn validate(&self) -> Result<(), SceneError> {
        match self {
            Scene::OffLattice(s) => s.validate(),
            Scene::Lattice(s) => s.validate(),
        }
    }

    /// Apply every `key=value` override, then validate the result once, so that coupled
    /// fields (width and mesh, generations and snapshots, initial and discs) change
    /// together. On any error `self` is left as it was.
    pub fn apply_overrides(&mut self, overrides: &[String]) -> Result<(), SceneError> {
        let mut s = self.clone();
        for o in overrides {
            s.set(o)?;
        }
        s.validate()?;
        *self = s;
        Ok(())
    }

    /// Apply one `key=value` override, without validating (see [`Scene::apply_overrides`],
    /// which validates once after all of them). The value is RON of the field's type. A
    /// relative `File(..)` path is taken from the working directory and recorded absolute.
    pub fn set(&mut self, assignment: &str) -> Result<(), SceneError> {
        let (key, value) = assignment.split_once('=').ok_or_else(|| {
            SceneError::Override(format!(
                "override `{assignment}` is not of the form key=value"
            ))
        })?;
        let (key, value) = (key.trim(), value.trim());
        fn parse<T: serde::de::DeserializeOwned>(key: &str, value: &str) -> Result<T, SceneError> {
            ron_options().from_str(value).map_err(|e| {
                // An integer out of its type's range names the field and its range, as
                // the error of the same value in a scene file does: the key itself, or
                // the field inside the value (`settling=Dynamics(max_steps: -1)`).
                let field = is_integer_out_of_bounds(&e.code).then(|| {
                    integer_out_of_bounds_field(value, &e)
                        .unwrap_or_else(|| key.rsplit('.').next().unwrap_or(key).to_string())
                });
                match field {
                    Some(f) => SceneError::Override(format!(
                        "override `{key}={value}`: {e}: field `{f}` (allowed {})",
                        integer_allowed(&f, &e)
                    )),
                    None => SceneError::Override(format!("override `{key}={value}`: {e}")),
                }
            })
        }
        let unknown = |fields: &str| {
            SceneError::Override(format!(
                "override `{key}`: no such field in this scene; fields: {fields}"
            ))
        };
        if let Some(field) = key.strip_prefix("output.") {
            let output = match self {
                Scene::OffLattice(s) => &mut s.output,
                Scene::Lattice(s) => &mut s.output,
            };
            match field {
                "snapshots" => output.snapshots = parse(key, value)?,
                "snapshot_every" => output.snapshot_every = parse(key, value)?,
                "pictures" => output.pictures = parse(key, value)?,
                "checkpoint_every" => output.checkpoint_every = Some(parse(key, value)?),
                "vtk" => output.vtk = parse(key, value)?,
                _ => return Err(unknown(OUTPUT_FIELDS)),
            }
            return Ok(());
        }
        match self {
            Scene::OffLattice(s) => match key {
                "discs" => s.discs = Some(parse(key, value)?),
                "radius" => s.radius = parse(key, value)?,
                // Integers are accepted for the lengths, as written on a command line.
                "width" => s.width = parse_f64(key, value)?,
                "mesh" => s.mesh = parse_f64(key, value)?,
                "mesh_offset" => s.mesh_offset = parse(key, value)?,
                "initial" => s.initial = resolve_from_cwd(parse(key, value)?),
                "generations" => s.generations = parse(key, value)?,
                "seed" => s.seed = parse(key, value)?,
                "max_pivot_steps" => s.max_pivot_steps = parse(key, value)?,
                "own_disc_pivot" => s.own_disc_pivot = parse(key, value)?,
                "settling" => s.settling = parse(key, value)?,
                _ => return Err(unknown(&format!("discs, radius, width, mesh, mesh_offset, initial, generations, seed, max_pivot_steps, own_disc_pivot, settling, {OUTPUT_FIELDS}"))),
            },
            Scene::Lattice(s) => match key {
                "particles" => s.particles = parse(key, value)?,
                "width" => s.width = parse(key, value)?,
                "mesh" => s.mesh = parse(key, value)?,
                "mesh_offset" => s.mesh_offset = parse(key, value)?,
                "generations" => s.generations = parse(key, value)?,
                "seed" => s.seed = parse(key, value)?,
                _ => return Err(unknown(&format!("particles, width, mesh, mesh_offset, generations, seed, {OUTPUT_FIELDS}"))),
            },
        }
        Ok(())
    }
}

/// A packing file named on the command line: relative to the working directory, recorded
/// absolute (as [`Scene::load`] records one named in a scene file).
pub(super) fn resolve_from_cwd(initial: InitialPacking) -> InitialPacking {
    match initial {
        InitialPacking::File(p) => {
            let p = if p.is_relative() {
                std::env::current_dir().map(|d| d.join(&p)).unwrap_or(p)
            } else {
                p
            };
            InitialPacking::File(std::fs::canonicalize(&p).unwrap_or(p))
        }
        other => other,
    }
}

/// RON's error, with the field named when RON does not say it (an integer out of the
/// range of its type: "Integer is out of bounds").
pub(super) fn parse_error(text: &str, e: &ron::error::SpannedError) -> SceneError {
    let mut m = e.to_string();
    if let Some(field) = integer_out_of_bounds_field(text, e) {
        m = format!(
            "{m}: field `{field}` (allowed {})",
            integer_allowed(&field, e)
        );
    }
    SceneError::Parse(m)
}

/// The field of an "Integer is out of bounds" error of RON (which names none), found in
/// the text before the error's position; None for other errors.
pub fn integer_out_of_bounds_field(text: &str, e: &ron::error::SpannedError) -> Option<String> {
    if !is_integer_out_of_bounds(&e.code) {
        return None;
    }
    field_before(text, e.position.line, e.position.col)
}

/// RON's "Integer is out of bounds", also as the message a settling method's parameters
/// hand back: they are read through an erased deserializer (`scene::settling`), which
/// returns RON's error as its text.
fn is_integer_out_of_bounds(code: &ron::Error) -> bool {
    match code {
        ron::Error::IntegerOutOfBounds => true,
        ron::Error::Message(m) => m.ends_with(&ron::Error::IntegerOutOfBounds.to_string()),
        _ => false,
    }
}

/// The allowed range of an integer field of a scene, in words, for RON's error `e` of it:
/// a field of a settling method's parameters is looked up in the method the error names.
pub fn integer_allowed(field: &str, e: &ron::error::SpannedError) -> String {
    let message = e.code.to_string();
    if let Some(range) = method_named_in(&message)
        .and_then(Settling::named)
        .and_then(|s| s.settings().integer_allowed(field))
    {
        return range;
    }
    match field {
        "discs" => format!("1 ..= {MAX_DISCS}"),
        "particles" => format!("1 ..= {MAX_PARTICLES}"),
        "seed" => format!("0 ..= {}", u64::MAX),
        "width" | "mesh" | "generations" | "snapshot_every" | "snapshots" | "checkpoint_every" => {
            format!("0 ..= {}", u32::MAX)
        }
        // The ranges the scene's checks allow (validate), so that both errors agree.
        "max_pivot_steps" => format!("1 ..= {}", u32::MAX),
        _ => "the range of the field's integer type".into(),
    }
}

/// The name of the field whose value ends at or before 1-based (line, col): the
/// identifier before the last `:` (the value's digits, sign and spaces skipped).
pub(super) fn field_before(text: &str, line: usize, col: usize) -> Option<String> {
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            offset += l
                .char_indices()
                .nth(col.saturating_sub(1))
                .map_or(l.len(), |c| c.0);
            break;
        }
        offset += l.len();
    }
    let mut head = text.get(..offset.min(text.len()))?;
    // The value's digits, sign, list brackets and spaces, and the variants it is wrapped
    // in (`seeds: Count(-3)`, `seeds: List([1, -2])`).
    loop {
        head = head
            .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || "+-_.[], \t\r\n".contains(c));
        match head.strip_suffix('(') {
            Some(h) => head = h,
            None => break,
        }
    }
    let head = head.strip_suffix(':')?.trim_end();
    let start = head
        .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .map_or(0, |i| i + 1);
    let name = &head[start..];
    (!name.is_empty()).then(|| name.to_string())
}

/// The `--set` keys of [`OutputOptions`], shared by both models.
pub(super) const OUTPUT_FIELDS: &str =
    "output.snapshots, output.snapshot_every, output.pictures, output.checkpoint_every, output.vtk";

/// RON as crumble reads it: `discs: 20000` for an optional field (no `Some(..)` needed),
/// `OffLattice(discs: ..)` for the model variant (no inner parentheses).
pub(super) fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(
        ron::extensions::Extensions::IMPLICIT_SOME
            | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES,
    )
}

pub(super) fn parse_f64(key: &str, value: &str) -> Result<f64, SceneError> {
    value
        .parse::<f64>()
        .map_err(|e| SceneError::Override(format!("override `{key}={value}`: not a number: {e}")))
}

//! Typed, located parameter lists (pbrt's `ParamSet`).
//!
//! The scene reader fills a [`ParamSet`] for every directive; the code that
//! implements a shape, material, light, … reads the parameters it knows by
//! their pbrt names, and [`ParamSet::check_all_used`] turns whatever is left
//! into an "unknown parameter" error naming the file, line and column.

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use glam::Vec3;

use crate::spectrum::Rgb;

/// A position in a scene file (1-based line and column).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceLoc {
    /// The file.
    pub file: Arc<PathBuf>,
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub column: u32,
}

impl SourceLoc {
    /// The folder relative file names in this file are resolved against.
    pub fn dir(&self) -> &Path {
        self.file.parent().unwrap_or(Path::new("."))
    }
}

impl fmt::Display for SourceLoc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)
    }
}

/// The values of one parameter, by pbrt type. The reader normalises
/// spellings: `color`/`rgb` → [`ParamData::Rgb`], `point`/`point3` →
/// [`ParamData::Point3`], `vector`/`vector3` → [`ParamData::Vector3`],
/// `normal`/`normal3` → [`ParamData::Normal3`].
#[derive(Clone, Debug, PartialEq)]
pub enum ParamData {
    /// `integer`
    Int(Vec<i64>),
    /// `float`
    Float(Vec<f64>),
    /// `bool`
    Bool(Vec<bool>),
    /// `string`
    Str(Vec<String>),
    /// `point2`
    Point2(Vec<[f64; 2]>),
    /// `vector2`
    Vector2(Vec<[f64; 2]>),
    /// `point`, `point3`
    Point3(Vec<[f64; 3]>),
    /// `vector`, `vector3`
    Vector3(Vec<[f64; 3]>),
    /// `normal`, `normal3`
    Normal3(Vec<[f64; 3]>),
    /// `rgb`, `color`
    Rgb(Vec<[f64; 3]>),
    /// `blackbody` (temperature in kelvin, and for pbrt-v2 a scale)
    Blackbody(Vec<f64>),
    /// `spectrum` given as (wavelength, value) pairs
    Spectrum(Vec<f64>),
    /// `texture`: the name of a texture
    Texture(String),
}

impl ParamData {
    /// The canonical pbrt-v3 type name.
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamData::Int(_) => "integer",
            ParamData::Float(_) => "float",
            ParamData::Bool(_) => "bool",
            ParamData::Str(_) => "string",
            ParamData::Point2(_) => "point2",
            ParamData::Vector2(_) => "vector2",
            ParamData::Point3(_) => "point3",
            ParamData::Vector3(_) => "vector3",
            ParamData::Normal3(_) => "normal",
            ParamData::Rgb(_) => "rgb",
            ParamData::Blackbody(_) => "blackbody",
            ParamData::Spectrum(_) => "spectrum",
            ParamData::Texture(_) => "texture",
        }
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            ParamData::Int(v) => v.len(),
            ParamData::Float(v) | ParamData::Blackbody(v) | ParamData::Spectrum(v) => v.len(),
            ParamData::Bool(v) => v.len(),
            ParamData::Str(v) => v.len(),
            ParamData::Point2(v) | ParamData::Vector2(v) => v.len(),
            ParamData::Point3(v)
            | ParamData::Vector3(v)
            | ParamData::Normal3(v)
            | ParamData::Rgb(v) => v.len(),
            ParamData::Texture(_) => 1,
        }
    }

    /// True if there are no values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One named parameter with where it was written.
#[derive(Clone, Debug)]
pub struct Param {
    /// Name, e.g. `radius`.
    pub name: String,
    /// Values.
    pub data: ParamData,
    /// Where the parameter's declaration string starts, if read from a file.
    pub loc: Option<SourceLoc>,
    /// What set it, if not a file: the command-line option as written
    /// (`--set integrator.maxdepth=-3`), which its errors then name instead
    /// of the directive's line.
    pub origin: Option<Arc<str>>,
    used: UsedFlag,
}

impl Param {
    /// A parameter read from `loc`.
    pub fn new(name: impl Into<String>, data: ParamData, loc: Option<SourceLoc>) -> Self {
        Param {
            name: name.into(),
            data,
            loc,
            origin: None,
            used: UsedFlag::default(),
        }
    }

    /// A parameter set by a command-line option, `origin` as written.
    pub fn from_command_line(name: impl Into<String>, data: ParamData, origin: &str) -> Self {
        Param {
            origin: Some(origin.into()),
            ..Param::new(name, data, None)
        }
    }
}

/// Whether a parameter was read. Atomic (relaxed: it orders nothing) so that
/// a [`ParamSet`] kept in a scene shared between threads needs no lock.
#[derive(Debug, Default)]
struct UsedFlag(AtomicBool);

impl UsedFlag {
    fn mark(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    fn get(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl Clone for UsedFlag {
    fn clone(&self) -> Self {
        UsedFlag(AtomicBool::new(self.get()))
    }
}

/// A parameter that is missing, of the wrong type, out of range or unknown.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{message}", loc.as_ref().map(|l| format!("{l}: ")).unwrap_or_default())]
pub struct ParamError {
    /// Where (the parameter, or else the directive).
    pub loc: Option<SourceLoc>,
    /// What is wrong.
    pub message: String,
}

/// The parameters of one directive.
#[derive(Clone, Debug, Default)]
pub struct ParamSet {
    params: Vec<Param>,
    /// Where the directive that owns these parameters starts.
    pub loc: Option<SourceLoc>,
}

impl ParamSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a parameter; a later one of the same name replaces the earlier.
    pub fn add(&mut self, p: Param) {
        self.params.retain(|q| q.name != p.name);
        self.params.push(p);
    }

    /// Builder form of [`ParamSet::add`] without a location.
    pub fn with(mut self, name: &str, data: ParamData) -> Self {
        self.add(Param::new(name, data, None));
        self
    }

    /// All parameters.
    pub fn iter(&self) -> impl Iterator<Item = &Param> {
        self.params.iter()
    }

    /// The parameter called `name`, marking it as used.
    pub fn find(&self, name: &str) -> Option<&Param> {
        let p = self.params.iter().find(|p| p.name == name)?;
        p.used.mark();
        Some(p)
    }

    /// Marks `name` as used without reading it (for parameters that are
    /// accepted but ignored, with a warning by the caller).
    pub fn mark_used(&self, name: &str) {
        if let Some(p) = self.params.iter().find(|p| p.name == name) {
            p.used.mark();
        }
    }

    /// True if a parameter of that name exists (does not mark it used).
    pub fn contains(&self, name: &str) -> bool {
        self.params.iter().any(|p| p.name == name)
    }

    /// An error located at parameter `name` if present, else at the directive.
    pub fn error_at(&self, name: &str, message: impl Into<String>) -> ParamError {
        let param = self.params.iter().find(|p| p.name == name);
        if let Some(origin) = param.and_then(|p| p.origin.as_ref()) {
            // Set on the command line: the option is what to correct.
            return ParamError {
                loc: None,
                message: format!("{origin}: {}", message.into()),
            };
        }
        let loc = param
            .and_then(|p| p.loc.clone())
            .or_else(|| self.loc.clone());
        ParamError {
            loc,
            message: message.into(),
        }
    }

    fn wrong_type(&self, p: &Param, expected: &str) -> ParamError {
        self.error_at(
            &p.name,
            format!(
                "parameter \"{}\" has type {}, expected {}",
                p.name,
                p.data.type_name(),
                expected
            ),
        )
    }

    /// All values of a float parameter (an `integer` is not accepted).
    pub fn floats(&self, name: &str) -> Result<Option<Vec<f64>>, ParamError> {
        match self.find(name) {
            None => Ok(None),
            Some(p) => match &p.data {
                ParamData::Float(v) => Ok(Some(v.clone())),
                _ => Err(self.wrong_type(p, "float")),
            },
        }
    }

    /// A single float, or `default` if absent.
    pub fn float(&self, name: &str, default: f32) -> Result<f32, ParamError> {
        match self.floats(name)? {
            None => Ok(default),
            Some(v) if v.len() == 1 => Ok(v[0] as f32),
            Some(v) => Err(self.error_at(
                name,
                format!("parameter \"{name}\" needs 1 value, got {}", v.len()),
            )),
        }
    }

    /// All values of an integer parameter.
    pub fn ints(&self, name: &str) -> Result<Option<Vec<i64>>, ParamError> {
        match self.find(name) {
            None => Ok(None),
            Some(p) => match &p.data {
                ParamData::Int(v) => Ok(Some(v.clone())),
                _ => Err(self.wrong_type(p, "integer")),
            },
        }
    }

    /// A single integer, or `default` if absent.
    pub fn int(&self, name: &str, default: i64) -> Result<i64, ParamError> {
        match self.ints(name)? {
            None => Ok(default),
            Some(v) if v.len() == 1 => Ok(v[0]),
            Some(v) => Err(self.error_at(
                name,
                format!("parameter \"{name}\" needs 1 value, got {}", v.len()),
            )),
        }
    }

    /// A single bool, or `default` if absent.
    pub fn bool(&self, name: &str, default: bool) -> Result<bool, ParamError> {
        match self.find(name) {
            None => Ok(default),
            Some(p) => match &p.data {
                ParamData::Bool(v) if v.len() == 1 => Ok(v[0]),
                ParamData::Bool(v) => Err(self.error_at(
                    name,
                    format!("parameter \"{name}\" needs 1 value, got {}", v.len()),
                )),
                _ => Err(self.wrong_type(p, "bool")),
            },
        }
    }

    /// A single string, or `default` if absent.
    pub fn string(&self, name: &str, default: &str) -> Result<String, ParamError> {
        match self.find(name) {
            None => Ok(default.to_string()),
            Some(p) => match &p.data {
                ParamData::Str(v) if v.len() == 1 => Ok(v[0].clone()),
                ParamData::Str(v) => Err(self.error_at(
                    name,
                    format!("parameter \"{name}\" needs 1 value, got {}", v.len()),
                )),
                _ => Err(self.wrong_type(p, "string")),
            },
        }
    }

    /// A file name parameter resolved against the folder of the file that
    /// wrote it (absolute names are kept).
    pub fn filename(&self, name: &str) -> Result<Option<PathBuf>, ParamError> {
        if !self.contains(name) {
            return Ok(None);
        }
        let s = self.string(name, "")?;
        let p = self.find(name).expect("checked");
        let path = Path::new(&s);
        if path.is_absolute() {
            return Ok(Some(path.to_path_buf()));
        }
        let dir = p
            .loc
            .as_ref()
            .or(self.loc.as_ref())
            .map(|l| l.dir().to_path_buf());
        Ok(Some(
            dir.map(|d| d.join(path))
                .unwrap_or_else(|| path.to_path_buf()),
        ))
    }

    /// All values of a 3-component parameter of one of the given kinds
    /// (`point3`, `vector3`, `normal`).
    pub fn vec3s(&self, name: &str) -> Result<Option<Vec<Vec3>>, ParamError> {
        match self.find(name) {
            None => Ok(None),
            Some(p) => match &p.data {
                ParamData::Point3(v) | ParamData::Vector3(v) | ParamData::Normal3(v) => Ok(Some(
                    v.iter()
                        .map(|a| Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32))
                        .collect(),
                )),
                _ => Err(self.wrong_type(p, "point3, vector3 or normal")),
            },
        }
    }

    /// A single point/vector, or `default` if absent.
    pub fn vec3(&self, name: &str, default: Vec3) -> Result<Vec3, ParamError> {
        match self.vec3s(name)? {
            None => Ok(default),
            Some(v) if v.len() == 1 => Ok(v[0]),
            Some(v) => Err(self.error_at(
                name,
                format!("parameter \"{name}\" needs 1 value, got {}", v.len()),
            )),
        }
    }

    /// All values of a `point2` parameter.
    pub fn point2s(&self, name: &str) -> Result<Option<Vec<[f32; 2]>>, ParamError> {
        match self.find(name) {
            None => Ok(None),
            Some(p) => match &p.data {
                ParamData::Point2(v) | ParamData::Vector2(v) => {
                    Ok(Some(v.iter().map(|a| [a[0] as f32, a[1] as f32]).collect()))
                }
                _ => Err(self.wrong_type(p, "point2")),
            },
        }
    }

    /// A single RGB value (`rgb`/`color`; a `blackbody` is converted), or
    /// `default` if absent. A texture of that name is an error here: use
    /// [`ParamSet::texture_name`] first where textures are allowed.
    pub fn rgb(&self, name: &str, default: Rgb) -> Result<Rgb, ParamError> {
        match self.find(name) {
            None => Ok(default),
            Some(p) => match &p.data {
                ParamData::Rgb(v) if v.len() == 1 => {
                    Ok(Rgb::new(v[0][0] as f32, v[0][1] as f32, v[0][2] as f32))
                }
                ParamData::Rgb(v) => Err(self.error_at(
                    name,
                    format!("parameter \"{name}\" needs 1 value, got {}", v.len()),
                )),
                ParamData::Blackbody(v) if !v.is_empty() => {
                    let scale = v.get(1).copied().unwrap_or(1.0) as f32;
                    Ok(crate::spectrum::blackbody_rgb(v[0] as f32) * scale)
                }
                // pbrt-v1-v3's conversion of a sampled spectrum
                // (RGBSpectrum::FromSampled): XYZ / ∫ȳ, then sRGB.
                ParamData::Spectrum(_) => Ok(crate::spectra::emission_to_rgb(
                    &self.spectrum(name)?.expect("present"),
                )),
                _ => Err(self.wrong_type(p, "rgb")),
            },
        }
    }

    /// A single reflectance-like colour as pbrt-v4 means it: as
    /// [`ParamSet::rgb`], except that a sampled spectrum is a reflectance
    /// seen under D65 ([`crate::spectra::reflectance_to_rgb`]: a constant
    /// spectrum c gives (c, c, c)).
    pub fn rgb_reflectance(&self, name: &str, default: Rgb) -> Result<Rgb, ParamError> {
        match self.params.iter().find(|p| p.name == name).map(|p| &p.data) {
            Some(ParamData::Spectrum(_)) => Ok(crate::spectra::reflectance_to_rgb(
                &self.spectrum(name)?.expect("present"),
            )),
            _ => self.rgb(name, default),
        }
    }

    /// A `spectrum` parameter given as (wavelength, value) pairs, or a single
    /// float (a constant spectrum); `None` if absent.
    pub fn spectrum(&self, name: &str) -> Result<Option<crate::spectra::Spectrum>, ParamError> {
        match self.find(name) {
            None => Ok(None),
            Some(p) => match &p.data {
                ParamData::Spectrum(v) => crate::spectra::Spectrum::from_interleaved(v)
                    .map(Some)
                    .map_err(|m| self.error_at(name, format!("parameter \"{name}\": {m}"))),
                ParamData::Float(v) if v.len() == 1 => {
                    Ok(Some(crate::spectra::Spectrum::constant(v[0] as f32)))
                }
                _ => Err(self.wrong_type(p, "spectrum")),
            },
        }
    }

    /// True if the parameter `name` exists and is a sampled spectrum.
    pub fn is_spectrum(&self, name: &str) -> bool {
        self.params
            .iter()
            .any(|p| p.name == name && matches!(p.data, ParamData::Spectrum(_)))
    }

    /// If `name` is given as a texture reference, the texture's name.
    pub fn texture_name(&self, name: &str) -> Option<String> {
        let p = self.params.iter().find(|p| p.name == name)?;
        match &p.data {
            ParamData::Texture(t) => {
                p.used.mark();
                Some(t.clone())
            }
            _ => None,
        }
    }

    /// Fails on the first parameter nothing has read, naming what `what`
    /// (e.g. `Shape "sphere"`) accepts.
    pub fn check_all_used(&self, what: &str, known: &[&str]) -> Result<(), ParamError> {
        if let Some(p) = self.params.iter().find(|p| !p.used.get()) {
            let mut msg = format!(
                "unknown parameter \"{} {}\" for {what}{}",
                p.data.type_name(),
                p.name,
                crate::suggest::did_you_mean(&p.name, known.iter().copied())
            );
            if !known.is_empty() {
                msg.push_str(&format!(" (it takes: {})", known.join(", ")));
            }
            return Err(ParamError {
                loc: p.loc.clone().or_else(|| self.loc.clone()),
                message: msg,
            });
        }
        Ok(())
    }

    /// Names of parameters nothing has read yet.
    pub fn unused(&self) -> Vec<&str> {
        self.params
            .iter()
            .filter(|p| !p.used.get())
            .map(|p| p.name.as_str())
            .collect()
    }
}

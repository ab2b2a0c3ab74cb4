//! Which pbrt version a file is written for, and the one rule that differs
//! in geometry between them (pbrt-v1's `LookAt`).
//!
//! The version is chosen, in order, by:
//! 1. an explicit choice ([`crate::ParseOptions::version`], the CLI's
//!    `--pbrt-version`);
//! 2. an ancestor folder of the main file named `pbrt-v1`, `pbrt-v2`,
//!    `pbrt-v3` or `pbrt-v4` (the layout of pbrt's scene collections);
//! 3. syntax of the main file that only some versions have, the newest
//!    first: pbrt-v4's (see [`PBRT_V4_DIRECTIVES`], [`PBRT_V4_TYPES`],
//!    unquoted `true`/`false`) → pbrt-v4; else `Integrator`,
//!    `MakeNamedMedium`, `MediumInterface`, `Filter` or a pbrt-v3 parameter
//!    type (`point3`, `vector3`, `normal3`, `point2`, `vector2`) → pbrt-v3;
//!    else `SurfaceIntegrator`/`VolumeIntegrator`/`Renderer` → pbrt-v2
//!    (pbrt-v1 and pbrt-v2 share these spellings; pbrt-v2's `LookAt` is the
//!    modern one, so a pbrt-v1 file outside a `pbrt-v1` folder needs rule 1);
//! 4. otherwise pbrt-v3.

use std::fmt;
use std::path::Path;

use glam::DMat4;
use nyquist_scene::params::{Param, ParamData};
use nyquist_scene::scene_desc::NamedDesc;

use crate::lexer::{Lexer, Tok};

/// A pbrt release whose conventions a file follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PbrtVersion {
    /// pbrt-v1 (2004): mirrored `LookAt`, its own defaults and quirks.
    V1,
    /// pbrt-v2 (2010).
    V2,
    /// pbrt-v3 (2016).
    V3,
    /// pbrt-v4 (2023): spectral; new material, film and default names.
    V4,
}

impl PbrtVersion {
    /// Parses `1`, `v1`, `pbrt-v1` (and likewise 2, 3, 4).
    pub fn from_name(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().trim_start_matches("pbrt-") {
            "1" | "v1" => Some(PbrtVersion::V1),
            "2" | "v2" => Some(PbrtVersion::V2),
            "3" | "v3" => Some(PbrtVersion::V3),
            "4" | "v4" => Some(PbrtVersion::V4),
            _ => None,
        }
    }
}

impl fmt::Display for PbrtVersion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PbrtVersion::V1 => "pbrt-v1",
            PbrtVersion::V2 => "pbrt-v2",
            PbrtVersion::V3 => "pbrt-v3",
            PbrtVersion::V4 => "pbrt-v4",
        })
    }
}

/// Why a version was chosen.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum VersionReason {
    /// Given by the caller (option / `--pbrt-version`).
    Explicit,
    /// The main file lies under a folder of that name.
    Folder(String),
    /// The main file uses syntax of that version (the directive or type, and
    /// its line).
    Syntax(String, u32),
    /// Nothing decided: pbrt-v3 is the default.
    Default,
}

impl fmt::Display for VersionReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VersionReason::Explicit => f.write_str("chosen explicitly"),
            VersionReason::Folder(d) => write!(f, "the file is under a folder named {d}"),
            VersionReason::Syntax(what, line) => {
                write!(f, "the file uses {what} (line {line})")
            }
            VersionReason::Default => {
                f.write_str("nothing in the file or its path says otherwise (default)")
            }
        }
    }
}

/// Rule 2: the nearest ancestor folder named `pbrt-v1` … `pbrt-v4`
/// of `path` (as given, then canonicalised).
pub(crate) fn version_from_path(path: &Path) -> Option<(PbrtVersion, String)> {
    let check = |p: &Path| {
        p.parent()?.ancestors().find_map(|a| {
            let name = a.file_name()?.to_str()?;
            let v = match name {
                "pbrt-v1" => PbrtVersion::V1,
                "pbrt-v2" => PbrtVersion::V2,
                "pbrt-v3" => PbrtVersion::V3,
                "pbrt-v4" => PbrtVersion::V4,
                _ => return None,
            };
            Some((v, name.to_string()))
        })
    };
    check(path).or_else(|| check(&std::fs::canonicalize(path).ok()?))
}

/// Directives only pbrt-v4 has.
pub const PBRT_V4_DIRECTIVES: &[&str] = &["ColorSpace", "Attribute", "Option", "Import"];

/// (directive, type name) pairs only pbrt-v4 has: its films, samplers and
/// the material names that replaced pbrt-v3's (`diffuse` for `matte`,
/// `conductor` for `metal`, `dielectric` for `glass`, …).
pub const PBRT_V4_TYPES: &[(&str, &str)] = &[
    ("Film", "rgb"),
    ("Film", "gbuffer"),
    ("Film", "spectral"),
    ("Sampler", "zsobol"),
    ("Sampler", "pmj02bn"),
    ("Sampler", "independent"),
    ("Sampler", "paddedsobol"),
    ("Material", "diffuse"),
    ("Material", "coateddiffuse"),
    ("Material", "coatedconductor"),
    ("Material", "conductor"),
    ("Material", "dielectric"),
    ("Material", "thindielectric"),
    ("Material", "diffusetransmission"),
    ("Integrator", "simplepath"),
    ("Integrator", "lightpath"),
    ("Integrator", "simplevolpath"),
];

/// Rule 3: syntax of one version in the main file's tokens. pbrt-v4 syntax
/// anywhere wins; then pbrt-v3's; then pbrt-v2's. Tokenizing errors end the
/// scan (the real parse reports them).
pub(crate) fn version_from_syntax(lexer: &mut Lexer) -> Option<(PbrtVersion, String, u32)> {
    let mut v3: Option<(String, u32)> = None;
    let mut older: Option<(String, u32)> = None;
    // The directive whose type name may come next, and whether the previous
    // string was a "string type" declaration (MakeNamedMaterial's type).
    let mut directive: Option<String> = None;
    let mut named_type = false;
    while let Ok(Some(t)) = lexer.next_token() {
        let line = t.pos.line;
        match t.tok {
            Tok::Ident(d) => {
                named_type = false;
                if PBRT_V4_DIRECTIVES.contains(&d.as_str()) {
                    return Some((PbrtVersion::V4, d, line));
                }
                if d == "true" || d == "false" {
                    return Some((PbrtVersion::V4, format!("an unquoted bool `{d}`"), line));
                }
                if v3.is_none()
                    && matches!(
                        d.as_str(),
                        "Integrator" | "MakeNamedMedium" | "MediumInterface" | "Filter"
                    )
                {
                    v3 = Some((d.clone(), line));
                }
                if older.is_none()
                    && matches!(
                        d.as_str(),
                        "SurfaceIntegrator" | "VolumeIntegrator" | "Renderer"
                    )
                {
                    older = Some((d.clone(), line));
                }
                directive = Some(d);
            }
            Tok::Str(s) => {
                let kind = match directive.take() {
                    Some(d) => Some(d),
                    None if named_type => Some("Material".to_string()),
                    None => None,
                };
                if let Some(d) = kind {
                    if PBRT_V4_TYPES.contains(&(d.as_str(), s.as_str())) {
                        return Some((PbrtVersion::V4, format!("{d} \"{s}\""), line));
                    }
                }
                let words: Vec<&str> = s.split_whitespace().collect();
                named_type = words == ["string", "type"];
                if v3.is_none()
                    && words.len() == 2
                    && matches!(
                        words[0],
                        "point3" | "vector3" | "normal3" | "point2" | "vector2"
                    )
                {
                    v3 = Some((format!("the type \"{}\"", words[0]), line));
                }
            }
            Tok::LBracket => directive = None,
            _ => {
                directive = None;
                named_type = false;
            }
        }
    }
    if let Some((d, line)) = v3 {
        return Some((PbrtVersion::V3, d, line));
    }
    older.map(|(d, line)| (PbrtVersion::V2, d, line))
}

/// The world-to-camera matrix of `LookAt eye look up` as `version` reads it,
/// or `None` if the up vector is parallel to the view direction (or a
/// vector is zero).
///
/// pbrt-v2 and later build a left-handed camera frame: right = up × dir.
/// pbrt-v1 took right = dir × up, the opposite handedness: its camera x
/// axis points the other way, so its images are mirrored left to right
/// compared with pbrt-v2's. pbrt-v2's notes give the equivalent: put
/// `Scale -1 1 1` before the `LookAt`. That is exactly what this does for
/// [`PbrtVersion::V1`]: it returns `Scale(-1, 1, 1) * LookAt_v2`, which
/// equals pbrt-v1's matrix. Scenes that place the camera without `LookAt`
/// are read identically by all versions.
pub fn look_at_for_version(
    version: PbrtVersion,
    eye: [f64; 3],
    look: [f64; 3],
    up: [f64; 3],
) -> Option<DMat4> {
    let world_to_camera = look_at_v2(eye, look, up)?;
    Some(match version {
        PbrtVersion::V1 => DMat4::from_scale(glam::DVec3::new(-1.0, 1.0, 1.0)) * world_to_camera,
        PbrtVersion::V2 | PbrtVersion::V3 | PbrtVersion::V4 => world_to_camera,
    })
}

/// What a material directive of the file's version means where nyquist's
/// renderer reads the name differently: `translucent` is pbrt-v1's in the
/// renderer (Kd = Ks = 1, Blinn lobes, transmission by mirrored reflection);
/// pbrt-v2 kept its lobes but made Kd and Ks default to 0.25, and pbrt-v3
/// replaced the lobes by microfacet reflection and transmission. The reader
/// adds pbrt-v2/v3's defaults where the directive is silent, and returns a
/// warning for pbrt-v3 files (rendered with pbrt-v2's lobes).
///
/// pbrt-v1's measured materials (`bluepaint`, `clay`, `felt`, `primer`,
/// `skin`, `brushedmetal`) and `shinymetal` are passed through: the
/// renderer has them.
pub fn complete_material(version: PbrtVersion, desc: &mut NamedDesc) -> Option<String> {
    if desc.kind != "translucent" || version == PbrtVersion::V1 {
        return None;
    }
    for name in ["Kd", "Ks"] {
        if !desc.params.contains(name) {
            desc.params.add(Param::new(
                name,
                ParamData::Rgb(vec![[0.25, 0.25, 0.25]]),
                None,
            ));
        }
    }
    (version == PbrtVersion::V3).then(|| {
        "pbrt-v3's \"translucent\" (microfacet reflection and transmission) is rendered with \
         pbrt-v2's lobes: Blinn glossy reflection, transmission as the mirrored reflection"
            .to_string()
    })
}

/// Whether an `imagemap` texture's image is flipped vertically on load, so
/// that texture coordinate t = 0 is the image's bottom row. pbrt-v3 flips;
/// pbrt-v1 does not (t = 0 is the top row): the pbrt-v1 reference render of
/// `spheres-over-plane` lines up with its line texture only unflipped. pbrt-v2
/// is taken to behave like v1 (the flip arrived with v3; pbrt-v4 flips
/// too). The reader passes `"bool flipy" false` to the renderer's imagemap
/// for v1/v2 files.
pub fn imagemap_flips_y(version: PbrtVersion) -> bool {
    matches!(version, PbrtVersion::V3 | PbrtVersion::V4)
}

/// pbrt-v4's light units for an emission parameter (`L`, `I`) of a light or
/// area light, in RGB. pbrt-v4 divides every light's `scale` by the
/// photometric value ∫ȳ S of its spectrum S (`SpectrumToPhotometric`); for
/// an `rgb` value only the colour space's illuminant (D65, luminance 1)
/// counts, so an `rgb` colour is kept as it is. A `blackbody` (normalised
/// to a peak of 1 first) or a sampled spectrum therefore emits with
/// luminance 1 times `scale`: this returns the RGB of the spectrum
/// normalised to Y = 1 ([`nyquist_scene::spectra::emission_to_rgb_photometric`]),
/// `None` for values that stay as they are, or an error message.
pub fn pbrt_v4_light_rgb(data: &ParamData) -> Result<Option<ParamData>, String> {
    use nyquist_scene::spectra;
    let rgb = match data {
        ParamData::Blackbody(v) => {
            if v.len() != 1 {
                return Err(format!(
                    "pbrt-v4's \"blackbody\" takes one value, the temperature in kelvin \
                     (got {}); scale the light with \"float scale\"",
                    v.len()
                ));
            }
            if v[0].is_nan() || v[0] <= 0.0 {
                return Err(format!(
                    "a blackbody temperature must be positive, got {} K",
                    v[0]
                ));
            }
            spectra::emission_to_rgb_photometric(&spectra::blackbody(v[0]))
        }
        ParamData::Spectrum(v) => {
            let s = spectra::Spectrum::from_interleaved(v)?;
            spectra::emission_to_rgb_photometric(&s)
        }
        _ => return Ok(None),
    };
    Ok(Some(ParamData::Rgb(vec![[
        rgb.r as f64,
        rgb.g as f64,
        rgb.b as f64,
    ]])))
}

/// The filter of an `imagemap` texture that names none (neither pbrt-v4's
/// `"string filter"` nor pbrt-v1/v3's `"bool trilinear"`): pbrt-v1, v2 and
/// v3 filter image textures with EWA unless `trilinear` is true (their
/// `ImageTexture`, `maxanisotropy` 8). The reader passes it on as
/// `"string filter"`, since the renderer's own default is pbrt-v4's
/// bilinear (given explicitly for pbrt-v4 files too).
pub fn imagemap_default_filter(version: PbrtVersion) -> &'static str {
    match version {
        PbrtVersion::V1 | PbrtVersion::V2 | PbrtVersion::V3 => "ewa",
        PbrtVersion::V4 => "bilinear",
    }
}

/// pbrt-v2/v3's `LookAt` (world to camera), in f64.
fn look_at_v2(eye: [f64; 3], look: [f64; 3], up: [f64; 3]) -> Option<DMat4> {
    use glam::DVec3;
    let eye = DVec3::from_array(eye);
    let dir = (DVec3::from_array(look) - eye).try_normalize()?;
    let up = DVec3::from_array(up).try_normalize()?;
    let right = up.cross(dir);
    if right.length() < 1e-9 {
        return None;
    }
    let right = right.normalize();
    let new_up = dir.cross(right);
    let camera_to_world = DMat4::from_cols(
        right.extend(0.0),
        new_up.extend(0.0),
        dir.extend(0.0),
        eye.extend(1.0),
    );
    Some(camera_to_world.inverse())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use std::sync::Arc;

    #[test]
    fn v3_look_at_frame_is_left_handed_and_v1_mirrors_x() {
        let eye = [1.0, 2.0, 3.0];
        let look = [1.0, 2.0, 10.0];
        let w2c = look_at_for_version(PbrtVersion::V3, eye, look, [0.0, 1.0, 0.0]).unwrap();
        // Eye to origin, look point on +z, world +y stays +y.
        assert!(w2c.transform_point3(DVec3::from_array(eye)).length() < 1e-12);
        let p = w2c.transform_point3(DVec3::from_array(look));
        assert!((p - DVec3::new(0.0, 0.0, 7.0)).length() < 1e-12);
        // camera +x = up × dir = y × z = +x (world).
        assert!((w2c.transform_vector3(DVec3::X) - DVec3::X).length() < 1e-12);
        let v1 = look_at_for_version(PbrtVersion::V1, eye, look, [0.0, 1.0, 0.0]).unwrap();
        assert!((v1.transform_vector3(DVec3::X) + DVec3::X).length() < 1e-12);
        assert!((v1.transform_vector3(DVec3::Y) - DVec3::Y).length() < 1e-12);
        assert!(
            look_at_for_version(PbrtVersion::V3, eye, [1.0, 5.0, 3.0], [0.0, 1.0, 0.0]).is_none()
        );
    }

    #[test]
    fn folder_and_syntax_rules() {
        let p = Path::new("/x/scenes/pbrt-v1/sub/a.pbrt");
        assert_eq!(version_from_path(p).unwrap().0, PbrtVersion::V1);
        assert!(version_from_path(Path::new("/x/pbrt-v9/a.pbrt")).is_none());
        let mut l = Lexer::new(
            Arc::from(&b"SurfaceIntegrator \"x\"\nIntegrator \"path\""[..]),
            1000,
        );
        assert_eq!(
            version_from_syntax(&mut l),
            Some((PbrtVersion::V3, "Integrator".to_string(), 2))
        );
        let mut l = Lexer::new(Arc::from(&b"SurfaceIntegrator \"x\""[..]), 1000);
        assert_eq!(version_from_syntax(&mut l).unwrap().0, PbrtVersion::V2);
        let mut l = Lexer::new(Arc::from(&b"Shape \"s\" \"point3 P\" [0 0 0]"[..]), 1000);
        assert_eq!(version_from_syntax(&mut l).unwrap().0, PbrtVersion::V3);
        assert_eq!(PbrtVersion::from_name("pbrt-v1"), Some(PbrtVersion::V1));
        assert_eq!(PbrtVersion::from_name("3"), Some(PbrtVersion::V3));
    }
}

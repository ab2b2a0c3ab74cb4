//! The directive parser: the file stack (`Include`), the graphics state and
//! the scene description it fills.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use glam::{DMat4, DVec3};
use nyquist_scene::params::{Param, ParamData, ParamSet};
use nyquist_scene::scene_desc::{
    CameraDesc, InstanceDesc, LightDesc, MaterialDesc, MediumDesc, MediumInterfaceDesc, NamedDesc,
    ObjectDesc, SceneDescription, ShapeDesc, TextureDesc,
};
use nyquist_scene::{SourceLoc, Transform};

use crate::defaults;
use crate::error::{ErrorKind, PbrtError, Warning};
use crate::lexer::{Lexer, Pos, PosError, Tok, Token, shorten};
use crate::options::{ParseOptions, ParsedScene};
use crate::param_list::parse_param_list;
use crate::state::{ActiveTransform, BlockKind, GraphicsState, Saved, to_transform};
use crate::version::{PbrtVersion, VersionReason, look_at_for_version};

/// Every directive the reader knows (for "did you mean" hints).
const DIRECTIVES: &[&str] = &[
    "Accelerator",
    "ActiveTransform",
    "AreaLightSource",
    "Attribute",
    "AttributeBegin",
    "AttributeEnd",
    "Camera",
    "ColorSpace",
    "ConcatTransform",
    "CoordinateSystem",
    "CoordSysTransform",
    "Film",
    "Filter",
    "Identity",
    "Import",
    "Include",
    "Integrator",
    "LightSource",
    "LookAt",
    "MakeNamedMaterial",
    "MakeNamedMedium",
    "Material",
    "MediumInterface",
    "NamedMaterial",
    "ObjectBegin",
    "ObjectEnd",
    "ObjectInstance",
    "Option",
    "PixelFilter",
    "Renderer",
    "ReverseOrientation",
    "Rotate",
    "Sampler",
    "Scale",
    "Shape",
    "SurfaceIntegrator",
    "Texture",
    "Transform",
    "TransformBegin",
    "TransformEnd",
    "TransformTimes",
    "Translate",
    "Volume",
    "VolumeIntegrator",
    "WorldBegin",
    "WorldEnd",
];

/// How many times one warning text is repeated before it is suppressed.
const WARNING_REPEATS: u32 = 5;

/// Where in the file structure the parser is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Block {
    Options,
    World,
    AfterWorld,
}

/// One file being read.
struct FileCtx {
    lexer: Lexer,
    path: Arc<PathBuf>,
    canonical: PathBuf,
    included_at: Option<SourceLoc>,
}

/// Which option directives the file gave.
#[derive(Default)]
struct Seen {
    camera: bool,
    film: bool,
    sampler: bool,
    filter: bool,
    integrator: bool,
}

/// The reader's state.
pub(crate) struct Parser<'o> {
    opts: &'o ParseOptions,
    version: PbrtVersion,
    files: Vec<FileCtx>,
    files_read: Vec<PathBuf>,
    scene: SceneDescription,
    warnings: Vec<Warning>,
    warn_counts: HashMap<String, u32>,
    block: Block,
    ctm: DMat4,
    active: ActiveTransform,
    gs: GraphicsState,
    stack: Vec<Saved>,
    named_coords: HashMap<String, DMat4>,
    objects: HashMap<String, usize>,
    current_object: Option<usize>,
    texture_names: HashSet<String>,
    seen: Seen,
    transform_cache: Option<(DMat4, Transform)>,
}

/// The canonical form of a path, for cycle detection (the path itself if it
/// does not exist, as for in-memory text).
fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

/// Reads a whole file, refusing files above `limit` bytes before reading.
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, (ErrorKind, String)> {
    let meta = std::fs::metadata(path).map_err(|e| (ErrorKind::Io, e.to_string()))?;
    if meta.is_dir() {
        return Err((ErrorKind::Io, "it is a folder, not a file".into()));
    }
    if meta.len() > limit {
        return Err((
            ErrorKind::Limit,
            format!(
                "it is {} bytes, more than the limit of {limit} bytes \
                 (raise ParseOptions::max_file_bytes to read it)",
                meta.len()
            ),
        ));
    }
    std::fs::read(path).map_err(|e| (ErrorKind::Io, e.to_string()))
}

impl<'o> Parser<'o> {
    /// A parser for `src`, the text of the main file `path`.
    pub fn new(opts: &'o ParseOptions, version: PbrtVersion, path: &Path, src: Arc<[u8]>) -> Self {
        let mut scene = SceneDescription::default();
        scene.materials.push(MaterialDesc {
            name: None,
            desc: defaults::material(version),
        });
        Parser {
            opts,
            version,
            files: vec![FileCtx {
                lexer: Lexer::new(src, opts.max_token_bytes),
                path: Arc::new(path.to_path_buf()),
                canonical: canonical(path),
                included_at: None,
            }],
            files_read: vec![path.to_path_buf()],
            scene,
            warnings: Vec::new(),
            warn_counts: HashMap::new(),
            block: Block::Options,
            ctm: DMat4::IDENTITY,
            active: ActiveTransform::All,
            gs: GraphicsState::default(),
            stack: Vec::new(),
            named_coords: HashMap::new(),
            objects: HashMap::new(),
            current_object: None,
            texture_names: HashSet::new(),
            seen: Seen::default(),
            transform_cache: None,
        }
    }

    // ----- locations, errors, warnings -------------------------------------

    fn top(&mut self) -> &mut FileCtx {
        let last = self.files.len() - 1;
        &mut self.files[last]
    }

    fn loc(&self, pos: Pos) -> SourceLoc {
        let f = &self.files[self.files.len() - 1];
        SourceLoc {
            file: f.path.clone(),
            line: pos.line,
            column: pos.col,
        }
    }

    fn chain(&self) -> Vec<SourceLoc> {
        self.files
            .iter()
            .rev()
            .filter_map(|f| f.included_at.clone())
            .collect()
    }

    /// An error at `loc` (a place in the current file).
    fn err_loc(&self, loc: SourceLoc, kind: ErrorKind, msg: impl Into<String>) -> PbrtError {
        let f = &self.files[self.files.len() - 1];
        let src = (f.path == loc.file).then(|| &f.lexer.source()[..]);
        PbrtError::new(kind, Some(loc), msg.into(), self.chain(), src)
    }

    fn err(&self, pos: Pos, kind: ErrorKind, msg: impl Into<String>) -> PbrtError {
        self.err_loc(self.loc(pos), kind, msg)
    }

    fn located(&self, e: PosError) -> PbrtError {
        self.err(e.pos, e.kind, e.message)
    }

    fn warn(&mut self, loc: Option<SourceLoc>, msg: impl Into<String>) {
        let msg = msg.into();
        let n = self.warn_counts.entry(msg.clone()).or_insert(0);
        *n += 1;
        if *n <= WARNING_REPEATS {
            let message = if *n == WARNING_REPEATS {
                format!("{msg} (further warnings like this are not shown)")
            } else {
                msg
            };
            self.warnings.push(Warning { loc, message });
        }
    }

    fn warn_at(&mut self, pos: Pos, msg: impl Into<String>) {
        let loc = self.loc(pos);
        self.warn(Some(loc), msg);
    }

    // ----- token helpers ----------------------------------------------------

    fn next(&mut self) -> Result<Option<Token>, PbrtError> {
        match self.top().lexer.next_token() {
            Ok(t) => Ok(t),
            Err(e) => Err(self.located(e)),
        }
    }

    fn peek_tok(&mut self) -> Result<Option<Tok>, PbrtError> {
        match self.top().lexer.peek() {
            Ok(t) => Ok(t.map(|t| t.tok.clone())),
            Err(e) => Err(self.located(e)),
        }
    }

    fn here(&mut self) -> Pos {
        self.top().lexer.here()
    }

    /// A quoted string argument of `directive`.
    fn string_arg(&mut self, directive: &str, what: &str) -> Result<(String, Pos), PbrtError> {
        let here = self.here();
        match self.next()? {
            Some(Token {
                tok: Tok::Str(s),
                pos,
            }) => Ok((s, pos)),
            Some(t) => Err(self.err(
                t.pos,
                ErrorKind::Syntax,
                format!(
                    "{directive} needs {what} as a quoted string, found {}",
                    t.tok.describe()
                ),
            )),
            None => Err(self.err(
                here,
                ErrorKind::Syntax,
                format!("{directive} needs {what} as a quoted string, but the file ends"),
            )),
        }
    }

    /// `N` numbers after `directive` (bare, or in brackets if `brackets`).
    fn numbers<const N: usize>(
        &mut self,
        directive: &str,
        brackets: bool,
    ) -> Result<[f64; N], PbrtError> {
        let mut out = [0.0; N];
        let bracketed = brackets && self.peek_tok()? == Some(Tok::LBracket);
        if bracketed {
            self.next()?;
        }
        for (i, slot) in out.iter_mut().enumerate() {
            let here = self.here();
            match self.next()? {
                Some(Token {
                    tok: Tok::Num { value, .. },
                    ..
                }) => *slot = value,
                other => {
                    let (pos, found) = match &other {
                        Some(t) => (t.pos, t.tok.describe()),
                        None => (here, "the end of the file".to_string()),
                    };
                    let hint = match &other {
                        Some(Token {
                            tok: Tok::Ident(w), ..
                        }) if matches!(
                            w.to_ascii_lowercase().as_str(),
                            "nan" | "inf" | "infinity"
                        ) =>
                        {
                            ": NaN and infinity are not allowed in scene files"
                        }
                        _ => "",
                    };
                    return Err(self.err(
                        pos,
                        ErrorKind::Syntax,
                        format!("{directive} needs {N} numbers, found {found} after {i}{hint}"),
                    ));
                }
            }
        }
        if bracketed {
            let here = self.here();
            match self.next()? {
                Some(Token {
                    tok: Tok::RBracket, ..
                }) => {}
                other => {
                    let (pos, found) = match &other {
                        Some(t) => (t.pos, t.tok.describe()),
                        None => (here, "the end of the file".to_string()),
                    };
                    return Err(self.err(
                        pos,
                        ErrorKind::Syntax,
                        format!(
                            "{directive} takes exactly {N} numbers: expected `]`, found {found}"
                        ),
                    ));
                }
            }
        }
        Ok(out)
    }

    /// The parameter list after a directive, located.
    fn params(&mut self, directive_pos: Pos) -> Result<ParamSet, PbrtError> {
        let version = self.version;
        let mut warnings = Vec::new();
        let raw = {
            let top = self.top();
            parse_param_list(&mut top.lexer, version, &mut warnings)
        };
        for (pos, w) in warnings {
            self.warn_at(pos, w);
        }
        let raw = raw.map_err(|e| self.located(e))?;
        let mut ps = ParamSet::new();
        ps.loc = Some(self.loc(directive_pos));
        for p in raw {
            let data = if p.spectrum_ref {
                self.resolve_spectrum(&p.name, &p.data, p.pos)?
            } else {
                p.data
            };
            ps.add(Param::new(p.name, data, Some(self.loc(p.pos))));
        }
        Ok(ps)
    }

    /// A `spectrum` parameter given by a string: one of pbrt-v4's named
    /// spectra, else an SPD file (relative to the file that names it, or
    /// else to the main file), as (wavelength, value) pairs.
    fn resolve_spectrum(
        &mut self,
        name: &str,
        data: &ParamData,
        pos: Pos,
    ) -> Result<ParamData, PbrtError> {
        let ParamData::Str(v) = data else {
            return Ok(data.clone());
        };
        let s = v.first().cloned().unwrap_or_default();
        if let Some(sp) = nyquist_scene::spectra::named(&s) {
            return Ok(ParamData::Spectrum(sp.to_interleaved()));
        }
        let dir = self.files[self.files.len() - 1]
            .path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        let own = dir.join(&s);
        let path = match self.files[0].path.parent().map(|d| d.join(&s)) {
            Some(alt) if !own.is_file() && alt.is_file() => alt,
            _ => own,
        };
        let looks_named =
            s.starts_with("metal-") || s.starts_with("glass-") || s.starts_with("stdillum-");
        if looks_named && !path.exists() {
            let best = nyquist_scene::suggest::nearest(
                &s,
                nyquist_scene::spectra::NAMED_SPECTRA.iter().copied(),
            )
            .map(|n| format!("did you mean \"{n}\"? "))
            .unwrap_or_default();
            return Err(self.err(
                pos,
                ErrorKind::Semantic,
                format!(
                    "\"spectrum {name}\": unknown named spectrum \"{}\"; {best}(named spectra: \
                     metal-{{Ag,Al,Au,Cu,CuZn,MgO,TiO2}}-{{eta,k}}, glass-{{BK7,BAF10,FK51A,LASF9,F5,\
                     F10,F11}}, stdillum-{{A,D50,D65,F1..F12}}; other names are read as SPD files)",
                    shorten(&s)
                ),
            ));
        }
        let fail = |why: String| {
            let hint = if looks_named || !path.exists() {
                let best = nyquist_scene::suggest::did_you_mean(
                    &s,
                    nyquist_scene::spectra::NAMED_SPECTRA.iter().copied(),
                );
                format!(
                    " It is not one of the named spectra (metal-Ag-eta, metal-Au-k, glass-BK7, \
                     stdillum-D65, …){best}"
                )
            } else {
                String::new()
            };
            format!(
                "\"spectrum {name}\" \"{}\": cannot read the SPD file {}: {why}.{hint}",
                shorten(&s),
                path.display()
            )
        };
        let bytes = match read_limited(&path, self.opts.max_file_bytes) {
            Ok(b) => b,
            Err((kind, why)) => {
                let kind = if kind == ErrorKind::Io {
                    ErrorKind::Semantic
                } else {
                    kind
                };
                return Err(self.err(pos, kind, fail(why)));
            }
        };
        let text = String::from_utf8(bytes).map_err(|_| {
            self.err(
                pos,
                ErrorKind::Semantic,
                fail("it is not UTF-8 text".into()),
            )
        })?;
        match nyquist_scene::spectra::parse_spd(&text) {
            Ok(sp) => Ok(ParamData::Spectrum(sp.to_interleaved())),
            Err(why) => Err(self.err(pos, ErrorKind::Semantic, fail(why))),
        }
    }

    /// Adds pbrt-v4 `Attribute` defaults for `target` that `ps` does not give.
    fn apply_attributes(&self, target: &str, ps: &mut ParamSet) {
        if let Some(a) = self.gs.attributes.get(target) {
            for p in a.iter() {
                if !ps.contains(&p.name) {
                    ps.add(Param::new(p.name.clone(), p.data.clone(), p.loc.clone()));
                }
            }
        }
    }

    /// `Directive "kind" params...` as a located [`NamedDesc`].
    fn named_desc(&mut self, directive: &str, pos: Pos) -> Result<NamedDesc, PbrtError> {
        let (kind, _) = self.string_arg(directive, "a type name")?;
        let params = self.params(pos)?;
        Ok(NamedDesc {
            kind,
            params,
            loc: Some(self.loc(pos)),
        })
    }

    fn require_block(&self, pos: Pos, directive: &str, want: Block) -> Result<(), PbrtError> {
        if self.block == want {
            return Ok(());
        }
        let msg = match (want, self.block) {
            (_, Block::AfterWorld) => {
                format!("{directive} after WorldEnd: a file holds one scene, and it has ended")
            }
            (Block::World, _) => {
                format!("{directive} is only allowed inside the world block (after WorldBegin)")
            }
            _ => format!("{directive} is only allowed before WorldBegin (in the options block)"),
        };
        Err(self.err(pos, ErrorKind::Semantic, msg))
    }

    fn not_after_world(&self, pos: Pos, directive: &str) -> Result<(), PbrtError> {
        if self.block == Block::AfterWorld {
            return self.require_block(pos, directive, Block::World);
        }
        Ok(())
    }

    /// The CTM as a [`Transform`], or an error at `pos` if it is singular.
    fn current_transform(&mut self, pos: Pos, directive: &str) -> Result<Transform, PbrtError> {
        if let Some((m, t)) = &self.transform_cache {
            if *m == self.ctm {
                return Ok(*t);
            }
        }
        let Some(t) = to_transform(&self.ctm) else {
            return Err(self.err(
                pos,
                ErrorKind::Semantic,
                format!("{directive}: the current transform is singular or not finite"),
            ));
        };
        self.transform_cache = Some((self.ctm, t));
        Ok(t)
    }

    /// Checks that every `texture` parameter names a declared texture.
    fn check_texture_refs(&self, ps: &ParamSet) -> Result<(), PbrtError> {
        for p in ps.iter() {
            if let ParamData::Texture(name) = &p.data {
                if !self.texture_names.contains(name) {
                    let loc = p.loc.clone().or_else(|| ps.loc.clone());
                    // Sorted: the suggestion must not depend on the set's order.
                    let mut declared: Vec<&str> =
                        self.texture_names.iter().map(|s| s.as_str()).collect();
                    declared.sort_unstable();
                    let msg = format!(
                        "unknown texture \"{}\" in \"texture {}\": no Texture of that name is \
                         declared before this point{}",
                        shorten(name),
                        p.name,
                        nyquist_scene::suggest::did_you_mean(name, declared)
                    );
                    return Err(match loc {
                        Some(l) => self.err_loc(l, ErrorKind::Semantic, msg),
                        None => PbrtError::unlocated(ErrorKind::Semantic, msg),
                    });
                }
            }
        }
        Ok(())
    }

    // ----- the main loop ----------------------------------------------------

    /// Reads every directive of the main file and its includes.
    pub fn run(mut self, reason: VersionReason) -> Result<ParsedScene, PbrtError> {
        loop {
            let Some(tok) = self.next()? else {
                if self.files.len() > 1 {
                    self.files.pop();
                    continue;
                }
                break;
            };
            match tok.tok {
                Tok::Ident(name) => self.directive(&name, tok.pos)?,
                other => {
                    let hint = match other {
                        Tok::Str(_) => {
                            " (a parameter after a directive that takes none, or a missing \
                             directive name?)"
                        }
                        Tok::Num { .. } => " (too many numbers for the previous directive?)",
                        _ => "",
                    };
                    return Err(self.err(
                        tok.pos,
                        ErrorKind::Syntax,
                        format!(
                            "expected a directive such as Shape or AttributeBegin, found {}{hint}",
                            other.describe()
                        ),
                    ));
                }
            }
        }
        self.finish(reason)
    }

    fn directive(&mut self, name: &str, pos: Pos) -> Result<(), PbrtError> {
        match name {
            "Include" | "Import" => self.include(name, pos),
            "AttributeBegin" => {
                self.not_after_world(pos, name)?;
                self.begin(BlockKind::Attribute, pos)
            }
            "AttributeEnd" => self.end(BlockKind::Attribute, pos),
            "TransformBegin" => {
                self.not_after_world(pos, name)?;
                self.begin(BlockKind::Transform, pos)
            }
            "TransformEnd" => self.end(BlockKind::Transform, pos),
            "Translate" => {
                let [x, y, z] = self.numbers::<3>(name, false)?;
                self.apply(pos, name, DMat4::from_translation(DVec3::new(x, y, z)))
            }
            "Scale" => {
                let [x, y, z] = self.numbers::<3>(name, false)?;
                if x == 0.0 || y == 0.0 || z == 0.0 {
                    return Err(self.err(
                        pos,
                        ErrorKind::Semantic,
                        format!(
                            "Scale {x} {y} {z} has a zero factor: the transform would be singular"
                        ),
                    ));
                }
                self.apply(pos, name, DMat4::from_scale(DVec3::new(x, y, z)))
            }
            "Rotate" => {
                let [deg, x, y, z] = self.numbers::<4>(name, false)?;
                let Some(axis) = DVec3::new(x, y, z).try_normalize() else {
                    return Err(self.err(
                        pos,
                        ErrorKind::Semantic,
                        "Rotate: the axis is the zero vector",
                    ));
                };
                self.apply(pos, name, DMat4::from_axis_angle(axis, deg.to_radians()))
            }
            "LookAt" => {
                let v = self.numbers::<9>(name, false)?;
                let m = look_at_for_version(
                    self.version,
                    [v[0], v[1], v[2]],
                    [v[3], v[4], v[5]],
                    [v[6], v[7], v[8]],
                );
                let Some(m) = m else {
                    return Err(self.err(
                        pos,
                        ErrorKind::Semantic,
                        "LookAt: the eye equals the look-at point, or the up vector is zero or \
                         parallel to the viewing direction",
                    ));
                };
                self.apply(pos, name, m)
            }
            "Transform" | "ConcatTransform" => {
                let v = self.numbers::<16>(name, true)?;
                let m = DMat4::from_cols_array(&v);
                if to_transform(&m).is_none() {
                    return Err(self.err(
                        pos,
                        ErrorKind::Semantic,
                        format!("{name}: the matrix is singular"),
                    ));
                }
                if name == "Transform" {
                    self.set_ctm(pos, name, m);
                    Ok(())
                } else {
                    self.apply(pos, name, m)
                }
            }
            "Identity" => {
                self.set_ctm(pos, name, DMat4::IDENTITY);
                Ok(())
            }
            "CoordinateSystem" => {
                let (n, _) = self.string_arg(name, "a name")?;
                self.named_coords.insert(n, self.ctm);
                Ok(())
            }
            "CoordSysTransform" => {
                let (n, npos) = self.string_arg(name, "a name")?;
                match self.named_coords.get(&n) {
                    Some(m) => {
                        let m = *m;
                        self.set_ctm(pos, name, m);
                        Ok(())
                    }
                    None => {
                        let mut known: Vec<&str> =
                            self.named_coords.keys().map(|s| s.as_str()).collect();
                        known.sort_unstable();
                        Err(self.err(
                            npos,
                            ErrorKind::Semantic,
                            format!(
                                "unknown coordinate system \"{}\" (known: {})",
                                shorten(&n),
                                if known.is_empty() {
                                    "none".to_string()
                                } else {
                                    known.join(", ")
                                }
                            ),
                        ))
                    }
                }
            }
            "ReverseOrientation" => {
                self.require_block(pos, name, Block::World)?;
                self.gs.reverse_orientation = !self.gs.reverse_orientation;
                Ok(())
            }
            "TransformTimes" => {
                let [t0, t1] = self.numbers::<2>(name, false)?;
                if t1 != t0 {
                    self.warn_at(
                        pos,
                        "motion blur is not supported: TransformTimes is accepted and the \
                         start transform is used",
                    );
                }
                Ok(())
            }
            "ActiveTransform" => {
                let here = self.here();
                let which = match self.next()? {
                    Some(Token {
                        tok: Tok::Ident(w), ..
                    }) if w == "All" => ActiveTransform::All,
                    Some(Token {
                        tok: Tok::Ident(w), ..
                    }) if w == "StartTime" => ActiveTransform::Start,
                    Some(Token {
                        tok: Tok::Ident(w), ..
                    }) if w == "EndTime" => ActiveTransform::End,
                    other => {
                        let (p, found) = match &other {
                            Some(t) => (t.pos, t.tok.describe()),
                            None => (here, "the end of the file".to_string()),
                        };
                        return Err(self.err(
                            p,
                            ErrorKind::Syntax,
                            format!(
                                "ActiveTransform takes All, StartTime or EndTime, found {found}"
                            ),
                        ));
                    }
                };
                self.active = which;
                Ok(())
            }
            "Camera" => self.camera(pos),
            "Film" | "Sampler" | "PixelFilter" | "Filter" | "SurfaceIntegrator" | "Integrator"
            | "Accelerator" => self.option_directive(name, pos),
            "VolumeIntegrator" | "Renderer" => {
                self.require_block(pos, name, Block::Options)?;
                let d = self.named_desc(name, pos)?;
                self.warn_at(
                    pos,
                    format!(
                        "{name} \"{}\" is not supported and is ignored",
                        shorten(&d.kind)
                    ),
                );
                Ok(())
            }
            "Option" => {
                self.require_block(pos, name, Block::Options)?;
                self.option(pos)
            }
            "ColorSpace" => {
                self.not_after_world(pos, name)?;
                let (cs, _) = self.string_arg(name, "a color space name")?;
                if cs != "srgb" {
                    self.warn_at(
                        pos,
                        format!(
                            "ColorSpace \"{}\" is not supported: nyquist works in linear sRGB \
                             (\"srgb\"), and reads the file's colours as sRGB",
                            shorten(&cs)
                        ),
                    );
                }
                Ok(())
            }
            "MakeNamedMedium" => self.make_named_medium(pos),
            "MediumInterface" => {
                self.not_after_world(pos, name)?;
                let (inside, _) = self.string_arg(name, "the inside medium's name")?;
                let outside = match self.peek_tok()? {
                    Some(Tok::Str(_)) => self.string_arg(name, "the outside medium's name")?.0,
                    _ => inside.clone(),
                };
                let known = |n: &str| n.is_empty() || self.scene.media.iter().any(|m| m.name == n);
                for (which, n) in [("inside", &inside), ("outside", &outside)] {
                    if !known(n) {
                        let mut names: Vec<&str> =
                            self.scene.media.iter().map(|m| m.name.as_str()).collect();
                        names.sort_unstable();
                        names.dedup();
                        let msg = format!(
                            "MediumInterface: unknown {which} medium \"{}\" ({}); define it with \
                             MakeNamedMedium first",
                            shorten(n),
                            if names.is_empty() {
                                "no medium is defined".to_string()
                            } else {
                                format!("defined: {}", names.join(", "))
                            }
                        );
                        return Err(self.err(pos, ErrorKind::Semantic, msg));
                    }
                }
                let none = |n: String| (!n.is_empty()).then_some(n);
                let mi = MediumInterfaceDesc {
                    inside: none(inside),
                    outside: none(outside),
                };
                self.gs.medium_interface = (mi != MediumInterfaceDesc::default()).then_some(mi);
                Ok(())
            }
            "WorldBegin" => {
                if self.block == Block::World {
                    return Err(self.err(
                        pos,
                        ErrorKind::Semantic,
                        "a second WorldBegin: the world block has already begun",
                    ));
                }
                self.require_block(pos, name, Block::Options)?;
                self.block = Block::World;
                self.ctm = DMat4::IDENTITY;
                self.active = ActiveTransform::All;
                self.named_coords.insert("world".into(), DMat4::IDENTITY);
                Ok(())
            }
            "WorldEnd" => {
                self.require_block(pos, name, Block::World)?;
                self.end_world(pos)
            }
            "Shape" => self.shape(pos),
            "Material" => self.material(pos),
            "MakeNamedMaterial" => self.make_named_material(pos),
            "NamedMaterial" => self.named_material(pos),
            "Texture" => self.texture(pos),
            "LightSource" => self.light(pos),
            "AreaLightSource" => {
                self.require_block(pos, name, Block::World)?;
                let mut d = self.named_desc(name, pos)?;
                self.apply_attributes("light", &mut d.params);
                self.light_units(&mut d)?;
                self.gs.area_light = Some(d);
                Ok(())
            }
            "ObjectBegin" => self.object_begin(pos),
            "ObjectEnd" => self.object_end(pos),
            "ObjectInstance" => self.object_instance(pos),
            "Attribute" => self.attribute(pos),
            "Volume" => {
                self.require_block(pos, name, Block::World)?;
                let d = self.named_desc(name, pos)?;
                self.warn_at(
                    pos,
                    format!(
                        "{name} \"{}\" is not supported and is ignored",
                        shorten(&d.kind)
                    ),
                );
                Ok(())
            }
            _ => {
                let best = Some(name)
                    .filter(|n| n.len() <= 40)
                    .and_then(|n| nyquist_scene::suggest::nearest(n, DIRECTIVES.iter().copied()));
                let hint = match best {
                    Some(d) => format!("; did you mean {d}?"),
                    None => "; expected a directive such as Shape, Material, AttributeBegin or \
                             WorldBegin"
                        .to_string(),
                };
                Err(self.err(
                    pos,
                    ErrorKind::Syntax,
                    format!("unknown directive `{}`{hint}", shorten(name)),
                ))
            }
        }
    }

    // ----- transforms and blocks -----------------------------------------

    fn motion_ignored(&mut self, pos: Pos, directive: &str) -> bool {
        if self.active == ActiveTransform::End {
            self.warn_at(
                pos,
                format!(
                    "motion blur is not supported: {directive} under ActiveTransform EndTime \
                     is ignored"
                ),
            );
            return true;
        }
        false
    }

    fn apply(&mut self, pos: Pos, directive: &str, m: DMat4) -> Result<(), PbrtError> {
        if !self.motion_ignored(pos, directive) {
            self.ctm *= m;
        }
        Ok(())
    }

    fn set_ctm(&mut self, pos: Pos, directive: &str, m: DMat4) {
        if !self.motion_ignored(pos, directive) {
            self.ctm = m;
        }
    }

    fn begin(&mut self, kind: BlockKind, pos: Pos) -> Result<(), PbrtError> {
        if self.stack.len() >= self.opts.max_nesting {
            return Err(self.err(
                pos,
                ErrorKind::Limit,
                format!(
                    "{} nested more than {} deep (raise ParseOptions::max_nesting if the file \
                     is genuine)",
                    kind.opener(),
                    self.opts.max_nesting
                ),
            ));
        }
        let attributes = (kind != BlockKind::Transform).then(|| self.gs.clone());
        self.stack.push(Saved {
            kind,
            loc: self.loc(pos),
            ctm: self.ctm,
            active: self.active,
            attributes,
        });
        Ok(())
    }

    fn end(&mut self, kind: BlockKind, pos: Pos) -> Result<(), PbrtError> {
        self.not_after_world(pos, kind.closer())?;
        let Some(top) = self.stack.last() else {
            return Err(self.err(
                pos,
                ErrorKind::Semantic,
                format!(
                    "unbalanced {}: there is no open {}",
                    kind.closer(),
                    kind.opener()
                ),
            ));
        };
        if top.kind != kind {
            let msg = format!(
                "{} does not match the {} at {}: expected {}",
                kind.closer(),
                top.kind.opener(),
                top.loc,
                top.kind.closer()
            );
            return Err(self.err(pos, ErrorKind::Semantic, msg));
        }
        let saved = self.stack.pop().expect("checked non-empty");
        self.ctm = saved.ctm;
        self.active = saved.active;
        if let Some(gs) = saved.attributes {
            self.gs = gs;
        }
        Ok(())
    }

    fn end_world(&mut self, pos: Pos) -> Result<(), PbrtError> {
        if let Some(obj) = self.current_object {
            let open = self
                .stack
                .iter()
                .rev()
                .find(|s| s.kind == BlockKind::Object)
                .map(|s| s.loc.to_string())
                .unwrap_or_default();
            let msg = format!(
                "the world ends inside ObjectBegin \"{}\" (opened at {open}): ObjectEnd is missing",
                shorten(&self.scene.objects[obj].name)
            );
            return Err(self.err(pos, ErrorKind::Semantic, msg));
        }
        let open: Vec<Saved> = std::mem::take(&mut self.stack);
        for s in open.iter().rev().take(3) {
            self.warn(
                Some(s.loc.clone()),
                format!(
                    "{} has no matching {} before the end of the world",
                    s.kind.opener(),
                    s.kind.closer()
                ),
            );
        }
        if open.len() > 3 {
            self.warn(
                Some(self.loc(pos)),
                format!(
                    "{} blocks in all are left open at the end of the world",
                    open.len()
                ),
            );
        }
        self.block = Block::AfterWorld;
        Ok(())
    }

    // ----- files --------------------------------------------------------

    fn include(&mut self, directive: &str, pos: Pos) -> Result<(), PbrtError> {
        self.not_after_world(pos, directive)?;
        let (name, npos) = self.string_arg(directive, "a file name")?;
        let dir = self.files[self.files.len() - 1]
            .path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default();
        // Relative to the including file; pbrt-v3 resolved against the main
        // file's folder instead, so that is the fallback when the first
        // does not exist.
        let path = if Path::new(&name).is_absolute() {
            PathBuf::from(&name)
        } else {
            let own = dir.join(&name);
            let main_dir = self.files[0].path.parent().map(Path::to_path_buf);
            match main_dir.map(|d| d.join(&name)) {
                Some(alt) if !own.exists() && alt.is_file() => {
                    self.warn_at(
                        npos,
                        format!(
                            "\"{}\" is not beside the including file; using {} (relative to \
                             the main file, as pbrt-v3 resolves it)",
                            shorten(&name),
                            alt.display()
                        ),
                    );
                    alt
                }
                _ => own,
            }
        };
        if self.files.len() > self.opts.max_include_depth {
            return Err(self.err(
                npos,
                ErrorKind::Limit,
                format!(
                    "Includes nested more than {} deep (raise ParseOptions::max_include_depth)",
                    self.opts.max_include_depth
                ),
            ));
        }
        let canon = canonical(&path);
        if let Some(i) = self.files.iter().position(|f| f.canonical == canon) {
            let mut cycle: Vec<String> = self.files[i..]
                .iter()
                .map(|f| f.path.display().to_string())
                .collect();
            cycle.push(path.display().to_string());
            return Err(self.err(
                npos,
                ErrorKind::Semantic,
                format!(
                    "cyclic {directive}: \"{}\" is already being read ({})",
                    shorten(&name),
                    cycle.join(" -> ")
                ),
            ));
        }
        let bytes = match read_limited(&path, self.opts.max_file_bytes) {
            Ok(b) => b,
            Err((kind, why)) => {
                return Err(self.err(
                    npos,
                    kind,
                    format!(
                        "cannot read the included file \"{}\" (looked for {}): {why}",
                        shorten(&name),
                        path.display()
                    ),
                ));
            }
        };
        let included_at = Some(self.loc(pos));
        self.files_read.push(path.clone());
        self.files.push(FileCtx {
            lexer: Lexer::new(Arc::from(bytes), self.opts.max_token_bytes),
            path: Arc::new(path),
            canonical: canon,
            included_at,
        });
        Ok(())
    }

    // ----- options block --------------------------------------------------

    fn camera(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "Camera", Block::Options)?;
        let desc = self.named_desc("Camera", pos)?;
        let world_to_camera = self.current_transform(pos, "Camera")?;
        let camera_to_world = world_to_camera.inverse();
        self.named_coords
            .insert("camera".into(), self.ctm.inverse());
        if self.seen.camera {
            self.warn_at(pos, "a second Camera replaces the first");
        }
        self.seen.camera = true;
        self.scene.camera = CameraDesc {
            desc,
            camera_to_world,
        };
        self.scene.camera_medium = self
            .gs
            .medium_interface
            .as_ref()
            .and_then(|m| m.outside.clone());
        Ok(())
    }

    fn option_directive(&mut self, name: &str, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, name, Block::Options)?;
        let desc = self.named_desc(name, pos)?;
        let (slot, seen) = match name {
            "Film" => (&mut self.scene.film, &mut self.seen.film),
            "Sampler" => (&mut self.scene.sampler, &mut self.seen.sampler),
            "PixelFilter" | "Filter" => (&mut self.scene.filter, &mut self.seen.filter),
            "SurfaceIntegrator" | "Integrator" => {
                (&mut self.scene.integrator, &mut self.seen.integrator)
            }
            _ => {
                self.scene.accelerator = Some(desc);
                return Ok(());
            }
        };
        let again = *seen;
        *seen = true;
        *slot = desc;
        if again {
            self.warn_at(pos, format!("a second {name} replaces the first"));
        }
        Ok(())
    }

    /// `Option "type name" value` (pbrt-v4): read and ignored.
    fn option(&mut self, pos: Pos) -> Result<(), PbrtError> {
        let (decl, _) = self.string_arg("Option", "a \"type name\" declaration")?;
        let here = self.here();
        match self.next()? {
            Some(Token {
                tok: Tok::LBracket, ..
            }) => loop {
                let here = self.here();
                match self.next()? {
                    Some(Token {
                        tok: Tok::RBracket, ..
                    }) => break,
                    Some(_) => {}
                    None => {
                        return Err(self.err(
                            here,
                            ErrorKind::Syntax,
                            "Option: the value list is not closed before the end of the file",
                        ));
                    }
                }
            },
            Some(_) => {}
            None => {
                return Err(self.err(
                    here,
                    ErrorKind::Syntax,
                    "Option needs a value, but the file ends",
                ));
            }
        }
        self.warn_at(
            pos,
            format!(
                "Option \"{}\" is not supported and is ignored",
                shorten(&decl)
            ),
        );
        Ok(())
    }

    // ----- world block ------------------------------------------------------

    fn shape(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "Shape", Block::World)?;
        let mut desc = self.named_desc("Shape", pos)?;
        self.apply_attributes("shape", &mut desc.params);
        self.check_texture_refs(&desc.params)?;
        let object_to_world = self.current_transform(pos, "Shape")?;
        let mut area_light = self.gs.area_light.clone();
        if let Some(obj) = self.current_object {
            if area_light.take().is_some() {
                self.warn_at(
                    pos,
                    "area lights are not supported inside object definitions; this shape \
                     does not emit",
                );
            }
            let shape = ShapeDesc {
                desc,
                object_to_world,
                reverse_orientation: self.gs.reverse_orientation,
                material: self.gs.material,
                area_light,
                medium_interface: self.gs.medium_interface.clone(),
            };
            self.scene.objects[obj].shapes.push(shape);
        } else {
            self.scene.shapes.push(ShapeDesc {
                desc,
                object_to_world,
                reverse_orientation: self.gs.reverse_orientation,
                material: self.gs.material,
                area_light,
                medium_interface: self.gs.medium_interface.clone(),
            });
        }
        Ok(())
    }

    fn material(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "Material", Block::World)?;
        let mut desc = self.named_desc("Material", pos)?;
        self.apply_attributes("material", &mut desc.params);
        self.check_texture_refs(&desc.params)?;
        if let Some(note) = crate::version::complete_material(self.version, &mut desc) {
            self.warn_at(pos, note);
        }
        self.scene.materials.push(MaterialDesc { name: None, desc });
        self.gs.material = self.scene.materials.len() - 1;
        Ok(())
    }

    /// The `"string type"` of a named definition (`MakeNamedMaterial`,
    /// `MakeNamedMedium`) and its other parameters; located errors for a type
    /// that is missing or not one string.
    #[allow(clippy::too_many_arguments)]
    fn split_type(
        &self,
        pos: Pos,
        all: &ParamSet,
        name: &str,
        directive: &str,
        what: &str,
        example: &str,
        missing_hint: &str,
    ) -> Result<(String, ParamSet), PbrtError> {
        let kind = match all.find("type").map(|p| p.data.clone()) {
            Some(ParamData::Str(v)) if v.len() == 1 => v[0].clone(),
            Some(_) => {
                let e = all.error_at(
                    "type",
                    format!("\"type\" must be a single string, e.g. \"string type\" \"{example}\""),
                );
                let loc = e.loc.unwrap_or_else(|| self.loc(pos));
                return Err(self.err_loc(loc, ErrorKind::Semantic, e.message));
            }
            None => {
                return Err(self.err(
                    pos,
                    ErrorKind::Semantic,
                    format!(
                        "{directive} \"{}\" needs a \"string type\" parameter naming the \
                         {what} type{missing_hint}",
                        shorten(name)
                    ),
                ));
            }
        };
        let mut params = ParamSet::new();
        params.loc = all.loc.clone();
        for p in all.iter().filter(|p| p.name != "type") {
            params.add(Param::new(p.name.clone(), p.data.clone(), p.loc.clone()));
        }
        Ok((kind, params))
    }

    fn make_named_material(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "MakeNamedMaterial", Block::World)?;
        let (name, _) = self.string_arg("MakeNamedMaterial", "a material name")?;
        let mut all = self.params(pos)?;
        self.apply_attributes("material", &mut all);
        let (kind, params) = self.split_type(
            pos,
            &all,
            &name,
            "MakeNamedMaterial",
            "material",
            "matte",
            "",
        )?;
        self.check_texture_refs(&params)?;
        if self.gs.named_materials.contains_key(&name) {
            self.warn_at(
                pos,
                format!("named material \"{}\" is redefined", shorten(&name)),
            );
        }
        let mut desc = NamedDesc {
            kind,
            params,
            loc: Some(self.loc(pos)),
        };
        if let Some(note) = crate::version::complete_material(self.version, &mut desc) {
            self.warn_at(pos, note);
        }
        self.scene.materials.push(MaterialDesc {
            name: Some(name.clone()),
            desc,
        });
        let idx = self.scene.materials.len() - 1;
        Rc::make_mut(&mut self.gs.named_materials).insert(name, idx);
        Ok(())
    }

    fn named_material(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "NamedMaterial", Block::World)?;
        let (name, npos) = self.string_arg("NamedMaterial", "a material name")?;
        match self.gs.named_materials.get(&name) {
            Some(&i) => {
                self.gs.material = i;
                Ok(())
            }
            None => {
                let mut known: Vec<&str> =
                    self.gs.named_materials.keys().map(|s| s.as_str()).collect();
                known.sort_unstable();
                let hint = nyquist_scene::suggest::did_you_mean(&name, known.iter().copied());
                let known = if known.is_empty() {
                    "none is defined here".to_string()
                } else {
                    format!("defined here: {}", known.join(", "))
                };
                Err(self.err(
                    npos,
                    ErrorKind::Semantic,
                    format!(
                        "unknown named material \"{}\"{hint} ({known}); define it with \
                         MakeNamedMaterial first",
                        shorten(&name)
                    ),
                ))
            }
        }
    }

    fn texture(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "Texture", Block::World)?;
        let (name, _) = self.string_arg("Texture", "a texture name")?;
        let (ty, tpos) = self.string_arg("Texture", "a value type (\"float\" or \"spectrum\")")?;
        let value_type = match ty.as_str() {
            "float" => "float",
            "spectrum" | "color" | "rgb" => "spectrum",
            _ => {
                return Err(self.err(
                    tpos,
                    ErrorKind::Semantic,
                    format!(
                        "unknown texture value type \"{}\"; expected \"float\", \"spectrum\", \
                         \"color\" or \"rgb\"",
                        shorten(&ty)
                    ),
                ));
            }
        };
        let (class, _) = self.string_arg("Texture", "a texture class (e.g. \"checkerboard\")")?;
        let mut params = self.params(pos)?;
        self.apply_attributes("texture", &mut params);
        self.check_texture_refs(&params)?;
        if class == "imagemap"
            && !crate::version::imagemap_flips_y(self.version)
            && !params.contains("flipy")
        {
            params.add(Param::new("flipy", ParamData::Bool(vec![false]), None));
        }
        if class == "imagemap" && !params.contains("filter") && !params.contains("trilinear") {
            let filter = crate::version::imagemap_default_filter(self.version);
            params.add(Param::new(
                "filter",
                ParamData::Str(vec![filter.to_string()]),
                None,
            ));
        }
        let texture_to_world = self.current_transform(pos, "Texture")?;
        let desc = TextureDesc {
            name: name.clone(),
            value_type: value_type.to_string(),
            desc: NamedDesc {
                kind: class,
                params,
                loc: Some(self.loc(pos)),
            },
            texture_to_world,
        };
        if let Some(i) = self
            .scene
            .textures
            .iter()
            .position(|t| t.name == name && t.value_type == value_type)
        {
            self.warn_at(
                pos,
                format!(
                    "{value_type} texture \"{}\" is redefined; the new one replaces it",
                    shorten(&name)
                ),
            );
            self.scene.textures[i] = desc;
        } else {
            self.scene.textures.push(desc);
        }
        self.texture_names.insert(name);
        Ok(())
    }

    fn light(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "LightSource", Block::World)?;
        let mut desc = self.named_desc("LightSource", pos)?;
        self.apply_attributes("light", &mut desc.params);
        self.light_units(&mut desc)?;
        let light_to_world = self.current_transform(pos, "LightSource")?;
        if self.current_object.is_some() {
            self.warn_at(
                pos,
                "light sources cannot be instanced: this light is placed once, with the \
                 transform in effect here",
            );
        }
        self.scene.lights.push(LightDesc {
            desc,
            light_to_world,
        });
        Ok(())
    }

    /// pbrt-v4's light units (see [`crate::version::pbrt_v4_light_rgb`]):
    /// a blackbody or sampled spectrum `L`/`I` becomes the RGB of its
    /// spectrum normalised to luminance 1; a spot light gets pbrt-v4's
    /// smoothstep falloff.
    fn light_units(&mut self, desc: &mut NamedDesc) -> Result<(), PbrtError> {
        self.emission_units(&mut desc.params, &["L", "I"])?;
        if self.version == PbrtVersion::V4
            && desc.kind == "spot"
            && !desc.params.contains("falloff")
        {
            desc.params.add(Param::new(
                "falloff",
                ParamData::Str(vec!["smoothstep".into()]),
                None,
            ));
        }
        Ok(())
    }

    /// pbrt-v4's photometric units for the emission parameters `names` of
    /// a light or medium (see [`crate::version::pbrt_v4_light_rgb`]).
    fn emission_units(&mut self, params: &mut ParamSet, names: &[&str]) -> Result<(), PbrtError> {
        if self.version != PbrtVersion::V4 {
            return Ok(());
        }
        let present: Vec<String> = params.iter().map(|p| p.name.clone()).collect();
        for n in present.iter().filter(|n| names.contains(&n.as_str())) {
            let p = params.iter().find(|p| &p.name == n).expect("listed");
            let loc = p.loc.clone();
            match crate::version::pbrt_v4_light_rgb(&p.data) {
                Ok(Some(rgb)) => params.add(Param::new(n.clone(), rgb, loc)),
                Ok(None) => {}
                Err(msg) => {
                    let loc = loc.unwrap_or_else(|| self.loc(Pos::default()));
                    return Err(self.err_loc(loc, ErrorKind::Semantic, msg));
                }
            }
        }
        Ok(())
    }

    /// `MakeNamedMedium "name" "string type" "homogeneous" …`.
    fn make_named_medium(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.not_after_world(pos, "MakeNamedMedium")?;
        let (name, _) = self.string_arg("MakeNamedMedium", "a medium name")?;
        let mut all = self.params(pos)?;
        self.apply_attributes("medium", &mut all);
        self.emission_units(&mut all, &["Le"])?;
        let (kind, params) = self.split_type(
            pos,
            &all,
            &name,
            "MakeNamedMedium",
            "medium",
            "homogeneous",
            " (e.g. \"homogeneous\")",
        )?;
        let medium_to_world = self.current_transform(pos, "MakeNamedMedium")?;
        if self.scene.media.iter().any(|m| m.name == name) {
            self.warn_at(
                pos,
                format!(
                    "medium \"{}\" is redefined; the new one replaces it",
                    shorten(&name)
                ),
            );
            self.scene.media.retain(|m| m.name != name);
        }
        self.scene.media.push(MediumDesc {
            name,
            desc: NamedDesc {
                kind,
                params,
                loc: Some(self.loc(pos)),
            },
            medium_to_world,
        });
        Ok(())
    }

    /// pbrt-v4's `Attribute "target" params…`: defaults for the parameters of
    /// later directives of that kind in the same attribute block.
    fn attribute(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.not_after_world(pos, "Attribute")?;
        let (target, tpos) = self.string_arg(
            "Attribute",
            "a target (\"shape\", \"light\", \"material\", \"medium\" or \"texture\")",
        )?;
        if !matches!(
            target.as_str(),
            "shape" | "light" | "material" | "medium" | "texture"
        ) {
            return Err(self.err(
                tpos,
                ErrorKind::Semantic,
                format!(
                    "unknown Attribute target \"{}\"; expected \"shape\", \"light\", \
                     \"material\", \"medium\" or \"texture\"",
                    shorten(&target)
                ),
            ));
        }
        let ps = self.params(pos)?;
        let map = Rc::make_mut(&mut self.gs.attributes);
        let entry = map.entry(target).or_default();
        for p in ps.iter() {
            entry.add(Param::new(p.name.clone(), p.data.clone(), p.loc.clone()));
        }
        Ok(())
    }

    fn object_begin(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "ObjectBegin", Block::World)?;
        let (name, _) = self.string_arg("ObjectBegin", "an object name")?;
        if let Some(cur) = self.current_object {
            let msg = format!(
                "ObjectBegin \"{}\" inside the definition of object \"{}\": object \
                 definitions do not nest",
                shorten(&name),
                shorten(&self.scene.objects[cur].name)
            );
            return Err(self.err(pos, ErrorKind::Semantic, msg));
        }
        self.begin(BlockKind::Object, pos)?;
        if self.objects.contains_key(&name) {
            self.warn_at(
                pos,
                format!(
                    "object \"{}\" is redefined; later instances use the new one",
                    shorten(&name)
                ),
            );
        }
        self.scene.objects.push(ObjectDesc {
            name: name.clone(),
            shapes: Vec::new(),
        });
        let idx = self.scene.objects.len() - 1;
        self.objects.insert(name, idx);
        self.current_object = Some(idx);
        Ok(())
    }

    fn object_end(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "ObjectEnd", Block::World)?;
        if self.current_object.is_none() {
            return Err(self.err(
                pos,
                ErrorKind::Semantic,
                "unbalanced ObjectEnd: there is no open ObjectBegin",
            ));
        }
        self.end(BlockKind::Object, pos)?;
        self.current_object = None;
        Ok(())
    }

    fn object_instance(&mut self, pos: Pos) -> Result<(), PbrtError> {
        self.require_block(pos, "ObjectInstance", Block::World)?;
        let (name, npos) = self.string_arg("ObjectInstance", "an object name")?;
        if self.current_object.is_some() {
            return Err(self.err(
                pos,
                ErrorKind::Semantic,
                "ObjectInstance inside an object definition: instances do not nest",
            ));
        }
        let Some(&object) = self.objects.get(&name) else {
            let mut known: Vec<&str> = self.objects.keys().map(|s| s.as_str()).collect();
            known.sort_unstable();
            let known = if known.is_empty() {
                "no object is defined".to_string()
            } else {
                format!("defined: {}", known.join(", "))
            };
            return Err(self.err(
                npos,
                ErrorKind::Semantic,
                format!(
                    "ObjectInstance of unknown object \"{}\" ({known}); define it with \
                     ObjectBegin/ObjectEnd first",
                    shorten(&name)
                ),
            ));
        };
        let instance_to_world = self.current_transform(pos, "ObjectInstance")?;
        self.scene.instances.push(InstanceDesc {
            object,
            instance_to_world,
            loc: Some(self.loc(pos)),
        });
        Ok(())
    }

    // ----- the end --------------------------------------------------------

    fn finish(mut self, reason: VersionReason) -> Result<ParsedScene, PbrtError> {
        let end = self.here();
        match self.block {
            Block::Options => {
                return Err(self.err(
                    end,
                    ErrorKind::Semantic,
                    "the file ends before WorldBegin: a scene needs a world block \
                     (WorldBegin ... WorldEnd)",
                ));
            }
            Block::World => {
                // pbrt-v4 has no WorldEnd: its world ends with the file.
                if self.version != PbrtVersion::V4 {
                    self.warn_at(end, "the file ends without WorldEnd; the world ends here");
                }
                self.end_world(end)?;
            }
            Block::AfterWorld => {}
        }
        let v = self.version;
        if !self.seen.camera {
            self.scene.camera = CameraDesc {
                desc: defaults::camera(),
                camera_to_world: Transform::IDENTITY,
            };
        }
        if self.seen.film {
            defaults::complete_film(v, &mut self.scene.film.params);
        } else {
            self.scene.film = defaults::film(v);
        }
        if self.seen.sampler {
            defaults::complete_sampler(v, &mut self.scene.sampler);
        } else {
            self.scene.sampler = defaults::sampler(v);
        }
        if self.seen.filter {
            defaults::complete_filter(v, &mut self.scene.filter);
        } else {
            self.scene.filter = defaults::filter(v);
        }
        if self.seen.integrator {
            defaults::complete_integrator(v, &mut self.scene.integrator);
        } else {
            self.scene.integrator = defaults::integrator(v);
        }
        self.scene.warnings = self.warnings.iter().map(|w| w.to_string()).collect();
        Ok(ParsedScene {
            scene: self.scene,
            version: v,
            version_reason: reason,
            warnings: self.warnings,
            files: self.files_read,
        })
    }
}

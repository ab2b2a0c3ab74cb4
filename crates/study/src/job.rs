//! What determines one image ([`RenderJob`]) and what a backend returns
//! ([`RenderedImage`]).

use std::collections::BTreeMap;
use std::fmt;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

/// One parameter value, as written in a study file (`jitter = false`,
/// `xwidth = 2.0`, `scramble = "sobol"`). Passed to the renderer under the
/// same (pbrt) name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A boolean (`bool` in pbrt).
    Bool(bool),
    /// An integer (`integer` in pbrt).
    Int(i64),
    /// A floating-point number (`float` in pbrt).
    Float(f64),
    /// A string (`string` in pbrt).
    Str(String),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Bool(b) => write!(f, "{b}"),
            ParamValue::Int(i) => write!(f, "{i}"),
            ParamValue::Float(x) => write!(f, "{x}"),
            ParamValue::Str(s) => write!(f, "\"{s}\""),
        }
    }
}

/// Parameters by pbrt name, in a canonical (sorted) order.
pub type Params = BTreeMap<String, ParamValue>;

/// A named plugin with parameters: a sampler, a filter or an integrator.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PluginConfig {
    /// The pbrt name (`stratified`, `mitchell`, `directlighting`, …).
    pub name: String,
    /// Its parameters by pbrt name.
    #[serde(default)]
    pub params: Params,
}

impl PluginConfig {
    /// A plugin with no parameters.
    pub fn new(name: &str) -> Self {
        PluginConfig {
            name: name.to_string(),
            params: Params::new(),
        }
    }

    /// Builder: adds a parameter.
    pub fn with(mut self, key: &str, value: ParamValue) -> Self {
        self.params.insert(key.to_string(), value);
        self
    }
}

impl fmt::Display for PluginConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        for (k, v) in &self.params {
            write!(f, " {k}={v}")?;
        }
        Ok(())
    }
}

/// Everything that determines one rendered image. Two equal jobs give the
/// same image (renders are deterministic given the seed); the cache key is a
/// hash of this, see [`crate::cache::cache_key`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RenderJob {
    /// The scene file (resolved against the study file's folder).
    pub scene: PathBuf,
    /// The pbrt version of the scene file's syntax (1, 2 or 3).
    pub pbrt_version: u32,
    /// The pixel sampler and its parameters, not including the sample count.
    pub sampler: PluginConfig,
    /// Samples per pixel. The backend turns this into the sampler's own
    /// parameters with [`sampler_params_for_spp`].
    pub spp: u32,
    /// The reconstruction filter; `None` keeps the scene file's (or its pbrt
    /// version's default) filter.
    pub filter: Option<PluginConfig>,
    /// The surface integrator; `None` keeps the scene's.
    pub integrator: Option<PluginConfig>,
    /// Overrides `nsamples` of every area light (light samples per image
    /// sample); `None` keeps the scene's.
    pub light_samples: Option<u32>,
    /// Overrides the film resolution (width, height); `None` keeps the scene's.
    pub resolution: Option<[u32; 2]>,
    /// pbrt's crop window `[x0, x1, y0, y1]` in fractions of the image; `None`
    /// renders the whole image.
    pub crop_window: Option<[f64; 4]>,
    /// Seed of all randomisation.
    pub seed: u64,
}

impl RenderJob {
    /// A one-line description for messages and the progress bar.
    pub fn describe(&self) -> String {
        let scene = self
            .scene
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut s = format!("{scene}: {} {} spp", self.sampler, self.spp);
        if let Some(f) = &self.filter {
            s.push_str(&format!(", filter {f}"));
        }
        if let Some(n) = self.light_samples {
            s.push_str(&format!(", {n} light samples"));
        }
        if let Some([w, h]) = self.resolution {
            s.push_str(&format!(", {w}x{h}"));
        }
        s.push_str(&format!(", seed {}", self.seed));
        s
    }
}

/// A render's result: linear RGB radiance per pixel, row by row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderedImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` linear RGB values, row-major from the top-left.
    pub pixels: Vec<[f32; 3]>,
    /// Wall-clock seconds the render took (excluding scene loading when the
    /// backend can tell them apart).
    pub seconds: f64,
    /// Camera samples taken.
    pub samples: u64,
}

impl RenderedImage {
    /// An image of one colour (seconds and samples zero).
    pub fn filled(width: u32, height: u32, rgb: [f32; 3]) -> Self {
        RenderedImage {
            width,
            height,
            pixels: vec![rgb; (width * height) as usize],
            seconds: 0.0,
            samples: 0,
        }
    }

    /// The pixel at column `x`, row `y`.
    pub fn pixel(&self, x: u32, y: u32) -> [f32; 3] {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// The sampler parameters that realise `spp` samples per pixel for sampler
/// `name`, merged over the configured `params`:
/// - `stratified` and `uniform` take `xsamples` × `ysamples`: the most nearly square
///   factorisation with `xsamples ≥ ysamples` (2 → 2×1, 8 → 4×2, 16 → 4×4);
/// - every other sampler takes `pixelsamples = spp`.
///
/// Parameters already given in `params` win (so a study can force a layout).
pub fn sampler_params_for_spp(name: &str, params: &Params, spp: u32) -> Params {
    let mut out = params.clone();
    if name == "stratified" || name == "uniform" {
        let (x, y) = near_square_factors(spp);
        out.entry("xsamples".into())
            .or_insert(ParamValue::Int(x as i64));
        out.entry("ysamples".into())
            .or_insert(ParamValue::Int(y as i64));
    } else {
        out.entry("pixelsamples".into())
            .or_insert(ParamValue::Int(spp as i64));
    }
    out
}

/// The factorisation `n = x * y` with `x ≥ y` and `y` as large as possible.
pub fn near_square_factors(n: u32) -> (u32, u32) {
    let n = n.max(1);
    let mut y = (n as f64).sqrt() as u32;
    while y > 1 && n % y != 0 {
        y -= 1;
    }
    let y = y.max(1);
    (n / y, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_are_near_square() {
        assert_eq!(near_square_factors(1), (1, 1));
        assert_eq!(near_square_factors(2), (2, 1));
        assert_eq!(near_square_factors(4), (2, 2));
        assert_eq!(near_square_factors(8), (4, 2));
        assert_eq!(near_square_factors(16), (4, 4));
        assert_eq!(near_square_factors(64), (8, 8));
        assert_eq!(near_square_factors(7), (7, 1));
    }

    #[test]
    fn spp_maps_to_sampler_params() {
        let p = sampler_params_for_spp("stratified", &Params::new(), 16);
        assert_eq!(p["xsamples"], ParamValue::Int(4));
        assert_eq!(p["ysamples"], ParamValue::Int(4));
        let p = sampler_params_for_spp("halton", &Params::new(), 8);
        assert_eq!(p["pixelsamples"], ParamValue::Int(8));
        assert!(!p.contains_key("xsamples"));
    }
}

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
/// `name`, over the configured `params`, by the sampling registry's one rule
/// ([`nyquist_sampling::set_spp`]): a count in `params` (`pixelsamples`,
/// `xsamples`, `ysamples`) is replaced; `stratified` and `uniform` get the most
/// nearly square `xsamples × ysamples` with `xsamples ≥ ysamples` (2 → 2×1,
/// 8 → 4×2, 16 → 4×4); every other sampler `pixelsamples = spp`. Errors on an
/// unknown sampler or a count it cannot take.
pub fn sampler_params_for_spp(name: &str, params: &Params, spp: u32) -> Result<Params, String> {
    let layout = nyquist_sampling::find_sampler(name)
        .and_then(|info| info.layout(spp))
        .map_err(|e| e.to_string())?;
    let mut out = params.clone();
    for p in nyquist_sampling::registry::COUNT_PARAMS {
        out.remove(p);
    }
    for (k, v) in layout.params() {
        out.insert(k.to_string(), ParamValue::Int(v));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spp_maps_to_sampler_params() {
        let p = sampler_params_for_spp("stratified", &Params::new(), 16).unwrap();
        assert_eq!(p["xsamples"], ParamValue::Int(4));
        assert_eq!(p["ysamples"], ParamValue::Int(4));
        let p = sampler_params_for_spp("uniform", &Params::new(), 8).unwrap();
        assert_eq!(
            (&p["xsamples"], &p["ysamples"]),
            (&ParamValue::Int(4), &ParamValue::Int(2))
        );
        let p = sampler_params_for_spp("halton", &Params::new(), 8).unwrap();
        assert_eq!(p["pixelsamples"], ParamValue::Int(8));
        assert!(!p.contains_key("xsamples"));
        // A count in the configuration gives way to the job's spp.
        let given = Params::from([("pixelsamples".to_string(), ParamValue::Int(3))]);
        let p = sampler_params_for_spp("stratified", &given, 2).unwrap();
        assert_eq!(p.len(), 2, "{p:?}");
        assert_eq!(p["xsamples"], ParamValue::Int(2));
        assert!(sampler_params_for_spp("nosuch", &Params::new(), 2).is_err());
    }
}

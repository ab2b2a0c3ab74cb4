//! What determines one image ([`RenderJob`]) and what rendering it gave
//! ([`Render`]).

use std::path::PathBuf;

use nyquist_render::Image;
use serde::{Deserialize, Serialize};

use crate::params::{ParamValue, Params, PluginConfig};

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
    /// Samples per pixel, turned into the sampler's own parameters by
    /// [`sampler_params_for_spp`].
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

/// A finished render: the image (nyquist-render's, linear RGB) and how it
/// was made.
#[derive(Clone, Debug, PartialEq)]
pub struct Render {
    /// The image.
    pub image: Image,
    /// Wall-clock seconds the render took (scene loading excluded).
    pub seconds: f64,
    /// Camera samples taken.
    pub samples: u64,
    /// The sample dimensions each array the integrator requested occupies,
    /// in request order (`[first, end)`); empty when not recorded.
    pub array_dimensions: Vec<[u32; 2]>,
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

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
        if let Some([x0, x1, y0, y1]) = self.crop_window {
            s.push_str(&format!(", crop {x0},{x1},{y0},{y1}"));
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

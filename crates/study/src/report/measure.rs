//! Measuring an experiment: the metrics of every seed's image against its
//! reference, and per configuration (sampler, filter, spp, light samples)
//! their means with 95 % t-intervals over the seeds ([`crate::stats`]).

use std::collections::HashMap;

use serde::Serialize;

use crate::metrics::{ImageMetrics, PixelRect, crop_rect, flip_mean, image_metrics, signed_errors};
use crate::plan::ExperimentRun;
use crate::report::images::tonemap;
use crate::runner::RenderSet;
use crate::spec::{CropSpec, SceneSpec};
use crate::stats::Interval;

/// Annuli of each image's radially averaged error spectrum, over
/// 0 … 0.5 cycles per pixel.
pub const SPECTRUM_BINS: usize = 32;

/// The frequency (cycles per pixel) below which an image's low-frequency
/// error power is measured against white noise's.
pub const LOW_FREQUENCY: f64 = 0.125;

/// The metrics of one crop of one image.
#[derive(Clone, Debug, Serialize)]
pub struct CropResult {
    /// The crop's name.
    pub crop: String,
    /// RMSE in the crop.
    pub rmse: f64,
    /// Relative MSE in the crop.
    pub rel_mse: f64,
}

/// One seed's image of a configuration.
#[derive(Clone, Debug, Serialize)]
pub struct SeedResult {
    /// The seed.
    pub seed: u64,
    /// The render's cache key (and image file stem).
    pub key: String,
    /// RMSE of the whole image.
    pub rmse: Option<f64>,
    /// Relative MSE (ε = 0.01) of the whole image.
    pub rel_mse: Option<f64>,
    /// Relative MSE without the worst 0.1 % of pixels.
    pub rel_mse_trimmed: Option<f64>,
    /// Mean absolute error.
    pub mae: Option<f64>,
    /// Mean LDR-ꟻLIP of the tone-mapped images.
    pub flip: Option<f64>,
    /// Share of the squared error held by the worst 0.1 % of pixels.
    pub mse_worst_share: Option<f64>,
    /// Share of the relative MSE held by the worst 0.1 % of pixels.
    pub rel_mse_worst_share: Option<f64>,
    /// Per-crop metrics.
    pub crops: Vec<CropResult>,
    /// The radially averaged power spectrum of the signed per-pixel error,
    /// normalised by its mean square (white noise: 1 at every frequency), as
    /// (frequency in cycles per pixel, normalised power) per annulus.
    pub error_spectrum: Vec<(f64, f64)>,
    /// The error's power below [`LOW_FREQUENCY`] relative to white noise of
    /// the same mean square (white noise ≈ 1, blue noise < 1).
    pub low_frequency_power: Option<f64>,
    /// Render seconds.
    pub seconds: Option<f64>,
    /// 1 / (RMSE² × seconds).
    pub efficiency: Option<f64>,
    /// Why a value is missing.
    pub error: Option<String>,
}

impl SeedResult {
    /// Seed `seed`'s result with render key `key` and no value measured yet.
    pub fn unmeasured(seed: u64, key: String) -> SeedResult {
        SeedResult {
            seed,
            key,
            rmse: None,
            rel_mse: None,
            rel_mse_trimmed: None,
            mae: None,
            flip: None,
            mse_worst_share: None,
            rel_mse_worst_share: None,
            crops: Vec::new(),
            error_spectrum: Vec::new(),
            low_frequency_power: None,
            seconds: None,
            efficiency: None,
            error: None,
        }
    }
}

/// Means and 95 % intervals over the seeds of a configuration.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Summary {
    /// RMSE.
    pub rmse: Option<Interval>,
    /// Relative MSE.
    pub rel_mse: Option<Interval>,
    /// Relative MSE without the worst 0.1 % of pixels.
    pub rel_mse_trimmed: Option<Interval>,
    /// Mean absolute error.
    pub mae: Option<Interval>,
    /// Mean FLIP.
    pub flip: Option<Interval>,
    /// Share of the squared error held by the worst 0.1 % of pixels.
    pub mse_worst_share: Option<Interval>,
    /// Share of the relative MSE held by the worst 0.1 % of pixels.
    pub rel_mse_worst_share: Option<Interval>,
    /// Low-frequency error power relative to white noise's.
    pub low_frequency_power: Option<Interval>,
    /// Render seconds.
    pub seconds: Option<Interval>,
    /// 1 / (RMSE² × seconds).
    pub efficiency: Option<Interval>,
    /// Per crop: (name, RMSE, relative MSE).
    pub crops: Vec<(String, Option<Interval>, Option<Interval>)>,
}

/// One configuration of an experiment with all its seeds.
#[derive(Clone, Debug, Serialize)]
pub struct ConfigResult {
    /// The experiment's id.
    pub experiment: String,
    /// The scene's id.
    pub scene: String,
    /// Sampler label.
    pub sampler: String,
    /// Filter label (`None`: the scene's).
    pub filter: Option<String>,
    /// Samples per pixel.
    pub spp: u32,
    /// Light samples (`None`: the scene's).
    pub light_samples: Option<u32>,
    /// The seeds' results, in seed order.
    pub seeds: Vec<SeedResult>,
    /// Means and intervals over the seeds.
    pub summary: Summary,
}

impl ConfigResult {
    /// A short label: sampler, spp, light samples and filter.
    pub fn label(&self) -> String {
        let mut s = format!("{} {} spp", self.sampler, self.spp);
        if let Some(n) = self.light_samples {
            s.push_str(&format!(" × {n} light"));
        }
        if let Some(f) = &self.filter {
            s.push_str(&format!(", {f}"));
        }
        s
    }

    /// The series a configuration belongs to in a convergence plot: the
    /// label without the spp.
    pub fn series(&self) -> String {
        let mut s = self.sampler.clone();
        if let Some(n) = self.light_samples {
            s.push_str(&format!(", {n} light"));
        }
        if let Some(f) = &self.filter {
            s.push_str(&format!(", {f}"));
        }
        s
    }
}

fn interval(values: impl Iterator<Item = Option<f64>>) -> Option<Interval> {
    let v: Vec<f64> = values.flatten().collect();
    Interval::of(&v)
}

/// Measures every run of an experiment (grouped into configurations, in
/// study order) against its reference, with the crops `crops` of `scene`.
pub fn measure(
    experiment: &str,
    scene: &SceneSpec,
    crops: &[(&String, &CropSpec)],
    runs: &[&ExperimentRun],
    renders: &RenderSet,
) -> Vec<ConfigResult> {
    let mut out: Vec<ConfigResult> = Vec::new();
    let mut refs8: HashMap<String, crate::report::images::Rgb8> = HashMap::new();
    for r in runs {
        let seed = measure_seed(r, scene, crops, renders, &mut refs8);
        let pos = out.iter().position(|c| {
            c.sampler == r.sampler
                && c.filter == r.filter
                && c.spp == r.spp
                && c.light_samples == r.light_samples
        });
        match pos {
            Some(i) => out[i].seeds.push(seed),
            None => out.push(ConfigResult {
                experiment: experiment.to_string(),
                scene: scene.id.clone(),
                sampler: r.sampler.clone(),
                filter: r.filter.clone(),
                spp: r.spp,
                light_samples: r.light_samples,
                seeds: vec![seed],
                summary: Summary::default(),
            }),
        }
    }
    for c in &mut out {
        c.summary = summarise(&c.seeds);
    }
    out
}

/// Means and intervals of seed results.
pub fn summarise(seeds: &[SeedResult]) -> Summary {
    let names: Vec<String> = seeds
        .iter()
        .flat_map(|s| s.crops.iter().map(|c| c.crop.clone()))
        .fold(Vec::new(), |mut v, n| {
            if !v.contains(&n) {
                v.push(n);
            }
            v
        });
    let crop = |name: &str, pick: fn(&CropResult) -> f64| {
        interval(
            seeds
                .iter()
                .map(|s| s.crops.iter().find(|c| c.crop == name).map(pick)),
        )
    };
    Summary {
        rmse: interval(seeds.iter().map(|s| s.rmse)),
        rel_mse: interval(seeds.iter().map(|s| s.rel_mse)),
        rel_mse_trimmed: interval(seeds.iter().map(|s| s.rel_mse_trimmed)),
        mae: interval(seeds.iter().map(|s| s.mae)),
        flip: interval(seeds.iter().map(|s| s.flip)),
        mse_worst_share: interval(seeds.iter().map(|s| s.mse_worst_share)),
        rel_mse_worst_share: interval(seeds.iter().map(|s| s.rel_mse_worst_share)),
        low_frequency_power: interval(seeds.iter().map(|s| s.low_frequency_power)),
        seconds: interval(seeds.iter().map(|s| s.seconds)),
        efficiency: interval(seeds.iter().map(|s| s.efficiency)),
        crops: names
            .iter()
            .map(|n| (n.clone(), crop(n, |c| c.rmse), crop(n, |c| c.rel_mse)))
            .collect(),
    }
}

fn measure_seed(
    r: &ExperimentRun,
    scene: &SceneSpec,
    crops: &[(&String, &CropSpec)],
    renders: &RenderSet,
    refs8: &mut HashMap<String, crate::report::images::Rgb8>,
) -> SeedResult {
    let mut s = SeedResult::unmeasured(
        r.seed,
        renders
            .get(&r.job)
            .map(|x| x.key.clone())
            .unwrap_or_default(),
    );
    let (img, reference) = match (renders.image(&r.job), renders.image(&r.reference)) {
        (Ok(i), Ok(rf)) => (i, rf),
        (Ok(i), Err(e)) => {
            s.seconds = Some(i.seconds);
            s.error = Some(format!("reference: {e}"));
            return s;
        }
        (Err(e), _) => {
            s.error = Some(e);
            return s;
        }
    };
    s.seconds = Some(img.seconds);
    let m: ImageMetrics =
        match image_metrics(&img.image, &reference.image, PixelRect::of(&img.image)) {
            Ok(m) => m,
            Err(e) => {
                s.error = Some(e.to_string());
                return s;
            }
        };
    s.rmse = Some(m.rmse);
    s.rel_mse = Some(m.rel_mse);
    s.rel_mse_trimmed = Some(m.rel_mse_trimmed);
    s.mae = Some(m.mae);
    s.mse_worst_share = Some(m.mse_worst_share);
    s.rel_mse_worst_share = Some(m.rel_mse_worst_share);
    if m.rmse > 0.0 && img.seconds > 0.0 {
        s.efficiency = Some(1.0 / (m.rmse * m.rmse * img.seconds));
    }
    if let Ok(field) = signed_errors(&img.image, &reference.image)
        && let Ok(spectrum) =
            nyquist_lab::metrics::field_spectrum(&field, img.image.width, img.image.height)
    {
        let radial = spectrum.radial_average(SPECTRUM_BINS);
        s.low_frequency_power =
            Some(radial.low_frequency_ratio(LOW_FREQUENCY)).filter(|v| v.is_finite());
        s.error_spectrum = radial
            .bins
            .iter()
            .map(|b| (b.frequency, b.normalized))
            .collect();
    }
    let ref_key = renders
        .get(&r.reference)
        .map(|x| x.key.clone())
        .unwrap_or_default();
    let r8 = refs8
        .entry(ref_key)
        .or_insert_with(|| tonemap(&reference.image, scene.exposure));
    let t8 = tonemap(&img.image, scene.exposure);
    s.flip = Some(flip_mean(t8.width, t8.height, &t8.bytes, &r8.bytes));
    for (name, c) in crops {
        let rect = crop_rect(c.window, img.image.width as u32, img.image.height as u32);
        if let Ok(cm) = image_metrics(&img.image, &reference.image, rect) {
            s.crops.push(CropResult {
                crop: (*name).clone(),
                rmse: cm.rmse,
                rel_mse: cm.rel_mse,
            });
        }
    }
    s
}

//! Point sets on demand: "N points of randomisation r" from a sampler or a
//! closure, the common input of convergence and spectrum studies.

use nyquist_sampling::rng::hash_keys;
use nyquist_sampling::{ParamValue, SamplerContext, SamplerParams};

use crate::error::{Result, invalid};
use crate::points::{
    CollectSpec, Coords, PixelBlock, RequestPattern, collect_points, create_with_spp,
};

/// Something that produces 2D point sets in `[0,1)²`.
pub trait PointSource {
    /// A name for tables and legends.
    fn label(&self) -> String;

    /// About `n` points of randomisation `r` (different `r`, independent
    /// randomisations). The source may round `n` (to a square, a power of
    /// two); the length of the result is the true count.
    fn points(&self, n: u32, r: u32) -> Result<Vec<[f64; 2]>>;
}

/// What changes from one randomisation to the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Randomisation {
    /// The sampler's seed: `hash(base_seed, r)`, same pixel.
    Seed,
    /// The pixel: pixel `(r, 0)` relative to the base pixel, same seed.
    /// Meaningful for samplers that are deterministic for a seed but differ
    /// between pixels (e.g. an unscrambled sequence spread over the image).
    Pixel,
}

/// The samples of one pixel of a registry sampler, projected onto two
/// dimensions (film dims 0, 1 by default): `N` = samples per pixel.
///
/// A `seed` parameter set in `params` overrides the context seed, so with
/// [`Randomisation::Seed`] every randomisation would be the same: leave it
/// out, or use [`Randomisation::Pixel`].
#[derive(Clone, Debug)]
pub struct SamplerSource {
    /// Registry name.
    pub name: String,
    /// Parameters besides the sample count.
    pub params: SamplerParams,
    /// The two dimensions projected on.
    pub dims: [u32; 2],
    /// Calls after the camera sample.
    pub pattern: RequestPattern,
    /// Seed of randomisation 0.
    pub base_seed: u64,
    /// The pixel of randomisation 0.
    pub pixel: [i32; 2],
    /// What varies between randomisations.
    pub randomisation: Randomisation,
    /// Film resolution reported to the sampler.
    pub resolution: [u32; 2],
}

impl SamplerSource {
    /// Film dimensions of pixel (0, 0), randomised by seed; checks that the
    /// sampler exists and accepts `params`.
    pub fn new(name: &str, params: SamplerParams) -> Result<Self> {
        create_with_spp(name, &params, 1, SamplerContext::default())?;
        Ok(SamplerSource {
            name: name.to_string(),
            params,
            dims: [0, 1],
            pattern: RequestPattern::pairs(),
            base_seed: 0,
            pixel: [0, 0],
            randomisation: Randomisation::Seed,
            resolution: [1, 1],
        })
    }

    /// The same source projected onto dimensions `i`, `j`.
    pub fn with_dims(mut self, i: u32, j: u32) -> Self {
        self.dims = [i, j];
        self
    }

    /// The same source with another randomisation scheme. For
    /// [`Randomisation::Pixel`] the film resolution becomes at least
    /// 4096 × 1 pixels past the base pixel, so that image-indexed samplers
    /// (`sobol`, `halton`, `zsobol`, offset `hammersley`) see every visited
    /// pixel inside the image; randomisations beyond the width are refused.
    pub fn with_randomisation(mut self, r: Randomisation) -> Self {
        self.randomisation = r;
        if r == Randomisation::Pixel {
            let x = (self.pixel[0].max(0) as u32).saturating_add(4096);
            let y = (self.pixel[1].max(0) as u32).saturating_add(1);
            self.resolution = [self.resolution[0].max(x), self.resolution[1].max(y)];
        }
        self
    }

    /// The same source with another base seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.base_seed = seed;
        self
    }
}

impl PointSource for SamplerSource {
    fn label(&self) -> String {
        let mut s = self.name.clone();
        for (k, v) in self.params.iter() {
            let v = match v {
                ParamValue::Int(i) => i.to_string(),
                ParamValue::Float(f) => f.to_string(),
                ParamValue::Bool(b) => b.to_string(),
                ParamValue::Str(t) => t.clone(),
            };
            s.push_str(&format!(" {k}={v}"));
        }
        if self.dims != [0, 1] {
            s.push_str(&format!(" dims {},{}", self.dims[0], self.dims[1]));
        }
        s
    }

    fn points(&self, n: u32, r: u32) -> Result<Vec<[f64; 2]>> {
        let (seed, pixel) = match self.randomisation {
            Randomisation::Seed => (hash_keys(self.base_seed, &[r as u64]), self.pixel),
            Randomisation::Pixel => {
                let x = self.pixel[0] as i64 + r as i64;
                if x >= self.resolution[0] as i64 {
                    return Err(invalid(format!(
                        "randomisation {r} by pixel leaves the {}-pixel-wide film",
                        self.resolution[0]
                    )));
                }
                (self.base_seed, [x as i32, self.pixel[1]])
            }
        };
        let ctx = SamplerContext {
            resolution: self.resolution,
            seed,
        };
        let mut s = create_with_spp(&self.name, &self.params, n, ctx)?;
        let table = collect_points(
            s.as_mut(),
            &CollectSpec {
                pixels: PixelBlock::pixel(pixel),
                dims: self.dims[0].max(self.dims[1]) + 1,
                pattern: self.pattern.clone(),
            },
        )?;
        let pts = table.projection(self.dims[0], self.dims[1], Coords::Unit)?;
        if pts.is_empty() {
            return Err(invalid(format!(
                "sampler \"{}\" gave pixel ({}, {}) no samples for n = {n} (a sampler with spp only on average, e.g. bestcandidate: use more samples or randomise by pixel)",
                self.name, pixel[0], pixel[1]
            )));
        }
        Ok(pts)
    }
}

/// A [`PointSource`] from a closure `(n, r) -> points`.
pub struct FnSource<F> {
    label: String,
    f: F,
}

impl<F: Fn(u32, u32) -> Vec<[f64; 2]>> FnSource<F> {
    /// A source called `label` that returns `f(n, r)`.
    pub fn new(label: &str, f: F) -> Self {
        FnSource {
            label: label.to_string(),
            f,
        }
    }
}

impl<F: Fn(u32, u32) -> Vec<[f64; 2]>> PointSource for FnSource<F> {
    fn label(&self) -> String {
        self.label.clone()
    }

    fn points(&self, n: u32, r: u32) -> Result<Vec<[f64; 2]>> {
        let p = (self.f)(n, r);
        if p.is_empty() {
            return Err(invalid(format!(
                "source \"{}\" gave no points for n = {n}",
                self.label
            )));
        }
        Ok(p)
    }
}

/// The mean periodogram of `m` randomisations of about `n` points of a
/// source, for `|k_x|, |k_y| ≤ k_max` (see [`crate::metrics::spectrum`]).
pub fn source_spectrum(
    src: &dyn PointSource,
    n: u32,
    m: u32,
    k_max: u32,
) -> Result<crate::metrics::Spectrum2d> {
    crate::metrics::average_periodogram(&point_sets(src, n, m)?, k_max)
}

/// `M` point sets (randomisations `0..m`) of about `n` points each.
pub fn point_sets(src: &dyn PointSource, n: u32, m: u32) -> Result<Vec<Vec<[f64; 2]>>> {
    (0..m).map(|r| src.points(n, r)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn randomisations_differ_and_repeat() {
        let s = SamplerSource::new("random", SamplerParams::new()).unwrap();
        let a = s.points(16, 0).unwrap();
        let b = s.points(16, 1).unwrap();
        assert_eq!(a.len(), 16);
        assert_ne!(a, b);
        assert_eq!(a, s.points(16, 0).unwrap());
        let p = s
            .clone()
            .with_randomisation(Randomisation::Pixel)
            .with_dims(5, 6);
        assert_ne!(p.points(8, 0).unwrap(), p.points(8, 1).unwrap());
        assert!(p.label().contains("dims 5,6"));
        let e = SamplerSource::new("nosuch", SamplerParams::new())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown sampler \"nosuch\" (known samplers: random, stratified"),
            "{e}"
        );
    }
}

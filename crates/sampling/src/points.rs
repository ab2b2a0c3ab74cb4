//! Reading a sampler's points out, for plots and point-set metrics.

use crate::sampler::Sampler;

/// The first `n_dims` dimensions of every sample of `pixel`, sample after
/// sample (row-major: `n_dims` values per sample). Dimensions 0–4 come from
/// [`Sampler::camera_sample`], the rest from [`Sampler::get_1d`] (requested
/// arrays, if any, are skipped as the layout says).
///
/// ```
/// use nyquist_sampling::{create_sampler, points::pixel_points, SamplerContext, SamplerParams};
/// let mut s = create_sampler("stratified", &SamplerParams::new(), SamplerContext::default()).unwrap();
/// let pts = pixel_points(s.as_mut(), [0, 0], 8);
/// assert_eq!(pts.len(), 16 * 8);
/// ```
pub fn pixel_points(sampler: &mut dyn Sampler, pixel: [i32; 2], n_dims: usize) -> Vec<f32> {
    sampler.start_pixel(pixel);
    let n = sampler.pixel_sample_count() as usize;
    let mut out = Vec::with_capacity(n * n_dims);
    for i in 0..n {
        sampler.start_sample(i as u32);
        let cs = sampler.camera_sample();
        let camera = [cs.film[0], cs.film[1], cs.time, cs.lens[0], cs.lens[1]];
        out.extend(camera.iter().take(n_dims));
        for _ in camera.len()..n_dims {
            out.push(sampler.get_1d());
        }
    }
    out
}

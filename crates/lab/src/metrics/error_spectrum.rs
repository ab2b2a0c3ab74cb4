//! Power spectrum of a scalar image field — the per-pixel error of a render
//! against its reference — radially averaged, to tell white-noise error
//! (flat spectrum) from blue-noise error (little power at low frequencies).
//!
//! For a field `e(x, y)` of `W × H` pixels the periodogram is
//! `P(f) = |Σ_{x,y} e(x,y) exp(−2πi (f_x x + f_y y))|² / (W H)` on the
//! frequencies `f = (k_x / W, k_y / H)` cycles per pixel (`k` in
//! `−W/2 … W/2 − 1`, the image taken as periodic). With this normalisation
//! `Σ_f P(f) = Σ e²` (Parseval), so independent errors of variance `σ²` have
//! `E[P(f)] = σ²` at every `f ≠ 0`; the spectrum is also reported divided by
//! the field's mean square, which is 1 for white noise whatever its level.
//! A blue-noise error at the same mean square moves the same total power from
//! low to high frequencies (Ulichney, *Digital Halftoning*, 1987, ch. 8;
//! Georgiev & Fajardo, "Blue-noise dithered sampling", SIGGRAPH 2016 Talks).
//! The transforms are `rustfft`'s.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use crate::error::{Result, invalid};

/// The largest field accepted, in pixels along either axis.
pub const MAX_SIDE: usize = 1 << 14;

/// The periodogram of a field (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct FieldSpectrum {
    /// Width of the field.
    pub width: usize,
    /// Height of the field.
    pub height: usize,
    /// `P` at `(k_x, k_y)` for `k_x` in `0 … W−1`, `k_y` in `0 … H−1` (FFT
    /// order: `k ≥ W/2` stands for `k − W`), row by row.
    pub power: Vec<f64>,
    /// Mean square of the field, `Σ e² / (W H)`.
    pub mean_square: f64,
    /// Mean of the field (its power sits at `f = 0`, left out of the radial average).
    pub mean: f64,
}

/// One annulus of a radially averaged field spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct RadialBin {
    /// Centre of the annulus, cycles per pixel.
    pub frequency: f64,
    /// Mean `P(f)` over the annulus.
    pub power: f64,
    /// `power / mean_square` (1 for white noise).
    pub normalized: f64,
    /// Number of frequencies averaged.
    pub count: usize,
}

/// The radial average of a [`FieldSpectrum`].
#[derive(Clone, Debug, PartialEq)]
pub struct RadialFieldSpectrum {
    /// Annuli from the lowest frequency up to 0.5 cycles per pixel.
    pub bins: Vec<RadialBin>,
    /// Mean square of the field.
    pub mean_square: f64,
}

impl FieldSpectrum {
    /// The signed frequency (cycles per pixel) of FFT index `k` on an axis of `n`.
    fn freq(k: usize, n: usize) -> f64 {
        let k = if k >= n.div_ceil(2) {
            k as f64 - n as f64
        } else {
            k as f64
        };
        k / n as f64
    }

    /// `P` at the signed integer frequency `(kx, ky)` (|k| below half the side).
    pub fn at(&self, kx: i64, ky: i64) -> f64 {
        let x = kx.rem_euclid(self.width as i64) as usize;
        let y = ky.rem_euclid(self.height as i64) as usize;
        self.power[y * self.width + x]
    }

    /// The mean of `P(f)` over `bins` annuli of equal width covering
    /// `0 < |f| ≤ 0.5` cycles per pixel (`f = 0` and the corners beyond 0.5
    /// left out). Empty annuli (possible on tiny fields) are dropped.
    pub fn radial_average(&self, bins: usize) -> RadialFieldSpectrum {
        let bins = bins.max(1);
        let width = 0.5 / bins as f64;
        let mut sum = vec![0.0; bins];
        let mut count = vec![0usize; bins];
        for ky in 0..self.height {
            let fy = Self::freq(ky, self.height);
            for kx in 0..self.width {
                let fx = Self::freq(kx, self.width);
                let r = (fx * fx + fy * fy).sqrt();
                if r == 0.0 || r > 0.5 {
                    continue;
                }
                let b = ((r / width) as usize).min(bins - 1);
                sum[b] += self.power[ky * self.width + kx];
                count[b] += 1;
            }
        }
        let ms = self.mean_square;
        RadialFieldSpectrum {
            bins: (0..bins)
                .filter(|&b| count[b] > 0)
                .map(|b| {
                    let p = sum[b] / count[b] as f64;
                    RadialBin {
                        frequency: (b as f64 + 0.5) * width,
                        power: p,
                        normalized: if ms > 0.0 { p / ms } else { 0.0 },
                        count: count[b],
                    }
                })
                .collect(),
            mean_square: ms,
        }
    }
}

impl RadialFieldSpectrum {
    /// CSV lines `frequency,power,normalized,frequencies`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("frequency,power,normalized,frequencies\n");
        for b in &self.bins {
            s.push_str(&format!(
                "{},{:e},{:e},{}\n",
                b.frequency, b.power, b.normalized, b.count
            ));
        }
        s
    }

    /// The share of the field's power below `f_max` cycles per pixel, relative
    /// to white noise's (white noise: ≈ 1; blue noise: < 1): the mean
    /// normalised power of the annuli whose centre is below `f_max`, weighted
    /// by their frequency counts.
    pub fn low_frequency_ratio(&self, f_max: f64) -> f64 {
        let (mut s, mut n) = (0.0, 0usize);
        for b in self.bins.iter().filter(|b| b.frequency < f_max) {
            s += b.normalized * b.count as f64;
            n += b.count;
        }
        if n == 0 { f64::NAN } else { s / n as f64 }
    }
}

/// The periodogram of a `width × height` field given row by row.
pub fn field_spectrum(values: &[f64], width: usize, height: usize) -> Result<FieldSpectrum> {
    if width == 0 || height == 0 {
        return Err(invalid("the field is empty"));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(invalid(format!(
            "field of {width}×{height} exceeds {MAX_SIDE} pixels along an axis"
        )));
    }
    if values.len() != width * height {
        return Err(invalid(format!(
            "{} values for a {width}×{height} field",
            values.len()
        )));
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!(
            "value at pixel ({}, {}) is not finite",
            i % width,
            i / width
        )));
    }
    let mut data: Vec<Complex<f64>> = values.iter().map(|&v| Complex::new(v, 0.0)).collect();
    let mut planner = FftPlanner::<f64>::new();
    let row = planner.plan_fft_forward(width);
    for r in data.chunks_exact_mut(width) {
        row.process(r);
    }
    let col = planner.plan_fft_forward(height);
    let mut column = vec![Complex::new(0.0, 0.0); height];
    for x in 0..width {
        for y in 0..height {
            column[y] = data[y * width + x];
        }
        col.process(&mut column);
        for y in 0..height {
            data[y * width + x] = column[y];
        }
    }
    let n = (width * height) as f64;
    Ok(FieldSpectrum {
        width,
        height,
        power: data.iter().map(|c| c.norm_sqr() / n).collect(),
        mean_square: values.iter().map(|v| v * v).sum::<f64>() / n,
        mean: values.iter().sum::<f64>() / n,
    })
}

/// The correlation coefficients of horizontally and vertically adjacent
/// values of a `width × height` field (`[r_x, r_y]`, means removed; not
/// wrapped around): near 0 for white noise, negative for blue noise, positive
/// for errors that neighbouring pixels share.
pub fn neighbour_correlation(values: &[f64], width: usize, height: usize) -> [f64; 2] {
    let n = (width * height).max(1) as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let c = |dx: usize, dy: usize| {
        let mut s = 0.0;
        let mut count = 0usize;
        for y in 0..height.saturating_sub(dy) {
            for x in 0..width.saturating_sub(dx) {
                s += (values[y * width + x] - mean) * (values[(y + dy) * width + x + dx] - mean);
                count += 1;
            }
        }
        if count == 0 || var == 0.0 {
            0.0
        } else {
            s / count as f64 / var
        }
    };
    [c(1, 0), c(0, 1)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_sampling::rng::Pcg32;

    /// Standard normal values (Box–Muller on the PCG stream).
    fn gaussian_field(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Pcg32::new(seed, 7);
        (0..n)
            .map(|_| {
                let u1 = 1.0 - rng.uniform_f64();
                let u2 = rng.uniform_f64();
                (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
            })
            .collect()
    }

    #[test]
    fn parseval_and_a_single_cosine() {
        // cos(2π · 5x/32): all its power at k = (±5, 0), each (W H / 4) · ... / (W H).
        let (w, h) = (32, 16);
        let f: Vec<f64> = (0..w * h)
            .map(|i| (std::f64::consts::TAU * 5.0 * (i % w) as f64 / w as f64).cos())
            .collect();
        let s = field_spectrum(&f, w, h).unwrap();
        let total: f64 = s.power.iter().sum();
        let energy: f64 = f.iter().map(|v| v * v).sum();
        assert!((total - energy).abs() < 1e-9 * energy);
        // |Σ cos e^{-iωx}|² = (W H / 2)², divided by W H.
        let peak = (w * h) as f64 / 4.0;
        assert!((s.at(5, 0) - peak).abs() < 1e-9);
        assert!((s.at(-5, 0) - peak).abs() < 1e-9);
        assert!(s.at(4, 0).abs() < 1e-9 && s.at(5, 1).abs() < 1e-9);
    }

    #[test]
    fn bad_fields_are_refused() {
        assert!(field_spectrum(&[], 0, 4).is_err());
        assert!(field_spectrum(&[1.0; 5], 2, 2).is_err());
        let e = field_spectrum(&[0.0, f64::NAN, 0.0, 0.0], 2, 2).unwrap_err();
        assert!(e.to_string().contains("(1, 0)"), "{e}");
    }

    #[test]
    fn white_noise_is_flat_at_its_variance() {
        let (w, h) = (256, 192);
        let f: Vec<f64> = gaussian_field(w * h, 1).iter().map(|v| 0.3 * v).collect();
        let r = field_spectrum(&f, w, h).unwrap().radial_average(16);
        assert_eq!(r.bins.len(), 16);
        for b in &r.bins {
            // Each annulus averages ≥ 100 exponential(σ²) values: within 25 %
            // (the innermost has about 190 frequencies; relative sd ≈ 7 %).
            assert!(b.count > 100, "{b:?}");
            assert!((b.power / 0.09 - 1.0).abs() < 0.25, "{b:?}");
            assert!((b.normalized - 1.0).abs() < 0.25, "{b:?}");
        }
        let low = r.low_frequency_ratio(0.125);
        assert!((low - 1.0).abs() < 0.1, "{low}");
        // 49k pairs: standard error ≈ 0.005.
        let [rx, ry] = neighbour_correlation(&f, w, h);
        assert!(rx.abs() < 0.03 && ry.abs() < 0.03, "{rx} {ry}");
    }

    #[test]
    fn high_passed_noise_has_the_filters_spectrum() {
        // e = w − mean of its 4 neighbours (periodic): transfer function
        // H(f) = 1 − (cos 2πf_x + cos 2πf_y)/2, so E[P(f)] = σ² H(f)² — blue
        // noise, zero at f = 0 and 4σ² at (½, ½).
        let (w, h) = (256, 256);
        let white = gaussian_field(w * h, 2);
        let at = |x: i64, y: i64| {
            white[(y.rem_euclid(h as i64) as usize) * w + x.rem_euclid(w as i64) as usize]
        };
        let e: Vec<f64> = (0..(w * h) as i64)
            .map(|i| {
                let (x, y) = (i % w as i64, i / w as i64);
                at(x, y) - (at(x - 1, y) + at(x + 1, y) + at(x, y - 1) + at(x, y + 1)) / 4.0
            })
            .collect();
        let s = field_spectrum(&e, w, h).unwrap();
        let bins = 16;
        let r = s.radial_average(bins);
        // The expected radial average: H² averaged over the same frequencies.
        let width = 0.5 / bins as f64;
        let mut want = vec![(0.0, 0usize); bins];
        for ky in 0..h {
            for kx in 0..w {
                let (fx, fy) = (FieldSpectrum::freq(kx, w), FieldSpectrum::freq(ky, h));
                let rr = (fx * fx + fy * fy).sqrt();
                if rr == 0.0 || rr > 0.5 {
                    continue;
                }
                let t = 1.0
                    - ((std::f64::consts::TAU * fx).cos() + (std::f64::consts::TAU * fy).cos())
                        / 2.0;
                let b = ((rr / width) as usize).min(bins - 1);
                want[b].0 += t * t;
                want[b].1 += 1;
            }
        }
        for (b, &(sum, n)) in r.bins.iter().zip(&want) {
            assert_eq!(b.count, n);
            let expect = sum / n as f64;
            assert!(
                (b.power - expect).abs() < 0.2 * expect + 1e-4,
                "f {:.3}: {} vs {expect}",
                b.frequency,
                b.power
            );
        }
        // Lag-1 correlation: e(x) and e(x+1) share w(x) (weights 1 and −1/4) and
        // w(x+1) (−1/4 and 1), so cov = −1/2 σ², var = (1 + 4/16) σ²: r = −0.4.
        let [rx, ry] = neighbour_correlation(&e, w, h);
        assert!(
            (rx + 0.4).abs() < 0.03 && (ry + 0.4).abs() < 0.03,
            "{rx} {ry}"
        );
        // Blue: the lowest eighth of the band holds well under white noise's share.
        assert!(r.low_frequency_ratio(0.0625) < 0.05);
        assert!(r.bins.last().unwrap().normalized > 1.1);
    }
}

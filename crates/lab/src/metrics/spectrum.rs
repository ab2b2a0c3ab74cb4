//! Fourier power spectrum (periodogram) of 2D point sets.
//!
//! For points `x_0 … x_{N−1}` in `[0,1)²` and an integer frequency
//! `k = (k_x, k_y)`, the periodogram is
//! `P(k) = | Σ_j exp(−2πi k·x_j) |² / N`
//! (the squared magnitude of the Fourier transform of the sum of Dirac
//! impulses at the points, normalised so that independent uniform points
//! have `E[P(k)] = 1` for `k ≠ 0`; `P(0) = N`). See Ulichney, *Digital
//! Halftoning* (1987), and Heck, Schlömer & Deussen, "Blue noise sampling
//! with controlled aliasing", *ACM TOG* 32 (2013), §3. Integer frequencies
//! are the frequencies of the unit torus, so the spectrum describes the
//! point set tiled periodically, as pixel samples are.

use crate::error::{Result, invalid};

/// The largest `K` [`average_periodogram`] accepts (a grid of 4097² values).
pub const MAX_FREQUENCY: u32 = 2048;

/// A periodogram on the frequency grid `−K ≤ k_x, k_y ≤ K`, possibly
/// averaged over several point sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum2d {
    /// The largest frequency `K` on each axis.
    pub k_max: u32,
    /// `(2K+1)²` values, row by row: index `(k_y + K)(2K+1) + (k_x + K)`.
    pub power: Vec<f64>,
    /// Number of point sets averaged.
    pub sets: usize,
    /// Mean number of points per set.
    pub points: f64,
}

impl Spectrum2d {
    /// Width (and height) of the grid, `2K + 1`.
    pub fn side(&self) -> usize {
        2 * self.k_max as usize + 1
    }

    /// The value at frequency `(kx, ky)` (each within `±K`).
    pub fn at(&self, kx: i32, ky: i32) -> f64 {
        let k = self.k_max as i32;
        self.power[((ky + k) * (2 * k + 1) + kx + k) as usize]
    }

    /// The radial average: the mean of `P(k)` over the frequencies with
    /// `r − ½ ≤ |k| < r + ½` for `r = 1 … K` (the zero frequency is left
    /// out). Annuli with `r > K` would be incomplete and are not included.
    pub fn radial_average(&self) -> RadialSpectrum {
        let k = self.k_max as i32;
        let mut sum = vec![0.0; self.k_max as usize + 1];
        let mut count = vec![0usize; self.k_max as usize + 1];
        for ky in -k..=k {
            for kx in -k..=k {
                let r = ((kx * kx + ky * ky) as f64).sqrt().round() as usize;
                if r == 0 || r > self.k_max as usize {
                    continue;
                }
                sum[r] += self.at(kx, ky);
                count[r] += 1;
            }
        }
        RadialSpectrum {
            radius: (1..=self.k_max).map(|r| r as f64).collect(),
            power: (1..=self.k_max as usize)
                .map(|r| sum[r] / count[r] as f64)
                .collect(),
            count: count[1..].to_vec(),
        }
    }
}

impl Spectrum2d {
    /// CSV lines `kx,ky,power` over the whole grid.
    pub fn to_csv(&self) -> String {
        let k = self.k_max as i32;
        let mut s = String::from("kx,ky,power\n");
        for ky in -k..=k {
            for kx in -k..=k {
                s.push_str(&format!("{kx},{ky},{:e}\n", self.at(kx, ky)));
            }
        }
        s
    }
}

impl RadialSpectrum {
    /// CSV lines `radius,power,frequencies`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("radius,power,frequencies\n");
        for i in 0..self.radius.len() {
            s.push_str(&format!(
                "{},{:e},{}\n",
                self.radius[i], self.power[i], self.count[i]
            ));
        }
        s
    }
}

/// A radially averaged power spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct RadialSpectrum {
    /// Radius `|k|` of each annulus (1, 2, … K).
    pub radius: Vec<f64>,
    /// Mean power in each annulus.
    pub power: Vec<f64>,
    /// Frequencies in each annulus.
    pub count: Vec<usize>,
}

/// The periodogram of one 2D point set for `|k_x|, |k_y| ≤ k_max`.
///
/// Cost `O(N (2K+1)²)`: the exponential separates,
/// `exp(−2πi k·x) = exp(−2πi k_x x) · exp(−2πi k_y y)`, and the 1D factors
/// are computed per point with `cos`/`sin` directly (no recurrence drift).
pub fn periodogram(points: &[[f64; 2]], k_max: u32) -> Spectrum2d {
    let side = 2 * k_max as usize + 1;
    let k = k_max as i32;
    let mut re = vec![0.0f64; side * side];
    let mut im = vec![0.0f64; side * side];
    let mut ex = vec![(0.0f64, 0.0f64); side];
    let mut ey = vec![(0.0f64, 0.0f64); side];
    let tau = std::f64::consts::TAU;
    for p in points {
        for (i, kx) in (-k..=k).enumerate() {
            let a = -tau * kx as f64 * p[0];
            ex[i] = (a.cos(), a.sin());
            let b = -tau * kx as f64 * p[1];
            ey[i] = (b.cos(), b.sin());
        }
        for (iy, &(cy, sy)) in ey.iter().enumerate() {
            let row = iy * side;
            for (ix, &(cx, sx)) in ex.iter().enumerate() {
                re[row + ix] += cx * cy - sx * sy;
                im[row + ix] += cx * sy + sx * cy;
            }
        }
    }
    let n = points.len().max(1) as f64;
    Spectrum2d {
        k_max,
        power: re
            .iter()
            .zip(&im)
            .map(|(r, i)| (r * r + i * i) / n)
            .collect(),
        sets: 1,
        points: points.len() as f64,
    }
}

/// The mean periodogram of several point sets (e.g. `M` randomisations or
/// seeds of one sampler), which estimates the expected power spectrum. Sets
/// are transformed in parallel and summed in order.
pub fn average_periodogram(sets: &[Vec<[f64; 2]>], k_max: u32) -> Result<Spectrum2d> {
    if sets.is_empty() {
        return Err(invalid("average over at least one point set"));
    }
    if k_max > MAX_FREQUENCY {
        return Err(invalid(format!(
            "largest frequency {k_max} exceeds {MAX_FREQUENCY} (the grid has (2K+1)² frequencies)"
        )));
    }
    use rayon::prelude::*;
    let side = 2 * k_max as usize + 1;
    // One periodogram per set in parallel, summed in set order (deterministic).
    let each: Vec<Spectrum2d> = sets.par_iter().map(|s| periodogram(s, k_max)).collect();
    let mut acc = vec![0.0; side * side];
    let mut pts = 0.0;
    for (s, p) in sets.iter().zip(&each) {
        acc.iter_mut().zip(&p.power).for_each(|(a, b)| *a += b);
        pts += s.len() as f64;
    }
    let m = sets.len() as f64;
    Ok(Spectrum2d {
        k_max,
        power: acc.into_iter().map(|v| v / m).collect(),
        sets: sets.len(),
        points: pts / m,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{random_points, regular_grid};

    #[test]
    fn regular_grid_has_peaks_exactly_at_grid_frequencies() {
        // An n×n grid of cell centres: Σ_j exp(−2πi k·x_j) is N·(−1)^… when
        // n divides both k_x and k_y and 0 otherwise, so P = N or 0.
        let n = 8;
        let g = regular_grid(n, n);
        let s = periodogram(&g, 20);
        let total = (n * n) as f64;
        for ky in -20..=20i32 {
            for kx in -20..=20i32 {
                let v = s.at(kx, ky);
                if kx % n as i32 == 0 && ky % n as i32 == 0 {
                    assert!((v - total).abs() < 1e-9, "peak at ({kx},{ky}) = {v}");
                } else {
                    assert!(v.abs() < 1e-9, "({kx},{ky}) = {v}");
                }
            }
        }
    }

    #[test]
    fn random_points_have_flat_unit_spectrum() {
        let sets: Vec<Vec<[f64; 2]>> = (0..64).map(|s| random_points(256, 500 + s)).collect();
        let s = average_periodogram(&sets, 16).unwrap();
        assert!((s.at(0, 0) - 256.0).abs() < 1e-9);
        let r = s.radial_average();
        assert_eq!(r.power.len(), 16);
        // Mean over annuli 4..16 (many frequencies each): ≈ 1 within a few %.
        for (i, &p) in r.power.iter().enumerate().skip(3) {
            assert!((p - 1.0).abs() < 0.15, "radius {}: {p}", i + 1);
        }
        // Annulus 1 holds the 4 axis frequencies and 4 diagonals (|k| = √2 rounds to 1).
        assert_eq!(r.count[0], 8);
        assert_eq!(r.to_csv().lines().count(), 17);
        assert_eq!(s.to_csv().lines().count(), 1 + 33 * 33);
    }
}

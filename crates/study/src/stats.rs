//! Statistics over seeds: means with 95 % Student-t confidence intervals,
//! significance by non-overlapping intervals, ranks with ties.
//!
//! For the S values x₁…x_S of a metric over S independent seeds, the
//! interval is x̄ ± t₀.₉₇₅,S−1 · s / √S with s the sample standard deviation
//! (divisor S − 1): the t-interval over seeds. Two configurations differ
//! *significantly* when their intervals do not overlap (a conservative
//! test: non-overlapping 95 % intervals imply p < 0.05 and more). With one
//! seed there is no interval and nothing is significant.

use serde::Serialize;

/// Two-sided 95 % quantiles t₀.₉₇₅,ν of Student's t distribution for
/// ν = 1 … 30 degrees of freedom (standard tables, e.g. NIST/SEMATECH
/// e-Handbook of Statistical Methods, table 1.3.6.7.2).
const T975: [f64; 30] = [
    12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281, 2.2010,
    2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860, 2.0796, 2.0739, 2.0687,
    2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423,
];

/// t₀.₉₇₅,ν: the table for ν ≤ 30, beyond it the Cornish–Fisher expansion
/// z + (z³ + z)/(4ν) + (5z⁵ + 16z³ + 3z)/(96ν²) with z = 1.959964 (error
/// below 10⁻⁴ there). `ν = 0` has none.
pub fn t_quantile_975(df: usize) -> Option<f64> {
    match df {
        0 => None,
        1..=30 => Some(T975[df - 1]),
        _ => {
            let (z, n) = (1.959_964f64, df as f64);
            Some(
                z + (z.powi(3) + z) / (4.0 * n)
                    + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * n * n),
            )
        }
    }
}

/// A mean over seeds with its 95 % t-interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Interval {
    /// The mean.
    pub mean: f64,
    /// Half-width of the 95 % interval (`None` with fewer than two values).
    pub half: Option<f64>,
    /// Sample standard deviation (divisor n − 1; 0 with one value).
    pub sd: f64,
    /// Number of values.
    pub n: usize,
}

impl Interval {
    /// The mean and 95 % t-interval of `values` (non-finite values are left out).
    pub fn of(values: &[f64]) -> Option<Interval> {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return None;
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let half = t_quantile_975(n - 1).map(|t| t * sd / (n as f64).sqrt());
        Some(Interval { mean, half, sd, n })
    }

    /// Lower end (the mean without an interval).
    pub fn lo(&self) -> f64 {
        self.mean - self.half.unwrap_or(0.0)
    }

    /// Upper end (the mean without an interval).
    pub fn hi(&self) -> f64 {
        self.mean + self.half.unwrap_or(0.0)
    }

    /// True if `self` is significantly smaller than `other`: both have
    /// intervals and `self`'s lies wholly below `other`'s.
    pub fn significantly_below(&self, other: &Interval) -> bool {
        self.half.is_some() && other.half.is_some() && self.hi() < other.lo()
    }
}

/// Ranks of values where smaller is better: the rank of `i` is 1 plus the
/// number of values significantly below it ([`Interval::significantly_below`]),
/// so values whose intervals overlap share a rank.
pub fn ranks(values: &[Interval]) -> Vec<usize> {
    values
        .iter()
        .map(|v| 1 + values.iter().filter(|o| o.significantly_below(v)).count())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_sampling::rng::Pcg32;

    #[test]
    fn interval_of_one_to_five() {
        // mean 3, s = √2.5, half = t₀.₉₇₅,₄ · s / √5 = 2.7764 · 0.70711
        let i = Interval::of(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!(i.mean, 3.0);
        assert!((i.sd - 2.5f64.sqrt()).abs() < 1e-12);
        assert!((i.half.unwrap() - 2.7764 * 0.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(Interval::of(&[2.0]).unwrap().half, None);
        assert_eq!(Interval::of(&[f64::NAN]), None);
    }

    #[test]
    fn quantiles_join_the_expansion_smoothly() {
        assert_eq!(t_quantile_975(0), None);
        assert_eq!(t_quantile_975(1), Some(12.7062));
        // the expansion at 30 agrees with the table, and at 60 and 120 with
        // the published 2.0003 and 1.9799
        let at = |n: f64| {
            let z = 1.959_964f64;
            z + (z.powi(3) + z) / (4.0 * n)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * n * n)
        };
        assert!((at(30.0) - 2.0423).abs() < 2e-4);
        assert!((t_quantile_975(60).unwrap() - 2.0003).abs() < 2e-4);
        assert!((t_quantile_975(120).unwrap() - 1.9799).abs() < 2e-4);
    }

    /// Normal variates by Box–Muller from PCG32 uniforms.
    fn normals(rng: &mut Pcg32, n: usize, mean: f64, sd: f64) -> Vec<f64> {
        (0..n)
            .map(|_| {
                let u1 = (rng.next_u32() as f64 + 0.5) / 4294967296.0;
                let u2 = rng.next_u32() as f64 / 4294967296.0;
                mean + sd * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
            })
            .collect()
    }

    #[test]
    fn t_interval_covers_the_true_mean_95_percent_of_the_time() {
        // A metric with known mean 0.02 and standard deviation 0.005 over
        // seeds, 8 seeds per study, 4000 studies: the interval must contain
        // 0.02 in 95 % of them (binomial sd 0.34 %, so 93.6–96.4 % at 4 sd).
        let mut rng = Pcg32::new(7, 11);
        let mut covered = 0;
        let mut sd_sum = 0.0;
        for _ in 0..4000 {
            let i = Interval::of(&normals(&mut rng, 8, 0.02, 0.005)).unwrap();
            if i.lo() <= 0.02 && 0.02 <= i.hi() {
                covered += 1;
            }
            sd_sum += i.sd * i.sd;
        }
        let rate = covered as f64 / 4000.0;
        assert!((0.936..=0.964).contains(&rate), "coverage {rate}");
        // the sample variance is unbiased: mean of s² ≈ 0.005² (sd of the mean 1.3 %)
        let var = sd_sum / 4000.0;
        assert!((var / 2.5e-5 - 1.0).abs() < 0.06, "{var}");
    }

    #[test]
    fn overlapping_intervals_tie_and_separated_ones_rank() {
        let a = Interval::of(&[1.0, 1.1, 0.9]).unwrap(); // 1 ± 0.25
        let b = Interval::of(&[1.1, 1.2, 1.0]).unwrap(); // 1.1 ± 0.25: overlaps a
        let c = Interval::of(&[3.0, 3.1, 2.9]).unwrap(); // far above both
        assert!(!a.significantly_below(&b) && a.significantly_below(&c));
        assert_eq!(ranks(&[c, a, b]), vec![3, 1, 1]);
        // a single seed: no interval, no significance, everything ties
        let one = |x: f64| Interval::of(&[x]).unwrap();
        assert_eq!(ranks(&[one(1.0), one(5.0)]), vec![1, 1]);
    }
}

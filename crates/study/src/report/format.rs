//! Numbers as the report prints them.

use crate::stats::Interval;

/// `v` with `sig` significant digits; scientific below 10⁻³ and from 10⁵.
pub fn sig(v: f64, sig: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let e = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&e) {
        return format!("{:.*e}", sig.saturating_sub(1), v);
    }
    let d = (sig as i32 - 1 - e).max(0) as usize;
    format!("{v:.d$}")
}

/// A mean with its 95 % half-width: `0.0123 ± 0.0008` (the half-width to
/// two significant digits, the mean to the same decimals); one seed:
/// the mean alone.
pub fn interval(i: &Interval) -> String {
    let Some(h) = i.half else {
        return sig(i.mean, 4);
    };
    if !i.mean.is_finite() || !h.is_finite() {
        return "—".into();
    }
    if h <= 1e-6 * i.mean.abs() {
        // A sampler that ignores the seed: the same value every time (to
        // the last digits of floating-point summation).
        return format!("{} (fixed)", sig(i.mean, 4));
    }
    let big = i.mean.abs().max(h);
    if big > 0.0 && !(1e-3..1e5).contains(&big) {
        let e = big.log10().floor() as i32;
        let k = 10f64.powi(e);
        let d = if h > 0.0 {
            (1 - (h / k).log10().floor() as i32).clamp(0, 6) as usize
        } else {
            3
        };
        return format!("({:.d$} ± {:.d$})e{e}", i.mean / k, h / k);
    }
    let d = if h > 0.0 {
        (1 - h.log10().floor() as i32).clamp(0, 8) as usize
    } else {
        4
    };
    format!("{:.d$} ± {:.d$}", i.mean, h)
}

/// An optional interval, `—` without one.
pub fn opt_interval(i: &Option<Interval>) -> String {
    i.as_ref().map(interval).unwrap_or_else(|| "—".into())
}

/// A share as a percentage with one decimal.
pub fn percent(v: f64) -> String {
    format!("{:.1} %", 100.0 * v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_print_to_the_precision_of_their_half_width() {
        let i = Interval {
            mean: 0.012341,
            half: Some(0.00081),
            sd: 0.0,
            n: 3,
        };
        assert_eq!(interval(&i), "0.01234 ± 0.00081");
        let i = Interval {
            mean: 0.0001234,
            half: Some(0.0000081),
            sd: 0.0,
            n: 3,
        };
        assert_eq!(interval(&i), "(1.234 ± 0.081)e-4");
        let i = Interval {
            mean: 2.5,
            half: None,
            sd: 0.0,
            n: 1,
        };
        assert_eq!(interval(&i), "2.500");
        let i = Interval {
            mean: 0.0444093,
            half: Some(1e-18),
            sd: 0.0,
            n: 3,
        };
        assert_eq!(interval(&i), "0.04441 (fixed)");
        assert_eq!(sig(0.000123, 3), "1.23e-4");
        assert_eq!(sig(12.345, 3), "12.3");
        assert_eq!(percent(0.9981), "99.8 %");
    }
}

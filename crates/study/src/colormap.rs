//! False-colour error maps.
//!
//! The colour map ("nyquist heat") is piecewise linear in sRGB between five
//! control points, dark for no error and bright for large error:
//!
//! | t | colour (sRGB 8-bit) |
//! |---|---|
//! | 0.00 | black (0, 0, 0) |
//! | 0.25 | dark blue (30, 30, 140) |
//! | 0.50 | magenta (180, 40, 130) |
//! | 0.75 | orange (245, 130, 30) |
//! | 1.00 | pale yellow (255, 245, 190) |
//!
//! An error map shows the per-pixel RMS error over the channels
//! ([`crate::metrics::pixel_errors`]) divided by a scale and clamped to
//! [0, 1]; the study uses one scale per experiment (the 99th percentile of
//! all per-pixel errors of the experiment's images), so maps side by side are
//! comparable, and prints it beside the colour bar.

/// The control points of the colour map (t, sRGB).
pub const CONTROL_POINTS: [(f32, [u8; 3]); 5] = [
    (0.0, [0, 0, 0]),
    (0.25, [30, 30, 140]),
    (0.5, [180, 40, 130]),
    (0.75, [245, 130, 30]),
    (1.0, [255, 245, 190]),
];

/// The colour of `t` (clamped to [0, 1]; NaN counts as 1).
pub fn heat(t: f32) -> [u8; 3] {
    let t = if t.is_nan() { 1.0 } else { t.clamp(0.0, 1.0) };
    for w in CONTROL_POINTS.windows(2) {
        let (t0, c0) = w[0];
        let (t1, c1) = w[1];
        if t <= t1 {
            let f = (t - t0) / (t1 - t0);
            let mut out = [0u8; 3];
            for i in 0..3 {
                out[i] = (c0[i] as f32 + f * (c1[i] as f32 - c0[i] as f32)).round() as u8;
            }
            return out;
        }
    }
    CONTROL_POINTS[4].1
}

/// Maps errors / `scale` through [`heat`] to 8-bit RGB bytes.
pub fn error_map_rgb8(errors: &[f32], scale: f32) -> Vec<u8> {
    let s = if scale > 0.0 && scale.is_finite() {
        scale
    } else {
        1.0
    };
    let mut out = Vec::with_capacity(errors.len() * 3);
    for &e in errors {
        out.extend_from_slice(&heat(e / s));
    }
    out
}

/// A horizontal colour bar, `width × height` pixels, t = 0 at the left.
pub fn colour_bar_rgb8(width: u32, height: u32) -> Vec<u8> {
    let mut out = Vec::with_capacity((width * height * 3) as usize);
    for _ in 0..height {
        for x in 0..width {
            let t = x as f32 / (width.max(2) - 1) as f32;
            out.extend_from_slice(&heat(t));
        }
    }
    out
}

/// The `q`-quantile (0..=1) of finite values, by sorting a copy; 0 if none.
pub fn quantile(values: &[f32], q: f64) -> f32 {
    let mut v: Vec<f32> = values.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f32::total_cmp);
    let i = ((v.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
    v[i]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_points_are_hit_exactly() {
        for (t, c) in CONTROL_POINTS {
            assert_eq!(heat(t), c);
        }
        assert_eq!(heat(-1.0), [0, 0, 0]);
        assert_eq!(heat(7.0), [255, 245, 190]);
        // halfway between black and dark blue
        assert_eq!(heat(0.125), [15, 15, 70]);
    }

    #[test]
    fn brightness_rises_with_error() {
        let mut last = -1.0;
        for i in 0..=20 {
            let c = heat(i as f32 / 20.0);
            let l = 0.2126 * c[0] as f32 + 0.7152 * c[1] as f32 + 0.0722 * c[2] as f32;
            assert!(l > last, "luminance must increase at step {i}");
            last = l;
        }
    }

    #[test]
    fn quantile_of_known_values() {
        let v: Vec<f32> = (0..=100).map(|i| i as f32).collect();
        assert_eq!(quantile(&v, 0.99), 99.0);
        assert_eq!(quantile(&v, 0.0), 0.0);
        assert_eq!(quantile(&[], 0.5), 0.0);
    }
}

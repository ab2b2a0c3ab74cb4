//! Image pyramids and their filtered lookups: point, bilinear, trilinear
//! and EWA (Heckbert's elliptically weighted average, as pbrt-v1/v3's
//! `MIPMap`).
//!
//! A pyramid is built as pbrt-v1 and v3 build theirs: an image whose sides
//! are not powers of two is first resampled up to the next powers of two,
//! separably, with a Lanczos windowed sinc (τ = 2, four taps, weights
//! normalised, the wrap mode deciding the texels beyond the edges, values
//! clamped at zero); each further level box-filters 2×2 texels of the one
//! below, `max(1, ⌊size/2⌋)` per side, down to 1×1 (`1 + log2(max side)`
//! levels). A power-of-two image is used as it is.
//!
//! Texture space has (0, 0) at the lower-left corner of level 0; texel
//! `(i, j)` of a level of `w × h` texels has its centre at
//! `((i + ½)/w, (j + ½)/h)`.

use std::f32::consts::PI;

/// What a lookup outside [0, 1]² returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WrapMode {
    /// Tile the image.
    Repeat,
    /// Black outside.
    Black,
    /// The nearest edge texel.
    Clamp,
}

/// Entries of the EWA weight table over r² in [0, 1).
const LUT_SIZE: usize = 128;

/// The Gaussian EWA weight `e^{−2r²} − e^{−2}` tabulated at
/// `r² = i / (LUT_SIZE − 1)`, computed once.
fn gaussian_lut() -> &'static [f32; LUT_SIZE] {
    static LUT: std::sync::OnceLock<[f32; LUT_SIZE]> = std::sync::OnceLock::new();
    LUT.get_or_init(|| {
        let floor = (-2.0f32).exp();
        std::array::from_fn(|i| (-2.0 * i as f32 / (LUT_SIZE - 1) as f32).exp() - floor)
    })
}

/// One level: width, height, texels bottom row first.
#[derive(Debug)]
struct Level {
    w: usize,
    h: usize,
    texels: Vec<[f32; 3]>,
}

/// An RGB image pyramid (level 0 the finest).
#[derive(Debug)]
pub struct MipMap {
    levels: Vec<Level>,
}

/// The Lanczos windowed sinc with window `tau` (pbrt's `Lanczos`), on [−1, 1].
fn lanczos(x: f32, tau: f32) -> f32 {
    let x = x.abs();
    if x < 1e-5 {
        return 1.0;
    }
    if x > 1.0 {
        return 0.0;
    }
    let x = x * PI;
    let s = (x * tau).sin() / (x * tau);
    s * x.sin() / x
}

/// The four source texels and normalised weights of each texel of an axis
/// zoomed from `old` to `new` texels.
fn resample_weights(old: usize, new: usize) -> Vec<(i64, [f32; 4])> {
    let width = 2.0f32;
    (0..new)
        .map(|i| {
            let centre = (i as f32 + 0.5) * old as f32 / new as f32;
            let first = (centre - width + 0.5).floor() as i64;
            let mut w = [0.0f32; 4];
            for (j, wj) in w.iter_mut().enumerate() {
                let pos = first as f32 + j as f32 + 0.5;
                *wj = lanczos((pos - centre) / width, 2.0);
            }
            let sum: f32 = w.iter().sum();
            for wj in &mut w {
                *wj /= sum;
            }
            (first, w)
        })
        .collect()
}

/// Index `i` of an axis of `n` texels under `wrap`; `None` for black.
#[inline]
fn wrap_index(i: i64, n: usize, wrap: WrapMode) -> Option<usize> {
    let n = n as i64;
    match wrap {
        WrapMode::Repeat => Some(i.rem_euclid(n) as usize),
        WrapMode::Clamp => Some(i.clamp(0, n - 1) as usize),
        WrapMode::Black => (0..n).contains(&i).then_some(i as usize),
    }
}

/// Zooms an image to `nw × nh` (each at least the old size) with
/// [`resample_weights`], s first, then t.
fn resample(
    w: usize,
    h: usize,
    texels: &[[f32; 3]],
    nw: usize,
    nh: usize,
    wrap: WrapMode,
) -> Vec<[f32; 3]> {
    let sw = resample_weights(w, nw);
    let mut wide = vec![[0.0f32; 3]; nw * h];
    for t in 0..h {
        for (s, (first, wt)) in sw.iter().enumerate() {
            let mut acc = [0.0f32; 3];
            for (j, &wj) in wt.iter().enumerate() {
                if let Some(x) = wrap_index(first + j as i64, w, wrap) {
                    let v = texels[t * w + x];
                    for c in 0..3 {
                        acc[c] += wj * v[c];
                    }
                }
            }
            wide[t * nw + s] = acc;
        }
    }
    let tw = resample_weights(h, nh);
    let mut out = vec![[0.0f32; 3]; nw * nh];
    for s in 0..nw {
        for (t, (first, wt)) in tw.iter().enumerate() {
            let mut acc = [0.0f32; 3];
            for (j, &wj) in wt.iter().enumerate() {
                if let Some(y) = wrap_index(first + j as i64, h, wrap) {
                    let v = wide[y * nw + s];
                    for c in 0..3 {
                        acc[c] += wj * v[c];
                    }
                }
            }
            out[t * nw + s] = acc.map(|v| v.max(0.0));
        }
    }
    out
}

impl MipMap {
    /// The image alone (`w × h` texels, bottom row first), for point and
    /// bilinear lookups.
    pub fn single(w: usize, h: usize, texels: Vec<[f32; 3]>) -> Self {
        MipMap {
            levels: vec![Level { w, h, texels }],
        }
    }

    /// The full pyramid (see the [module docs](self)); `wrap` decides the
    /// texels beyond the edges while resampling.
    pub fn pyramid(w: usize, h: usize, texels: Vec<[f32; 3]>, wrap: WrapMode) -> Self {
        let (pw, ph) = (w.next_power_of_two(), h.next_power_of_two());
        let base = if (pw, ph) == (w, h) {
            Level { w, h, texels }
        } else {
            Level {
                w: pw,
                h: ph,
                texels: resample(w, h, &texels, pw, ph, wrap),
            }
        };
        let mut levels = vec![base];
        loop {
            let prev = levels.last().expect("non-empty");
            let (w, h) = (prev.w, prev.h);
            if w == 1 && h == 1 {
                break;
            }
            let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
            let mut next = vec![[0.0f32; 3]; nw * nh];
            for y in 0..nh {
                for x in 0..nw {
                    let mut acc = [0.0f32; 3];
                    for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let sx = (2 * x + dx).min(w - 1);
                        let sy = (2 * y + dy).min(h - 1);
                        let t = prev.texels[sy * w + sx];
                        for c in 0..3 {
                            acc[c] += 0.25 * t[c];
                        }
                    }
                    next[y * nw + x] = acc;
                }
            }
            levels.push(Level {
                w: nw,
                h: nh,
                texels: next,
            });
        }
        MipMap { levels }
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// Size of level 0 (after any resampling to powers of two).
    pub fn size(&self) -> (usize, usize) {
        (self.levels[0].w, self.levels[0].h)
    }

    /// Size of level `level`.
    pub fn level_size(&self, level: usize) -> (usize, usize) {
        let l = &self.levels[level.min(self.levels.len() - 1)];
        (l.w, l.h)
    }

    /// Texel `(x, y)` of `level` under `wrap` (black outside for `Black`).
    #[inline]
    pub fn texel(&self, level: usize, x: i64, y: i64, wrap: WrapMode) -> [f32; 3] {
        let l = &self.levels[level];
        match (wrap_index(x, l.w, wrap), wrap_index(y, l.h, wrap)) {
            (Some(x), Some(y)) => l.texels[y * l.w + x],
            _ => [0.0; 3],
        }
    }

    /// The texel of level 0 containing (s, t) (pbrt-v4's `point` filter).
    pub fn nearest(&self, st: [f32; 2], wrap: WrapMode) -> [f32; 3] {
        let l = &self.levels[0];
        let (x, y) = (st[0] * l.w as f32, st[1] * l.h as f32);
        if !(x.is_finite() && y.is_finite()) {
            return [0.0; 3];
        }
        self.texel(0, x.floor() as i64, y.floor() as i64, wrap)
    }

    /// Bilinear lookup at (s, t) in level `level`, over texel centres.
    pub fn bilinear(&self, level: usize, st: [f32; 2], wrap: WrapMode) -> [f32; 3] {
        let l = &self.levels[level];
        let x = st[0] * l.w as f32 - 0.5;
        let y = st[1] * l.h as f32 - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return [0.0; 3];
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (dx, dy) = (x - x0, y - y0);
        let (ix, iy) = (x0 as i64, y0 as i64);
        let a = self.texel(level, ix, iy, wrap);
        let b = self.texel(level, ix + 1, iy, wrap);
        let c = self.texel(level, ix, iy + 1, wrap);
        let d = self.texel(level, ix + 1, iy + 1, wrap);
        let mut out = [0.0; 3];
        for k in 0..3 {
            out[k] = (1.0 - dx) * (1.0 - dy) * a[k]
                + dx * (1.0 - dy) * b[k]
                + (1.0 - dx) * dy * c[k]
                + dx * dy * d[k];
        }
        out
    }

    /// Trilinear lookup for a footprint of `width` in texture space: the
    /// level where a texel is `width` wide (`log2(width · max side)`),
    /// blending the two nearest levels' bilinear lookups.
    pub fn trilinear(&self, st: [f32; 2], width: f32, wrap: WrapMode) -> [f32; 3] {
        let n = self.levels.len();
        if n == 1 || width.is_nan() || width <= 0.0 {
            return self.bilinear(0, st, wrap);
        }
        let (w, h) = self.size();
        let level = (width * w.max(h) as f32).max(1e-8).log2();
        if level <= 0.0 {
            return self.bilinear(0, st, wrap);
        }
        if level >= (n - 1) as f32 {
            return self.bilinear(n - 1, st, wrap);
        }
        let l0 = level.floor() as usize;
        let d = level - l0 as f32;
        let a = self.bilinear(l0, st, wrap);
        let b = self.bilinear(l0 + 1, st, wrap);
        [
            (1.0 - d) * a[0] + d * b[0],
            (1.0 - d) * a[1] + d * b[1],
            (1.0 - d) * a[2] + d * b[2],
        ]
    }

    /// EWA lookup for the footprint spanned by the texture-space
    /// differentials `d0` and `d1` (∂(s,t)/∂x and ∂(s,t)/∂y).
    ///
    /// The ellipse's minor axis is lengthened where needed so that the
    /// major axis is at most `max_anisotropy` times it; the level is the one
    /// where a texel spans the minor axis (`log2(minor · max side)` above
    /// level 0), blending two levels. At each, the texels inside the
    /// ellipse (grown by one texel, so it never falls between texels) are
    /// averaged with the Gaussian weight `e^{−2r²} − e^{−2}` of their
    /// elliptical radius `r` in [0, 1) (tabulated in 128 steps of r², as
    /// pbrt does). A zero minor axis falls back to bilinear filtering at
    /// level 0.
    pub fn ewa(
        &self,
        st: [f32; 2],
        d0: [f32; 2],
        d1: [f32; 2],
        max_anisotropy: f32,
        wrap: WrapMode,
    ) -> [f32; 3] {
        let len2 = |d: [f32; 2]| d[0] * d[0] + d[1] * d[1];
        let (major, mut minor) = if len2(d0) < len2(d1) {
            (d1, d0)
        } else {
            (d0, d1)
        };
        let major_len = len2(major).sqrt();
        let mut minor_len = len2(minor).sqrt();
        if !(major_len.is_finite() && minor_len.is_finite()) {
            return self.bilinear(0, st, wrap);
        }
        if minor_len * max_anisotropy < major_len && minor_len > 0.0 {
            let scale = major_len / (minor_len * max_anisotropy);
            minor = [minor[0] * scale, minor[1] * scale];
            minor_len *= scale;
        }
        if minor_len == 0.0 {
            return self.bilinear(0, st, wrap);
        }
        let (w, h) = self.size();
        // Not clamped above: a footprint whose minor axis spans more than
        // the whole texture (lod ≥ levels) reads the top level's texel, as
        // pbrt does; walking its ellipse over the 1 × 1 top level instead
        // cost millions of texel visits per lookup behind glass at depth.
        let lod = (minor_len * w.max(h) as f32).log2().max(0.0);
        let l0 = lod.floor() as usize;
        let d = lod - l0 as f32;
        let a = self.ewa_level(l0, st, major, minor, wrap);
        if d == 0.0 {
            return a;
        }
        let b = self.ewa_level(l0 + 1, st, major, minor, wrap);
        [
            (1.0 - d) * a[0] + d * b[0],
            (1.0 - d) * a[1] + d * b[1],
            (1.0 - d) * a[2] + d * b[2],
        ]
    }

    /// The EWA average over one level (the last level's single texel
    /// beyond the pyramid).
    fn ewa_level(
        &self,
        level: usize,
        st: [f32; 2],
        d0: [f32; 2],
        d1: [f32; 2],
        wrap: WrapMode,
    ) -> [f32; 3] {
        if level >= self.levels.len() {
            return self.texel(self.levels.len() - 1, 0, 0, wrap);
        }
        let (w, h) = (self.levels[level].w as f32, self.levels[level].h as f32);
        // In texel units of this level.
        let (s, t) = (st[0] * w - 0.5, st[1] * h - 0.5);
        let (a0, b0) = (d0[0] * w, d0[1] * h);
        let (a1, b1) = (d1[0] * w, d1[1] * h);
        // The implicit ellipse A x² + B x y + C y² = 1 through the
        // differentials, each axis grown by one texel.
        let mut ea = b0 * b0 + b1 * b1 + 1.0;
        let mut eb = -2.0 * (a0 * b0 + a1 * b1);
        let mut ec = a0 * a0 + a1 * a1 + 1.0;
        let inv_f = 1.0 / (ea * ec - 0.25 * eb * eb);
        ea *= inv_f;
        eb *= inv_f;
        ec *= inv_f;
        // Its bounding box.
        let det = 4.0 * ea * ec - eb * eb;
        let (ds, dt) = (2.0 * (det * ec).sqrt() / det, 2.0 * (det * ea).sqrt() / det);
        if !(ds.is_finite() && dt.is_finite()) {
            return self.bilinear(level, st, wrap);
        }
        let (s0, s1) = ((s - ds).ceil() as i64, (s + ds).floor() as i64);
        let (t0, t1) = ((t - dt).ceil() as i64, (t + dt).floor() as i64);
        let lut = gaussian_lut();
        let l = &self.levels[level];
        let mut sum = [0.0f32; 3];
        let mut weights = 0.0f32;
        for it in t0..=t1 {
            let Some(y) = wrap_index(it, l.h, wrap) else {
                continue;
            };
            let row = &l.texels[y * l.w..(y + 1) * l.w];
            let tt = it as f32 - t;
            // The wrapped column of s0, then stepped (no division per texel).
            let mut x = wrap_index(s0, l.w, WrapMode::Repeat).expect("repeat wraps");
            for is in s0..=s1 {
                let ss = is as f32 - s;
                let r2 = ea * ss * ss + eb * ss * tt + ec * tt * tt;
                if r2 < 1.0 {
                    let col = match wrap {
                        WrapMode::Repeat => Some(x),
                        WrapMode::Clamp => Some(is.clamp(0, l.w as i64 - 1) as usize),
                        WrapMode::Black => (0..l.w as i64).contains(&is).then_some(is as usize),
                    };
                    if let Some(col) = col {
                        let wgt = lut[((r2 * LUT_SIZE as f32) as usize).min(LUT_SIZE - 1)];
                        let v = row[col];
                        for c in 0..3 {
                            sum[c] += wgt * v[c];
                        }
                        weights += wgt;
                    } else {
                        // Black: the weight counts, the texel adds nothing.
                        weights += lut[((r2 * LUT_SIZE as f32) as usize).min(LUT_SIZE - 1)];
                    }
                }
                x += 1;
                if x == l.w {
                    x = 0;
                }
            }
        }
        if weights <= 0.0 {
            return self.bilinear(level, st, wrap);
        }
        sum.map(|v| v / weights)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: usize, h: usize, f: impl Fn(usize, usize) -> f32) -> Vec<[f32; 3]> {
        let mut t = Vec::with_capacity(w * h);
        for y in 0..h {
            for x in 0..w {
                t.push([f(x, y); 3]);
            }
        }
        t
    }

    /// A 64×64 checkerboard of 8×8-texel checks, 0 and 1.
    fn checks() -> MipMap {
        MipMap::pyramid(
            64,
            64,
            image(64, 64, |x, y| ((x / 8 + y / 8) % 2) as f32),
            WrapMode::Repeat,
        )
    }

    #[test]
    fn pyramids_resample_to_powers_of_two_and_halve_to_one_texel() {
        let m = MipMap::pyramid(3, 5, image(3, 5, |x, y| (x + y) as f32), WrapMode::Clamp);
        let sizes: Vec<_> = (0..m.levels()).map(|l| m.level_size(l)).collect();
        assert_eq!(sizes, vec![(4, 8), (2, 4), (1, 2), (1, 1)]);
        // A power-of-two image is kept as it is.
        let p = MipMap::pyramid(4, 2, image(4, 2, |x, _| x as f32), WrapMode::Clamp);
        assert_eq!(p.level_size(0), (4, 2));
        assert_eq!(p.texel(0, 3, 1, WrapMode::Clamp)[0], 3.0);
        assert_eq!(p.texel(1, 1, 0, WrapMode::Clamp)[0], 2.5);
        assert_eq!(p.texel(2, 0, 0, WrapMode::Clamp)[0], 1.5);
        // Lanczos resampling of a constant is the constant (normalised weights).
        for wrap in [WrapMode::Repeat, WrapMode::Clamp] {
            let c = MipMap::pyramid(37, 23, image(37, 23, |_, _| 0.7), wrap);
            assert_eq!(c.level_size(0), (64, 32));
            for l in 0..c.levels() {
                let (w, h) = c.level_size(l);
                for y in 0..h as i64 {
                    for x in 0..w as i64 {
                        assert!((c.texel(l, x, y, wrap)[0] - 0.7).abs() < 1e-5);
                    }
                }
            }
        }
        assert_eq!(
            (
                lanczos(0.0, 2.0),
                lanczos(1.0, 2.0).abs() < 1e-6,
                lanczos(1.5, 2.0)
            ),
            (1.0, true, 0.0)
        );
    }

    #[test]
    fn every_filter_returns_a_constant_texture() {
        let m = MipMap::pyramid(37, 23, image(37, 23, |_, _| 0.25), WrapMode::Repeat);
        let footprints = [
            ([0.0, 0.0], [0.0, 0.0]),
            ([1e-3, 0.0], [0.0, 1e-3]),
            ([0.2, 0.05], [-0.01, 0.03]),
            ([3.0, 1.0], [0.5, -2.0]),
            ([1e-4, 0.3], [0.0, 0.0]),
        ];
        for st in [[0.1f32, 0.9], [0.5, 0.5], [0.99, 0.01], [-0.3, 1.7]] {
            for (d0, d1) in footprints {
                for aniso in [1.0, 8.0, 64.0] {
                    let v = m.ewa(st, d0, d1, aniso, WrapMode::Repeat)[0];
                    assert!((v - 0.25).abs() < 1e-5, "EWA {st:?} {d0:?} {d1:?}: {v}");
                }
                let w = 2.0
                    * d0[0]
                        .abs()
                        .max(d0[1].abs())
                        .max(d1[0].abs())
                        .max(d1[1].abs());
                assert!((m.trilinear(st, w, WrapMode::Repeat)[0] - 0.25).abs() < 1e-5);
            }
            assert!((m.bilinear(0, st, WrapMode::Repeat)[0] - 0.25).abs() < 1e-5);
            assert!((m.nearest(st, WrapMode::Repeat)[0] - 0.25).abs() < 1e-5);
        }
    }

    #[test]
    fn checks_average_to_one_half_at_large_footprints() {
        let m = checks();
        // From a quarter of the texture up, the levels are all 0.5 and so is
        // every filtered lookup, isotropic or not.
        for size in [0.25f32, 0.5, 1.0, 4.0] {
            for st in [[0.03f32, 0.4], [0.5, 0.5], [0.77, 0.12]] {
                let iso = m.ewa(st, [size, 0.0], [0.0, size], 8.0, WrapMode::Repeat)[0];
                assert!((iso - 0.5).abs() < 1e-6, "{size} {st:?}: {iso}");
                let tilted = m.ewa(
                    st,
                    [0.6 * size, 0.8 * size],
                    [-2.0 * size, 1.5 * size],
                    8.0,
                    WrapMode::Repeat,
                )[0];
                assert!((tilted - 0.5).abs() < 1e-6, "{size} {st:?}: {tilted}");
                assert!((m.trilinear(st, size, WrapMode::Repeat)[0] - 0.5).abs() < 1e-6);
            }
        }
        // A footprint of one texel at a check's centre sees the check alone.
        let centre = [(8.0 * 2.0 + 4.0) / 64.0, (8.0 * 5.0 + 4.0) / 64.0];
        let v = m.ewa(
            centre,
            [1.0 / 64.0, 0.0],
            [0.0, 1.0 / 64.0],
            8.0,
            WrapMode::Repeat,
        )[0];
        assert!((v - 1.0).abs() < 1e-6, "{v}");
        // Averages stay within the texels' range.
        for i in 0..50 {
            let st = [i as f32 * 0.0731, i as f32 * 0.0419];
            let v = m.ewa(st, [0.03, 0.01], [-0.002, 0.004], 8.0, WrapMode::Repeat)[0];
            assert!((0.0..=1.0).contains(&v), "{v}");
        }
    }

    #[test]
    fn ewa_keeps_detail_across_an_elongated_footprint() {
        // Stripes along s (8 texels of 1, 8 of 0), constant along t; a
        // footprint half the texture long along t and one texel wide along
        // s, centred on a band of ones.
        let m = MipMap::pyramid(
            64,
            64,
            image(64, 64, |x, _| ((x / 8) % 2 == 0) as u8 as f32),
            WrapMode::Repeat,
        );
        let st = [4.0 / 64.0, 0.5];
        let (along_t, across) = ([0.0, 0.5], [1.0 / 64.0, 0.0]);
        let sharp = m.ewa(st, along_t, across, 64.0, WrapMode::Repeat)[0];
        let default = m.ewa(st, along_t, across, 8.0, WrapMode::Repeat)[0];
        let isotropic = m.ewa(st, along_t, across, 1.0, WrapMode::Repeat)[0];
        let tri = m.trilinear(st, 2.0 * 0.5, WrapMode::Repeat)[0];
        // Unclamped, the ellipse stays inside the band: the band's value.
        assert!((sharp - 1.0).abs() < 1e-6, "{sharp}");
        // maxanisotropy 1 widens it to a disc over many stripes, as trilinear.
        assert!((isotropic - 0.5).abs() < 1e-3, "{isotropic}");
        assert!((tri - 0.5).abs() < 1e-6, "{tri}");
        // The default 8 widens the 1:32 footprint to 1:8, four texels (level
        // 2, where a band is two texels): still inside the band.
        assert!((default - 1.0).abs() < 1e-6, "{default}");
        // Stripes of one texel at level 2 (four at level 0) are blurred there.
        let fine = MipMap::pyramid(
            64,
            64,
            image(64, 64, |x, _| ((x / 4) % 2 == 0) as u8 as f32),
            WrapMode::Repeat,
        );
        let st = [2.0 / 64.0, 0.5];
        let sharp = fine.ewa(st, along_t, across, 64.0, WrapMode::Repeat)[0];
        let default = fine.ewa(st, along_t, across, 8.0, WrapMode::Repeat)[0];
        assert!((sharp - 1.0).abs() < 1e-6, "{sharp}");
        assert!(default > 0.5 && default < sharp - 0.2, "{default}");
    }

    #[test]
    fn ewa_footprints_beyond_the_texture_read_the_top_texel() {
        // Texel values whose mean is not a short binary fraction, so that an
        // average over many copies of it would round differently.
        let m = MipMap::pyramid(
            16,
            16,
            image(16, 16, |x, y| {
                0.1 + 0.7 * ((x * 7 + y * 3) % 11) as f32 / 11.0
            }),
            WrapMode::Repeat,
        );
        let top = m.texel(m.levels.len() - 1, 0, 0, WrapMode::Repeat)[0];
        // Minor axes of 2, 1000 and 1e6 textures: past the last level.
        for size in [2.0f32, 1e3, 1e6] {
            let v = m.ewa(
                [0.3, 0.6],
                [size * 4.0, size],
                [-size, size * 2.0],
                8.0,
                WrapMode::Repeat,
            )[0];
            assert_eq!(v, top, "minor axis {size}");
        }
        // Between the last level and beyond it (lod in (4, 5) for a 16²
        // texture): a blend of the top level's EWA and its texel.
        let v = m.ewa([0.3, 0.6], [1.4, 0.0], [0.0, 1.4], 8.0, WrapMode::Repeat)[0];
        assert!((v - top).abs() < 1e-5, "{v} vs {top}");
    }

    #[test]
    fn ewa_reproduces_a_linear_ramp_at_texel_centres() {
        // Symmetric weights about a texel centre average a linear function to its value.
        let m = MipMap::pyramid(
            32,
            32,
            image(32, 32, |x, y| x as f32 + 2.0 * y as f32),
            WrapMode::Clamp,
        );
        for (x, y) in [(10usize, 7usize), (16, 16), (5, 20)] {
            let st = [(x as f32 + 0.5) / 32.0, (y as f32 + 0.5) / 32.0];
            let v = m.ewa(
                st,
                [1.5 / 32.0, 0.5 / 32.0],
                [-0.5 / 32.0, 1.0 / 32.0],
                8.0,
                WrapMode::Clamp,
            )[0];
            let want = x as f32 + 2.0 * y as f32;
            assert!((v - want).abs() < 1e-3 * want, "({x}, {y}): {v} vs {want}");
        }
    }
}

//! Spectra for an RGB renderer: piecewise-linear sampled spectra, the CIE 1931
//! observer, pbrt-v4's named spectra, SPD files, and the conversions to the
//! linear sRGB values nyquist renders with.
//!
//! ## Method
//! nyquist renders in linear sRGB (Rec. 709 primaries, D65 white). A spectrum
//! is converted according to what it describes:
//! - **reflectance** (pbrt-v4's `reflectance`, `albedo`, `transmittance`,
//!   media coefficients): [`reflectance_to_rgb`] integrates it against the
//!   CIE 1931 functions under the colour space's illuminant D65, divides by
//!   the illuminant's Y, and converts XYZ to sRGB. A constant spectrum *c*
//!   gives exactly (*c*, *c*, *c*). Parameters of pbrt-v1–v3 materials
//!   ([`crate::params::ParamSet::rgb`]) keep pbrt-v3's own conversion
//!   (`RGBSpectrum::FromSampled`: XYZ/∫ȳ to sRGB, [`emission_to_rgb`]),
//!   under which a constant spectrum comes out slightly pink, as in pbrt-v3.
//! - **emission** (`L`, `I`): [`emission_to_xyz`] integrates it against the
//!   CIE functions; pbrt-v4 divides a light's scale by the spectrum's
//!   photometric value ∫ȳ S, so [`emission_to_rgb_photometric`] normalises
//!   the colour to luminance Y = 1 (a blackbody of any temperature then
//!   has luminance `scale`); pbrt-v3's blackbody is the normalised-peak
//!   spectrum divided by ∫ȳ ([`crate::spectrum::blackbody_rgb`]).
//! - **conductor indices** (η, k): [`fit_conductor`] computes, from the
//!   spectral Fresnel reflectance at 32 incidence angles, the sRGB
//!   reflectance curve of each channel under D65 (as a single bounce of
//!   white light would show it) and fits, per channel, the (η, k) whose
//!   Fresnel curve matches it best in least squares over cos θ. The RGB
//!   conductor then reproduces the spectral single-bounce colour at every
//!   angle to within the fit error (below 0.005 for the named metals).
//! - **dielectric indices**: [`representative_eta`], the average of η
//!   weighted by ȳ·D65 (dispersion is not modelled).

// The tables keep the published digits, beyond f32 precision.
#[allow(clippy::excessive_precision, clippy::approx_constant)]
mod tables;

use crate::spectrum::{Rgb, xyz_to_linear_srgb};

/// Shortest wavelength of the visible range used for integrals (nm).
pub const LAMBDA_MIN: f32 = 360.0;
/// Longest wavelength of the visible range used for integrals (nm).
pub const LAMBDA_MAX: f32 = 830.0;
/// ∫ ȳ(λ) dλ of the tabulated CIE 1931 Y function (1 nm steps).
pub const CIE_Y_INTEGRAL: f64 = 106.856895;

/// A piecewise-linear spectrum: values at ascending wavelengths (nm),
/// constant beyond the first and last sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    lambda: Vec<f64>,
    value: Vec<f64>,
}

impl Spectrum {
    /// A spectrum from interleaved (wavelength, value) pairs: at least one
    /// pair, finite values, strictly increasing wavelengths.
    pub fn from_interleaved(pairs: &[f64]) -> Result<Self, String> {
        if pairs.is_empty() || pairs.len() % 2 != 0 {
            return Err(format!(
                "a spectrum needs (wavelength, value) pairs, got {} numbers",
                pairs.len()
            ));
        }
        let mut lambda = Vec::with_capacity(pairs.len() / 2);
        let mut value = Vec::with_capacity(pairs.len() / 2);
        for (i, c) in pairs.chunks_exact(2).enumerate() {
            if !(c[0].is_finite() && c[1].is_finite()) {
                return Err(format!("spectrum pair {} is not finite", i + 1));
            }
            if let Some(&last) = lambda.last() {
                if c[0] <= last {
                    return Err(format!(
                        "spectrum wavelengths must increase: {} nm follows {last} nm",
                        c[0]
                    ));
                }
            }
            lambda.push(c[0]);
            value.push(c[1]);
        }
        Ok(Spectrum { lambda, value })
    }

    /// The same value at every wavelength.
    pub fn constant(v: f32) -> Self {
        Spectrum {
            lambda: vec![LAMBDA_MIN as f64],
            value: vec![v as f64],
        }
    }

    /// The value at `lambda` nm (linear interpolation, constant beyond the ends).
    pub fn eval(&self, lambda: f32) -> f32 {
        let lambda = lambda as f64;
        let n = self.lambda.len();
        if lambda <= self.lambda[0] {
            return self.value[0] as f32;
        }
        if lambda >= self.lambda[n - 1] {
            return self.value[n - 1] as f32;
        }
        let i = self.lambda.partition_point(|&l| l <= lambda) - 1;
        let t = (lambda - self.lambda[i]) / (self.lambda[i + 1] - self.lambda[i]);
        (self.value[i] * (1.0 - t) + self.value[i + 1] * t) as f32
    }

    /// The samples as interleaved (wavelength, value) pairs.
    pub fn to_interleaved(&self) -> Vec<f64> {
        self.lambda
            .iter()
            .zip(&self.value)
            .flat_map(|(&l, &v)| [l, v])
            .collect()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.lambda.len()
    }

    /// True if there is no sample (never, for a constructed spectrum).
    pub fn is_empty(&self) -> bool {
        self.lambda.is_empty()
    }

    /// The spectrum multiplied by `s`.
    pub fn scaled(mut self, s: f32) -> Self {
        for v in &mut self.value {
            *v *= s as f64;
        }
        self
    }
}

/// The CIE 1931 colour-matching functions (x̄, ȳ, z̄) at `lambda` nm
/// (tabulated at 1 nm, linearly interpolated; zero outside 360–830 nm).
pub fn cie_xyz(lambda: f32) -> [f32; 3] {
    if !(LAMBDA_MIN..=LAMBDA_MAX).contains(&lambda) {
        return [0.0; 3];
    }
    let x = lambda - LAMBDA_MIN;
    let i = (x as usize).min(469);
    let t = x - i as f32;
    let lerp = |a: &[f32; 471]| a[i] * (1.0 - t) + a[i + 1] * t;
    [
        lerp(&tables::CIE_X),
        lerp(&tables::CIE_Y),
        lerp(&tables::CIE_Z),
    ]
}

/// ∫ S(λ) (x̄, ȳ, z̄)(λ) dλ / ∫ ȳ over 360–830 nm (1 nm steps): the XYZ of
/// an emission spectrum in the units where a constant 1 has Y = 1.
pub fn emission_to_xyz(s: &Spectrum) -> [f64; 3] {
    let mut xyz = [0.0f64; 3];
    for i in 0..471 {
        let l = LAMBDA_MIN + i as f32;
        let v = s.eval(l) as f64;
        xyz[0] += v * tables::CIE_X[i] as f64;
        xyz[1] += v * tables::CIE_Y[i] as f64;
        xyz[2] += v * tables::CIE_Z[i] as f64;
    }
    xyz.map(|c| c / CIE_Y_INTEGRAL)
}

/// The linear sRGB of an emission spectrum, normalised to luminance 1
/// (pbrt-v4's photometric light normalisation: the light's `scale` is
/// divided by ∫ȳ S). Black if the spectrum has no luminance.
pub fn emission_to_rgb_photometric(s: &Spectrum) -> Rgb {
    let xyz = emission_to_xyz(s);
    if xyz[1].is_nan() || xyz[1] <= 0.0 {
        return Rgb::BLACK;
    }
    xyz_to_linear_srgb(xyz.map(|c| c / xyz[1]))
}

/// The linear sRGB of an emission spectrum as pbrt-v3 converted it (XYZ
/// divided by ∫ȳ, no normalisation).
pub fn emission_to_rgb(s: &Spectrum) -> Rgb {
    xyz_to_linear_srgb(emission_to_xyz(s))
}

/// The CIE standard illuminant D65 (relative spectral power, 100 at 560 nm).
pub fn d65() -> Spectrum {
    table_spectrum(&tables::ILLUM_D65)
}

/// The linear sRGB of a reflectance spectrum seen under D65 (the sRGB white):
/// XYZ of `s`·D65 divided by the Y of D65, converted to sRGB.
pub fn reflectance_to_rgb(s: &Spectrum) -> Rgb {
    let d65 = d65();
    let mut xyz = [0.0f64; 3];
    let mut y_white = 0.0f64;
    for i in 0..471 {
        let l = LAMBDA_MIN + i as f32;
        let w = d65.eval(l) as f64;
        let v = s.eval(l) as f64 * w;
        xyz[0] += v * tables::CIE_X[i] as f64;
        xyz[1] += v * tables::CIE_Y[i] as f64;
        xyz[2] += v * tables::CIE_Z[i] as f64;
        y_white += w * tables::CIE_Y[i] as f64;
    }
    xyz_to_linear_srgb(xyz.map(|c| c / y_white))
}

/// A black body's spectral radiance at `kelvin`, normalised to a peak of 1
/// at Wien's wavelength (pbrt-v4's `BlackbodySpectrum`), sampled at 1 nm
/// over 360–830 nm.
pub fn blackbody(kelvin: f64) -> Spectrum {
    let peak_nm = 2.897_771_955e-3 / kelvin * 1e9;
    let peak = crate::spectrum::planck(peak_nm, kelvin);
    let mut pairs = Vec::with_capacity(2 * 471);
    for i in 0..471 {
        let l = LAMBDA_MIN as f64 + i as f64;
        pairs.push(l);
        pairs.push(crate::spectrum::planck(l, kelvin) / peak);
    }
    Spectrum::from_interleaved(&pairs).unwrap_or_else(|_| Spectrum::constant(0.0))
}

fn table_spectrum(t: &[f32]) -> Spectrum {
    let pairs: Vec<f64> = t.iter().map(|&v| v as f64).collect();
    Spectrum::from_interleaved(&pairs).expect("tabulated spectra are valid")
}

/// pbrt-v4's named spectra: `metal-{Ag,Al,Au,Cu,CuZn,MgO,TiO2}-{eta,k}`,
/// `glass-{BK7,BAF10,FK51A,LASF9,F5,F10,F11}` and the CIE illuminants
/// `stdillum-{A,D50,D65,F1…F12}`.
pub const NAMED_SPECTRA: &[&str] = &[
    "metal-Ag-eta",
    "metal-Ag-k",
    "metal-Al-eta",
    "metal-Al-k",
    "metal-Au-eta",
    "metal-Au-k",
    "metal-Cu-eta",
    "metal-Cu-k",
    "metal-CuZn-eta",
    "metal-CuZn-k",
    "metal-MgO-eta",
    "metal-MgO-k",
    "metal-TiO2-eta",
    "metal-TiO2-k",
    "glass-BK7",
    "glass-BAF10",
    "glass-FK51A",
    "glass-LASF9",
    "glass-F5",
    "glass-F10",
    "glass-F11",
    "stdillum-A",
    "stdillum-D50",
    "stdillum-D65",
    "stdillum-F1",
    "stdillum-F2",
    "stdillum-F3",
    "stdillum-F4",
    "stdillum-F5",
    "stdillum-F6",
    "stdillum-F7",
    "stdillum-F8",
    "stdillum-F9",
    "stdillum-F10",
    "stdillum-F11",
    "stdillum-F12",
];

/// The named spectrum `name` (see [`NAMED_SPECTRA`]), or `None`. The
/// illuminants are scaled to luminance 1 (∫ȳS = ∫ȳ), as pbrt-v4 does.
pub fn named(name: &str) -> Option<Spectrum> {
    use tables::*;
    let t: &[f32] = match name {
        "metal-Ag-eta" => &AG_ETA,
        "metal-Ag-k" => &AG_K,
        "metal-Al-eta" => &AL_ETA,
        "metal-Al-k" => &AL_K,
        "metal-Au-eta" => &AU_ETA,
        "metal-Au-k" => &AU_K,
        "metal-Cu-eta" => &CU_ETA,
        "metal-Cu-k" => &CU_K,
        "metal-CuZn-eta" => &CUZN_ETA,
        "metal-CuZn-k" => &CUZN_K,
        "metal-MgO-eta" => &MGO_ETA,
        "metal-MgO-k" => &MGO_K,
        "metal-TiO2-eta" => &TIO2_ETA,
        "metal-TiO2-k" => &TIO2_K,
        "glass-BK7" => &GLASS_BK7,
        "glass-BAF10" => &GLASS_BAF10,
        "glass-FK51A" => &GLASS_FK51A,
        "glass-LASF9" => &GLASS_LASF9,
        "glass-F5" => &GLASS_SF5,
        "glass-F10" => &GLASS_SF10,
        "glass-F11" => &GLASS_SF11,
        "stdillum-A" => &ILLUM_A,
        "stdillum-D50" => &ILLUM_D50,
        "stdillum-D65" => &ILLUM_D65,
        "stdillum-F1" => &ILLUM_F1,
        "stdillum-F2" => &ILLUM_F2,
        "stdillum-F3" => &ILLUM_F3,
        "stdillum-F4" => &ILLUM_F4,
        "stdillum-F5" => &ILLUM_F5,
        "stdillum-F6" => &ILLUM_F6,
        "stdillum-F7" => &ILLUM_F7,
        "stdillum-F8" => &ILLUM_F8,
        "stdillum-F9" => &ILLUM_F9,
        "stdillum-F10" => &ILLUM_F10,
        "stdillum-F11" => &ILLUM_F11,
        "stdillum-F12" => &ILLUM_F12,
        _ => return None,
    };
    let s = table_spectrum(t);
    if name.starts_with("stdillum-") {
        let y = emission_to_xyz(&s)[1];
        return Some(s.scaled((1.0 / y) as f32));
    }
    Some(s)
}

/// Parses the text of an SPD file (pbrt's format: whitespace-separated
/// wavelength/value pairs, `#` comments). Errors name the line.
pub fn parse_spd(text: &str) -> Result<Spectrum, String> {
    let mut nums = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for w in line.split_whitespace() {
            let v: f64 = w
                .parse()
                .map_err(|_| format!("line {}: `{w}` is not a number", i + 1))?;
            if !v.is_finite() {
                return Err(format!("line {}: `{w}` is not finite", i + 1));
            }
            nums.push(v);
        }
    }
    if nums.is_empty() {
        return Err("the file holds no (wavelength, value) pairs".into());
    }
    if nums.len() % 2 != 0 {
        return Err(format!(
            "the file holds {} numbers: an odd count, not (wavelength, value) pairs",
            nums.len()
        ));
    }
    Spectrum::from_interleaved(&nums)
}

/// The η of a dielectric for an RGB renderer: η averaged with the weight
/// ȳ(λ)·D65(λ) (the wavelengths that decide perceived brightness).
pub fn representative_eta(eta: &Spectrum) -> f32 {
    let d65 = d65();
    let (mut num, mut den) = (0.0f64, 0.0f64);
    for i in 0..471 {
        let l = LAMBDA_MIN + i as f32;
        let w = tables::CIE_Y[i] as f64 * d65.eval(l) as f64;
        num += w * eta.eval(l) as f64;
        den += w;
    }
    (num / den) as f32
}

/// Unpolarised Fresnel reflectance of a conductor of complex relative index
/// `eta + i k` for incident cosine `cos_i` (f64, for fitting).
fn fresnel_conductor(cos_i: f64, eta: f64, k: f64) -> f64 {
    let c2 = cos_i * cos_i;
    let s2 = 1.0 - c2;
    let e2 = eta * eta;
    let k2 = k * k;
    let t0 = e2 - k2 - s2;
    let a2b2 = (t0 * t0 + 4.0 * e2 * k2).max(0.0).sqrt();
    let t1 = a2b2 + c2;
    let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
    let t2 = 2.0 * cos_i * a;
    let rs = (t1 - t2) / (t1 + t2);
    let t3 = c2 * a2b2 + s2 * s2;
    let t4 = t2 * s2;
    let rp = rs * (t3 - t4) / (t3 + t4);
    0.5 * (rp + rs)
}

/// Incidence cosines at which conductor curves are compared (midpoints of
/// 32 equal steps in cos θ).
fn fit_cosines() -> [f64; 32] {
    std::array::from_fn(|i| (i as f64 + 0.5) / 32.0)
}

/// The sRGB reflectance, under D65, of a conductor of spectral indices
/// (`eta`, `k`) relative to an outside medium of index `outside`, at each
/// of [`fit_cosines`].
pub fn conductor_rgb_curve(eta: &Spectrum, k: &Spectrum, outside: f32) -> Vec<[f64; 3]> {
    let d65 = d65();
    let mut white = 0.0f64;
    let mut samples = Vec::with_capacity(95);
    // 5 nm steps are ample for these smooth curves.
    for i in (0..471).step_by(5) {
        let l = LAMBDA_MIN + i as f32;
        let w = d65.eval(l) as f64;
        white += w * tables::CIE_Y[i] as f64;
        samples.push((
            l,
            w,
            [
                tables::CIE_X[i] as f64,
                tables::CIE_Y[i] as f64,
                tables::CIE_Z[i] as f64,
            ],
        ));
    }
    fit_cosines()
        .iter()
        .map(|&c| {
            let mut xyz = [0.0f64; 3];
            for &(l, w, cmf) in &samples {
                let f = fresnel_conductor(
                    c,
                    eta.eval(l) as f64 / outside as f64,
                    k.eval(l) as f64 / outside as f64,
                );
                for j in 0..3 {
                    xyz[j] += f * w * cmf[j];
                }
            }
            let rgb = xyz_to_linear_srgb(xyz.map(|v| v / white));
            [rgb.r as f64, rgb.g as f64, rgb.b as f64]
        })
        .collect()
}

/// Per-channel (η, k) for an RGB conductor that reproduces, in least squares
/// over the incidence cosine, the sRGB single-bounce reflectance of the
/// spectral conductor (`eta`, `k`) under D65 (see the module notes).
/// `outside` is the index of the medium above (1 for air, the coating's for
/// `coatedconductor`); the result is relative to it. Also returns the
/// largest absolute error of the fitted curves.
pub fn fit_conductor(eta: &Spectrum, k: &Spectrum, outside: f32) -> (Rgb, Rgb, f32) {
    let target = conductor_rgb_curve(eta, k, outside);
    let cos = fit_cosines();
    let mut out_eta = [0.0f32; 3];
    let mut out_k = [0.0f32; 3];
    let mut worst = 0.0f64;
    for ch in 0..3 {
        let t: Vec<f64> = target.iter().map(|v| v[ch].clamp(0.0, 1.0)).collect();
        let err = |e: f64, kk: f64| -> f64 {
            cos.iter()
                .zip(&t)
                .map(|(&c, &r)| {
                    let d = fresnel_conductor(c, e, kk) - r;
                    d * d
                })
                .sum()
        };
        // Coarse grid in (ln η, k), then shrinking pattern search.
        let (mut be, mut bk, mut best) = (1.0f64, 1.0f64, f64::INFINITY);
        for i in 0..48 {
            let e = (0.02f64.ln() + (6.0f64.ln() - 0.02f64.ln()) * i as f64 / 47.0).exp();
            for j in 0..48 {
                let kk = 10.0 * j as f64 / 47.0;
                let v = err(e, kk);
                if v < best {
                    (be, bk, best) = (e, kk, v);
                }
            }
        }
        let mut step = [be * 0.1, 0.1];
        while step[0] > 1e-7 || step[1] > 1e-7 {
            let mut improved = false;
            for (de, dk) in [
                (step[0], 0.0),
                (-step[0], 0.0),
                (0.0, step[1]),
                (0.0, -step[1]),
            ] {
                let (e, kk) = ((be + de).max(1e-4), (bk + dk).max(0.0));
                let v = err(e, kk);
                if v < best {
                    (be, bk, best) = (e, kk, v);
                    improved = true;
                }
            }
            if !improved {
                step = [step[0] * 0.5, step[1] * 0.5];
            }
        }
        out_eta[ch] = be as f32;
        out_k[ch] = bk as f32;
        for (&c, &r) in cos.iter().zip(&t) {
            worst = worst.max((fresnel_conductor(c, be, bk) - r).abs());
        }
    }
    (Rgb::from(out_eta), Rgb::from(out_k), worst as f32)
}

/// Linear sRGB to CIE XYZ (Rec. 709 primaries, D65 white; the inverse of
/// [`xyz_to_linear_srgb`]).
pub fn linear_srgb_to_xyz(c: Rgb) -> [f64; 3] {
    let (r, g, b) = (c.r as f64, c.g as f64, c.b as f64);
    [
        0.412453 * r + 0.357580 * g + 0.180423 * b,
        0.212671 * r + 0.715160 * g + 0.072169 * b,
        0.019334 * r + 0.119193 * g + 0.950227 * b,
    ]
}

/// The chromaticity (x, y) of a white of colour temperature `kelvin` as
/// pbrt-v4's sensor white balance takes it: CIE daylight (the CIE 15
/// formula for x(T), y(x)) at 4000 K and above, a black body below; the
/// temperature is first corrected for the revised c₂ (×1.4388/1.4380).
pub fn white_point_xy(kelvin: f64) -> [f64; 2] {
    let cct = kelvin * 1.4388 / 1.4380;
    if cct < 4000.0 {
        let xyz = emission_to_xyz(&blackbody(cct));
        let s = xyz[0] + xyz[1] + xyz[2];
        return [xyz[0] / s, xyz[1] / s];
    }
    let x = if cct <= 7000.0 {
        -4.607e9 / cct.powi(3) + 2.9678e6 / (cct * cct) + 0.09911e3 / cct + 0.244063
    } else {
        -2.0064e9 / cct.powi(3) + 1.9018e6 / (cct * cct) + 0.24748e3 / cct + 0.23704
    };
    [x, -3.0 * x * x + 2.870 * x - 0.275]
}

/// The matrix, acting on linear sRGB, that white-balances from the white
/// of temperature `kelvin` to D65: von Kries scaling in the Bradford cone
/// space (Lam 1985; the matrix as published by Lindbloom).
pub fn white_balance_srgb(kelvin: f64) -> [[f64; 3]; 3] {
    const M: [[f64; 3]; 3] = [
        [0.8951, 0.2664, -0.1614],
        [-0.7502, 1.7135, 0.0367],
        [0.0389, -0.0685, 1.0296],
    ];
    let mul = |a: &[[f64; 3]; 3], v: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
    };
    let xyz_of = |xy: [f64; 2]| [xy[0] / xy[1], 1.0, (1.0 - xy[0] - xy[1]) / xy[1]];
    let src = mul(&M, xyz_of(white_point_xy(kelvin)));
    let dst = mul(&M, xyz_of([0.3127, 0.3290]));
    let inv = invert3(&M);
    // Columns: the images of the sRGB basis vectors.
    let mut out = [[0.0f64; 3]; 3];
    #[allow(clippy::needless_range_loop)]
    for j in 0..3 {
        let mut e = Rgb::BLACK;
        match j {
            0 => e.r = 1.0,
            1 => e.g = 1.0,
            _ => e.b = 1.0,
        }
        let lms = mul(&M, linear_srgb_to_xyz(e));
        let adapted = [
            lms[0] * dst[0] / src[0],
            lms[1] * dst[1] / src[1],
            lms[2] * dst[2] / src[2],
        ];
        let rgb = xyz_to_linear_srgb(mul(&inv, adapted));
        out[0][j] = rgb.r as f64;
        out[1][j] = rgb.g as f64;
        out[2][j] = rgb.b as f64;
    }
    out
}

fn invert3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let [[a, b, c], [d, e, f], [g, h, i]] = *m;
    let det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    [
        [
            (e * i - f * h) / det,
            (c * h - b * i) / det,
            (b * f - c * e) / det,
        ],
        [
            (f * g - d * i) / det,
            (a * i - c * g) / det,
            (c * d - a * f) / det,
        ],
        [
            (d * h - e * g) / det,
            (b * g - a * h) / det,
            (a * e - b * d) / det,
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cie_integral_and_white_points() {
        let y: f64 = (0..471).map(|i| cie_xyz(360.0 + i as f32)[1] as f64).sum();
        assert!((y - CIE_Y_INTEGRAL).abs() < 1e-3, "{y}");
        // A constant reflectance is grey under D65.
        let g = reflectance_to_rgb(&Spectrum::constant(0.73));
        for c in [g.r, g.g, g.b] {
            assert!((c - 0.73).abs() < 2e-3, "{g:?}");
        }
        // D65 normalised to luminance 1 is sRGB white.
        let w = emission_to_rgb_photometric(&named("stdillum-D65").unwrap());
        for c in [w.r, w.g, w.b] {
            assert!((c - 1.0).abs() < 3e-3, "{w:?}");
        }
        // The CIE tables peak where they should: ȳ(555) ≈ 1.
        assert!((cie_xyz(555.0)[1] - 1.0).abs() < 1e-3);
    }

    #[test]
    fn spectra_interpolate_and_validate() {
        let s = Spectrum::from_interleaved(&[400.0, 1.0, 500.0, 3.0]).unwrap();
        assert_eq!(s.eval(450.0), 2.0);
        assert_eq!(s.eval(300.0), 1.0);
        assert_eq!(s.eval(900.0), 3.0);
        assert!(Spectrum::from_interleaved(&[500.0, 1.0, 400.0, 2.0]).is_err());
        assert!(Spectrum::from_interleaved(&[500.0]).is_err());
        let spd = parse_spd("# gold\n400 1.5\n500 2.5 # note\n").unwrap();
        assert_eq!(spd.to_interleaved(), vec![400.0, 1.5, 500.0, 2.5]);
        assert!(parse_spd("400 1\n500 x").unwrap_err().contains("line 2"));
        assert!(parse_spd("400 1 500").unwrap_err().contains("odd"));
        for n in NAMED_SPECTRA {
            assert!(named(n).is_some(), "{n}");
        }
        assert!(named("metal-Xx-eta").is_none());
        // BK7 at 587.6 nm (the d line) is 1.5168.
        let bk7 = named("glass-BK7").unwrap();
        assert!((bk7.eval(587.6) - 1.5168).abs() < 5e-4);
        assert!((representative_eta(&bk7) - 1.518).abs() < 2e-3);
    }

    #[test]
    fn white_balance_maps_its_white_to_d65() {
        // 6504 K daylight is D65 itself: the identity, nearly.
        let m = white_balance_srgb(6504.0);
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((m[i][j] - want).abs() < 0.01, "{m:?}");
            }
        }
        // A 3000 K white becomes neutral after balancing for 3000 K.
        let w = emission_to_rgb_photometric(&blackbody(3000.0 * 1.4388 / 1.4380));
        let m = white_balance_srgb(3000.0);
        let v = [w.r as f64, w.g as f64, w.b as f64];
        let o: Vec<f64> = (0..3)
            .map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
            .collect();
        assert!(
            (o[0] - o[2]).abs() < 0.01 * o[1] && (o[0] - o[1]).abs() < 0.01 * o[1],
            "{o:?}"
        );
    }

    #[test]
    fn parameter_conversions_by_version_of_meaning() {
        use crate::params::{ParamData, ParamSet};
        let ps = ParamSet::new().with("s", ParamData::Spectrum(vec![300.0, 0.5, 900.0, 0.5]));
        // pbrt-v3's FromSampled: equal-energy white in sRGB is pinkish.
        let v3 = ps.rgb("s", Rgb::BLACK).unwrap();
        assert!(
            (v3.r - 0.5 * 1.2048).abs() < 2e-3 && (v3.b - 0.5 * 0.9088).abs() < 2e-3,
            "{v3:?}"
        );
        // pbrt-v4's reflectance under D65: grey stays grey.
        let v4 = ps.rgb_reflectance("s", Rgb::BLACK).unwrap();
        assert!(
            (v4.r - 0.5).abs() < 2e-3 && (v4.b - 0.5).abs() < 2e-3,
            "{v4:?}"
        );
    }

    #[test]
    fn blackbody_photometric_colour() {
        // Luminance 1 whatever the temperature; 2700 K reddish, 10000 K bluish.
        let warm = emission_to_rgb_photometric(&blackbody(2700.0));
        assert!((warm.luminance() - 1.0).abs() < 1e-2, "{warm:?}");
        assert!(warm.r > warm.g && warm.g > warm.b);
        let cold = emission_to_rgb_photometric(&blackbody(10000.0));
        assert!(cold.b > cold.r);
    }

    #[test]
    fn conductor_fits_reproduce_the_spectral_colour() {
        for m in ["Ag", "Al", "Au", "Cu", "CuZn"] {
            let eta = named(&format!("metal-{m}-eta")).unwrap();
            let k = named(&format!("metal-{m}-k")).unwrap();
            let (e, kk, worst) = fit_conductor(&eta, &k, 1.0);
            assert!(worst < 0.01, "{m}: fit error {worst} ({e:?}, {kk:?})");
        }
        // Gold is yellow at normal incidence: red > green > blue.
        let curve = conductor_rgb_curve(
            &named("metal-Au-eta").unwrap(),
            &named("metal-Au-k").unwrap(),
            1.0,
        );
        let f0 = curve[31];
        assert!(f0[0] > f0[1] && f0[1] > f0[2], "{f0:?}");
    }
}

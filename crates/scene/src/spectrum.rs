//! RGB radiance and reflectance, the renderer's spectral representation
//! (as pbrt's `RGBSpectrum`).

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Sub};

/// A linear RGB triple (radiance, reflectance or throughput).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rgb {
    /// Red.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
}

impl Rgb {
    /// Black.
    pub const BLACK: Rgb = Rgb {
        r: 0.0,
        g: 0.0,
        b: 0.0,
    };
    /// White (1, 1, 1).
    pub const WHITE: Rgb = Rgb {
        r: 1.0,
        g: 1.0,
        b: 1.0,
    };

    /// From components.
    #[inline]
    pub const fn new(r: f32, g: f32, b: f32) -> Self {
        Rgb { r, g, b }
    }

    /// All three components equal to `v`.
    #[inline]
    pub const fn splat(v: f32) -> Self {
        Rgb { r: v, g: v, b: v }
    }

    /// True if every component is zero.
    #[inline]
    pub fn is_black(self) -> bool {
        self.r == 0.0 && self.g == 0.0 && self.b == 0.0
    }

    /// True if every component is finite (no NaN or infinity).
    #[inline]
    pub fn is_finite(self) -> bool {
        self.r.is_finite() && self.g.is_finite() && self.b.is_finite()
    }

    /// Luminance with the Rec. 709 / sRGB weights (as pbrt's `y()`).
    #[inline]
    pub fn luminance(self) -> f32 {
        0.212671 * self.r + 0.715160 * self.g + 0.072169 * self.b
    }

    /// Largest component.
    #[inline]
    pub fn max_component(self) -> f32 {
        self.r.max(self.g).max(self.b)
    }

    /// Average of the three components.
    #[inline]
    pub fn average(self) -> f32 {
        (self.r + self.g + self.b) / 3.0
    }

    /// Applies `f` to each component.
    #[inline]
    pub fn map(self, f: impl Fn(f32) -> f32) -> Self {
        Rgb::new(f(self.r), f(self.g), f(self.b))
    }

    /// Component `i` (0 = r, 1 = g, 2 = b).
    #[inline]
    pub fn component(self, i: usize) -> f32 {
        [self.r, self.g, self.b][i]
    }
}

impl From<[f32; 3]> for Rgb {
    fn from(v: [f32; 3]) -> Self {
        Rgb::new(v[0], v[1], v[2])
    }
}

impl Add for Rgb {
    type Output = Rgb;
    #[inline]
    fn add(self, o: Rgb) -> Rgb {
        Rgb::new(self.r + o.r, self.g + o.g, self.b + o.b)
    }
}
impl AddAssign for Rgb {
    #[inline]
    fn add_assign(&mut self, o: Rgb) {
        *self = *self + o;
    }
}
impl Sub for Rgb {
    type Output = Rgb;
    #[inline]
    fn sub(self, o: Rgb) -> Rgb {
        Rgb::new(self.r - o.r, self.g - o.g, self.b - o.b)
    }
}
impl Mul for Rgb {
    type Output = Rgb;
    #[inline]
    fn mul(self, o: Rgb) -> Rgb {
        Rgb::new(self.r * o.r, self.g * o.g, self.b * o.b)
    }
}
impl MulAssign for Rgb {
    #[inline]
    fn mul_assign(&mut self, o: Rgb) {
        *self = *self * o;
    }
}
impl Mul<f32> for Rgb {
    type Output = Rgb;
    #[inline]
    fn mul(self, s: f32) -> Rgb {
        Rgb::new(self.r * s, self.g * s, self.b * s)
    }
}
impl Mul<Rgb> for f32 {
    type Output = Rgb;
    #[inline]
    fn mul(self, c: Rgb) -> Rgb {
        c * self
    }
}
impl MulAssign<f32> for Rgb {
    #[inline]
    fn mul_assign(&mut self, s: f32) {
        *self = *self * s;
    }
}
impl Div<f32> for Rgb {
    type Output = Rgb;
    #[inline]
    fn div(self, s: f32) -> Rgb {
        self * (1.0 / s)
    }
}
impl Div for Rgb {
    type Output = Rgb;
    /// Component-wise division; 0/0 gives 0.
    #[inline]
    fn div(self, o: Rgb) -> Rgb {
        let d = |a: f32, b: f32| if b == 0.0 { 0.0 } else { a / b };
        Rgb::new(d(self.r, o.r), d(self.g, o.g), d(self.b, o.b))
    }
}

/// Planck's law: spectral radiance of a black body at `lambda_nm`
/// nanometres and temperature `kelvin` (W·sr⁻¹·m⁻³).
pub fn planck(lambda_nm: f64, kelvin: f64) -> f64 {
    const C: f64 = 299_792_458.0;
    const H: f64 = 6.626_070_15e-34;
    const KB: f64 = 1.380_649e-23;
    let l = lambda_nm * 1e-9;
    2.0 * H * C * C / (l.powi(5) * ((H * C / (l * KB * kelvin)).exp() - 1.0))
}

/// Piecewise Gaussian used by the CIE 1931 fit of Wyman, Sloan and Shirley,
/// "Simple Analytic Approximations to the CIE XYZ Color Matching Functions"
/// (JCGT 2(2), 2013).
fn lobe(x: f64, mu: f64, s1: f64, s2: f64) -> f64 {
    let t = (x - mu) / if x < mu { s1 } else { s2 };
    (-0.5 * t * t).exp()
}

/// CIE 1931 colour-matching functions (x̄, ȳ, z̄) at `lambda_nm`, by the
/// multi-lobe fit of Wyman, Sloan and Shirley (2013).
pub fn cie_xyz_fit(lambda_nm: f64) -> [f64; 3] {
    let l = lambda_nm;
    let x = 1.056 * lobe(l, 599.8, 37.9, 31.0) + 0.362 * lobe(l, 442.0, 16.0, 26.7)
        - 0.065 * lobe(l, 501.1, 20.4, 26.2);
    let y = 0.821 * lobe(l, 568.8, 46.9, 40.5) + 0.286 * lobe(l, 530.9, 16.3, 31.1);
    let z = 1.217 * lobe(l, 437.0, 11.8, 36.0) + 0.681 * lobe(l, 459.0, 26.0, 13.8);
    [x, y, z]
}

/// CIE XYZ to linear sRGB (Rec. 709 primaries, D65 white).
pub fn xyz_to_linear_srgb(xyz: [f64; 3]) -> Rgb {
    let [x, y, z] = xyz;
    Rgb::new(
        (3.240479 * x - 1.537150 * y - 0.498535 * z) as f32,
        (-0.969256 * x + 1.875991 * y + 0.041556 * z) as f32,
        (0.055648 * x - 0.204043 * y + 1.057311 * z) as f32,
    )
}

/// Linear RGB of a black body at `kelvin`, its spectrum normalised to a
/// peak of 1 over 360–830 nm (pbrt-v3's normalised blackbody), integrated
/// against the CIE functions and divided by ∫ȳ.
pub fn blackbody_rgb(kelvin: f32) -> Rgb {
    let t = kelvin as f64;
    if t.is_nan() || t <= 0.0 {
        return Rgb::BLACK;
    }
    // Wien's displacement law gives the peak; clamp it to the range.
    let peak_nm = (2.897_771_955e-3 / t * 1e9).clamp(360.0, 830.0);
    let peak = planck(peak_nm, t);
    let mut xyz = [0.0f64; 3];
    let mut y_integral = 0.0;
    let mut l = 360.0;
    while l <= 830.0 {
        let s = planck(l, t) / peak;
        let cmf = cie_xyz_fit(l);
        for i in 0..3 {
            xyz[i] += s * cmf[i];
        }
        y_integral += cmf[1];
        l += 1.0;
    }
    for v in &mut xyz {
        *v /= y_integral;
    }
    xyz_to_linear_srgb(xyz).map(|c| c.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn luminance_of_white_is_one() {
        assert!((Rgb::WHITE.luminance() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn d65_like_blackbody_is_near_white() {
        // A 6500 K black body is close to the D65 white point: its RGB
        // components lie within 15% of each other.
        let c = blackbody_rgb(6500.0);
        assert!(c.max_component() / c.r.min(c.g).min(c.b) < 1.15, "{c:?}");
        // A 2700 K body is reddish, a 10000 K one bluish.
        let warm = blackbody_rgb(2700.0);
        assert!(warm.r > warm.b);
        let cold = blackbody_rgb(10000.0);
        assert!(cold.b > cold.r);
    }
}

//! The Trowbridge–Reitz (GGX) microfacet distribution as pbrt-v4 uses it:
//! Smith masking, and sampling of the normals visible from a direction
//! (Heitz 2018, "Sampling the GGX Distribution of Visible Normals").

use std::f32::consts::PI;

use glam::Vec3;

/// pbrt-v4's roughness-to-α map (`remaproughness` true): α = √roughness.
pub fn roughness_to_alpha_v4(roughness: f32) -> f32 {
    roughness.max(0.0).sqrt()
}

/// Anisotropic Trowbridge–Reitz with (αx, αy) around +z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrowbridgeReitz {
    /// α along x.
    pub ax: f32,
    /// α along y.
    pub ay: f32,
}

#[inline]
fn tan2_theta(w: Vec3) -> f32 {
    (1.0 - w.z * w.z).max(0.0) / (w.z * w.z)
}

#[inline]
fn cos_sin_phi(w: Vec3) -> (f32, f32) {
    let s = (1.0 - w.z * w.z).max(0.0).sqrt();
    if s == 0.0 {
        (1.0, 0.0)
    } else {
        ((w.x / s).clamp(-1.0, 1.0), (w.y / s).clamp(-1.0, 1.0))
    }
}

impl TrowbridgeReitz {
    /// A distribution; below α = 10⁻³ on both axes it is a perfect mirror
    /// ([`TrowbridgeReitz::effectively_smooth`]); otherwise both α are at
    /// least 10⁻⁴.
    pub fn new(ax: f32, ay: f32) -> Self {
        let mut d = TrowbridgeReitz { ax, ay };
        if !d.effectively_smooth() {
            d.ax = d.ax.max(1e-4);
            d.ay = d.ay.max(1e-4);
        }
        d
    }

    /// True if the surface is to be treated as perfectly specular.
    #[inline]
    pub fn effectively_smooth(&self) -> bool {
        self.ax.max(self.ay) < 1e-3
    }

    /// D(wm): the density of microfacet normals per unit projected area.
    pub fn d(&self, wm: Vec3) -> f32 {
        let t2 = tan2_theta(wm);
        if !t2.is_finite() {
            return 0.0;
        }
        let c4 = (wm.z * wm.z) * (wm.z * wm.z);
        if c4 < 1e-16 {
            return 0.0;
        }
        let (c, s) = cos_sin_phi(wm);
        let e = t2 * ((c / self.ax) * (c / self.ax) + (s / self.ay) * (s / self.ay));
        1.0 / (PI * self.ax * self.ay * c4 * (1.0 + e) * (1.0 + e))
    }

    /// Smith's Λ(w).
    pub fn lambda(&self, w: Vec3) -> f32 {
        let t2 = tan2_theta(w);
        if !t2.is_finite() {
            return 0.0;
        }
        let (c, s) = cos_sin_phi(w);
        let a2 = (c * self.ax) * (c * self.ax) + (s * self.ay) * (s * self.ay);
        ((1.0 + a2 * t2).sqrt() - 1.0) / 2.0
    }

    /// Masking G1(w).
    pub fn g1(&self, w: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(w))
    }

    /// Height-correlated masking–shadowing G(wo, wi).
    pub fn g(&self, wo: Vec3, wi: Vec3) -> f32 {
        1.0 / (1.0 + self.lambda(wo) + self.lambda(wi))
    }

    /// The distribution of normals visible from `w`: G1(w)/|cos θ| D(wm) |w·wm|.
    pub fn d_visible(&self, w: Vec3, wm: Vec3) -> f32 {
        let c = w.z.abs();
        if c == 0.0 {
            return 0.0;
        }
        self.g1(w) / c * self.d(wm) * w.dot(wm).abs()
    }

    /// Density of [`TrowbridgeReitz::sample_wm`].
    pub fn pdf(&self, w: Vec3, wm: Vec3) -> f32 {
        self.d_visible(w, wm)
    }

    /// A microfacet normal visible from `w`, on the +z side.
    pub fn sample_wm(&self, w: Vec3, u: [f32; 2]) -> Vec3 {
        // To the hemisphere configuration.
        let mut wh = Vec3::new(self.ax * w.x, self.ay * w.y, w.z).normalize();
        if wh.z < 0.0 {
            wh = -wh;
        }
        let t1 = if wh.z < 0.99999 {
            Vec3::Z.cross(wh).normalize()
        } else {
            Vec3::X
        };
        let t2 = wh.cross(t1);
        // A uniform point on the disk (polar), warped to the visible half.
        let r = u[0].sqrt();
        let phi = 2.0 * PI * u[1];
        let (mut px, mut py) = (r * phi.cos(), r * phi.sin());
        let h = (1.0 - px * px).max(0.0).sqrt();
        let s = (1.0 + wh.z) / 2.0;
        py = (1.0 - s) * h + s * py;
        let pz = (1.0 - px * px - py * py).max(0.0).sqrt();
        let nh = t1 * px + t2 * py + wh * pz;
        px = nh.x;
        py = nh.y;
        Vec3::new(self.ax * px, self.ay * py, nh.z.max(1e-6)).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ D(wm) cos θm dωm = 1, and the visible-normal density integrates to 1.
    #[test]
    fn normalised_and_sampling_matches_density() {
        let d = TrowbridgeReitz::new(0.3, 0.15);
        let n = 400;
        let (mut proj, mut vis) = (0.0f64, 0.0f64);
        let w = Vec3::new(0.5, 0.2, 0.6).normalize();
        for i in 0..n {
            for j in 0..n {
                // Uniform over the hemisphere in (cos θ, φ).
                let c = (i as f32 + 0.5) / n as f32;
                let phi = 2.0 * PI * (j as f32 + 0.5) / n as f32;
                let s = (1.0 - c * c).sqrt();
                let wm = Vec3::new(s * phi.cos(), s * phi.sin(), c);
                let dw = 2.0 * PI as f64 / (n * n) as f64;
                proj += (d.d(wm) * c) as f64 * dw;
                vis += d.pdf(w, wm) as f64 * dw;
            }
        }
        // (midpoint rule in cos θ; the peak at cos θ = 1 costs ~2 %)
        assert!((proj - 1.0).abs() < 0.03, "{proj}");
        // (pbrt-v4 weights by |w·wm|, so back-facing normals add a little)
        assert!((vis - 1.0).abs() < 0.03, "{vis}");
        // Samples are visible from w and on +z.
        let mut rng = nyquist_sampling::rng::Pcg32::new(1, 2);
        for _ in 0..1000 {
            let wm = d.sample_wm(w, [rng.uniform_f32(), rng.uniform_f32()]);
            assert!(wm.z > 0.0 && (wm.length() - 1.0).abs() < 1e-4);
        }
        assert!(TrowbridgeReitz::new(5e-4, 5e-4).effectively_smooth());
        assert_eq!(roughness_to_alpha_v4(0.0025), 0.05);
    }
}

//! Warps from the unit square to shapes' domains, and frame helpers.

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use glam::Vec3;

/// Shirley–Chiu concentric map of the unit square onto the unit disk
/// (area-preserving, low distortion).
#[inline]
pub fn concentric_sample_disk(u: [f32; 2]) -> [f32; 2] {
    let ox = 2.0 * u[0] - 1.0;
    let oy = 2.0 * u[1] - 1.0;
    if ox == 0.0 && oy == 0.0 {
        return [0.0, 0.0];
    }
    let (r, theta) = if ox.abs() > oy.abs() {
        (ox, FRAC_PI_4 * (oy / ox))
    } else {
        (oy, FRAC_PI_2 - FRAC_PI_4 * (ox / oy))
    };
    [r * theta.cos(), r * theta.sin()]
}

/// Uniform direction on the unit sphere.
#[inline]
pub fn uniform_sample_sphere(u: [f32; 2]) -> Vec3 {
    let z = 1.0 - 2.0 * u[0];
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u[1];
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Solid-angle density of uniform sampling of a cone of directions with
/// half-angle cosine `cos_theta_max`.
#[inline]
pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_theta_max))
}

/// Uniform barycentric coordinates `(b0, b1)` over a triangle.
#[inline]
pub fn uniform_sample_triangle(u: [f32; 2]) -> [f32; 2] {
    let su0 = u[0].sqrt();
    [1.0 - su0, u[1] * su0]
}

/// Two unit vectors that make an orthonormal frame with the unit vector `v`
/// (the branch-free construction of Duff et al. 2017).
#[inline]
pub fn coordinate_system(v: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(v.z);
    let a = -1.0 / (sign + v.z);
    let b = v.x * v.y * a;
    (
        Vec3::new(1.0 + sign * v.x * v.x * a, sign * b, -sign * v.x),
        Vec3::new(b, sign + v.y * v.y * a, -v.y),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concentric_disk_stays_in_disk_and_hits_the_rim() {
        for i in 0..=16 {
            for j in 0..=16 {
                let d = concentric_sample_disk([i as f32 / 16.0, j as f32 / 16.0]);
                assert!(d[0] * d[0] + d[1] * d[1] <= 1.0 + 1e-6);
            }
        }
        let d = concentric_sample_disk([1.0, 0.5]);
        assert!((d[0] - 1.0).abs() < 1e-6 && d[1].abs() < 1e-6);
    }

    #[test]
    fn coordinate_system_is_orthonormal() {
        for v in [
            Vec3::X,
            Vec3::Y,
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(1.0, -2.0, 0.5).normalize(),
        ] {
            let (a, b) = coordinate_system(v);
            assert!(a.dot(v).abs() < 1e-6 && b.dot(v).abs() < 1e-6 && a.dot(b).abs() < 1e-6);
            assert!((a.length() - 1.0).abs() < 1e-6 && (b.length() - 1.0).abs() < 1e-6);
        }
    }
}

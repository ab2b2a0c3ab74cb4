//! Shared helpers for the integration tests: a small deterministic PRNG and
//! the location of the shared scene files.
#![allow(dead_code)]

use std::path::PathBuf;

use glam::Vec3;

/// PCG32 (O'Neill 2014), enough for reproducible test inputs.
pub struct Pcg(u64);

impl Pcg {
    pub fn new(seed: u64) -> Self {
        let mut p = Pcg(seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407));
        p.next_u32();
        p
    }
    pub fn next_u32(&mut self) -> u32 {
        let old = self.0;
        self.0 = old
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }
    /// Uniform in [0, 1).
    pub fn f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
    }
    pub fn u2(&mut self) -> [f32; 2] {
        [self.f32(), self.f32()]
    }
    pub fn range(&mut self, a: f32, b: f32) -> f32 {
        a + (b - a) * self.f32()
    }
    pub fn in_box(&mut self, lo: Vec3, hi: Vec3) -> Vec3 {
        Vec3::new(
            self.range(lo.x, hi.x),
            self.range(lo.y, hi.y),
            self.range(lo.z, hi.z),
        )
    }
    /// Uniform on the unit sphere.
    pub fn dir(&mut self) -> Vec3 {
        let z = 1.0 - 2.0 * self.f32();
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = 2.0 * std::f32::consts::PI * self.f32();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

/// The shared folder (scenes, references, data).
pub use nyquist_scene::shared_folder as shared;

pub fn scenes() -> PathBuf {
    shared().join("scenes")
}

/// A `Shape` directive of `kind` with `ps`, untransformed, no area light.
pub fn shape_desc(kind: &str, ps: nyquist_scene::ParamSet) -> nyquist_scene::scene_desc::ShapeDesc {
    nyquist_scene::scene_desc::ShapeDesc {
        desc: nyquist_scene::scene_desc::NamedDesc::new(kind).with_params(ps),
        object_to_world: nyquist_scene::Transform::IDENTITY,
        reverse_orientation: false,
        material: 0,
        area_light: None,
        medium_interface: None,
    }
}

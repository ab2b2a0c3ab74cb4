//! One tile of the render loop: its pixels' samples traced (by the lane
//! path tracer where it handles the scene, else one sample at a time) and
//! splatted into the tile's own film, as baseline or as AVX2 code.
//!
//! The workspace is built for the baseline x86-64 instruction set (SSE2),
//! so that one binary runs on every x86-64 machine. Where the CPU has AVX2
//! (and the render allows it), the tile loop enters each tile through a
//! function compiled for AVX2: what is inlined into it — the loop, the
//! lanes' four-wide arithmetic, the traversal inlined into the lanes — is
//! then encoded with VEX three-operand instructions, which spare the
//! register copies SSE's two-operand forms need (5–8 % fewer instructions
//! on the shipped scenes). Only the encoding changes: every floating-point
//! operation is the same IEEE operation (Rust never fuses a multiply and an
//! add unless told to), so the image is the same bytes either way (tested).

use std::sync::atomic::{AtomicBool, Ordering};

use nyquist_sampling::Sampler;
use nyquist_sampling::random::RandomSampler;
use nyquist_scene::{Camera, Rgb, SceneCamera};

use crate::film::{Film, FilmTile, PixelBounds};
use crate::integrators::{Integrator, LANES, LaneSamplers, LaneSampling, LaneTracer, RayCounts};
use crate::scene::Scene;

/// What one tile gives: its film and counts.
pub(crate) struct TileOut<'f> {
    pub film: FilmTile<'f>,
    pub rays: RayCounts,
    pub samples: u64,
    pub discarded: u64,
}

/// True if the tile loop can run AVX2 code on this machine.
pub fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    false
}

/// Everything a tile reads, shared by all tiles of a render.
pub(crate) struct TileLoop<'a, 'f> {
    pub scene: &'a Scene,
    pub integrator: &'a dyn Integrator,
    pub prototype: &'a dyn Sampler,
    pub camera: &'a SceneCamera,
    pub film: &'a Film<'f>,
    /// The lane path tracer, where it handles the scene.
    pub lanes: Option<&'a LaneTracer<'a>>,
    /// Camera rays carry differentials (for filtering textures), scaled by
    /// `diff_scale`.
    pub differentials: bool,
    pub diff_scale: f32,
    /// The film's clamps of a sample's luminance and largest component.
    pub max_lum: f32,
    pub max_comp: f32,
    pub cancel: Option<&'a AtomicBool>,
    pub progress: &'a indicatif::ProgressBar,
    /// Enter tiles as AVX2 code (only if [`avx2_available`]).
    pub avx2: bool,
}

impl<'f> TileLoop<'_, 'f> {
    /// Renders `tile`; `None` if the render was cancelled.
    pub fn run(&self, tile: &PixelBounds) -> Option<TileOut<'f>> {
        if self.avx2 {
            // SAFETY: `avx2` is set only where `avx2_available()` said the
            // CPU has AVX2, all that `tile_avx2`'s target feature requires.
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            return unsafe { self.tile_avx2(tile) };
        }
        self.tile(tile)
    }

    /// [`TileLoop::tile`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn tile_avx2(&self, tile: &PixelBounds) -> Option<TileOut<'f>> {
        self.tile(tile)
    }

    fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }

    /// A tile's film and counts, empty.
    fn tile_out(&self, tile: &PixelBounds) -> TileOut<'f> {
        TileOut {
            film: self.film.tile(*tile),
            rays: RayCounts::default(),
            samples: 0,
            discarded: 0,
        }
    }

    /// A sample's radiance clamped and splatted (discarded and counted if
    /// not finite).
    #[inline(always)]
    fn splat(&self, out: &mut TileOut<'_>, p_film: [f32; 2], mut l: Rgb) {
        if !l.is_finite() {
            out.discarded += 1;
            return;
        }
        if self.max_lum.is_finite() {
            let y = l.luminance();
            if y > self.max_lum {
                l *= self.max_lum / y;
            }
        }
        if self.max_comp.is_finite() {
            let m = l.max_component();
            if m > self.max_comp {
                l *= self.max_comp / m;
            }
        }
        out.film.add_sample(p_film, l);
    }

    #[inline(always)]
    fn tile(&self, tile: &PixelBounds) -> Option<TileOut<'f>> {
        if self.cancelled() {
            return None;
        }
        let out = match self.lanes {
            Some(lanes) => self.tile_lanes(tile, lanes)?,
            None => self.tile_scalar(tile)?,
        };
        self.progress.inc(1);
        Some(out)
    }

    /// The tile by the lane path tracer.
    #[inline(always)]
    fn tile_lanes(&self, tile: &PixelBounds, lanes: &LaneTracer<'_>) -> Option<TileOut<'f>> {
        // A sampler with per-pixel tables is shared by the lanes (the
        // tables built once per pixel); others are copied per lane, the
        // random sampler as its concrete type (its draws inline).
        let mut shared: Box<dyn Sampler>;
        let mut copies: [Box<dyn Sampler>; LANES];
        let mut random: [RandomSampler; LANES];
        let mut samplers = match (LaneSampling::of(self.prototype), self.prototype.as_random()) {
            (Some(LaneSampling::Random), Some(r)) => {
                random = std::array::from_fn(|_| r.clone());
                LaneSamplers::Random(&mut random)
            }
            (Some(LaneSampling::Shared), _) => {
                shared = self.prototype.clone_box();
                LaneSamplers::shared(shared.as_mut())
            }
            _ => {
                copies = std::array::from_fn(|_| self.prototype.clone_box());
                LaneSamplers::Copies(&mut copies)
            }
        };
        let mut out = self.tile_out(tile);
        // A pixel's samples (film position, radiance if a camera ray),
        // splatted in sample order once the pixel is done.
        let mut results: Vec<([f32; 2], Option<Rgb>)> = Vec::new();
        for py in tile.min[1]..tile.max[1] {
            if self.cancelled() {
                return None;
            }
            for px in tile.min[0]..tile.max[0] {
                samplers.start_pixel([px, py]);
                let n = samplers.pixel_sample_count();
                results.resize(n as usize, ([0.0; 2], None));
                lanes.pixel(
                    n,
                    &mut samplers,
                    |cs| {
                        let p_film = [px as f32 + cs.film[0], py as f32 + cs.film[1]];
                        (
                            p_film,
                            self.camera.generate_ray_only(p_film, cs.lens, cs.time),
                        )
                    },
                    &mut out.rays,
                    &mut results,
                );
                out.samples += n as u64;
                for &(p_film, l) in &results[..n as usize] {
                    if let Some(l) = l {
                        self.splat(&mut out, p_film, l);
                    }
                }
            }
        }
        Some(out)
    }

    /// The tile one sample at a time.
    #[inline(always)]
    fn tile_scalar(&self, tile: &PixelBounds) -> Option<TileOut<'f>> {
        let mut sampler = self.prototype.clone_box();
        let mut out = self.tile_out(tile);
        for py in tile.min[1]..tile.max[1] {
            if self.cancelled() {
                return None;
            }
            for px in tile.min[0]..tile.max[0] {
                sampler.start_pixel([px, py]);
                // A best-candidate pixel receives the samples of the tiled
                // pattern that fall into it: spp on average, not exactly.
                for i in 0..sampler.pixel_sample_count() {
                    sampler.start_sample(i);
                    let cs = sampler.camera_sample();
                    let p_film = [px as f32 + cs.film[0], py as f32 + cs.film[1]];
                    out.samples += 1;
                    let (ray, rd) = if self.differentials {
                        let Some((ray, rd)) = self.camera.generate_ray(p_film, cs.lens, cs.time)
                        else {
                            continue;
                        };
                        (ray, Some(rd.scaled(&ray, self.diff_scale)))
                    } else {
                        let Some(ray) = self.camera.generate_ray_only(p_film, cs.lens, cs.time)
                        else {
                            continue;
                        };
                        (ray, None)
                    };
                    out.rays.camera += 1;
                    let l = self.integrator.li(
                        &ray,
                        rd.as_ref(),
                        self.scene,
                        sampler.as_mut(),
                        &mut out.rays,
                    );
                    self.splat(&mut out, p_film, l);
                }
            }
        }
        Some(out)
    }
}

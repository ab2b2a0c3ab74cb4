//! The render loop: tiles in parallel, one sampler clone per tile, film
//! tiles merged in a fixed order.
//!
//! The sample pixels (the crop window grown by the filter radius) are cut
//! into square tiles (16×16 by default) numbered row by row. Each tile gets
//! its own clone of the prototype sampler and its own [`crate::film::FilmTile`]; the
//! sampler's values depend only on (seed, pixel, sample index), so a tile's
//! result does not depend on which thread renders it, and the tiles are
//! added to the film in tile order after all are done: the image is
//! bit-identical for any number of threads. A sample whose radiance has a
//! NaN or infinite component is discarded (not splatted) and counted. The
//! cancellation flag is checked before each tile (and each tile row); an
//! interrupted render returns the tiles finished so far, marked partial.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use nyquist_sampling::SamplerContext;
use nyquist_scene::create_camera;
use nyquist_scene::scene_desc::NamedDesc;
use rayon::prelude::*;

use crate::error::RenderError;
use crate::film::{Film, FilmLimits, PixelBounds, check_crop, check_resolution};
use crate::filter::create_filter;
use crate::image_io::Image;
use crate::integrators::{LaneSampling, RayCounts, create_integrator};
use crate::sampler_params::make_sampler;
use crate::scene::Scene;
use crate::tile_loop::{TileLoop, TileOut, avx2_available};

/// What to render, overriding the scene's own settings where given.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// Sampler (name and parameters) instead of the scene's.
    pub sampler: Option<NamedDesc>,
    /// Samples per pixel, replacing the sampler's own count by the sampling
    /// registry's rule ([`nyquist_sampling::set_spp`]: `pixelsamples`, or the
    /// most square `xsamples`×`ysamples` for `stratified` and `uniform`).
    pub spp: Option<u32>,
    /// Filter instead of the scene's.
    pub filter: Option<NamedDesc>,
    /// Integrator instead of the scene's.
    pub integrator: Option<NamedDesc>,
    /// Seed for every sampler's randomisation.
    pub seed: u64,
    /// Full film resolution instead of the scene's.
    pub resolution: Option<[u32; 2]>,
    /// Crop window `[x0, x1, y0, y1]` instead of the scene's.
    pub crop_window: Option<[f32; 4]>,
    /// Worker threads (`None`: rayon's global pool, one per core).
    pub threads: Option<usize>,
    /// Set to stop after the tiles in progress; the result is then partial.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Show a progress bar with ETA on stderr.
    pub progress: bool,
    /// Resolution limits checked before allocating the film.
    pub limits: FilmLimits,
    /// Tile edge in pixels.
    pub tile_size: u32,
    /// Use the lane path tracer ([`crate::integrators::LaneTracer`]) where it
    /// handles the scene (the default); false always takes the scalar loop.
    /// The image is the same either way.
    pub lanes: bool,
    /// Run the tile loop as AVX2 code where the CPU has it ([`crate::tile_loop`]:
    /// the default); false keeps the baseline code. The image is the same
    /// either way.
    pub avx2: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            sampler: None,
            spp: None,
            filter: None,
            integrator: None,
            seed: 0,
            resolution: None,
            crop_window: None,
            threads: None,
            cancel: None,
            progress: false,
            limits: FilmLimits::default(),
            tile_size: 16,
            lanes: true,
            avx2: true,
        }
    }
}

/// Figures of a finished (or interrupted) render.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Wall-clock time of the tile loop.
    pub time: Duration,
    /// Camera samples taken.
    pub samples: u64,
    /// Rays traced by kind.
    pub rays: RayCounts,
    /// Samples discarded for NaN or infinite radiance.
    pub discarded: u64,
    /// Tiles rendered.
    pub tiles_done: usize,
    /// Tiles in the image.
    pub tiles_total: usize,
    /// Threads used.
    pub threads: usize,
    /// True if the lane path tracer ([`crate::integrators::LaneTracer`])
    /// rendered the image, false for the scalar loop.
    pub lanes: bool,
    /// True if the tile loop ran as AVX2 code ([`crate::tile_loop`]).
    pub avx2: bool,
}

impl RenderStats {
    /// Rays (of all kinds) per second of wall-clock time.
    pub fn rays_per_second(&self) -> f64 {
        let s = self.time.as_secs_f64();
        if s > 0.0 {
            self.rays.total() as f64 / s
        } else {
            0.0
        }
    }

    /// A one-paragraph summary for the end of a render.
    pub fn summary(&self) -> String {
        format!(
            "{:.2} s on {} thread(s){}{}, {} samples, {} camera + {} secondary + {} shadow rays ({:.2} Mrays/s){}{}",
            self.time.as_secs_f64(),
            self.threads,
            if self.lanes { " in 4 lanes" } else { "" },
            if self.avx2 { " (AVX2)" } else { "" },
            self.samples,
            self.rays.camera,
            self.rays.secondary,
            self.rays.shadow,
            self.rays_per_second() / 1e6,
            if self.discarded > 0 {
                format!(
                    ", {} sample(s) with NaN/Inf radiance discarded",
                    self.discarded
                )
            } else {
                String::new()
            },
            if self.tiles_done < self.tiles_total {
                format!(
                    ", INTERRUPTED after {}/{} tiles",
                    self.tiles_done, self.tiles_total
                )
            } else {
                String::new()
            }
        )
    }
}

/// A rendered image with what produced it.
#[derive(Clone, Debug)]
pub struct RenderResult {
    /// The crop window's pixels (linear RGB).
    pub image: Image,
    /// Full film resolution.
    pub resolution: [u32; 2],
    /// The crop window in pixels.
    pub pixel_bounds: PixelBounds,
    /// True if the render was cancelled: the image holds only the tiles finished.
    pub partial: bool,
    /// Figures.
    pub stats: RenderStats,
    /// Name of the sampler used.
    pub sampler: String,
    /// Samples per pixel.
    pub spp: u32,
    /// Name of the filter used.
    pub filter: String,
    /// Name of the integrator used.
    pub integrator: String,
    /// The sampler dimensions of each array the integrator requested, in
    /// request order (for `directlighting`/`all`: light 1's position
    /// samples, light 1's BSDF samples, light 2's, …, then the next depth).
    pub array_dimensions: Vec<std::ops::Range<u32>>,
}

impl RenderResult {
    /// Where the image lies in the full film (the crop window in pixels),
    /// for [`crate::write_image_in`].
    pub fn window(&self) -> crate::ImageWindow {
        crate::ImageWindow {
            full: [self.resolution[0] as usize, self.resolution[1] as usize],
            origin: self.pixel_bounds.min,
        }
    }
}

/// Renders `scene` with `opts`.
pub fn render(scene: &Scene, opts: &RenderOptions) -> Result<RenderResult, RenderError> {
    let dirs = scene.directives();
    let film_loc = dirs
        .film
        .loc
        .clone()
        .or_else(|| dirs.film.params.loc.clone());
    let resolution = opts.resolution.unwrap_or(scene.film.resolution);
    check_resolution(resolution, &opts.limits).map_err(|e| RenderError::Limit {
        loc: film_loc.clone(),
        message: e.message,
        limit: e.limit,
    })?;
    let crop = opts.crop_window.unwrap_or(scene.film.crop_window);
    check_crop(crop).map_err(|m| RenderError::scene(film_loc.clone(), m))?;

    let filter_desc = opts.filter.as_ref().unwrap_or(&dirs.filter);
    let filter = create_filter(filter_desc)?;
    let camera = create_camera(&dirs.camera, resolution)?;
    let sampler_desc = opts.sampler.as_ref().unwrap_or(&dirs.sampler);
    if opts.spp == Some(0) {
        return Err(RenderError::scene(
            None,
            "samples per pixel must be at least 1",
        ));
    }
    let mut prototype = make_sampler(
        sampler_desc,
        opts.spp,
        SamplerContext {
            resolution,
            seed: opts.seed,
        },
    )?;
    let mut integrator = create_integrator(opts.integrator.as_ref().unwrap_or(&dirs.integrator))?;
    integrator.preprocess(scene, prototype.as_mut());
    let spp = prototype.samples_per_pixel();

    // The resolution is checked above; what remains is the crop window.
    let mut film = Film::new(resolution, crop, filter.as_ref(), &opts.limits)
        .map_err(|m| RenderError::scene(film_loc.clone(), m))?;
    let sb = film.sample_bounds();
    let ts = opts.tile_size.max(1) as i32;
    let mut tiles = Vec::new();
    let mut y = sb.min[1];
    while y < sb.max[1] {
        let mut x = sb.min[0];
        while x < sb.max[0] {
            tiles.push(PixelBounds {
                min: [x, y],
                max: [(x + ts).min(sb.max[0]), (y + ts).min(sb.max[1])],
            });
            x += ts;
        }
        y += ts;
    }

    let progress = if opts.progress {
        let pb = indicatif::ProgressBar::new(tiles.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} tiles, ETA {eta}",
        ) {
            pb.set_style(style);
        }
        pb
    } else {
        indicatif::ProgressBar::hidden()
    };

    // Without filtering textures the camera rays' differentials are not needed.
    let differentials = scene.uses_differentials();
    // The lane path tracer where it handles the scene (`integrators::lanes`).
    let lane_tracer = integrator
        .as_path()
        .filter(|_| opts.lanes && !differentials && LaneSampling::of(prototype.as_ref()).is_some())
        .and_then(|p| p.lane_tracer(scene));
    let avx2 = opts.avx2 && avx2_available();
    let tile_loop = TileLoop {
        scene,
        integrator: integrator.as_ref(),
        prototype: prototype.as_ref(),
        camera: &camera,
        film: &film,
        lanes: lane_tracer.as_ref(),
        differentials,
        diff_scale: (1.0 / (spp as f32).sqrt()).max(0.125),
        max_lum: scene.film.max_sample_luminance,
        max_comp: scene.film.max_component_value,
        cancel: opts.cancel.as_deref(),
        progress: &progress,
        avx2,
    };
    let render_tile = |tile: &PixelBounds| tile_loop.run(tile);
    let start = Instant::now();
    let (results, threads): (Vec<Option<TileOut<'_>>>, usize) = match opts.threads {
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .build()
                .map_err(|e| RenderError::scene(None, format!("cannot start {n} threads: {e}")))?;
            (
                pool.install(|| tiles.par_iter().map(render_tile).collect()),
                n.max(1),
            )
        }
        None => (
            tiles.par_iter().map(render_tile).collect(),
            rayon::current_num_threads(),
        ),
    };
    let time = start.elapsed();
    progress.finish_and_clear();

    let mut stats = RenderStats {
        time,
        tiles_total: tiles.len(),
        threads,
        lanes: tile_loop.lanes.is_some(),
        avx2,
        ..Default::default()
    };
    for r in results.iter().flatten() {
        film.merge_tile(&r.film);
        stats.rays.add(&r.rays);
        stats.samples += r.samples;
        stats.discarded += r.discarded;
        stats.tiles_done += 1;
    }
    let array_dimensions = integrator
        .requested_arrays()
        .into_iter()
        .map(|id| prototype.array_dimensions(id))
        .collect();
    let mut image = film.image(scene.film.scale);
    if scene.film.white_balance > 0.0 {
        let m = nyquist_scene::spectra::white_balance_srgb(scene.film.white_balance as f64);
        for p in image.pixels.iter_mut() {
            let v = [p[0] as f64, p[1] as f64, p[2] as f64];
            for (i, row) in m.iter().enumerate() {
                p[i] = (row[0] * v[0] + row[1] * v[1] + row[2] * v[2]).max(0.0) as f32;
            }
        }
    }
    Ok(RenderResult {
        image,
        resolution,
        pixel_bounds: film.pixel_bounds,
        partial: stats.tiles_done < stats.tiles_total,
        stats,
        sampler: prototype.name().to_string(),
        spp,
        filter: filter.name().to_string(),
        integrator: integrator.name().to_string(),
        array_dimensions,
    })
}

//! Surface integrators: radiance along a camera ray.
//!
//! | name | what |
//! |---|---|
//! | `directlighting` | emission + direct light at the first hit (MIS of light and BSDF samples, pbrt's `EstimateDirect`), perfect specular reflection and refraction followed to `maxdepth`; `strategy` `all` (every light, `nsamples` each, from sampler arrays) or `one` (one light chosen uniformly) |
//! | `whitted` | emission + one sample per light at each hit (no MIS), specular recursion to `maxdepth` |
//! | `path` | unidirectional path tracing with next-event estimation (one light chosen by `lightsamplestrategy`: `spatial` (pbrt-v3's default; nyquist's up to 64 lights, `power` above), `power` or `uniform`; MIS with a BSDF sample of its own (`mis` `pbrt-v3`) or with the continuation ray (`pbrt-v4`, pbrt-v4 files' default)), Russian roulette after 3 bounces (`roulette` `pbrt-v4`: after 1), `maxdepth` |
//! | `volpath` | pbrt-v4's default: `path` through homogeneous participating media (see [`volpath`](VolPathIntegrator)); `simplepath`/`simplevolpath` are read as it |
//!
//! ## Sample dimensions
//! The sampler's layout (see `nyquist_sampling::sampler`): dimensions 0–1
//! film position, 2 time, 3–4 lens, then the requested arrays in request
//! order, then `get_1d`/`get_2d` values in call order.
//!
//! `directlighting` with strategy `all` (and the default `samplelayout
//! "pbrt-v3"`) requests, before rendering, for
//! each depth `d = 0 … maxdepth−1` (while fewer than
//! [`MAX_REQUESTED_ARRAYS`] arrays and [`MAX_REQUESTED_VALUES`] values
//! have been requested) and for each light
//! `j` in scene order: a 2D array of `round_count(nsamples_j)` light-position
//! samples, then a 2D array of as many BSDF samples. So in the default
//! layout **the first light's position samples are dimensions 5 and 6 and
//! its BSDF samples dimensions 7 and 8**; light 2 uses 9–12, and so on.
//! (A sampler that gives every array element its own dimensions, such as
//! the n-dimensional Hammersley sampler, reports its own numbers through
//! `Sampler::array_dimensions`.) Depths beyond the requested arrays use
//! `get_2d` (light, then BSDF, per light sample).
//!
//! With `"string samplelayout" "pbrt-v1"` it requests, once, for each light
//! a 2D light array, a 2D BSDF array and a 1D BSDF-component array (pbrt-v1's
//! `DirectLighting::RequestSamples`) and reuses them at every depth, as
//! pbrt-v1 did: light 1 then uses dimensions 5–6, 7–8 and 9.
//!
//! ## Ray differentials
//! Camera rays carry differentials (scaled by `max(1/8, 1/√spp)` as in
//! pbrt-v3); `directlighting` and `whitted` carry them through perfect
//! specular reflection and refraction (see `specular_bounce`: the offset
//! rays are traced to the same surface and bounced there), so textures
//! seen in mirrors and through glass are filtered. `path` uses them at the
//! camera vertex only.
//!
//! `directlighting` with `one`, `whitted` and `path` request no arrays:
//! at each depth, `one`/`path` call `get_1d` (light choice), `get_2d`
//! (light position), `get_2d` (BSDF sample for MIS), then `path` calls
//! `get_2d` (the BSDF direction to continue) and, after 3 bounces, `get_1d`
//! (Russian roulette); `whitted` calls `get_2d` once per light. `path` with
//! `mis` `pbrt-v4` calls, per vertex, `get_1d` and `get_2d` (light choice and
//! position, when the BSDF has a non-specular lobe), `get_1d` and `get_2d`
//! (the BSDF sample) and `get_1d` (roulette), as pbrt-v4's path tracer.

mod direct_lighting;
mod lane_simd;
mod lanes;
mod path;
mod volpath;
mod whitted;

pub use direct_lighting::{DirectLighting, LightStrategy, SampleLayout};
pub use lanes::{LANES, LaneSamplers, LaneSampling, LaneTracer};
pub use path::{DirectMis, PathIntegrator, Roulette};
pub use volpath::VolPathIntegrator;
pub use whitted::Whitted;

use glam::Vec3;
use nyquist_sampling::Sampler;
use nyquist_scene::info::{BoolParam, ComponentInfo, FloatParam, IntParam, ParamDoc, StrParam};
use nyquist_scene::scene_desc::NamedDesc;
use nyquist_scene::{Ray, RayDifferential, Rgb, SurfaceInteraction};

use crate::bxdf::{Bsdf, flags};
use crate::error::RenderError;
use crate::lights::{Light, LightSampler, LightStrategyKind, Visibility};
use crate::scene::Scene;

/// Most sample arrays `directlighting` requests (deeper bounces then use
/// `get_2d`), so that scenes with many light-emitting triangles stay bounded.
pub const MAX_REQUESTED_ARRAYS: usize = 512;

/// Most array values (summed over the arrays of one sample) `directlighting`
/// requests: a sampler stores them per sample (some per pixel), so huge
/// `nsamples` counts fall back to `get_2d` instead of allocating.
pub const MAX_REQUESTED_VALUES: usize = 1 << 16;

/// Rays traced, counted per kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Camera rays.
    pub camera: u64,
    /// Other nearest-hit rays (bounces, MIS BSDF rays).
    pub secondary: u64,
    /// Shadow (any-hit) rays.
    pub shadow: u64,
}

impl RayCounts {
    /// Sum of counts.
    pub fn add(&mut self, o: &RayCounts) {
        self.camera += o.camera;
        self.secondary += o.secondary;
        self.shadow += o.shadow;
    }
    /// All rays.
    pub fn total(&self) -> u64 {
        self.camera + self.secondary + self.shadow
    }
}

/// Computes radiance along camera rays.
pub trait Integrator: Send + Sync + std::fmt::Debug {
    /// Registry name.
    fn name(&self) -> &'static str;
    /// Requests sample arrays from the prototype sampler (before it is cloned per tile).
    fn preprocess(&mut self, scene: &Scene, sampler: &mut dyn Sampler);
    /// The arrays requested in [`Integrator::preprocess`], in request order.
    fn requested_arrays(&self) -> Vec<nyquist_sampling::ArrayId> {
        Vec::new()
    }
    /// Radiance arriving along `ray` (the camera ray, whose differentials are `rd`).
    fn li(
        &self,
        ray: &Ray,
        rd: Option<&RayDifferential>,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> Rgb;
    /// The path tracer that renders scenes without participating media for
    /// this integrator, if there is one: `path` itself, `volpath`'s own (the
    /// render loop asks it whether its lane tracer, which takes no media,
    /// handles the scene).
    fn as_path(&self) -> Option<&PathIntegrator> {
        None
    }
}

const MAXDEPTH: IntParam = IntParam::new("maxdepth", 5, "specular bounces");
const PATH_MAXDEPTH: IntParam = MAXDEPTH.with_doc("path length");
const STRATEGY: StrParam = StrParam::new(
    "strategy",
    "all",
    "all (every light, nsamples each, sampler arrays) or one",
);
const SAMPLELAYOUT: StrParam = StrParam::new(
    "samplelayout",
    "pbrt-v3",
    "nyquist: pbrt-v3 (per depth, per light: 2D light + 2D BSDF arrays) or pbrt-v1 (once, per light: 2D light, 2D BSDF, 1D component; reused at every depth)",
);
const RRTHRESHOLD: FloatParam = FloatParam::new(
    "rrthreshold",
    1.0,
    "roulette when the throughput's max component is below this",
);
const MIS: StrParam = StrParam::new(
    "mis",
    "pbrt-v3",
    "nyquist: how light and BSDF samples share direct light: pbrt-v3 (each light sample has a BSDF sample of its own) or pbrt-v4 (the continuation ray is the BSDF sample, as in pbrt-v4 and Mitsuba 3); pbrt-v4 files default to pbrt-v4; with participating media volpath pairs as pbrt-v3",
);
const ROULETTE: StrParam = StrParam::new(
    "roulette",
    "pbrt-v3",
    "nyquist: Russian roulette as pbrt-v3 (after 3 bounces, below rrthreshold, ending with probability at least 0.05) or pbrt-v4 (after 1 bounce, below 1); pbrt-v4 files default to pbrt-v4",
);
const LIGHTSAMPLER: ParamDoc = ParamDoc::optional(
    "lightsampler",
    "string",
    "pbrt-v4's name of the light choice, read as lightsamplestrategy (bvh as spatial)",
);
const REGULARIZE: BoolParam = BoolParam::new("regularize", false, "pbrt-v4: accepted, no effect");
const SAMPLELIGHTS: BoolParam = BoolParam::new(
    "samplelights",
    true,
    "pbrt-v4 simplepath: accepted, lights are always sampled",
);
const SAMPLEBSDF: BoolParam = BoolParam::new(
    "samplebsdf",
    true,
    "pbrt-v4 simplepath: accepted, the BSDF is always sampled",
);
const LIGHTSAMPLESTRATEGY: ParamDoc = ParamDoc::derived(
    "lightsamplestrategy",
    "string",
    "spatial up to 64 lights, power above",
    "how next-event estimation picks a light: spatial (pbrt-v3's default: per-voxel estimates of each light's contribution, built lazily; pbrt-v4's bvh reads as it), power (by power Φ) or uniform",
);
static INTEGRATOR_INFOS: &[ComponentInfo] = &[
    ComponentInfo {
        name: "directlighting",
        doc: "direct lighting with MIS, specular reflection/refraction to maxdepth (pbrt-v1's default)",
        params: &[MAXDEPTH.decl(), STRATEGY.decl(), SAMPLELAYOUT.decl()],
    },
    ComponentInfo {
        name: "whitted",
        doc: "Whitted ray tracing: one sample per light, specular recursion",
        params: &[MAXDEPTH.decl()],
    },
    ComponentInfo {
        name: "path",
        doc: "path tracing with next-event estimation, MIS and Russian roulette after 3 bounces (pbrt-v3's default)",
        params: &[
            PATH_MAXDEPTH.decl(),
            RRTHRESHOLD.decl(),
            LIGHTSAMPLESTRATEGY,
            LIGHTSAMPLER,
            REGULARIZE.decl(),
            MIS.decl(),
            ROULETTE.decl(),
        ],
    },
    ComponentInfo {
        name: "volpath",
        doc: "pbrt-v4's default: path tracing through homogeneous participating media (also simplepath, simplevolpath)",
        params: &[
            PATH_MAXDEPTH.decl(),
            LIGHTSAMPLER,
            REGULARIZE.decl(),
            SAMPLELIGHTS.decl(),
            SAMPLEBSDF.decl(),
            MIS.decl(),
            ROULETTE.decl(),
        ],
    },
];

/// The integrators nyquist knows, with their parameters.
pub fn integrator_infos() -> &'static [ComponentInfo] {
    INTEGRATOR_INFOS
}

/// The light strategy asked for by `lightsamplestrategy` (pbrt-v3) or
/// `lightsampler` (pbrt-v4; the first wins if both are given), if any.
fn light_strategy(
    p: &nyquist_scene::params::ParamSet,
) -> Result<Option<LightStrategyKind>, RenderError> {
    let (param, name) = if p.contains(LIGHTSAMPLESTRATEGY.name) {
        p.mark_used(LIGHTSAMPLER.name);
        (
            LIGHTSAMPLESTRATEGY.name,
            p.string(LIGHTSAMPLESTRATEGY.name, "")?,
        )
    } else if p.contains(LIGHTSAMPLER.name) {
        (LIGHTSAMPLER.name, p.string(LIGHTSAMPLER.name, "bvh")?)
    } else {
        return Ok(None);
    };
    LightStrategyKind::from_name(&name)
        .map(Some)
        .ok_or_else(|| {
            RenderError::from(p.error_at(
                param,
                format!("unknown light sample strategy \"{name}\" (uniform, power, spatial, bvh)"),
            ))
        })
}

/// The `mis` and `roulette` choices of a path integrator (`rrthreshold`
/// belongs to pbrt-v3's roulette).
fn path_rules(
    p: &nyquist_scene::params::ParamSet,
    rr_threshold: f32,
) -> Result<(DirectMis, Roulette), RenderError> {
    let mis_name = MIS.read(p)?;
    let mis = DirectMis::from_name(&mis_name).ok_or_else(|| {
        RenderError::from(p.error_at(
            MIS.name,
            format!("unknown \"mis\" \"{mis_name}\" (pbrt-v3 or pbrt-v4)"),
        ))
    })?;
    let roulette = match ROULETTE.read(p)?.as_str() {
        "pbrt-v3" | "v3" => Roulette::PbrtV3 {
            threshold: rr_threshold,
        },
        "pbrt-v4" | "v4" => Roulette::PbrtV4,
        other => {
            return Err(p
                .error_at(
                    ROULETTE.name,
                    format!("unknown \"roulette\" \"{other}\" (pbrt-v3 or pbrt-v4)"),
                )
                .into());
        }
    };
    Ok((mis, roulette))
}

fn max_depth(desc: &NamedDesc, decl: &IntParam) -> Result<u32, RenderError> {
    let d = decl.read(&desc.params)?;
    if !(0..=10_000).contains(&d) {
        return Err(desc
            .params
            .error_at(
                decl.name,
                format!("\"maxdepth\" must be in 0..=10000, got {d}"),
            )
            .into());
    }
    Ok(d as u32)
}

/// Creates an integrator (`SurfaceIntegrator`/`Integrator`). Unknown names
/// and unknown parameters are errors located at the directive.
pub fn create_integrator(desc: &NamedDesc) -> Result<Box<dyn Integrator>, RenderError> {
    let p = &desc.params;
    let kind = desc.kind.as_str();
    let i: Box<dyn Integrator> = match kind {
        "directlighting" => {
            let strategy = match STRATEGY.read(p)?.as_str() {
                "all" => LightStrategy::All,
                "one" => LightStrategy::One,
                other => {
                    return Err(p
                        .error_at(
                            "strategy",
                            format!("unknown strategy \"{other}\" (all or one)"),
                        )
                        .into());
                }
            };
            let layout = match SAMPLELAYOUT.read(p)?.as_str() {
                "pbrt-v3" | "v3" => SampleLayout::PbrtV3,
                "pbrt-v1" | "v1" => SampleLayout::PbrtV1,
                other => {
                    return Err(p
                        .error_at(
                            "samplelayout",
                            format!("unknown sample layout \"{other}\" (pbrt-v3 or pbrt-v1)"),
                        )
                        .into());
                }
            };
            Box::new(DirectLighting::new(max_depth(desc, &MAXDEPTH)?, strategy).with_layout(layout))
        }
        "whitted" => Box::new(Whitted::new(max_depth(desc, &MAXDEPTH)?)),
        "path" => {
            let _ = REGULARIZE.read(p)?;
            let rr_threshold = RRTHRESHOLD.read(p)?;
            let (mis, roulette) = path_rules(p, rr_threshold)?;
            let mut path = PathIntegrator::new(max_depth(desc, &PATH_MAXDEPTH)?, rr_threshold)
                .with_mis(mis)
                .with_roulette(roulette);
            if let Some(strategy) = light_strategy(p)? {
                path = path.with_light_strategy(strategy);
            }
            Box::new(path)
        }
        "volpath" | "simplepath" | "simplevolpath" => {
            let _ = SAMPLELIGHTS.read(p)?;
            let _ = SAMPLEBSDF.read(p)?;
            let _ = REGULARIZE.read(p)?;
            let (mis, roulette) = path_rules(p, 1.0)?;
            let mut v = VolPathIntegrator::new(max_depth(desc, &PATH_MAXDEPTH)?)
                .with_path_rules(mis, roulette);
            if let Some(strategy) = light_strategy(p)? {
                v = v.with_light_strategy(strategy);
            }
            Box::new(v)
        }
        other => {
            return Err(RenderError::scene(
                desc.loc.clone().or_else(|| p.loc.clone()),
                nyquist_scene::info::unknown_component("integrator", other, integrator_infos()),
            ));
        }
    };
    let known: Vec<&str> = integrator_infos()
        .iter()
        .find(|x| x.name == kind)
        .map(|x| x.params.iter().map(|d| d.name).collect())
        .unwrap_or_default();
    // pbrt-v3's "pixelbounds" restricts rendering to a window: accepted, ignored.
    p.mark_used("pixelbounds");
    p.check_all_used(&format!("Integrator \"{kind}\""), &known)?;
    Ok(i)
}

/// The power heuristic with exponent 2 (Veach).
#[inline]
pub fn power_heuristic(nf: f32, f_pdf: f32, ng: f32, g_pdf: f32) -> f32 {
    let f = nf * f_pdf;
    let g = ng * g_pdf;
    if f.is_infinite() {
        return 1.0;
    }
    let d = f * f + g * g;
    if d == 0.0 { 0.0 } else { f * f / d }
}

/// True if the shadow ray for a light sample is unblocked.
#[inline]
pub(crate) fn unoccluded(
    si: &SurfaceInteraction,
    wi: Vec3,
    vis: &Visibility,
    scene: &Scene,
    counts: &mut RayCounts,
) -> bool {
    counts.shadow += 1;
    let ray = match *vis {
        Visibility::Point { p, p_error, n } => {
            if n == Vec3::ZERO {
                si.spawn_ray_to(p)
            } else {
                si.spawn_ray_to_surface(p, p_error, n)
            }
        }
        Visibility::Infinite => si.spawn_ray(wi),
    };
    !scene.intersect_p(&ray)
}

/// Direct light from light `light_index` at `si` by one light sample and
/// (for non-delta lights) one BSDF sample, combined by MIS (pbrt-v3's
/// `EstimateDirect`). Specular lobes are excluded.
#[allow(clippy::too_many_arguments)]
pub(crate) fn estimate_direct(
    si: &SurfaceInteraction,
    bsdf: &Bsdf,
    wo: Vec3,
    light_index: usize,
    light: &dyn Light,
    u_light: [f32; 2],
    u_scatter: [f32; 2],
    u_component: Option<f32>,
    scene: &Scene,
    counts: &mut RayCounts,
) -> Rgb {
    let bf = flags::ALL & !flags::SPECULAR;
    let ns = bsdf.shading_normal();
    let mut ld = Rgb::BLACK;
    if let Some(ls) = light.sample_li(si.p, u_light) {
        if ls.pdf > 0.0 && !ls.li.is_black() {
            let pair = bsdf.pair(wo, ls.wi);
            let f = bsdf.f_of(&pair, bf) * ls.wi.dot(ns).abs();
            if !f.is_black() && unoccluded(si, ls.wi, &ls.vis, scene, counts) {
                if light.is_delta() {
                    ld += f * ls.li / ls.pdf;
                } else {
                    let sp = bsdf.pdf_of(&pair, bf);
                    let w = power_heuristic(1.0, ls.pdf, 1.0, sp);
                    ld += f * ls.li * (w / ls.pdf);
                }
            }
        }
    }
    if !light.is_delta() {
        let bs = match u_component {
            Some(c) => bsdf.sample_f_component(wo, u_scatter, c, bf),
            None => bsdf.sample_f(wo, u_scatter, bf),
        };
        if let Some(bs) = bs {
            // A specular sample of a lobe that is not itself specular (pbrt-v4's
            // layered coat) is a delta the path's own bounce accounts for.
            if bs.sampled & flags::SPECULAR != 0 && bsdf.wants_uc() {
                return ld;
            }
            let f = bs.f * bs.wi.dot(ns).abs();
            if !f.is_black() && bs.pdf > 0.0 {
                let mut weight = 1.0;
                let ray = si.spawn_ray(bs.wi);
                if bs.sampled & flags::SPECULAR == 0 {
                    // From the offset origin, so the density's ray cannot hit the surface it starts on.
                    let lp = light.pdf_li(ray.o, bs.wi);
                    if lp == 0.0 {
                        return ld;
                    }
                    // A layered sample's density is only proportional: MIS uses the BSDF's.
                    let bp = if bs.proportional {
                        bsdf.pdf(wo, bs.wi, bf)
                    } else {
                        bs.pdf
                    };
                    weight = power_heuristic(1.0, bp, 1.0, lp);
                }
                counts.secondary += 1;
                let li = match scene.intersect(&ray) {
                    Some(hit) => {
                        if scene.area_light_index(&hit) == Some(light_index) {
                            light.l_emit(hit.n, -bs.wi)
                        } else {
                            Rgb::BLACK
                        }
                    }
                    None => light.le(bs.wi),
                };
                if !li.is_black() {
                    ld += f * li * (weight / bs.pdf);
                }
            }
        }
    }
    ld
}

/// One light chosen by `lights` with `get_1d`, then [`estimate_direct`]
/// with two `get_2d` values, divided by the light's probability.
pub(crate) fn sample_one_light(
    si: &SurfaceInteraction,
    bsdf: &Bsdf,
    wo: Vec3,
    scene: &Scene,
    lights: &LightSampler,
    sampler: &mut dyn Sampler,
    counts: &mut RayCounts,
) -> Rgb {
    if scene.lights.is_empty() {
        return Rgb::BLACK;
    }
    let u = sampler.get_1d();
    let ul = sampler.get_2d();
    let us = sampler.get_2d();
    let Some((i, inv_pmf)) = lights.sample(si.p, u) else {
        return Rgb::BLACK;
    };
    estimate_direct(
        si,
        bsdf,
        wo,
        i,
        scene.lights[i].as_ref(),
        ul,
        us,
        None,
        scene,
        counts,
    ) * inv_pmf
}

/// The continuation ray of a perfect specular bounce (reflection or
/// transmission, by `kind`), its throughput `f |cos| / pdf`, and, when the
/// incoming ray has differentials, the outgoing ones.
///
/// Differentials are carried through the bounce by intersecting the two
/// offset rays with the same surface and reflecting or refracting them
/// there with that point's own shading normal: a finite-difference form of
/// pbrt's ray-differential propagation that needs no normal derivatives
/// (curved mirrors and lenses widen the footprint as they should). Meshes
/// use the hit triangle's tangent plane and shading normal. If an offset
/// ray misses the surface, the bounce has no differentials (point sampling).
pub(crate) fn specular_bounce(
    si: &SurfaceInteraction,
    bsdf: &Bsdf,
    wo: Vec3,
    kind: u8,
    u: [f32; 2],
    rd: Option<&RayDifferential>,
    scene: &Scene,
) -> Option<(Ray, Rgb, Option<RayDifferential>)> {
    let bs = bsdf.sample_f(wo, u, kind | flags::SPECULAR)?;
    let ns = bsdf.shading_normal();
    let c = bs.wi.dot(ns).abs();
    if bs.pdf == 0.0 || bs.f.is_black() || c == 0.0 {
        return None;
    }
    let eta = bsdf.eta();
    let shape = scene.shapes.get(si.shape_id as usize);
    let bounce = |o: Vec3, d: Vec3| -> Option<(Vec3, Vec3)> {
        // The offset ray meets the same surface: a single shape (sphere,
        // disk, ...) is intersected directly, a mesh triangle by its tangent
        // plane with the hit's shading normal (no BVH traversal either way).
        let (p, n) = match shape? {
            nyquist_scene::BuiltShape::Single(s) => {
                // Start a little along the ray: the origin may lie on the previous surface.
                let o = o + d.normalize_or_zero() * (1e-4 * (1.0 + o.abs().max_element()));
                let hit = s.intersect(&Ray::new(o, d))?;
                (hit.p, hit.shading_n)
            }
            nyquist_scene::BuiltShape::Mesh(_) => {
                let den = si.n.dot(d);
                if den == 0.0 {
                    return None;
                }
                let t = si.n.dot(si.p - o) / den;
                if !(t.is_finite() && t > 0.0) {
                    return None;
                }
                (o + d * t, si.shading_n)
            }
        };
        let w = -d.normalize();
        let dir = if kind == flags::REFLECTION {
            crate::bxdf::reflect(w, n)
        } else {
            let eta = eta?;
            let (n, e) = if w.dot(n) > 0.0 {
                (n, 1.0 / eta)
            } else {
                (-n, eta)
            };
            crate::bxdf::refract(w, n, e)?
        };
        Some((p, dir))
    };
    let out_rd = rd.and_then(|rd| {
        let (rx_o, rx_d) = bounce(rd.rx_o, rd.rx_d)?;
        let (ry_o, ry_d) = bounce(rd.ry_o, rd.ry_d)?;
        Some(RayDifferential {
            rx_o,
            rx_d,
            ry_o,
            ry_d,
        })
    });
    Some((si.spawn_ray(bs.wi), bs.f * (c / bs.pdf), out_rd))
}

/// The radiance arriving by perfect specular reflection, then perfect
/// specular transmission, at `si`: for each lobe the BSDF has, one 2D sample
/// picks the direction and `trace` follows the ray one level deeper.
#[allow(clippy::too_many_arguments)]
pub(crate) fn specular_recursion(
    si: &SurfaceInteraction,
    bsdf: &Bsdf,
    wo: Vec3,
    rd: Option<&RayDifferential>,
    scene: &Scene,
    sampler: &mut dyn Sampler,
    counts: &mut RayCounts,
    mut trace: impl FnMut(&Ray, Option<&RayDifferential>, &mut dyn Sampler, &mut RayCounts) -> Rgb,
) -> Rgb {
    let mut l = Rgb::BLACK;
    for kind in [flags::REFLECTION, flags::TRANSMISSION] {
        if bsdf.num_components(kind | flags::SPECULAR) == 0 {
            continue;
        }
        let u = sampler.get_2d();
        if let Some((r, t, rd2)) = specular_bounce(si, bsdf, wo, kind, u, rd, scene) {
            counts.secondary += 1;
            l += t * trace(&r, rd2.as_ref(), sampler, counts);
        }
    }
    l
}

/// Radiance of infinite lights along an escaping ray.
pub(crate) fn escaped(scene: &Scene, d: Vec3) -> Rgb {
    let mut l = Rgb::BLACK;
    for &i in &scene.infinite_lights {
        l += scene.lights[i].le(d);
    }
    l
}

/// Limit on consecutive pass-through hits of `none` surfaces.
pub(crate) const MAX_PASS_THROUGH: u32 = 64;

/// Moves `ray` on through the hit `si` of a surface without a BSDF, in the
/// same direction, counting the pass in `passes` and the new ray in
/// `counts`; false (and `ray` unchanged) once this would be more than
/// [`MAX_PASS_THROUGH`] passes: the path ends there.
#[inline]
pub(crate) fn pass_through(
    si: &SurfaceInteraction,
    ray: &mut Ray,
    passes: &mut u32,
    counts: &mut RayCounts,
) -> bool {
    *passes += 1;
    if *passes > MAX_PASS_THROUGH {
        return false;
    }
    *ray = si.spawn_ray(ray.d);
    counts.secondary += 1;
    true
}

/// The first surface along `ray` that scatters light (has a BSDF), passing
/// through surfaces of material `none`. `Err` carries the radiance to return
/// instead: the infinite lights' when the ray escapes, black after more than
/// [`MAX_PASS_THROUGH`] pass-throughs.
#[inline]
pub(crate) fn first_scattering_hit(
    scene: &Scene,
    ray: &Ray,
    rd: Option<&RayDifferential>,
    counts: &mut RayCounts,
) -> Result<(nyquist_scene::SurfaceInteraction, crate::bxdf::Bsdf), Rgb> {
    let mut ray = *ray;
    let mut passes = 0;
    loop {
        let Some(si) = scene.intersect(&ray) else {
            return Err(escaped(scene, ray.d));
        };
        if let Some(b) = scene.bsdf(&si, rd) {
            return Ok((si, b));
        }
        if !pass_through(&si, &mut ray, &mut passes, counts) {
            return Err(Rgb::BLACK);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nyquist_scene::params::{ParamData, ParamSet};

    #[test]
    fn power_heuristic_values() {
        assert_eq!(power_heuristic(1.0, 1.0, 1.0, 1.0), 0.5);
        assert!((power_heuristic(1.0, 3.0, 1.0, 1.0) - 0.9).abs() < 1e-6);
        assert_eq!(power_heuristic(1.0, f32::INFINITY, 1.0, 1.0), 1.0);
        assert_eq!(power_heuristic(1.0, 0.0, 1.0, 0.0), 0.0);
    }

    #[test]
    fn integrator_parameters_are_checked() {
        let d = NamedDesc::new("directlighting")
            .with_params(ParamSet::new().with("strategy", ParamData::Str(vec!["some".into()])));
        assert!(
            create_integrator(&d)
                .unwrap_err()
                .to_string()
                .contains("unknown strategy")
        );
        let d = NamedDesc::new("path")
            .with_params(ParamSet::new().with("maxdepht", ParamData::Int(vec![3])));
        assert!(
            create_integrator(&d)
                .unwrap_err()
                .to_string()
                .contains("unknown parameter \"integer maxdepht\"")
        );
        for (name, value, message) in [
            (
                "mis",
                "pbrt-v5",
                "unknown \"mis\" \"pbrt-v5\" (pbrt-v3 or pbrt-v4)",
            ),
            (
                "roulette",
                "always",
                "unknown \"roulette\" \"always\" (pbrt-v3 or pbrt-v4)",
            ),
        ] {
            for kind in ["path", "volpath"] {
                let d = NamedDesc::new(kind)
                    .with_params(ParamSet::new().with(name, ParamData::Str(vec![value.into()])));
                let e = create_integrator(&d).unwrap_err().to_string();
                assert!(e.contains(message), "{kind}: {e}");
            }
        }
        assert!(
            create_integrator(&NamedDesc::new("bdpt"))
                .unwrap_err()
                .to_string()
                .contains("unknown integrator")
        );
        assert_eq!(
            create_integrator(&NamedDesc::new("whitted"))
                .unwrap()
                .name(),
            "whitted"
        );
    }
}

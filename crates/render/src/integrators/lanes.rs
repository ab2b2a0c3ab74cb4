//! The lane path tracer: [`PathIntegrator`]'s [`DirectMis::PbrtV4`] paths
//! of several camera samples of one pixel traced in lockstep "lanes".
//!
//! Each lane draws its own sample's values in the same order as the scalar
//! path tracer ([`PathIntegrator`]'s `li_pbrt_v4`) does for that sample
//! ([`LaneSamplers`]: a copy of the tile's sampler per lane, started on the
//! same pixel and its own sample index, or, for a sampler that builds
//! per-pixel tables, one sampler that the lanes hand round, each resuming
//! its own sample by cursor). Traversal, intersection, the light
//! choice, the sample of a light other than a mesh triangle, the shadow
//! rays' traversal and the roulette stay scalar per lane. A vertex on a
//! constant Lambertian material is shaded on the four lanes at once in
//! structure-of-arrays form (an `N`-lane vector per component,
//! [`super::lane_simd`]): the BSDF frame, the Lambertian lobe's value,
//! density and sample, a triangle light's area sample and density, the
//! power heuristic, the throughput, the shadow and continuation rays'
//! offset origins; each operation the same one, in the
//! same order, as the scalar code's. Any other vertex (an escaped ray,
//! another material) is the scalar path tracer's own
//! [`PathIntegrator::vertex_v4`] on that lane's state. So each lane's
//! radiance is bit-identical to the scalar result. A lane whose path ends
//! takes the pixel's next sample at once, and traces it to its first hit
//! before the step shades ([`LaneTracer::pixel`]: 97 % of the lanes shade
//! in each step on the open scenes, 67–70 % when a freed lane waited for the
//! next step); the render loop
//! splats a pixel's samples in sample order once all are done. Used by the
//! render loop for the scenes [`PathIntegrator::lane_tracer`] accepts.

use glam::Vec3;
use nyquist_sampling::random::RandomSampler;
use nyquist_sampling::{CameraSample, SampleCursor, Sampler};
use nyquist_scene::fp::gamma;
use nyquist_scene::interaction::{SHADOW_EPSILON, offset_ray_origin, step_away_each};
use nyquist_scene::warp::coordinate_system;
use nyquist_scene::{Ray, Rgb};

use super::RayCounts;
use super::lane_simd::{F, M};
use super::path::{
    DirectMis, PathIntegrator, PathV4, PrevVertex, add_escaped_v4, weighted_emission,
};
use crate::bxdf::cosine_sample_hemisphere;
use crate::lights::{LightSampler, Visibility};
use crate::scene::Scene;

/// Paths traced in lockstep by [`LaneTracer::pixel`].
pub const LANES: usize = 4;

/// `1/π` as the Lambertian lobe uses it.
const INV_PI: f32 = std::f32::consts::FRAC_1_PI;

/// Three components of `N` lanes in memory: what per-lane code writes
/// and reads ([`V3::w`] loads it into SIMD registers).
#[derive(Clone, Copy, Debug)]
struct V3<const N: usize> {
    x: [f32; N],
    y: [f32; N],
    z: [f32; N],
}

impl<const N: usize> V3<N> {
    const ZERO: Self = V3 {
        x: [0.0; N],
        y: [0.0; N],
        z: [0.0; N],
    };
    #[inline(always)]
    fn set(&mut self, k: usize, v: Vec3) {
        self.x[k] = v.x;
        self.y[k] = v.y;
        self.z[k] = v.z;
    }
    #[inline(always)]
    fn get(&self, k: usize) -> Vec3 {
        Vec3::new(self.x[k], self.y[k], self.z[k])
    }
    /// Lane `k` set to a colour (r, g, b as x, y, z).
    #[inline(always)]
    fn set_rgb(&mut self, k: usize, c: Rgb) {
        self.set(k, Vec3::new(c.r, c.g, c.b));
    }
    /// Lane `k` as a colour.
    #[inline(always)]
    fn get_rgb(&self, k: usize) -> Rgb {
        Rgb::new(self.x[k], self.y[k], self.z[k])
    }
    #[inline(always)]
    fn w(&self) -> W3<N> {
        W3 {
            x: F(self.x),
            y: F(self.y),
            z: F(self.z),
        }
    }
}

/// Three components of `N` lanes in SIMD registers.
#[derive(Clone, Copy, Debug)]
struct W3<const N: usize> {
    x: F<N>,
    y: F<N>,
    z: F<N>,
}

impl<const N: usize> W3<N> {
    const ZERO: Self = W3 {
        x: F::ZERO,
        y: F::ZERO,
        z: F::ZERO,
    };
    #[inline(always)]
    fn store(self) -> V3<N> {
        V3 {
            x: self.x.0,
            y: self.y.0,
            z: self.z.0,
        }
    }
    /// `(x·x' + y·y') + z·z'`: glam's order for `Vec3` and `Vec3A`.
    #[inline(always)]
    fn dot(self, o: Self) -> F<N> {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Component by component (a colour's product).
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        W3 {
            x: self.x * o.x,
            y: self.y * o.y,
            z: self.z * o.z,
        }
    }
    #[inline(always)]
    fn scale(self, s: F<N>) -> Self {
        W3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        W3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        W3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
    #[inline(always)]
    fn div(self, s: F<N>) -> Self {
        W3 {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
    #[inline(always)]
    fn neg(self) -> Self {
        W3 {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        W3 {
            x: self.x.abs(),
            y: self.y.abs(),
            z: self.z.abs(),
        }
    }
    /// glam's cross product: `x = a.y·b.z − a.z·b.y`, …
    #[inline(always)]
    fn cross(self, b: Self) -> Self {
        W3 {
            x: self.y * b.z - self.z * b.y,
            y: self.z * b.x - self.x * b.z,
            z: self.x * b.y - self.y * b.x,
        }
    }
    #[inline(always)]
    fn select(m: M<N>, a: Self, b: Self) -> Self {
        W3 {
            x: F::select(m, a.x, b.x),
            y: F::select(m, a.y, b.y),
            z: F::select(m, a.z, b.z),
        }
    }
    /// True where all three components are zero (`== Vec3::ZERO`, or a
    /// black colour).
    #[inline(always)]
    fn is_zero(self) -> M<N> {
        self.x.cmpeq(F::ZERO) & self.y.cmpeq(F::ZERO) & self.z.cmpeq(F::ZERO)
    }
}

/// `offset_ray_origin` of `N` lanes: `p` moved off its surface (normal
/// `n`, error bound `p_error`) to the side of `w`, then rounded away.
#[inline(always)]
fn offset_origin<const N: usize>(p: W3<N>, p_error: W3<N>, n: W3<N>, w: W3<N>) -> W3<N> {
    let d = n.abs().dot(p_error);
    let offset = n.scale(d);
    let offset = W3::select(w.dot(n).cmplt(F::ZERO), offset.neg(), offset);
    let po = p.add(offset);
    W3 {
        x: F(step_away_each(po.x.0, offset.x.0)),
        y: F(step_away_each(po.y.0, offset.y.0)),
        z: F(step_away_each(po.z.0, offset.z.0)),
    }
}

/// How the lanes take a sampler ([`LaneSamplers`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LaneSampling {
    /// A copy per lane of the independent random sampler, called as its
    /// concrete type.
    Random,
    /// A copy per lane: the sampler builds no per-pixel tables.
    Copies,
    /// One sampler shared by the lanes, by cursor: it builds per-pixel
    /// tables and can resume samples.
    Shared,
}

impl LaneSampling {
    /// How the lanes take `sampler`; `None` if they cannot (it builds
    /// per-pixel tables but gives no cursors: the one-sample loop renders).
    pub fn of(sampler: &dyn Sampler) -> Option<Self> {
        if sampler.as_random().is_some() {
            Some(LaneSampling::Random)
        } else if !sampler.builds_pixel_tables() {
            Some(LaneSampling::Copies)
        } else if sampler.sample_cursor().is_some() {
            Some(LaneSampling::Shared)
        } else {
            None
        }
    }
}

/// The lanes' samplers: a copy per lane (for samplers without per-pixel
/// tables: each copy starts the pixel cheaply; the random sampler's copies
/// by their concrete type, so that its draws inline), or one sampler
/// shared by all lanes, which builds the pixel's tables once and switches
/// between the lanes' samples with [`Sampler::sample_cursor`] and
/// [`Sampler::resume_sample`]. Either way each lane draws its own sample's
/// values in order.
pub enum LaneSamplers<'s, const N: usize> {
    /// One random sampler per lane.
    Random(&'s mut [RandomSampler; N]),
    /// One sampler per lane.
    Copies(&'s mut [Box<dyn Sampler>; N]),
    /// One sampler; `holds`: the lane whose sample it is at (`N`: none);
    /// `cursors`: where the other lanes' samples stand.
    Shared {
        /// The sampler.
        sampler: &'s mut dyn Sampler,
        /// Per lane, its sample's position when the lane last let go.
        cursors: [SampleCursor; N],
        /// The lane the sampler is positioned for (`N`: none).
        holds: usize,
    },
}

impl<'s, const N: usize> LaneSamplers<'s, N> {
    /// One sampler shared by the lanes (it must give cursors).
    pub fn shared(sampler: &'s mut dyn Sampler) -> Self {
        LaneSamplers::Shared {
            sampler,
            cursors: [SampleCursor::default(); N],
            holds: N,
        }
    }

    /// Every lane's sampler (one or all) begins `pixel`.
    pub fn start_pixel(&mut self, pixel: [i32; 2]) {
        match self {
            LaneSamplers::Random(c) => c.iter_mut().for_each(|s| s.start_pixel(pixel)),
            LaneSamplers::Copies(c) => c.iter_mut().for_each(|s| s.start_pixel(pixel)),
            LaneSamplers::Shared { sampler, holds, .. } => {
                sampler.start_pixel(pixel);
                *holds = N;
            }
        }
    }

    /// The samples the current pixel receives.
    pub fn pixel_sample_count(&self) -> u32 {
        match self {
            LaneSamplers::Random(c) => c[0].pixel_sample_count(),
            LaneSamplers::Copies(c) => c[0].pixel_sample_count(),
            LaneSamplers::Shared { sampler, .. } => sampler.pixel_sample_count(),
        }
    }

    /// Lane `k`'s sampler, at lane `k`'s sample.
    #[inline(always)]
    fn lane(&mut self, k: usize) -> &mut dyn Sampler {
        self.take(k, true)
    }

    /// Lane `k`'s sampler, to begin a new sample on.
    #[inline(always)]
    fn fresh(&mut self, k: usize) -> &mut dyn Sampler {
        self.take(k, false)
    }

    /// Lane `k`'s sampler. A shared one is handed over from the lane that
    /// holds it (whose sample's position is kept) and, if `resume`, put
    /// back at lane `k`'s sample.
    #[inline(always)]
    fn take(&mut self, k: usize, resume: bool) -> &mut dyn Sampler {
        match self {
            LaneSamplers::Random(c) => &mut c[k],
            LaneSamplers::Copies(c) => c[k].as_mut(),
            LaneSamplers::Shared {
                sampler,
                cursors,
                holds,
            } => {
                if *holds != k {
                    if *holds < N
                        && let Some(c) = sampler.sample_cursor()
                    {
                        cursors[*holds] = c;
                    }
                    if resume {
                        sampler.resume_sample(&cursors[k]);
                    }
                    *holds = k;
                }
                &mut **sampler
            }
        }
    }

    /// Lane `k` begins sample `index`: its camera sample.
    #[inline(always)]
    fn camera_sample(&mut self, k: usize, index: u32) -> CameraSample {
        match self {
            LaneSamplers::Random(c) => {
                c[k].start_sample(index);
                c[k].camera_sample()
            }
            _ => {
                let s = self.fresh(k);
                s.start_sample(index);
                s.camera_sample()
            }
        }
    }

    /// Each lane of `lanes` draws a 1D then a 2D value (unset in the
    /// others).
    #[inline(always)]
    fn get_1d_2d(&mut self, lanes: [bool; N]) -> ([f32; N], [[f32; 2]; N]) {
        let (mut u1, mut u2) = ([0.0; N], [[0.0; 2]; N]);
        match self {
            LaneSamplers::Random(c) => {
                for k in 0..N {
                    if lanes[k] {
                        (u1[k], u2[k]) = c[k].get_1d_2d();
                    }
                }
            }
            _ => {
                for k in 0..N {
                    if lanes[k] {
                        let s = self.lane(k);
                        u1[k] = s.get_1d();
                        u2[k] = s.get_2d();
                    }
                }
            }
        }
        (u1, u2)
    }
}

/// [`PathIntegrator`]'s lane tracer for one scene (see the module notes).
#[derive(Debug)]
pub struct LaneTracer<'a> {
    path: &'a PathIntegrator,
    scene: &'a Scene,
    lights: &'a LightSampler,
    /// Per material ([`Scene::material_index`]): its constant reflectance
    /// if it is a constant Lambertian (shaded in the lanes); `None` for the
    /// others (shaded by the scalar [`PathIntegrator::vertex_v4`], lane by
    /// lane).
    albedo: Vec<Option<Rgb>>,
    /// Per light: its triangle's sampling data, if it is a mesh triangle of
    /// fixed orientation (the lanes sample it); other lights are sampled
    /// by their own `sample_li`, lane by lane.
    triangles: Vec<Option<LaneTriangle>>,
    /// True if some shape's material is not a constant Lambertian (so some
    /// vertices are the scalar path tracer's).
    mixed: bool,
}

/// What sampling a triangle light reads ([`Light::sample_li`] of a
/// [`crate::lights::DiffuseAreaLight`] on a [`nyquist_scene::shapes::Triangle`]).
///
/// [`Light::sample_li`]: crate::lights::Light::sample_li
#[derive(Clone, Copy, Debug)]
struct LaneTriangle {
    p: [Vec3; 3],
    n: Vec3,
    /// `1 / area`: the area density.
    inv_area: f32,
    l: Rgb,
    two_sided: bool,
}

impl PathIntegrator {
    /// The lane tracer for `scene` if it handles it with this integrator
    /// (after `preprocess`): [`DirectMis::PbrtV4`], no participating media,
    /// no texture differentials, and some material a constant Lambertian
    /// ([`crate::materials::Material::constant_lambertian`]), whose hits
    /// the lanes shade; any lights.
    pub fn lane_tracer<'a>(&'a self, scene: &'a Scene) -> Option<LaneTracer<'a>> {
        let ok = self.mis == DirectMis::PbrtV4 && !scene.has_media() && !scene.uses_differentials();
        if !ok {
            return None;
        }
        let albedo: Vec<Option<Rgb>> = scene
            .materials()
            .iter()
            .map(|m| m.constant_lambertian())
            .collect();
        // Over the materials some shape has: does any take the lanes, does
        // any not (one pass over the shapes, not one per material).
        let used = scene.materials_in_use();
        let in_use = || {
            albedo
                .iter()
                .zip(&used)
                .filter(|(_, u)| **u)
                .map(|(a, _)| a)
        };
        if !in_use().any(Option::is_some) {
            return None;
        }
        let triangles = scene
            .lights
            .iter()
            .map(|light| {
                let (t, l, two_sided) = light.emitting_triangle()?;
                let (p, n, area) = t.fixed_sampling_data()?;
                Some(LaneTriangle {
                    p,
                    n,
                    inv_area: 1.0 / area,
                    l,
                    two_sided,
                })
            })
            .collect();
        let mixed = in_use().any(Option::is_none);
        Some(LaneTracer {
            path: self,
            scene,
            lights: self.lights.as_ref()?,
            albedo,
            triangles,
            mixed,
        })
    }
}

impl LaneTracer<'_> {
    /// The scalar path tracer's vertex at `si` (a material the lanes do
    /// not shade) on one lane's `path`; false if the path ends there. Out of
    /// line, so that the lanes' loop keeps its registers.
    #[inline(never)]
    fn scalar_vertex(
        &self,
        path: &mut PathV4,
        si: &nyquist_scene::SurfaceInteraction,
        sampler: &mut dyn Sampler,
        counts: &mut RayCounts,
    ) -> bool {
        self.path.vertex_v4(
            path,
            Some(si),
            None,
            self.scene,
            self.lights,
            sampler,
            counts,
        )
    }

    /// Traces the `n` samples of one pixel, each sample `i` in the next
    /// free lane, which starts it on its sampler (`samplers` must have
    /// started the pixel); `camera_ray` maps the sample's camera sample to
    /// its film position and camera ray; `out[i]` receives them with the radiance
    /// (`None` without a camera ray). A lane whose path ends takes the next
    /// sample, so the lanes stay busy while samples remain. Each sample's
    /// radiance is bit-identical to the scalar `li` of its ray and sampler.
    #[inline(always)]
    pub fn pixel<const N: usize>(
        &self,
        n: u32,
        samplers: &mut LaneSamplers<'_, N>,
        camera_ray: impl FnMut(CameraSample) -> ([f32; 2], Option<Ray>),
        counts: &mut RayCounts,
        out: &mut [([f32; 2], Option<Rgb>)],
    ) {
        // Compiled twice: without the scalar vertices' call where every
        // material is a constant Lambertian (the call alone, never made,
        // cost the lanes' loop 1-2 % of its instructions in registers).
        if self.mixed {
            self.pixel_of::<true, N>(n, samplers, camera_ray, counts, out);
        } else {
            self.pixel_of::<false, N>(n, samplers, camera_ray, counts, out);
        }
    }

    /// [`LaneTracer::pixel`]; `MIXED`: some materials are not constant
    /// Lambertian.
    #[inline(always)]
    fn pixel_of<const MIXED: bool, const N: usize>(
        &self,
        n: u32,
        samplers: &mut LaneSamplers<'_, N>,
        mut camera_ray: impl FnMut(CameraSample) -> ([f32; 2], Option<Ray>),
        counts: &mut RayCounts,
        out: &mut [([f32; 2], Option<Rgb>)],
    ) {
        let scene = self.scene;
        let lights = self.lights;
        let max_depth = self.path.max_depth;
        // Per lane: radiance, throughput, the ray, the previous vertex (for
        // the MIS weight of emission found: its point, the continuation
        // ray's origin, the BSDF's density; none at the camera vertex).
        let mut l = V3::<N>::ZERO;
        let mut beta = V3::<N>::ZERO;
        let mut active = [false; N];
        let mut ray = [Ray::new(Vec3::ZERO, Vec3::Z); N];
        let mut has_prev = [false; N];
        let mut prev_p = V3::<N>::ZERO;
        let mut prev_o = V3::<N>::ZERO;
        let mut prev_pdf: [f32; N] = [0.0; N];
        let mut bounces = [0u32; N];
        // The scalar vertices' share of the state (constant on the lanes'
        // Lambertian vertices): the roulette's η scale, pass-throughs.
        let mut eta: [f32; N] = [1.0; N];
        let mut passes = [0u32; N];
        // Each lane's sample index; the next sample to start.
        let mut sample = [0u32; N];
        let mut next = 0u32;
        // The hits' data gathered per lane (stale in lanes that do not
        // shade, which every use masks out).
        let (mut g_p, mut g_pe, mut g_ng, mut g_ns, mut g_dpdu, mut g_wo) = (
            V3::<N>::ZERO,
            V3::<N>::ZERO,
            V3::<N>::ZERO,
            V3::<N>::ZERO,
            V3::<N>::ZERO,
            V3::<N>::ZERO,
        );
        let mut g_r = V3::<N>::ZERO;
        let mut time: [f32; N] = [0.0; N];
        // The light samples gathered per lane.
        let (mut g_wi, mut g_tp, mut g_tpe, mut g_tn) =
            (V3::<N>::ZERO, V3::<N>::ZERO, V3::<N>::ZERO, V3::<N>::ZERO);
        let mut g_li = V3::<N>::ZERO;
        let mut g_pdf: [f32; N] = [1.0; N];
        let mut g_inv_pmf: [f32; N] = [1.0; N];
        let mut disk = V3::<N>::ZERO;
        // The triangle lights' samples gathered per lane.
        let (mut g_v0, mut g_v1, mut g_v2) = (V3::<N>::ZERO, V3::<N>::ZERO, V3::<N>::ZERO);
        let (mut g_u0, mut g_u1, mut g_inv_area): ([f32; N], [f32; N], [f32; N]) =
            ([0.0; N], [0.0; N], [0.0; N]);
        let mut g_le = V3::<N>::ZERO;
        // A lane's path ended: its radiance is the sample's.
        macro_rules! end {
            ($k:expr) => {{
                let k = $k;
                active[k] = false;
                out[sample[k] as usize].1 = Some(l.get_rgb(k));
            }};
        }
        // Lane `k` (free) starts the next sample; it stays free if the
        // sample has no camera ray.
        macro_rules! start {
            ($k:expr) => {{
                let k = $k;
                let i = next;
                next += 1;
                let (p_film, r) = camera_ray(samplers.camera_sample(k, i));
                out[i as usize] = (p_film, None);
                if let Some(r) = r {
                    counts.camera += 1;
                    active[k] = true;
                    ray[k] = r;
                    l.set_rgb(k, Rgb::BLACK);
                    beta.set_rgb(k, Rgb::WHITE);
                    has_prev[k] = false;
                    bounces[k] = 0;
                    eta[k] = 1.0;
                    passes[k] = 0;
                    sample[k] = i;
                }
            }};
        }
        loop {
            // The lanes freed in the last step start their samples together
            // first: their camera rays' chains of divisions and square roots
            // then overlap, where each would otherwise wait for the one
            // before it and its traversal. (Which lane takes which sample
            // changes nothing: each sample draws its own values.)
            for k in 0..N {
                if !active[k] && next < n {
                    start!(k);
                }
            }
            // Per lane, until it holds a hit on a constant Lambertian
            // material to shade or no samples remain: start the next sample
            // if the lane is free, find its ray's nearest hit (scalar per
            // lane), and follow it through whatever the lanes do not shade.
            // Escaped rays and other materials are the scalar path tracer's
            // vertex on the lane's state; a path that ends there frees the
            // lane for the next sample at once, so every step shades as
            // many lanes as samples remain for. Lambertian hits: the emission
            // found and the depth limit, then the hit's data gathered into
            // lanes.
            let mut shade = [false; N];
            for k in 0..N {
                while !shade[k] {
                    if !active[k] {
                        if next >= n {
                            break;
                        }
                        start!(k);
                        if !active[k] {
                            continue;
                        }
                    }
                    let hit = scene.intersect(&ray[k]);
                    let prev = || {
                        has_prev[k].then(|| PrevVertex {
                            p: prev_p.get(k),
                            o: prev_o.get(k),
                            pdf: prev_pdf[k],
                        })
                    };
                    let Some(si) = &hit else {
                        let mut lk = l.get_rgb(k);
                        add_escaped_v4(&mut lk, beta.get_rgb(k), ray[k].d, &prev(), scene, lights);
                        l.set_rgb(k, lk);
                        end!(k);
                        continue;
                    };
                    let Some(albedo) = self.albedo[scene.material_index(si)] else {
                        if !MIXED {
                            // Not reached: every material in use is a constant Lambertian.
                            end!(k);
                            continue;
                        }
                        let mut path = PathV4 {
                            l: l.get_rgb(k),
                            beta: beta.get_rgb(k),
                            eta_scale: eta[k],
                            ray: ray[k],
                            prev: prev(),
                            bounces: bounces[k],
                            passes: passes[k],
                        };
                        let more = self.scalar_vertex(&mut path, si, samplers.lane(k), counts);
                        l.set_rgb(k, path.l);
                        beta.set_rgb(k, path.beta);
                        eta[k] = path.eta_scale;
                        ray[k] = path.ray;
                        has_prev[k] = path.prev.is_some();
                        if let Some(v) = path.prev {
                            prev_p.set(k, v.p);
                            prev_o.set(k, v.o);
                            prev_pdf[k] = v.pdf;
                        }
                        bounces[k] = path.bounces;
                        passes[k] = path.passes;
                        if !more {
                            end!(k);
                        }
                        continue;
                    };
                    if let Some(i) = scene.area_light_index(si) {
                        let le = scene.lights[i].l_emit(si.n, si.wo);
                        if !le.is_black() {
                            let w = weighted_emission(le, i, ray[k].d, &prev(), scene, lights);
                            l.set_rgb(k, l.get_rgb(k) + beta.get_rgb(k) * w);
                        }
                    }
                    // A Lambertian surface is never passed through.
                    if bounces[k] >= max_depth {
                        end!(k);
                        continue;
                    }
                    shade[k] = true;
                    g_p.set(k, si.p);
                    g_pe.set(k, si.p_error);
                    g_ng.set(k, si.n);
                    g_ns.set(k, si.shading_n);
                    g_dpdu.set(k, si.shading_dpdu);
                    g_wo.set(k, si.wo);
                    g_r.set_rgb(k, albedo);
                    time[k] = si.time;
                }
            }
            // No lane to shade: every path has ended and no samples remain.
            if !shade.iter().any(|&s| s) {
                break;
            }
            let (p, ng, ns, wo) = (g_p.w(), g_ng.w(), g_ns.w(), g_wo.w());
            // The BSDF frame (`Bsdf::new`): Gram–Schmidt of the tangent.
            let dpdu = g_dpdu.w();
            let t = dpdu.sub(ns.scale(ns.dot(dpdu)));
            let rcp = F::ONE / t.dot(t).sqrt();
            let normal = rcp.is_finite_mask() & rcp.cmpgt(F::ZERO);
            let ss = if (M::from_bools(shade) & !normal).any() {
                let mut ss = t.scale(rcp).store();
                for (k, ok) in normal.to_bools().into_iter().enumerate() {
                    if shade[k] && !ok {
                        ss.set(k, coordinate_system(g_ns.get(k)).0);
                    }
                }
                ss.w()
            } else {
                t.scale(rcp)
            };
            let ts = ns.cross(ss);
            let wo_lz = wo.dot(ns);
            let wo_ng = wo.dot(ng);
            let wo_z_zero = wo_lz.cmpeq(F::ZERO);
            // `R/π` (the lone Lambertian lobe's value), 0 + it as the BSDF sums.
            let r = g_r.w();
            let f_lobe = W3::ZERO.add(r.scale(F::splat(INV_PI)));
            let shading = M::from_bools(shade) & !r.is_zero();
            let shading_l = shading.to_bools();

            // Next-event estimation: light choice and sample scalar per lane.
            let mut lit = [false; N];
            let mut vis_inf = [false; N];
            let mut tri = [false; N];
            let mut two_sided = [false; N];
            let mut delta = [false; N];
            let (u_light, u_li) = samplers.get_1d_2d(shading_l);
            for k in 0..N {
                if !shading_l[k] {
                    continue;
                }
                let (u, ul) = (u_light[k], u_li[k]);
                let pk = g_p.get(k);
                let Some((i, ip)) = lights.sample(pk, u) else {
                    continue;
                };
                if let Some(t) = &self.triangles[i] {
                    tri[k] = true;
                    g_v0.set(k, t.p[0]);
                    g_v1.set(k, t.p[1]);
                    g_v2.set(k, t.p[2]);
                    g_tn.set(k, t.n);
                    g_inv_area[k] = t.inv_area;
                    g_le.set_rgb(k, t.l);
                    two_sided[k] = t.two_sided;
                    g_u0[k] = ul[0];
                    g_u1[k] = ul[1];
                    g_inv_pmf[k] = ip;
                    continue;
                }
                let Some(ls) = scene.lights[i].sample_li(pk, ul) else {
                    continue;
                };
                if ls.pdf == 0.0 || ls.li.is_black() {
                    continue;
                }
                lit[k] = true;
                delta[k] = scene.lights[i].is_delta();
                g_wi.set(k, ls.wi);
                g_li.set_rgb(k, ls.li);
                g_pdf[k] = ls.pdf;
                g_inv_pmf[k] = ip;
                match ls.vis {
                    Visibility::Point { p, p_error, n } => {
                        g_tp.set(k, p);
                        g_tpe.set(k, p_error);
                        g_tn.set(k, n);
                    }
                    // Not from area lights; shadow-tested below by lane.
                    Visibility::Infinite => vis_inf[k] = true,
                }
            }
            let tri_m = M::from_bools(tri);
            if tri_m.any() {
                // The triangle's area sample (`sample_prepared`), its solid-
                // angle density (`area_to_solid_angle`), then `sample_li`'s
                // direction, emission and checks.
                let su0 = F(g_u0).sqrt();
                let b0 = F::ONE - su0;
                let b1 = F(g_u1) * su0;
                let b2 = (F::ONE - b0 - b1).max(F::ZERO);
                let t0 = g_v0.w().scale(b0);
                let t1 = g_v1.w().scale(b1);
                let t2 = g_v2.w().scale(b2);
                let q = t0.add(t1).add(t2);
                let q_error = t0
                    .abs()
                    .add(t1.abs())
                    .add(t2.abs())
                    .scale(F::splat(gamma(6)));
                let tn = g_tn.w();
                let d = q.sub(p);
                let dist2 = d.dot(d);
                let len = dist2.sqrt();
                let cos = tn.dot(d).abs() / len;
                let pdf = F(g_inv_area) * dist2 / cos;
                let ok = !dist2.cmpeq(F::ZERO)
                    & !cos.cmpeq(F::ZERO)
                    & pdf.is_finite_mask()
                    & !pdf.cmple(F::ZERO)
                    & !len.cmpeq(F::ZERO);
                let wi = d.div(len);
                let emits = M::from_bools(two_sided) | tn.dot(wi.neg()).cmpgt(F::ZERO);
                let le = W3::select(emits, g_le.w(), W3::ZERO);
                let ok = tri_m & ok & !pdf.cmpeq(F::ZERO) & !le.is_zero();
                g_wi = W3::select(tri_m, wi, g_wi.w()).store();
                g_li = W3::select(tri_m, le, g_li.w()).store();
                g_pdf = F::select(tri_m, pdf, F(g_pdf)).0;
                g_tp = W3::select(tri_m, q, g_tp.w()).store();
                g_tpe = W3::select(tri_m, q_error, g_tpe.w()).store();
                for (k, on) in ok.to_bools().into_iter().enumerate() {
                    lit[k] |= on;
                }
            }
            let wi = g_wi.w();
            let wi_lz = wi.dot(ns);
            let reflect = (wi.dot(ng) * wo_ng).cmpgt(F::ZERO);
            let f_of = W3::select(!wo_z_zero & reflect, f_lobe, W3::ZERO);
            let f = f_of.scale(wi_lz.abs());
            let test = M::from_bools(lit) & !f.is_zero();
            // Shadow rays (`spawn_ray_to_surface`, or `spawn_ray_to` for a
            // target without a normal).
            let mut visible = [false; N];
            if test.any() {
                let pe = g_pe.w();
                let (tp, tn) = (g_tp.w(), g_tn.w());
                let o = offset_origin(p, pe, ng, tp.sub(p));
                let to = offset_origin(tp, g_tpe.w(), tn, o.sub(tp));
                let d = W3::select(tn.is_zero(), tp.sub(o), to.sub(o)).store();
                let o = o.store();
                for (k, on) in test.to_bools().into_iter().enumerate() {
                    if !on {
                        continue;
                    }
                    counts.shadow += 1;
                    let mut shadow = Ray {
                        o: o.get(k),
                        d: d.get(k),
                        t_max: 1.0 - SHADOW_EPSILON,
                        time: time[k],
                    };
                    if vis_inf[k] {
                        let wik = g_wi.get(k);
                        shadow = Ray {
                            o: offset_ray_origin(g_p.get(k), g_pe.get(k), g_ng.get(k), wik),
                            d: wik,
                            t_max: f32::INFINITY,
                            time: time[k],
                        };
                    }
                    visible[k] = !scene.intersect_p_inline(&shadow);
                }
            }
            let p_l = F(g_pdf) / F(g_inv_pmf);
            // `pdf_of`: the cosine density on wo's side (0 + it, / 1 lobe:
            // both exact, left out).
            let same = (wo_lz * wi_lz).cmpgt(F::ZERO);
            let bsdf_pdf = F::select(!wo_z_zero & same, wi_lz.abs() * F::splat(INV_PI), F::ZERO);
            // The power heuristic with one sample each (1 · pdf is exact).
            let d = p_l * p_l + bsdf_pdf * bsdf_pdf;
            let w = F::select(
                !p_l.is_finite_mask() & !p_l.is_nan_mask(),
                F::ONE,
                F::select(d.cmpeq(F::ZERO), F::ZERO, p_l * p_l / d),
            );
            let fl = f.mul(g_li.w());
            // A delta light's sample is not weighted: `f · Li · (1/pmf) / pdf`.
            let delta = M::from_bools(delta);
            let ld = if delta.any() {
                W3::select(delta, fl.scale(F(g_inv_pmf) / F(g_pdf)), fl.scale(w / p_l))
            } else {
                fl.scale(w / p_l)
            };
            let ld = W3::select(M::from_bools(visible), ld, W3::ZERO);
            let mut beta_w = beta.w();
            l = W3::select(shading, l.w().add(beta_w.mul(ld)), l.w()).store();

            // The continuation: the BSDF sample (1D and 2D values drawn
            // also where the BSDF has no lobe, as the scalar path).
            let (_uc, u_bsdf) = samplers.get_1d_2d(shade);
            for k in 0..N {
                if shading_l[k] {
                    let u = [u_bsdf[k][0].min(1.0 - f32::EPSILON / 2.0), u_bsdf[k][1]];
                    disk.set(k, cosine_sample_hemisphere(u));
                }
            }
            let disk_w = disk.w();
            let wi_l = W3 {
                x: disk_w.x,
                y: disk_w.y,
                z: F::select(wo_lz.cmplt(F::ZERO), -disk_w.z, disk_w.z),
            };
            let same = (wo_lz * wi_l.z).cmpgt(F::ZERO);
            let pdf = F::select(same, wi_l.z.abs() * F::splat(INV_PI), F::ZERO);
            let pdf_ok = !(pdf.is_nan_mask() | pdf.cmple(F::ZERO));
            let wi_w = ss.scale(wi_l.x).add(ts.scale(wi_l.y)).add(ns.scale(wi_l.z));
            let reflect = (wi_w.dot(ng) * wo_ng).cmpgt(F::ZERO);
            let f = W3::select(reflect, f_lobe, W3::ZERO);
            let go_on = shading & !wo_z_zero & pdf_ok & !f.is_zero() & pdf.cmpne(F::ZERO);
            beta_w = W3::select(go_on, beta_w.mul(f.scale(wi_w.dot(ns).abs() / pdf)), beta_w);
            beta = beta_w.store();
            // The continuation ray's origin (`spawn_ray`).
            let o = offset_origin(p, g_pe.w(), ng, wi_w);
            prev_p = W3::select(go_on, p, prev_p.w()).store();
            prev_o = W3::select(go_on, o, prev_o.w()).store();
            prev_pdf = F::select(go_on, pdf, F(prev_pdf)).0;
            let (o, wi_w) = (o.store(), wi_w.store());
            for (k, on) in go_on.to_bools().into_iter().enumerate() {
                if !shade[k] {
                    continue;
                }
                if !on {
                    end!(k);
                    continue;
                }
                ray[k] = Ray {
                    o: o.get(k),
                    d: wi_w.get(k),
                    t_max: f32::INFINITY,
                    time: time[k],
                };
                has_prev[k] = true;
                counts.secondary += 1;
                bounces[k] += 1;
                // No transmission: the roulette's η scale stays the same.
                match self.path.survive_roulette(
                    beta.get_rgb(k),
                    eta[k],
                    bounces[k],
                    samplers.lane(k),
                ) {
                    Some(b) => {
                        if b.is_black() {
                            end!(k);
                        }
                        beta.set_rgb(k, b);
                    }
                    None => end!(k),
                }
            }
        }
    }
}

//! Cameras with pbrt-v3's conventions: camera space is left-handed, looking
//! down +z with +y up; raster space has x to the right and y down, in pixels
//! of the full film; screen space is the `screenwindow` rectangle, whose
//! shorter side spans [-1, 1] by default.

use glam::Vec3;

use crate::geometry::{Ray, RayDifferential, Transform};
use crate::info::{ComponentInfo, FloatParam, ParamDoc};
use crate::params::{ParamError, ParamSet};
use crate::scene_desc::CameraDesc;
use crate::warp::concentric_sample_disk;

/// Generates the rays of a camera.
pub trait Camera: Send + Sync {
    /// The world-space ray through raster position `film` (pixel coordinates,
    /// continuous, x right, y down), through lens position `lens` and at time
    /// `time` (each in [0, 1): a sampler's camera sample), with normalised
    /// direction, and its differentials for one-pixel offsets in x and y.
    /// `None` if there is no ray.
    fn generate_ray(
        &self,
        film: [f32; 2],
        lens: [f32; 2],
        time: f32,
    ) -> Option<(Ray, RayDifferential)>;

    /// The ray of [`Camera::generate_ray`] (the same bits) without its
    /// differentials, for scenes whose textures do not filter.
    fn generate_ray_only(&self, film: [f32; 2], lens: [f32; 2], time: f32) -> Option<Ray> {
        self.generate_ray(film, lens, time).map(|(ray, _)| ray)
    }
}

/// What perspective and orthographic cameras share: the raster-to-screen
/// map, the thin lens and the shutter.
#[derive(Clone, Debug)]
struct Projection {
    camera_to_world: Transform,
    /// The camera-space origin in world space (`camera_to_world.point` of
    /// zero, kept: every pinhole perspective ray starts there).
    eye: Vec3,
    /// Screen window (x0, x1, y0, y1).
    window: [f32; 4],
    resolution: [f32; 2],
    /// `1 / resolution` where both sides are powers of two (then
    /// `x / r == x · (1 / r)` exactly: both are the rounding of the same
    /// real number), else `None` (a division).
    inv_resolution: Option<[f32; 2]>,
    lens_radius: f32,
    focal_distance: f32,
    shutter: [f32; 2],
}

impl Projection {
    /// Screen-space point of a raster position (y flipped: raster y down).
    #[inline]
    fn screen(&self, film: [f32; 2]) -> [f32; 2] {
        let [x0, x1, y0, y1] = self.window;
        let unit = match self.inv_resolution {
            Some([ix, iy]) => [film[0] * ix, film[1] * iy],
            None => [film[0] / self.resolution[0], film[1] / self.resolution[1]],
        };
        [x0 + unit[0] * (x1 - x0), y1 - unit[1] * (y1 - y0)]
    }

    /// Screen units per raster pixel in x and y.
    #[inline]
    fn pixel_size(&self) -> [f32; 2] {
        let [x0, x1, y0, y1] = self.window;
        [
            (x1 - x0) / self.resolution[0],
            (y1 - y0) / self.resolution[1],
        ]
    }

    /// The time in the shutter interval of a time sample `u` in [0, 1).
    #[inline]
    fn time(&self, u: f32) -> f32 {
        self.shutter[0] + u * (self.shutter[1] - self.shutter[0])
    }

    /// Refocuses a camera-space ray (origin `o`, direction `d` with d.z > 0)
    /// through the thin lens: origin on the lens, through the point of the
    /// original ray on the plane of focus.
    #[inline]
    fn through_lens(&self, o: Vec3, d: Vec3, lens: [f32; 2]) -> (Vec3, Vec3) {
        if self.lens_radius <= 0.0 {
            return (o, d);
        }
        let l = concentric_sample_disk(lens);
        let p_lens = Vec3::new(l[0] * self.lens_radius, l[1] * self.lens_radius, 0.0);
        let ft = self.focal_distance / d.z;
        let p_focus = o + d * ft;
        // The lens is centred on the unperturbed origin (for the orthographic
        // camera, pbrt-v4's correction of pbrt-v3, whose rays all left
        // around the lens centre).
        let origin = Vec3::new(o.x + p_lens.x, o.y + p_lens.y, 0.0);
        (origin, (p_focus - origin).normalize())
    }

    fn to_world(&self, o: Vec3, d: Vec3, time: f32) -> Ray {
        Ray {
            // The pinhole's origin (+0 exactly, not -0): bit for bit what
            // the transform gives.
            o: if o.to_array().map(f32::to_bits) == [0; 3] {
                self.eye
            } else {
                self.camera_to_world.point(o)
            },
            d: self.camera_to_world.vector(d).normalize(),
            t_max: f32::INFINITY,
            time,
        }
    }
}

/// pbrt's perspective camera (pinhole or thin lens).
#[derive(Clone, Debug)]
pub struct PerspectiveCamera {
    proj: Projection,
    /// tan(fov / 2): screen units to camera-space units on the z = 1 plane.
    tan_half_fov: f32,
}

impl PerspectiveCamera {
    #[inline]
    fn camera_dir(&self, s: [f32; 2]) -> Vec3 {
        Vec3::new(s[0] * self.tan_half_fov, s[1] * self.tan_half_fov, 1.0)
    }
}

impl Camera for PerspectiveCamera {
    #[inline]
    fn generate_ray(
        &self,
        film: [f32; 2],
        lens: [f32; 2],
        time: f32,
    ) -> Option<(Ray, RayDifferential)> {
        let p = &self.proj;
        let s = p.screen(film);
        let [px, py] = p.pixel_size();
        let time = p.time(time);
        let d = self.camera_dir(s);
        let dx = self.camera_dir([s[0] + px, s[1]]);
        let dy = self.camera_dir([s[0], s[1] - py]);
        let (o, d) = p.through_lens(Vec3::ZERO, d, lens);
        let (ox, dx) = p.through_lens(Vec3::ZERO, dx, lens);
        let (oy, dy) = p.through_lens(Vec3::ZERO, dy, lens);
        let ray = p.to_world(o, d.normalize(), time);
        if !ray.d.is_finite() {
            return None;
        }
        let rx = p.to_world(ox, dx.normalize(), time);
        let ry = p.to_world(oy, dy.normalize(), time);
        Some((ray, RayDifferential::between(&rx, &ry)))
    }

    #[inline]
    fn generate_ray_only(&self, film: [f32; 2], lens: [f32; 2], time: f32) -> Option<Ray> {
        let p = &self.proj;
        let d = self.camera_dir(p.screen(film));
        let (o, d) = p.through_lens(Vec3::ZERO, d, lens);
        let ray = p.to_world(o, d.normalize(), p.time(time));
        ray.d.is_finite().then_some(ray)
    }
}

/// pbrt's orthographic camera (optionally with a thin lens).
#[derive(Clone, Debug)]
pub struct OrthographicCamera {
    proj: Projection,
}

impl Camera for OrthographicCamera {
    #[inline]
    fn generate_ray(
        &self,
        film: [f32; 2],
        lens: [f32; 2],
        time: f32,
    ) -> Option<(Ray, RayDifferential)> {
        let p = &self.proj;
        let s = p.screen(film);
        let [px, py] = p.pixel_size();
        let time = p.time(time);
        let o = Vec3::new(s[0], s[1], 0.0);
        let ox = Vec3::new(s[0] + px, s[1], 0.0);
        let oy = Vec3::new(s[0], s[1] - py, 0.0);
        let (o, d) = p.through_lens(o, Vec3::Z, lens);
        let (ox, dx) = p.through_lens(ox, Vec3::Z, lens);
        let (oy, dy) = p.through_lens(oy, Vec3::Z, lens);
        let ray = p.to_world(o, d, time);
        let rx = p.to_world(ox, dx, time);
        let ry = p.to_world(oy, dy, time);
        Some((ray, RayDifferential::between(&rx, &ry)))
    }

    #[inline]
    fn generate_ray_only(&self, film: [f32; 2], lens: [f32; 2], time: f32) -> Option<Ray> {
        let p = &self.proj;
        let s = p.screen(film);
        let (o, d) = p.through_lens(Vec3::new(s[0], s[1], 0.0), Vec3::Z, lens);
        Some(p.to_world(o, d, p.time(time)))
    }
}

const LENSRADIUS: FloatParam =
    FloatParam::new("lensradius", 0.0, "thin-lens aperture radius (0 = pinhole)");
const FOCALDISTANCE: FloatParam =
    FloatParam::new("focaldistance", 1e6, "distance of the plane in focus");
const FRAMEASPECTRATIO: ParamDoc = ParamDoc::derived(
    "frameaspectratio",
    "float",
    "xres / yres",
    "aspect ratio of the screen window",
);
const SCREENWINDOW: ParamDoc = ParamDoc::derived(
    "screenwindow",
    "float[4]",
    "shorter axis [-1, 1]",
    "x0 x1 y0 y1 of the screen window",
);
const SHUTTEROPEN: FloatParam = FloatParam::new("shutteropen", 0.0, "shutter open time");
const SHUTTERCLOSE: FloatParam = FloatParam::new("shutterclose", 1.0, "shutter close time");
const HITHER: FloatParam = FloatParam::new(
    "hither",
    1e-3,
    "near clip (pbrt-v1/v2; accepted, no effect)",
);
const YON: FloatParam = FloatParam::new("yon", 1e30, "far clip (pbrt-v1/v2; accepted, no effect)");
const FOV: FloatParam = FloatParam::new(
    "fov",
    90.0,
    "field of view in degrees, spanning the shorter image axis",
);
const HALFFOV: ParamDoc = ParamDoc::optional(
    "halffov",
    "float",
    "half of fov (pbrt-v2/v3 alternative; given, it sets fov)",
);

/// The perspective camera's parameters: its field of view, then the
/// projection's (all the orthographic camera takes).
const PERSPECTIVE: &[ParamDoc] = &[
    FOV.decl(),
    HALFFOV,
    LENSRADIUS.decl(),
    FOCALDISTANCE.decl(),
    FRAMEASPECTRATIO,
    SCREENWINDOW,
    SHUTTEROPEN.decl(),
    SHUTTERCLOSE.decl(),
    HITHER.decl(),
    YON.decl(),
];

static CAMERA_INFOS: [ComponentInfo; 2] = [
    ComponentInfo {
        name: "perspective",
        doc: "pinhole or thin-lens perspective projection",
        params: PERSPECTIVE,
    },
    ComponentInfo {
        name: "orthographic",
        doc: "parallel projection of the screen window",
        params: PERSPECTIVE.split_at(2).1,
    },
];

/// The cameras [`create_camera`] knows, with their parameters.
pub fn camera_infos() -> &'static [ComponentInfo] {
    &CAMERA_INFOS
}

fn read_projection(
    ps: &ParamSet,
    desc: &CameraDesc,
    full_resolution: [u32; 2],
) -> Result<Projection, ParamError> {
    if full_resolution[0] == 0 || full_resolution[1] == 0 {
        return Err(ps.error_at(
            "",
            format!("film resolution {full_resolution:?} has a zero side"),
        ));
    }
    let res = [full_resolution[0] as f32, full_resolution[1] as f32];
    let lens_radius = LENSRADIUS.read(ps)?;
    if !(lens_radius >= 0.0 && lens_radius.is_finite()) {
        return Err(ps.error_at(
            "lensradius",
            format!("\"lensradius\" must be >= 0, got {lens_radius}"),
        ));
    }
    let focal_distance = FOCALDISTANCE.read(ps)?;
    if focal_distance.is_nan() || focal_distance <= 0.0 {
        return Err(ps.error_at(
            "focaldistance",
            format!("\"focaldistance\" must be > 0, got {focal_distance}"),
        ));
    }
    let frame = ps.float(FRAMEASPECTRATIO.name, res[0] / res[1])?;
    if !(frame > 0.0 && frame.is_finite()) {
        return Err(ps.error_at(
            "frameaspectratio",
            format!("\"frameaspectratio\" must be > 0, got {frame}"),
        ));
    }
    let window = match ps.floats(SCREENWINDOW.name)? {
        Some(w) if w.len() == 4 => {
            let w = [w[0] as f32, w[1] as f32, w[2] as f32, w[3] as f32];
            if w[0] == w[1] || w[2] == w[3] {
                return Err(
                    ps.error_at("screenwindow", "\"screenwindow\" has zero width or height")
                );
            }
            w
        }
        Some(w) => {
            return Err(ps.error_at(
                "screenwindow",
                format!("\"screenwindow\" needs 4 values, got {}", w.len()),
            ));
        }
        None if frame > 1.0 => [-frame, frame, -1.0, 1.0],
        None => [-1.0, 1.0, -1.0 / frame, 1.0 / frame],
    };
    let shutter = [SHUTTEROPEN.read(ps)?, SHUTTERCLOSE.read(ps)?];
    if shutter[1] < shutter[0] {
        return Err(ps.error_at("shutterclose", "\"shutterclose\" is before \"shutteropen\""));
    }
    // Accepted for pbrt-v1/v2 scenes; nyquist does not clip.
    HITHER.read(ps)?;
    YON.read(ps)?;
    Ok(Projection {
        camera_to_world: desc.camera_to_world,
        eye: desc.camera_to_world.point(Vec3::ZERO),
        window,
        resolution: res,
        inv_resolution: full_resolution
            .iter()
            .all(|r| r.is_power_of_two())
            .then(|| res.map(|r| 1.0 / r)),
        lens_radius,
        focal_distance,
        shutter,
    })
}

/// The cameras a scene can have, as one type: the render loop calls them
/// through this `match`, which the compiler inlines, instead of through a
/// trait object (a `dyn` call cannot be inlined, and the camera's ray starts
/// every path's chain of dependent work).
#[derive(Clone, Debug)]
pub enum SceneCamera {
    /// pbrt's `perspective`.
    Perspective(PerspectiveCamera),
    /// pbrt's `orthographic`.
    Orthographic(OrthographicCamera),
}

impl Camera for SceneCamera {
    #[inline]
    fn generate_ray(
        &self,
        film: [f32; 2],
        lens: [f32; 2],
        time: f32,
    ) -> Option<(Ray, RayDifferential)> {
        match self {
            SceneCamera::Perspective(c) => c.generate_ray(film, lens, time),
            SceneCamera::Orthographic(c) => c.generate_ray(film, lens, time),
        }
    }

    #[inline]
    fn generate_ray_only(&self, film: [f32; 2], lens: [f32; 2], time: f32) -> Option<Ray> {
        match self {
            SceneCamera::Perspective(c) => c.generate_ray_only(film, lens, time),
            SceneCamera::Orthographic(c) => c.generate_ray_only(film, lens, time),
        }
    }
}

/// Builds the camera of `desc` for a film of `full_resolution` pixels
/// (before any crop window): `perspective` or `orthographic`.
pub fn create_camera(
    desc: &CameraDesc,
    full_resolution: [u32; 2],
) -> Result<SceneCamera, ParamError> {
    let ps = &desc.desc.params;
    match desc.desc.kind.as_str() {
        "perspective" => {
            let proj = read_projection(ps, desc, full_resolution)?;
            let mut fov = FOV.read(ps)?;
            if ps.contains(HALFFOV.name) {
                fov = 2.0 * ps.float(HALFFOV.name, fov / 2.0)?;
            }
            if !(fov > 0.0 && fov < 180.0) {
                return Err(ps.error_at(
                    "fov",
                    format!("\"fov\" must be in (0, 180) degrees, got {fov}"),
                ));
            }
            ps.check_all_used("Camera \"perspective\"", &CAMERA_INFOS[0].param_names())?;
            Ok(SceneCamera::Perspective(PerspectiveCamera {
                proj,
                tan_half_fov: (fov.to_radians() * 0.5).tan(),
            }))
        }
        "orthographic" => {
            let proj = read_projection(ps, desc, full_resolution)?;
            ps.check_all_used("Camera \"orthographic\"", &CAMERA_INFOS[1].param_names())?;
            Ok(SceneCamera::Orthographic(OrthographicCamera { proj }))
        }
        other => Err(ParamError {
            loc: desc.desc.loc.clone().or_else(|| ps.loc.clone()),
            message: crate::info::unknown_component("camera", other, camera_infos()),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A power-of-two film's multiplications by `1 / resolution` give the
    /// divisions' screen points, bit for bit, over the film and beyond.
    #[test]
    fn power_of_two_films_multiply_with_the_divisions_bits() {
        for full in [[512u32, 512], [64, 1024], [1, 2]] {
            let res = full.map(|r| r as f32);
            let divide = Projection {
                camera_to_world: Transform::IDENTITY,
                eye: Vec3::ZERO,
                window: [-1.3, 1.3, -0.7, 0.7],
                resolution: res,
                inv_resolution: None,
                lens_radius: 0.0,
                focal_distance: 1e6,
                shutter: [0.0, 1.0],
            };
            let multiply = Projection {
                inv_resolution: Some(res.map(|r| 1.0 / r)),
                ..divide.clone()
            };
            let mut u = 0x9e37_79b9u32;
            for i in 0..100_000 {
                u = u.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                let x = (u >> 8) as f32 / (1 << 24) as f32 * res[0] * 1.5 - 0.25 * res[0];
                let film = if i % 2 == 0 {
                    [x, x * 0.5]
                } else {
                    [f32::from_bits(u), x]
                };
                let bits = |p: &Projection| p.screen(film).map(f32::to_bits);
                assert_eq!(bits(&multiply), bits(&divide), "{full:?} {film:?}");
            }
        }
    }
}

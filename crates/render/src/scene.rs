//! The renderable scene: geometry in a BVH, materials, lights, and the
//! render settings of the description.

use std::sync::Arc;

use glam::Vec3;
use nyquist_scene::Shape as _;
use nyquist_scene::scene_desc::{CameraDesc, NamedDesc, ShapeDesc};
use nyquist_scene::shapes::Triangle;
use nyquist_scene::{
    Bounds3, BuiltShape, Bvh, HitDetail, Ray, RayDifferential, Rgb, SceneDescription,
    SurfaceInteraction, create_camera, create_shape,
};

use crate::bxdf::Bsdf;
use crate::differentials::TextureEvalContext;
use crate::error::RenderError;
use crate::film::FilmSettings;
use crate::lights::{AreaLightSettings, Light, create_light};
use crate::materials::{Material, Matte, NamedMaterials, create_material_with};
use crate::media::{HomogeneousMedium, create_medium};
use crate::textures::TextureTable;

const NO_LIGHT: u32 = u32::MAX;

/// The render-setting directives of a description.
#[derive(Clone, Debug)]
pub struct Directives {
    /// The camera (created per render with the final resolution).
    pub camera: CameraDesc,
    /// `Film` (for its location in errors).
    pub film: NamedDesc,
    /// `Sampler`.
    pub sampler: NamedDesc,
    /// `PixelFilter`.
    pub filter: NamedDesc,
    /// `SurfaceIntegrator` / `Integrator`.
    pub integrator: NamedDesc,
}

/// A scene ready to render.
pub struct Scene {
    /// Every shape (world shapes, then flattened instances), in BVH id order.
    pub shapes: Vec<BuiltShape>,
    /// The acceleration structure over `shapes`.
    pub bvh: Bvh,
    shape_material: Vec<u32>,
    materials: Vec<Arc<dyn Material>>,
    /// Per material: [`Material::uses_differentials`].
    material_differentials: Vec<bool>,
    /// What the materials read of a hit: its normal derivatives if some
    /// material uses [`Material::uses_normal_derivatives`], the quadrics'
    /// (u, v) if some material has a texture ([`Material::uses_differentials`]:
    /// only texture lookups read them).
    hit_detail: HitDetail,
    /// All lights: `LightSource`s first, then one per area-light shape part.
    pub lights: Vec<Arc<dyn Light>>,
    /// Indices into `lights` of infinite lights.
    pub infinite_lights: Vec<usize>,
    area_light_base: Vec<u32>,
    /// The film settings of the description.
    pub film: FilmSettings,
    /// Participating media (the supported ones of the description).
    pub media: Vec<HomogeneousMedium>,
    /// Per shape: the media (inside, outside) if the shape separates two media.
    shape_media: Vec<Option<[Option<u32>; 2]>>,
    /// The medium the camera is in.
    pub camera_medium: Option<u32>,
    /// The directives read at render time.
    directives: Directives,
    /// Warnings from reading and building (file:line: message).
    pub warnings: Vec<String>,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("shapes", &self.shapes.len())
            .field("primitives", &self.bvh.primitive_count())
            .field("lights", &self.lights.len())
            .finish()
    }
}

impl Scene {
    /// Builds the scene: textures and materials in declaration order,
    /// shapes (instances flattened by composing their transforms), area
    /// lights (one per shape part: each mesh triangle is a light), the
    /// other lights, and the BVH. Errors carry the file:line of the
    /// directive or parameter at fault.
    pub fn build(desc: &SceneDescription) -> Result<Scene, RenderError> {
        let mut warnings = desc.warnings.clone();
        let mut film = FilmSettings::from_desc(&desc.film)?;
        if film.pbrt_v4 {
            let floc = desc
                .film
                .loc
                .clone()
                .or_else(|| desc.film.params.loc.clone());
            if matches!(desc.film.kind.as_str(), "gbuffer" | "spectral") {
                warnings.push(crate::error::warn_at(
                    &floc,
                    format!(
                        "Film \"{}\" is read as \"rgb\" (RGB output only)",
                        desc.film.kind
                    ),
                ));
            }
            let sensor = desc.film.params.string("sensor", "cie1931")?;
            if sensor != "cie1931" {
                warnings.push(crate::error::warn_at(
                    &floc,
                    format!(
                        "Film sensor \"{sensor}\" is not supported: the CIE 1931 observer is used"
                    ),
                ));
            }
            // pbrt-v4's imaging ratio: exposure time (the camera's shutter
            // interval) times ISO/100.
            let cp = &desc.camera.desc.params;
            let exposure = cp.float("shutterclose", 1.0)? - cp.float("shutteropen", 0.0)?;
            film.scale *= film.iso_ratio * exposure.abs();
        }
        // Check the camera now, so that its errors come with the scene's.
        create_camera(&desc.camera, film.resolution)?;

        let mut textures = TextureTable::new();
        for t in &desc.textures {
            textures.add(t, &mut warnings)?;
        }
        let mut materials: Vec<Arc<dyn Material>> = Vec::with_capacity(desc.materials.len().max(1));
        let mut named = NamedMaterials::new();
        for m in &desc.materials {
            let made = create_material_with(m, &textures, &named, &mut warnings)?;
            if let Some(n) = &m.name {
                named.insert(n.clone(), made.clone());
            }
            materials.push(made);
        }
        if materials.is_empty() {
            materials.push(Arc::new(Matte::constant(Rgb::splat(0.5))));
        }

        let mut lights: Vec<Arc<dyn Light>> = Vec::new();
        for l in &desc.lights {
            lights.push(create_light(l, &mut warnings)?);
        }

        let mut media = Vec::new();
        let mut medium_index: std::collections::HashMap<&str, Option<u32>> =
            std::collections::HashMap::new();
        for m in &desc.media {
            let made = create_medium(m, &mut warnings)?;
            let idx = made.map(|mm| {
                media.push(mm);
                (media.len() - 1) as u32
            });
            medium_index.insert(m.name.as_str(), idx);
        }
        let lookup = |name: &Option<String>,
                      loc: &Option<nyquist_scene::SourceLoc>|
         -> Result<Option<u32>, RenderError> {
            match name {
                None => Ok(None),
                Some(n) => medium_index.get(n.as_str()).copied().ok_or_else(|| {
                    RenderError::scene(loc.clone(), format!("unknown medium \"{n}\""))
                }),
            }
        };
        let camera_medium = lookup(&desc.camera_medium, &desc.camera.desc.loc)?;
        let mut shape_media = Vec::new();

        let mut shapes = Vec::new();
        let mut shape_material = Vec::new();
        let mut area_light_base = Vec::new();
        let mut add = |sd: &ShapeDesc,
                       warnings: &mut Vec<String>,
                       lights: &mut Vec<Arc<dyn Light>>|
         -> Result<(), RenderError> {
            let built = create_shape(sd, warnings)?;
            if sd.material >= materials.len() {
                return Err(RenderError::scene(
                    sd.desc.loc.clone(),
                    format!(
                        "shape refers to material {} of {}",
                        sd.material,
                        materials.len()
                    ),
                ));
            }
            let base = match &sd.area_light {
                Some(al) => {
                    let s = AreaLightSettings::from_desc(al)?;
                    if al.params.contains("filename") {
                        warnings.push(crate::error::warn_at(
                            &al.loc,
                            "AreaLightSource \"filename\": image-textured emission is not \
                             supported; the image's mean colour is emitted uniformly",
                        ));
                    }
                    let base = lights.len() as u32;
                    match &built {
                        // Concrete triangles: their sampling inlines into the light's.
                        BuiltShape::Mesh(m) => {
                            let triangles: Vec<Arc<Triangle>> = (0..m.triangle_count() as u32)
                                .map(|i| Arc::new(Triangle::new(m.clone(), i)))
                                .collect();
                            let s = s.scaled_for_area(triangles.iter().map(|t| t.area()).sum());
                            for t in triangles {
                                lights.push(Arc::new(s.light(t)));
                            }
                        }
                        BuiltShape::Single(shape) => {
                            let s = s.scaled_for_area(shape.area());
                            lights.push(Arc::new(s.light(shape.clone())));
                        }
                    }
                    base
                }
                None => NO_LIGHT,
            };
            shapes.push(built);
            shape_material.push(sd.material as u32);
            area_light_base.push(base);
            let mi = match &sd.medium_interface {
                Some(mi) => {
                    let inside = lookup(&mi.inside, &sd.desc.loc)?;
                    let outside = lookup(&mi.outside, &sd.desc.loc)?;
                    (inside != outside).then_some([inside, outside])
                }
                None => None,
            };
            shape_media.push(mi);
            Ok(())
        };
        for sd in &desc.shapes {
            add(sd, &mut warnings, &mut lights)?;
        }
        for inst in &desc.instances {
            let obj = desc.objects.get(inst.object).ok_or_else(|| {
                RenderError::scene(
                    inst.loc.clone(),
                    format!(
                        "object instance refers to object {} of {}",
                        inst.object,
                        desc.objects.len()
                    ),
                )
            })?;
            for sd in &obj.shapes {
                let mut s = sd.clone();
                s.object_to_world = inst.instance_to_world.then_after(&sd.object_to_world);
                add(&s, &mut warnings, &mut lights)?;
            }
        }
        let infinite_lights = lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.is_infinite())
            .map(|(i, _)| i)
            .collect();
        Bvh::check_size(&shapes).map_err(|message| RenderError::Limit {
            loc: None,
            message,
            limit: None,
        })?;
        let bvh = Bvh::build(&shapes);
        let material_differentials: Vec<bool> =
            materials.iter().map(|m| m.uses_differentials()).collect();
        Ok(Scene {
            shapes,
            bvh,
            shape_material,
            hit_detail: {
                let normal_derivatives = materials.iter().any(|m| m.uses_normal_derivatives());
                // What `Scene::uses_differentials` answers.
                let differentials = material_differentials.iter().any(|&d| d);
                HitDetail {
                    normal_derivatives,
                    uv: differentials,
                    // Read by bump mapping and the texture differentials.
                    dpdv: normal_derivatives || differentials,
                }
            },
            material_differentials,
            materials,
            lights,
            infinite_lights,
            area_light_base,
            film,
            media,
            shape_media,
            camera_medium,
            directives: Directives {
                camera: desc.camera.clone(),
                film: desc.film.clone(),
                sampler: desc.sampler.clone(),
                filter: desc.filter.clone(),
                integrator: desc.integrator.clone(),
            },
            warnings,
        })
    }

    /// A copy of the render-setting directives (camera, film, sampler, filter, integrator).
    pub fn directives(&self) -> Directives {
        self.directives.clone()
    }

    /// True if the hit surface's material is `interface`/`none` (rays pass through).
    #[inline]
    pub fn is_pass_through(&self, si: &SurfaceInteraction) -> bool {
        self.materials[self.shape_material[si.shape_id as usize] as usize].is_interface()
    }

    /// True if the scene has participating media.
    pub fn has_media(&self) -> bool {
        !self.media.is_empty()
    }

    /// The medium a ray leaving the hit surface in direction `w` travels
    /// in: for a surface between two media, the one on `w`'s side of the
    /// geometric normal; for any other surface, `current` (pbrt's rule).
    #[inline]
    pub fn medium_after(
        &self,
        si: &SurfaceInteraction,
        w: Vec3,
        current: Option<u32>,
    ) -> Option<u32> {
        match self
            .shape_media
            .get(si.shape_id as usize)
            .copied()
            .flatten()
        {
            Some([inside, outside]) => {
                if w.dot(si.n) > 0.0 {
                    outside
                } else {
                    inside
                }
            }
            None => current,
        }
    }

    /// World bounds of the geometry.
    pub fn bounds(&self) -> Bounds3 {
        self.bvh.bounds()
    }

    /// Nearest hit.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        // Normal derivatives only where bump mapping reads them, the
        // quadrics' (u, v) only where textures do.
        self.bvh.intersect_with(ray, self.hit_detail)
    }

    /// Any hit.
    #[inline]
    pub fn intersect_p(&self, ray: &Ray) -> bool {
        self.bvh.intersect_p(ray)
    }

    /// [`Scene::intersect_p`] inlined into its caller (the lane tracer:
    /// compiled with the tile loop's instruction set).
    #[inline(always)]
    pub fn intersect_p_inline(&self, ray: &Ray) -> bool {
        self.bvh.intersect_p_inline(ray)
    }

    /// The BSDF at a hit (`None` for pass-through surfaces); textures are
    /// filtered with the footprint of `rd` when given.
    #[inline]
    pub fn bsdf(&self, si: &SurfaceInteraction, rd: Option<&RayDifferential>) -> Option<Bsdf> {
        let i = self.shape_material[si.shape_id as usize] as usize;
        let ctx = if self.material_differentials[i] {
            TextureEvalContext::with_differentials(si, rd)
        } else {
            TextureEvalContext::from_interaction(si)
        };
        self.materials[i].bsdf(si, &ctx)
    }

    /// Index into [`Scene::materials`] of the hit surface's material.
    #[inline]
    pub fn material_index(&self, si: &SurfaceInteraction) -> usize {
        self.shape_material[si.shape_id as usize] as usize
    }

    /// The materials, indexed by [`Scene::material_index`].
    pub fn materials(&self) -> &[Arc<dyn Material>] {
        &self.materials
    }

    /// Per material (as [`Scene::materials`]): true if some shape has it.
    pub fn materials_in_use(&self) -> Vec<bool> {
        let mut used = vec![false; self.materials.len()];
        for &m in &self.shape_material {
            used[m as usize] = true;
        }
        used
    }

    /// True if some material's BSDF depends on texture differentials (so
    /// camera rays need theirs).
    pub fn uses_differentials(&self) -> bool {
        self.material_differentials.iter().any(|&d| d)
    }

    /// Index into [`Scene::lights`] of the area light of the hit surface.
    #[inline]
    pub fn area_light_index(&self, si: &SurfaceInteraction) -> Option<usize> {
        let base = *self.area_light_base.get(si.shape_id as usize)?;
        (base != NO_LIGHT).then(|| base as usize + si.sub_index as usize)
    }

    /// Radiance emitted by the hit surface towards `w`.
    #[inline]
    pub fn emitted(&self, si: &SurfaceInteraction, w: Vec3) -> Rgb {
        match self.area_light_index(si) {
            Some(i) => self.lights[i].l_emit(si.n, w),
            None => Rgb::BLACK,
        }
    }
}

use super::*;
use glam::Vec3;
use nyquist_scene::Rgb;
use nyquist_scene::params::{ParamData, ParamSet, SourceLoc};
use nyquist_scene::scene_desc::NamedDesc;
use std::path::PathBuf;

fn desc(kind: &str, params: ParamSet) -> MaterialDesc {
    let loc = SourceLoc {
        file: std::sync::Arc::new(PathBuf::from("scene.pbrt")),
        line: 12,
        column: 1,
    };
    let mut d = NamedDesc::new(kind).with_params(params);
    d.loc = Some(loc);
    MaterialDesc {
        name: None,
        desc: d,
    }
}

fn si() -> SurfaceInteraction {
    SurfaceInteraction {
        n: Vec3::Z,
        shading_n: Vec3::Z,
        dpdu: Vec3::X,
        shading_dpdu: Vec3::X,
        ..Default::default()
    }
}

#[test]
fn unknown_material_falls_back_to_matte_with_a_located_warning() {
    let mut w = Vec::new();
    let m = create_material(
        &desc("velvet", ParamSet::new()),
        &TextureTable::new(),
        &mut w,
    )
    .unwrap();
    assert_eq!(w.len(), 1);
    assert!(
        w[0].starts_with("scene.pbrt:12:1: unknown material \"velvet\""),
        "{}",
        w[0]
    );
    let s = si();
    let b = m
        .bsdf(&s, &TextureEvalContext::from_interaction(&s))
        .unwrap();
    let wo = Vec3::new(0.2, 0.1, 0.9).normalize();
    let wi = Vec3::new(-0.5, 0.3, 0.6).normalize();
    assert!((b.f(wo, wi, crate::bxdf::flags::ALL).g - 0.5 / std::f32::consts::PI).abs() < 1e-6);
}

#[test]
fn unknown_parameter_of_a_known_material_is_an_error() {
    let mut w = Vec::new();
    let e = create_material(
        &desc(
            "matte",
            ParamSet::new().with("Kx", ParamData::Rgb(vec![[1.0, 1.0, 1.0]])),
        ),
        &TextureTable::new(),
        &mut w,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("unknown parameter \"rgb Kx\" for Material \"matte\""),
        "{e}"
    );
}

#[test]
fn glass_reflects_four_percent_at_normal_incidence() {
    let mut w = Vec::new();
    let m = create_material(
        &desc("glass", ParamSet::new()),
        &TextureTable::new(),
        &mut w,
    )
    .unwrap();
    let s = si();
    let b = m
        .bsdf(&s, &TextureEvalContext::from_interaction(&s))
        .unwrap();
    use crate::bxdf::flags::*;
    let r = b
        .sample_f(Vec3::Z, [0.1, 0.5], REFLECTION | SPECULAR)
        .unwrap();
    assert!((r.f.r * r.wi.z - 0.04).abs() < 1e-6);
    let t = b
        .sample_f(Vec3::Z, [0.1, 0.5], TRANSMISSION | SPECULAR)
        .unwrap();
    assert!((t.wi - -Vec3::Z).length() < 1e-6);
    assert!((t.f.r * t.wi.z.abs() - 0.96 / 2.25).abs() < 1e-6);
}

#[test]
fn metal_and_plastic_reflect_plausibly() {
    let mut w = Vec::new();
    let t = TextureTable::new();
    let m = create_material(
        &desc(
            "metal",
            ParamSet::new().with("roughness", ParamData::Float(vec![0.2])),
        ),
        &t,
        &mut w,
    )
    .unwrap();
    let s = si();
    let ctx = TextureEvalContext::from_interaction(&s);
    let b = m.bsdf(&s, &ctx).unwrap();
    let wo = Vec3::new(0.3, 0.0, 1.0).normalize();
    let spec = crate::bxdf::reflect(wo, Vec3::Z);
    // Copper: red reflects more than blue.
    let f = b.f(wo, spec, crate::bxdf::flags::ALL);
    assert!(f.r > f.b && f.b > 0.0, "{f:?}");
    let p = create_material(&desc("plastic", ParamSet::new()), &t, &mut w).unwrap();
    let b = p.bsdf(&s, &ctx).unwrap();
    assert_eq!(b.len(), 2);
    assert!(w.is_empty());
    let _ = Rgb::BLACK;
}

#[test]
fn pbrt_v1_measured_materials_are_known_and_lafortune() {
    for name in [
        "bluepaint",
        "clay",
        "felt",
        "primer",
        "skin",
        "brushedmetal",
    ] {
        let mut w = Vec::new();
        let m =
            create_material(&desc(name, ParamSet::new()), &TextureTable::new(), &mut w).unwrap();
        assert!(w.is_empty(), "{name}: {w:?}");
        let s = si();
        let b = m
            .bsdf(&s, &TextureEvalContext::from_interaction(&s))
            .unwrap();
        assert_eq!(b.len(), 1, "{name}");
        let (fit, _) = measured::measured_fit(name).unwrap();
        let l = crate::bxdf::Lafortune { fit, glossy: false };
        let (wo, wi) = (
            Vec3::new(0.2, 0.1, 0.9).normalize(),
            Vec3::new(-0.5, 0.3, 0.6).normalize(),
        );
        assert_eq!(b.f(wo, wi, crate::bxdf::flags::ALL), l.f(wo, wi), "{name}");
    }
    // They take a bump map, and nothing else.
    let e = create_material(
        &desc(
            "bluepaint",
            ParamSet::new().with("Kd", ParamData::Rgb(vec![[0.1, 0.2, 0.3]])),
        ),
        &TextureTable::new(),
        &mut Vec::new(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("unknown parameter"), "{e}");
}

#[test]
fn shinymetal_and_translucent_have_pbrt_v1s_lobes() {
    let s = si();
    let ctx = TextureEvalContext::from_interaction(&s);
    let mut w = Vec::new();
    let m = create_material(
        &desc(
            "shinymetal",
            ParamSet::new()
                .with("Ks", ParamData::Rgb(vec![[0.5, 0.5, 0.5]]))
                .with("Kr", ParamData::Rgb(vec![[0.8, 0.8, 0.8]])),
        ),
        &TextureTable::new(),
        &mut w,
    )
    .unwrap();
    let b = m.bsdf(&s, &ctx).unwrap();
    assert_eq!(b.len(), 2);
    // The mirror reflects Kr at normal incidence (FresnelApproxEta inverted by FrCond).
    let wo = Vec3::Z;
    let r = b
        .sample_f(
            wo,
            [0.5, 0.5],
            crate::bxdf::flags::SPECULAR | crate::bxdf::flags::REFLECTION,
        )
        .unwrap();
    assert!((r.f.g * r.wi.z - 0.8).abs() < 1e-4, "{:?}", r.f);
    let t = create_material(
        &desc("translucent", ParamSet::new()),
        &TextureTable::new(),
        &mut w,
    )
    .unwrap();
    let b = t.bsdf(&s, &ctx).unwrap();
    assert_eq!(b.len(), 4);
    assert_eq!(
        b.num_components(crate::bxdf::flags::TRANSMISSION | crate::bxdf::flags::DIFFUSE),
        1
    );
    assert_eq!(
        b.num_components(crate::bxdf::flags::TRANSMISSION | crate::bxdf::flags::GLOSSY),
        1
    );
    // Diffuse transmission: reflect·Kd/π = 0.5/π below the surface, the same above.
    let wo = Vec3::new(0.1, 0.2, 0.9).normalize();
    let below = Vec3::new(0.8, -0.3, -0.5).normalize();
    let diffuse = crate::bxdf::flags::TRANSMISSION | crate::bxdf::flags::DIFFUSE;
    assert!((b.f(wo, below, diffuse).r - 0.5 / std::f32::consts::PI).abs() < 1e-6);
    assert!(w.is_empty(), "{w:?}");
}

#[test]
fn pbrt_v4_mix_chooses_the_second_material_with_probability_amount() {
    let t = TextureTable::new();
    let mut w = Vec::new();
    let mut named = NamedMaterials::new();
    for (name, r) in [("black", 0.0), ("white", 1.0)] {
        let mut d = desc(
            "diffuse",
            ParamSet::new().with("reflectance", ParamData::Float(vec![r])),
        );
        d.name = Some(name.into());
        named.insert(name.into(), create_material(&d, &t, &mut w).unwrap());
    }
    let mix = desc(
        "mix",
        ParamSet::new()
            .with(
                "materials",
                ParamData::Str(vec!["black".into(), "white".into()]),
            )
            .with("amount", ParamData::Float(vec![0.3])),
    );
    let m = create_material_with(&mix, &t, &named, &mut w).unwrap();
    let ctx = TextureEvalContext::default();
    let n = 20000;
    let mut white = 0;
    for i in 0..n {
        let mut s = si();
        s.p = Vec3::new(i as f32 * 0.37, (i % 101) as f32, 1.0);
        s.wo = Vec3::Z;
        let b = m.bsdf(&s, &ctx).unwrap();
        white += (b.len() == 1) as usize;
        // Deterministic: the same point and direction choose the same material.
        assert_eq!(m.bsdf(&s, &ctx).unwrap().len(), b.len());
    }
    let f = white as f64 / n as f64;
    assert!((f - 0.3).abs() < 0.015, "{f}");
    // pbrt-v3's spelling weights namedmaterial1 by amount.
    let v3 = desc(
        "mix",
        ParamSet::new()
            .with("namedmaterial1", ParamData::Str(vec!["white".into()]))
            .with("namedmaterial2", ParamData::Str(vec!["black".into()]))
            .with("amount", ParamData::Float(vec![1.0])),
    );
    let m = create_material_with(&v3, &t, &named, &mut w).unwrap();
    assert_eq!(m.bsdf(&si(), &ctx).unwrap().len(), 1);
    // An unknown name is an error at the parameter.
    let bad = desc(
        "mix",
        ParamSet::new().with(
            "materials",
            ParamData::Str(vec!["black".into(), "grey".into()]),
        ),
    );
    let e = create_material_with(&bad, &t, &named, &mut w).unwrap_err();
    assert!(
        e.to_string().contains("unknown named material \"grey\""),
        "{e}"
    );
}

#[test]
fn pbrt_v4_conductor_defaults_to_fitted_copper() {
    let t = TextureTable::new();
    let m = create_material(&desc("conductor", ParamSet::new()), &t, &mut Vec::new()).unwrap();
    let b = m.bsdf(&si(), &TextureEvalContext::default()).unwrap();
    // Smooth (roughness 0): a mirror whose normal-incidence colour is copper's.
    let s = b
        .sample(Vec3::Z, 0.5, [0.5, 0.5], crate::bxdf::flags::ALL)
        .unwrap();
    let f0 = s.f * s.wi.z;
    assert!(f0.r > f0.g && f0.g > f0.b && f0.r > 0.9, "{f0:?}");
}

#[test]
fn rough_glass_is_a_microfacet_dielectric_that_tends_to_smooth_glass() {
    let s = si();
    let ctx = TextureEvalContext::from_interaction(&s);
    let glass = |params: ParamSet| {
        let mut w = Vec::new();
        let m = create_material(&desc("glass", params), &TextureTable::new(), &mut w).unwrap();
        assert!(w.is_empty(), "{w:?}");
        m.bsdf(&s, &ctx).unwrap()
    };
    let rough = |r: f64, remap: bool| {
        ParamSet::new()
            .with("uroughness", ParamData::Float(vec![r]))
            .with("vroughness", ParamData::Float(vec![r]))
            .with("remaproughness", ParamData::Bool(vec![remap]))
    };
    // Rough: one lobe, reflection and transmission, glossy; pbrt-v3's roughness mapping.
    let b = glass(rough(0.3, false));
    assert_eq!(b.len(), 1);
    assert!(b.wants_uc());
    // Nearly smooth (α = 0.01): at normal incidence the reflected share is
    // the Fresnel reflectance ((1.5 - 1) / (1.5 + 1))² = 0.04 of smooth glass.
    let b = glass(rough(0.01, false));
    let wo = Vec3::Z;
    let n = 20_000;
    let (mut refl, mut count) = (0.0f64, 0);
    for i in 0..n {
        let u = [
            (i as f32 + 0.5) / n as f32,
            ((i as u64 * 2_654_435_761) % n as u64) as f32 / n as f32,
        ];
        let uc = ((i as u64 * 40_503) % n as u64) as f32 / n as f32;
        if let Some(bs) = b.sample(wo, uc, u, crate::bxdf::flags::ALL) {
            count += 1;
            if bs.wi.z > 0.0 && bs.pdf > 0.0 {
                refl += (bs.f.g * bs.wi.z.abs() / bs.pdf) as f64;
            }
        }
    }
    assert!(count > n * 9 / 10, "{count} samples of {n}");
    let r = refl / n as f64;
    assert!((r - 0.04).abs() < 0.002, "reflected share {r}");
    // remaproughness maps the roughness as pbrt-v3 does: different α, different lobe.
    let a = glass(rough(0.3, true));
    let wi = Vec3::new(0.3, 0.1, 0.95).normalize();
    let wo = Vec3::new(-0.2, 0.0, 0.98).normalize();
    let fa = a.f(wo, wi, crate::bxdf::flags::ALL);
    let fb = glass(rough(0.3, false)).f(wo, wi, crate::bxdf::flags::ALL);
    assert_ne!(fa, fb);
}

/// A texture that is not a constant (what differentials would filter).
#[derive(Debug)]
struct Varying;

impl crate::textures::Texture<f32> for Varying {
    fn evaluate(&self, _ctx: &TextureEvalContext) -> f32 {
        0.5
    }
}

impl crate::textures::Texture<Rgb> for Varying {
    fn evaluate(&self, _ctx: &TextureEvalContext) -> Rgb {
        Rgb::splat(0.5)
    }
}

/// Every material asks for texture differentials exactly when one of its
/// texture parameters is bound to a texture that is not constant: with
/// its defaults (constants) it asks for none, and with any one declared
/// texture parameter bound to a varying texture it asks for them. Bump
/// mapping (`bumpmap`) always asks (its step follows the differentials).
#[test]
fn materials_use_differentials_exactly_when_a_texture_varies() {
    let mut textures = TextureTable::new();
    textures.floats.insert("varying".into(), Arc::new(Varying));
    textures.spectra.insert("varying".into(), Arc::new(Varying));
    let build = |kind: &str, params: ParamSet| {
        let mut w = Vec::new();
        create_material(&desc(kind, params), &textures, &mut w)
    };
    let mut checked = 0;
    for info in material_infos() {
        let Ok(m) = build(info.name, ParamSet::new()) else {
            // Materials that need a parameter of their own to exist.
            assert!(
                ["mix", "measured"].contains(&info.name),
                "{} cannot be built from its defaults",
                info.name
            );
            continue;
        };
        assert!(
            !m.uses_differentials(),
            "{} with constant parameters",
            info.name
        );
        for p in info.params.iter().filter(|p| p.ty.ends_with("texture")) {
            let m = build(
                info.name,
                ParamSet::new().with(p.name, ParamData::Texture("varying".into())),
            )
            .unwrap_or_else(|e| panic!("{} with texture {}: {e}", info.name, p.name));
            assert!(
                m.uses_differentials(),
                "{} with a varying texture for {}",
                info.name,
                p.name
            );
            checked += 1;
        }
    }
    assert!(checked > 30, "{checked} texture parameters checked");
}

//! Every filter, integrator, material, light, texture and the film is
//! created from its declared parameters alone (the examples of required
//! parameters, nothing else), and then from every declared default given
//! explicitly, which must build the same thing: the defaults `nyquist list`
//! shows are the ones the factories use.

use std::path::{Path, PathBuf};

use nyquist_render::lights::{AreaLightSettings, create_light};
use nyquist_render::materials::{NamedMaterials, create_material, create_material_with};
use nyquist_render::nyquist_scene::info::ComponentInfo;
use nyquist_render::nyquist_scene::params::{Param, ParamData};
use nyquist_render::nyquist_scene::scene_desc::{LightDesc, MaterialDesc, NamedDesc, TextureDesc};
use nyquist_render::nyquist_scene::{ParamSet, Transform};
use nyquist_render::textures::TextureTable;
use nyquist_render::{
    FilmSettings, create_filter, create_integrator, filter_infos, integrator_infos, light_infos,
    material_infos, texture_infos,
};

/// The repository's root, against which file examples are resolved.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The examples of the required parameters, and with `all` every other
/// declared default that has a value.
fn params(info: &ComponentInfo, all: bool) -> ParamSet {
    let mut ps = ParamSet::new();
    for p in info.params {
        if all || p.default.is_required() {
            if let Some(data) = p.default.data(&root()) {
                ps.add(Param::new(p.name, data, None));
            }
        }
    }
    ps
}

/// `make` on the minimal and the explicit parameters gives the same `Debug` text.
fn same<T: std::fmt::Debug, E: std::fmt::Display>(
    what: &str,
    infos: &[ComponentInfo],
    make: impl Fn(&ComponentInfo, ParamSet) -> Result<T, E>,
) {
    assert!(!infos.is_empty());
    for info in infos {
        let minimal =
            make(info, params(info, false)).unwrap_or_else(|e| panic!("{what} {}: {e}", info.name));
        let explicit = make(info, params(info, true))
            .unwrap_or_else(|e| panic!("{what} {} with its declared defaults: {e}", info.name));
        assert_eq!(
            format!("{minimal:?}"),
            format!("{explicit:?}"),
            "{what} {}: the declared defaults are not the ones the factory uses",
            info.name
        );
    }
}

#[test]
fn filters_and_integrators_are_created_from_their_declarations() {
    same("filter", filter_infos(), |i, ps| {
        create_filter(&NamedDesc::new(i.name).with_params(ps))
    });
    same("integrator", integrator_infos(), |i, ps| {
        create_integrator(&NamedDesc::new(i.name).with_params(ps))
    });
}

#[test]
fn film_is_created_from_its_declarations() {
    same("film", nyquist_render::film::film_infos(), |i, ps| {
        FilmSettings::from_desc(&NamedDesc::new(i.name).with_params(ps))
    });
    let none = FilmSettings::from_desc(&NamedDesc::new("image")).unwrap();
    assert_eq!(none, FilmSettings::default());
}

#[test]
fn materials_are_created_from_their_declarations() {
    // `mix` picks between two named materials defined before it: it is
    // created with its two names (and their defaults) given.
    let t = TextureTable::new();
    let mut named = NamedMaterials::new();
    for name in ["a", "b"] {
        let d = MaterialDesc {
            name: Some(name.into()),
            desc: NamedDesc::new("diffuse"),
        };
        named.insert(
            name.into(),
            create_material(&d, &t, &mut Vec::new()).unwrap(),
        );
    }
    same("material", material_infos(), |i, mut ps| {
        if i.name == "mix" {
            ps.add(Param::new(
                "materials",
                ParamData::Str(vec!["a".into(), "b".into()]),
                None,
            ));
        }
        let desc = MaterialDesc {
            name: None,
            desc: NamedDesc::new(i.name).with_params(ps),
        };
        let mut warnings = Vec::new();
        let m = create_material_with(&desc, &t, &named, &mut warnings);
        assert!(warnings.is_empty(), "{}: {warnings:?}", i.name);
        m
    });
}

#[test]
fn lights_are_created_from_their_declarations() {
    let (area, sources): (Vec<ComponentInfo>, Vec<ComponentInfo>) =
        light_infos().iter().partition(|i| i.name == "area");
    assert_eq!(area.len(), 1);
    same("light", &sources, |i, ps| {
        let desc = LightDesc {
            desc: NamedDesc::new(i.name).with_params(ps),
            light_to_world: Transform::IDENTITY,
        };
        create_light(&desc, &mut Vec::new())
    });
    same("area light", &area, |i, ps| {
        AreaLightSettings::from_desc(&NamedDesc::new(i.name).with_params(ps))
    });
}

#[test]
fn textures_are_created_from_their_declarations() {
    for value_type in ["float", "spectrum"] {
        same("texture", texture_infos(), |i, ps| {
            let desc = TextureDesc {
                name: "t".into(),
                value_type: value_type.into(),
                desc: NamedDesc::new(i.name).with_params(ps),
                texture_to_world: Transform::IDENTITY,
            };
            let mut table = TextureTable::new();
            let mut warnings = Vec::new();
            table.add(&desc, &mut warnings)?;
            assert!(warnings.is_empty(), "{}: {warnings:?}", i.name);
            Ok::<_, nyquist_render::RenderError>(match value_type {
                "float" => format!("{:?}", table.floats["t"]),
                _ => format!("{:?}", table.spectra["t"]),
            })
        });
    }
}

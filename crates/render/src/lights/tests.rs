use super::*;
use crate::image_io::Image;
use nyquist_scene::Transform;
use nyquist_scene::params::ParamData;

fn light(kind: &str, params: ParamSet) -> Arc<dyn Light> {
    let d = LightDesc {
        desc: NamedDesc::new(kind).with_params(params),
        light_to_world: Transform::IDENTITY,
    };
    create_light(&d, &mut Vec::new()).unwrap()
}

#[test]
fn point_light_falls_off_with_the_square_of_distance() {
    let l = light(
        "point",
        ParamSet::new()
            .with("I", ParamData::Rgb(vec![[4.0, 4.0, 4.0]]))
            .with("from", ParamData::Point3(vec![[0.0, 2.0, 0.0]])),
    );
    let s = l.sample_li(Vec3::ZERO, [0.5, 0.5]).unwrap();
    assert_eq!(s.wi, Vec3::Y);
    assert_eq!(s.li, Rgb::splat(1.0));
    assert!(l.is_delta());
}

#[test]
fn spot_light_cone() {
    let s = SpotLight::new(Vec3::ZERO, Vec3::Z, Rgb::WHITE, 30.0, 5.0);
    assert_eq!(s.falloff(Vec3::Z), 1.0);
    assert_eq!(
        s.falloff(Vec3::new(
            0.0,
            31f32.to_radians().sin(),
            31f32.to_radians().cos()
        )),
        0.0
    );
    let mid = s.falloff(Vec3::new(
        0.0,
        27.5f32.to_radians().sin(),
        27.5f32.to_radians().cos(),
    ));
    assert!(mid > 0.0 && mid < 1.0);
}

#[test]
fn distant_light_direction_is_from_minus_to() {
    let l = light(
        "distant",
        ParamSet::new()
            .with("from", ParamData::Point3(vec![[0.0, 10.0, 0.0]]))
            .with("to", ParamData::Point3(vec![[0.0, 0.0, 0.0]]))
            .with("L", ParamData::Rgb(vec![[3.0, 3.0, 3.0]])),
    );
    let s = l.sample_li(Vec3::new(5.0, 1.0, 2.0), [0.1, 0.2]).unwrap();
    assert!((s.wi - Vec3::Y).length() < 1e-6);
    assert_eq!(s.li, Rgb::splat(3.0));
    assert_eq!(s.vis, Visibility::Infinite);
}

#[test]
fn missing_environment_map_is_a_warning_and_constant() {
    let d = LightDesc {
        desc: NamedDesc::new("infinite").with_params(
            ParamSet::new()
                .with(
                    "mapname",
                    ParamData::Str(vec!["/no/such/doge2_latlong.exr".into()]),
                )
                .with("L", ParamData::Rgb(vec![[0.5, 0.5, 0.5]])),
        ),
        light_to_world: Transform::IDENTITY,
    };
    let mut w = Vec::new();
    let l = create_light(&d, &mut w).unwrap();
    assert_eq!(w.len(), 1);
    assert!(w[0].contains("not found"), "{}", w[0]);
    assert_eq!(l.le(Vec3::new(0.3, 0.2, 0.9)), Rgb::splat(0.5));
}

#[test]
fn environment_map_sampling_matches_its_density() {
    // A 8x4 map, brighter in one texel (a mild contrast keeps the
    // stratified estimate's quadrature error small).
    let mut img = Image::new(8, 4, false);
    for p in img.pixels.iter_mut() {
        *p = [0.5, 0.5, 0.5, 1.0];
    }
    img.pixels[8 + 5] = [4.0, 4.0, 4.0, 1.0];
    let l = InfiniteLight::new(Transform::IDENTITY, Rgb::WHITE, Some(&img), 1);
    // E[Le / pdf] = ∫ Le dω: compare with a fine quadrature of le() over the sphere.
    let mut exact = 0.0f64;
    let q = 800;
    for i in 0..q {
        let z = -1.0 + 2.0 * (i as f64 + 0.5) / q as f64;
        for j in 0..2 * q {
            let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / (2 * q) as f64;
            let r = (1.0 - z * z).sqrt();
            let d = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
            exact += l.le(d).r as f64;
        }
    }
    exact *= 4.0 * std::f64::consts::PI / (2 * q * q) as f64;
    let n = 400;
    let mut est = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let u = [(i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32];
            if let Some(s) = l.sample_li(Vec3::ZERO, u) {
                assert!(
                    (s.pdf - l.pdf_li(Vec3::ZERO, s.wi)).abs() < 2e-3 * s.pdf,
                    "{} {}",
                    s.pdf,
                    l.pdf_li(Vec3::ZERO, s.wi)
                );
                est += (s.li.r / s.pdf) as f64;
            }
        }
    }
    est /= (n * n) as f64;
    assert!((est - exact).abs() < 0.01 * exact, "{est} vs {exact}");
}

#[test]
fn area_light_settings_and_errors() {
    let d = NamedDesc::new("area").with_params(
        ParamSet::new()
            .with("L", ParamData::Rgb(vec![[2.0, 2.0, 2.0]]))
            .with("nsamples", ParamData::Int(vec![8])),
    );
    let s = AreaLightSettings::from_desc(&d).unwrap();
    assert_eq!(s.n_samples, 8);
    assert_eq!(s.l, Rgb::splat(2.0));
    assert!(!s.two_sided);
    let d = NamedDesc::new("area")
        .with_params(ParamSet::new().with("powr", ParamData::Float(vec![2.0])));
    assert!(
        AreaLightSettings::from_desc(&d)
            .unwrap_err()
            .to_string()
            .contains("unknown parameter")
    );
    // pbrt-v4's power: Φ = π A L (twice for two-sided), whatever L was.
    let d = NamedDesc::new("diffuse").with_params(
        ParamSet::new()
            .with("L", ParamData::Rgb(vec![[3.0, 3.0, 3.0]]))
            .with("scale", ParamData::Float(vec![2.0]))
            .with("power", ParamData::Float(vec![100.0]))
            .with("twosided", ParamData::Bool(vec![true])),
    );
    let s = AreaLightSettings::from_desc(&d).unwrap();
    assert_eq!(s.l, Rgb::splat(6.0));
    let scaled = s.scaled_for_area(4.0);
    let phi = std::f32::consts::PI * 4.0 * 2.0 * scaled.l.luminance();
    assert!((phi - 100.0).abs() < 1e-3, "{phi}");
    let d = LightDesc {
        desc: NamedDesc::new("goniometric"),
        light_to_world: Transform::IDENTITY,
    };
    assert!(
        create_light(&d, &mut Vec::new())
            .unwrap_err()
            .to_string()
            .contains("unknown light")
    );
}

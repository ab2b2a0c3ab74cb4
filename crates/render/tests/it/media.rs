//! Participating media with the volpath integrator, against closed forms:
//! a purely absorbing medium attenuates an emitter by exp(−σa d) per
//! channel, and a non-absorbing medium inside a white furnace (a constant
//! environment of radiance 1 around a sphere of medium, the camera inside)
//! leaves radiance 1 everywhere, whatever σs and g.

use nyquist_render::{RenderOptions, Scene, render};

fn render_text(text: &str, spp: u32) -> nyquist_render::Image {
    let parsed = nyquist_pbrt::parse_str(text, "/virtual/media.pbrt", &Default::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(!parsed.scene.media.is_empty());
    let scene = Scene::build(&parsed.scene).unwrap();
    render(
        &scene,
        &RenderOptions {
            spp: Some(spp),
            ..Default::default()
        },
    )
    .unwrap()
    .image
}

#[test]
fn absorbing_medium_attenuates_by_beer_lambert() {
    let img = render_text(
        r#"MakeNamedMedium "ink" "string type" "homogeneous"
           "rgb sigma_a" [0.1 0.2 0.4] "rgb sigma_s" [0 0 0]
        MediumInterface "" "ink"
        LookAt 0 0 0  0 0 1  0 1 0
        Camera "perspective" "float fov" [4]
        Film "rgb" "integer xresolution" [8] "integer yresolution" [8]
        Sampler "independent"
        Integrator "volpath"
        WorldBegin
        AttributeBegin
          Translate 0 0 3
          AreaLightSource "diffuse" "rgb L" [1 1 1] "bool twosided" true
          Shape "trianglemesh" "point3 P" [-5 -5 0 5 -5 0 5 5 0 -5 5 0]
            "integer indices" [0 1 2 0 2 3]
        AttributeEnd
        "#,
        1024,
    );
    let m = img.block_mean(0, 0, img.width, img.height);
    for (c, sigma) in [0.1f64, 0.2, 0.4].iter().enumerate() {
        let want = (-3.0 * sigma).exp();
        assert!(
            (m[c] - want).abs() < 0.01 * want,
            "channel {c}: {} vs {want}",
            m[c]
        );
    }
}

#[test]
fn scattering_medium_in_a_white_furnace_stays_white() {
    let img = render_text(
        r#"MakeNamedMedium "fog" "string type" "homogeneous"
           "rgb sigma_a" [0 0 0] "rgb sigma_s" [0.5 1 2] "float g" [0.3]
        MediumInterface "" "fog"
        LookAt 0 0 0  0 0 1  0 1 0
        Camera "perspective" "float fov" [60]
        Film "rgb" "integer xresolution" [16] "integer yresolution" [16]
        Sampler "independent"
        Integrator "volpath" "integer maxdepth" [200]
        WorldBegin
        LightSource "infinite" "rgb L" [1 1 1]
        AttributeBegin
          MediumInterface "fog" ""
          Material "interface"
          Shape "sphere" "float radius" [1]
        AttributeEnd
        "#,
        256,
    );
    let m = img.block_mean(0, 0, img.width, img.height);
    for (c, v) in m.iter().enumerate() {
        assert!((v - 1.0).abs() < 0.02, "channel {c}: {v}");
    }
}

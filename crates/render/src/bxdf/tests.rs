//! Analytic checks of the lobes: Fresnel values, directions, normalisation,
//! reciprocity-free energy integrals and sampling densities.

use super::*;
use std::f64::consts::PI as PI64;

fn dir(theta: f32, phi: f32) -> Vec3 {
    Vec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// ∫ g(ω) dω over the upper hemisphere by the midpoint rule in (cos θ, φ).
fn hemisphere_integral(g: impl Fn(Vec3) -> f64, n: usize) -> f64 {
    let mut s = 0.0;
    for i in 0..n {
        let z = (i as f64 + 0.5) / n as f64;
        for j in 0..2 * n {
            let phi = 2.0 * PI64 * (j as f64 + 0.5) / (2 * n) as f64;
            let r = (1.0 - z * z).sqrt();
            let w = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
            s += g(w);
        }
    }
    s * 2.0 * PI64 / (2 * n * n) as f64
}

#[test]
fn dielectric_fresnel_values() {
    // Normal incidence: ((n1 - n2)/(n1 + n2))² = 0.04 for glass.
    assert!((fr_dielectric(1.0, 1.0, 1.5) - 0.04).abs() < 1e-6);
    // Same from inside (cos < 0 swaps the indices).
    assert!((fr_dielectric(-1.0, 1.0, 1.5) - 0.04).abs() < 1e-6);
    // Brewster's angle: the parallel part vanishes, R = r_perp²/2.
    let tb = 1.5f32.atan();
    let ct = (1.0 - (tb.sin() / 1.5).powi(2)).sqrt();
    let rs = (tb.cos() - 1.5 * ct) / (tb.cos() + 1.5 * ct);
    assert!((fr_dielectric(tb.cos(), 1.0, 1.5) - 0.5 * rs * rs).abs() < 1e-6);
    // Grazing incidence reflects everything.
    assert!((fr_dielectric(1e-6, 1.0, 1.5) - 1.0).abs() < 1e-4);
    // Total internal reflection beyond the critical angle from inside.
    let crit = (1.0f32 / 1.5).asin();
    assert_eq!(fr_dielectric(-(crit + 0.01).cos(), 1.0, 1.5), 1.0);
    assert!(fr_dielectric(-(crit - 0.05).cos(), 1.0, 1.5) < 1.0);
}

#[test]
fn conductor_fresnel_values() {
    let eta = Rgb::new(0.2, 1.0, 1.5);
    let k = Rgb::new(3.9, 2.4, 0.0);
    let r = fr_conductor(1.0, 1.0, eta, k);
    let normal = |n: f32, k: f32| ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
    assert!((r.r - normal(0.2, 3.9)).abs() < 1e-5);
    assert!((r.g - normal(1.0, 2.4)).abs() < 1e-5);
    // k = 0 reduces to the dielectric formula at every angle.
    for c in [0.1f32, 0.5, 0.9] {
        assert!((fr_conductor(c, 1.0, eta, k).b - fr_dielectric(c, 1.0, 1.5)).abs() < 1e-5);
    }
    assert!((fr_conductor(1e-5, 1.0, eta, k).r - 1.0).abs() < 1e-3);
}

#[test]
fn mirror_and_refraction_directions() {
    let wo = Vec3::new(1.0, 1.0, 1.0).normalize();
    assert!((reflect(wo, Vec3::Z) - Vec3::new(-1.0, -1.0, 1.0).normalize()).length() < 1e-6);
    let m = SpecularReflection {
        r: Rgb::WHITE,
        fresnel: Fresnel::NoOp,
    };
    let s = m.sample_f(wo).unwrap();
    assert!((s.wi - Vec3::new(-wo.x, -wo.y, wo.z)).length() < 1e-6);
    assert!((s.f.r * s.wi.z - 1.0).abs() < 1e-6);
    // Snell: sin θt = sin θi / 1.5 into glass, and the direction stays in the plane of incidence.
    let theta = 0.7f32;
    let wo = dir(theta, 0.3);
    let wt = refract(wo, Vec3::Z, 1.0 / 1.5).unwrap();
    assert!((wt.length() - 1.0).abs() < 1e-6);
    assert!(wt.z < 0.0);
    let sin_t = (wt.x * wt.x + wt.y * wt.y).sqrt();
    assert!((sin_t - theta.sin() / 1.5).abs() < 1e-6);
    assert!((wt.y / wt.x - wo.y / wo.x).abs() < 1e-5);
    // TIR from inside.
    assert!(refract(dir(1.2, 0.0), Vec3::Z, 1.5).is_none());
    // Energy: reflected + transmitted (undoing the (ηi/ηt)² radiance factor) = 1.
    let t = SpecularTransmission {
        t: Rgb::WHITE,
        eta_a: 1.0,
        eta_b: 1.5,
    };
    let st = t.sample_f(wo).unwrap();
    let fr = fr_dielectric(wo.z, 1.0, 1.5);
    let tr = st.f.r * st.wi.z.abs() * 1.5 * 1.5;
    assert!((fr + tr - 1.0).abs() < 1e-5, "{fr} + {tr}");
    // Leaving the glass the factor is the inverse.
    let back = t.sample_f(st.wi).unwrap();
    assert!((back.wi - wo).length() < 1e-5);
    let tr_back = back.f.r * back.wi.z.abs() / (1.5 * 1.5);
    assert!((tr_back - tr).abs() < 1e-5);
}

#[test]
fn microfacet_distributions_are_normalised() {
    for d in [
        MicrofacetDistribution::TrowbridgeReitz { ax: 0.3, ay: 0.3 },
        MicrofacetDistribution::TrowbridgeReitz { ax: 0.2, ay: 0.5 },
        MicrofacetDistribution::Beckmann { ax: 0.3, ay: 0.3 },
        MicrofacetDistribution::Blinn { exponent: 10.0 },
    ] {
        let i = hemisphere_integral(|w| d.d(w) as f64 * w.z as f64, 600);
        assert!((i - 1.0).abs() < 5e-3, "{d:?}: {i}");
        let p = hemisphere_integral(|w| d.pdf_wh(w) as f64, 600);
        assert!((p - 1.0).abs() < 5e-3, "{d:?}: pdf {p}");
    }
    assert!((roughness_to_alpha(1.0) - 1.62142).abs() < 1e-5);
    assert!(roughness_to_alpha(0.01) < roughness_to_alpha(0.1));
}

/// Checks that sampling is consistent with `f` and `pdf`: the sample
/// estimate of ∫ f cos equals the quadrature, and ∫ pdf ≤ 1.
fn check_lobe(b: Bxdf, wo: Vec3) {
    let quad = hemisphere_integral(|wi| (b.f(wo, wi).g * wi.z) as f64, 400);
    let pdf_int = hemisphere_integral(|wi| b.pdf(wo, wi) as f64, 400);
    assert!(pdf_int <= 1.0 + 1e-2, "{b:?}: ∫pdf = {pdf_int}");
    let n = 256;
    let mut est = 0.0f64;
    for i in 0..n {
        for j in 0..n {
            let u = [(i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32];
            if let Some(s) = b.sample_f(wo, u) {
                assert!(
                    (s.pdf - b.pdf(wo, s.wi)).abs() <= 1e-3 * s.pdf.max(1.0),
                    "{b:?}"
                );
                est += (s.f.g * s.wi.z.abs() / s.pdf) as f64;
            }
        }
    }
    est /= (n * n) as f64;
    assert!(
        (est - quad).abs() < 0.02 * quad.max(0.05),
        "{b:?}: sampled {est} vs quadrature {quad}"
    );
}

#[test]
fn lobes_sample_their_own_density() {
    let wo = dir(0.6, 0.4);
    check_lobe(Bxdf::Lambertian(Lambertian { r: Rgb::splat(0.8) }), wo);
    check_lobe(Bxdf::OrenNayar(OrenNayar::new(Rgb::splat(0.8), 20.0)), wo);
    check_lobe(
        Bxdf::TorranceSparrow(TorranceSparrow {
            r: Rgb::WHITE,
            distribution: MicrofacetDistribution::TrowbridgeReitz { ax: 0.4, ay: 0.4 },
            fresnel: Fresnel::Dielectric {
                eta_i: 1.0,
                eta_t: 1.5,
            },
        }),
        wo,
    );
    check_lobe(
        Bxdf::TorranceSparrow(TorranceSparrow {
            r: Rgb::WHITE,
            distribution: MicrofacetDistribution::Beckmann { ax: 0.3, ay: 0.3 },
            fresnel: Fresnel::NoOp,
        }),
        wo,
    );
    check_lobe(
        Bxdf::FresnelBlend(FresnelBlend {
            rd: Rgb::splat(0.5),
            rs: Rgb::splat(0.2),
            distribution: MicrofacetDistribution::TrowbridgeReitz { ax: 0.3, ay: 0.3 },
        }),
        wo,
    );
}

#[test]
fn lambertian_albedo_and_oren_nayar_at_sigma_zero() {
    let b = Lambertian { r: Rgb::splat(0.7) };
    let a = hemisphere_integral(|wi| (b.f(Vec3::Z, wi).r * wi.z) as f64, 200);
    assert!((a - 0.7).abs() < 1e-3);
    let on = OrenNayar::new(Rgb::splat(0.7), 0.0);
    let (wo, wi) = (dir(0.5, 0.1), dir(1.0, 2.0));
    assert!((on.f(wo, wi).r - 0.7 / std::f32::consts::PI).abs() < 1e-6);
}

#[test]
fn bsdf_frame_and_lobe_selection() {
    let n = Vec3::new(0.0, 1.0, 0.0);
    let mut bsdf = Bsdf::new(n, n, Vec3::X);
    bsdf.add(Bxdf::Lambertian(Lambertian { r: Rgb::splat(0.5) }));
    bsdf.add(Bxdf::SpecularReflection(SpecularReflection {
        r: Rgb::WHITE,
        fresnel: Fresnel::NoOp,
    }));
    let wo = Vec3::new(0.3, 0.8, 0.2).normalize();
    assert!((bsdf.to_world(bsdf.to_local(wo)) - wo).length() < 1e-6);
    // Only the specular lobe when asked for it.
    let s = bsdf
        .sample_f(wo, [0.3, 0.3], flags::REFLECTION | flags::SPECULAR)
        .unwrap();
    assert_eq!(s.sampled, flags::REFLECTION | flags::SPECULAR);
    assert!((s.wi - reflect(wo, n)).length() < 1e-5);
    // f ignores specular lobes and transmission pairs.
    let wi = Vec3::new(-0.2, 0.9, 0.1).normalize();
    assert!((bsdf.f(wo, wi, flags::ALL).r - 0.5 / std::f32::consts::PI).abs() < 1e-6);
    assert_eq!(bsdf.f(wo, -wi, flags::ALL), Rgb::BLACK);
    // Non-specular sampling only picks the diffuse lobe.
    let s = bsdf
        .sample_f(wo, [0.7, 0.2], flags::ALL & !flags::SPECULAR)
        .unwrap();
    assert_eq!(s.sampled, flags::REFLECTION | flags::DIFFUSE);
    assert!((s.pdf - bsdf.pdf(wo, s.wi, flags::ALL & !flags::SPECULAR)).abs() < 1e-5);
}

#[test]
fn lafortune_lobes_follow_pbrt_v1s_formula() {
    use crate::materials::measured::{BLUEPAINT, BRUSHEDMETAL, CLAY, measured_fit};
    let paint = Lafortune {
        fit: &BLUEPAINT,
        glossy: false,
    };
    // Normal incidence and exitance: R/π + Σ Cz^n (every Cz of bluepaint is positive).
    let f = paint.f(Vec3::Z, Vec3::Z);
    let red = 0.3094 / PI64
        + 0.803624f64.powf(21.820103)
        + 0.023123f64.powf(2.774499)
        + 0.706734f64.powf(66.899060);
    assert!((f.r as f64 - red).abs() < 1e-6 * red, "{} vs {red}", f.r);
    // A lobe whose base is negative adds nothing: clay's first lobe has Cz < 0.
    let clay = Lafortune {
        fit: &CLAY,
        glossy: false,
    };
    let g = clay.f(Vec3::Z, Vec3::Z).g as f64;
    let want = 0.260749 / PI64 + 0.679314f64.powf(9.055139) + 0.885239f64.powf(141.937171);
    assert!((g - want).abs() < 1e-6 * want, "{g} vs {want}");
    // In the mirror direction the forward lobes (Cx < 0) peak: (|Cx| sin² + Cz cos²)^n.
    let (wo, wi) = (dir(0.5, 0.0), dir(0.5, std::f32::consts::PI));
    let (s2, c2) = (0.5f64.sin().powi(2), 0.5f64.cos().powi(2));
    let blue = 0.70837 / PI64
        + (0.670982 * -s2 + 0.586674 * c2).max(0.0).powf(7.472717)
        + (0.477976 * s2 + 0.227295 * c2).powf(3.677653)
        + (1.026588 * s2 + 0.687715 * c2).powf(57.489181);
    assert!((paint.f(wo, wi).b as f64 - blue).abs() < 1e-5 * blue);
    // Reciprocal, and each channel's albedo below 1 away from grazing (the
    // fits are not energy-conserving there: brushed metal's green albedo
    // at θ = 1.3 is 1.04).
    for theta in [0.1f32, 0.5, 0.9] {
        let wo = dir(theta, 0.3);
        let wi = dir(0.9, 2.0);
        for fit in [
            "bluepaint",
            "clay",
            "felt",
            "primer",
            "skin",
            "brushedmetal",
        ] {
            let (fit, glossy) = measured_fit(fit).unwrap();
            let l = Lafortune { fit, glossy };
            assert_eq!(l.f(wo, wi), l.f(wi, wo));
            for c in 0..3 {
                let a = hemisphere_integral(|w| (l.f(wo, w).component(c) * w.z) as f64, 300);
                assert!(
                    a > 0.0 && a < 1.0,
                    "{fit:?} channel {c} at θ {theta}: albedo {a}"
                );
            }
        }
    }
    let metal = Bxdf::Lafortune(Lafortune {
        fit: &BRUSHEDMETAL,
        glossy: true,
    });
    assert_eq!(metal.flags(), flags::REFLECTION | flags::GLOSSY);
    assert_eq!(
        Bxdf::Lafortune(paint).flags(),
        flags::REFLECTION | flags::DIFFUSE
    );
    check_lobe(Bxdf::Lafortune(paint), dir(0.6, 0.4));
    check_lobe(Bxdf::Lafortune(clay), dir(1.1, 0.4));
}

#[test]
fn brdf_to_btdf_mirrors_its_lobe_into_transmission() {
    let glossy = TorranceSparrow {
        r: Rgb::WHITE,
        distribution: MicrofacetDistribution::Blinn { exponent: 10.0 },
        fresnel: Fresnel::Dielectric {
            eta_i: 1.5,
            eta_t: 1.0,
        },
    };
    let wo = dir(0.6, 0.4);
    for lobe in [
        ReflectionLobe::Lambertian(Lambertian { r: Rgb::splat(0.6) }),
        ReflectionLobe::TorranceSparrow(glossy),
    ] {
        let b = BrdfToBtdf { lobe };
        let reflected = match lobe {
            ReflectionLobe::Lambertian(l) => Bxdf::Lambertian(l),
            ReflectionLobe::TorranceSparrow(t) => Bxdf::TorranceSparrow(t),
        };
        let wi = dir(2.3, 1.9);
        assert!(wi.z < 0.0);
        assert_eq!(b.f(wo, wi), reflected.f(wo, other_hemisphere(wi)));
        assert_eq!(b.pdf(wo, wi), reflected.pdf(wo, other_hemisphere(wi)));
        assert_eq!(b.f(wo, other_hemisphere(wi)), Rgb::BLACK);
        // Sampling is consistent with f and pdf over the lower hemisphere.
        let quad = hemisphere_integral(|w| (b.f(wo, other_hemisphere(w)).g * w.z) as f64, 400);
        let n = 256;
        let mut est = 0.0f64;
        for i in 0..n {
            for j in 0..n {
                let u = [(i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32];
                if let Some(s) = b.sample_f(wo, u) {
                    assert!(s.wi.z < 0.0);
                    assert!((s.pdf - b.pdf(wo, s.wi)).abs() <= 1e-3 * s.pdf.max(1.0));
                    assert_eq!(s.sampled, b.flags());
                    est += (s.f.g * s.wi.z.abs() / s.pdf) as f64;
                }
            }
        }
        est /= (n * n) as f64;
        assert!((est - quad).abs() < 0.02 * quad, "{b:?}: {est} vs {quad}");
    }
}

#[test]
fn approximate_conductor_fresnel_inverts_approx_eta() {
    // At normal incidence with k = 0 pbrt-v1's FrCond is ((η − 1)/(η + 1))²,
    // and FresnelApproxEta picks the η that gives back the reflectance.
    for r in [0.04f32, 0.3, 0.9] {
        let eta = approx_eta(Rgb::splat(r));
        let back = fr_conductor_approx(1.0, eta, Rgb::BLACK);
        assert!((back.g - r).abs() < 1e-5, "{r}: {back:?}");
    }
    // With k = 0 it agrees with the exact formula at normal incidence, and
    // reflects everything at grazing incidence.
    let (eta, k) = (Rgb::new(0.2, 1.1, 2.0), Rgb::new(3.9, 2.4, 1.0));
    let exact = fr_conductor(1.0, 1.0, eta, k);
    let approx = fr_conductor_approx(1.0, eta, k);
    assert!((exact.r - approx.r).abs() < 1e-5 && (exact.b - approx.b).abs() < 1e-5);
    assert!((fr_conductor_approx(0.0, eta, k).g - 1.0).abs() < 1e-6);
}

#[test]
fn a_lone_lambertian_samples_as_the_general_path() {
    // Bsdf::sample_f's one-Lambertian path against the general one
    // (sample_f_component with the component value 0 picks the same lobe
    // with the sample unchanged), bit for bit, including shading normals
    // that differ from the geometric one (samples of the other kind).
    let mut u = 0x2545_f491u32;
    let mut next = || {
        u = u.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (u >> 8) as f32 / (1u32 << 24) as f32
    };
    for k in 0..2000 {
        let ng = dir(next() * 3.0, next() * 6.2);
        let ns = (ng + dir(next() * 3.0, next() * 6.2) * 0.4).normalize();
        let mut b = Bsdf::new(ng, ns, dir(next() * 3.0, next() * 6.2));
        b.add(Bxdf::Lambertian(Lambertian {
            r: Rgb::new(next(), next(), next()),
        }));
        let wo = dir(next() * 3.1, next() * 6.2);
        let s = [next(), next()];
        let flags = if k % 2 == 0 {
            flags::ALL
        } else {
            flags::ALL & !flags::SPECULAR
        };
        assert_eq!(
            b.sample_f(wo, s, flags),
            b.sample_f_component(wo, s, 0.0, flags),
            "wo {wo:?}, u {s:?}"
        );
    }
}

//! Each sampler parameter is declared once (`param_info`): the factory reads
//! its default from the same declaration `nyquist list` shows. Every
//! registered sampler is created from its declared defaults alone, and giving
//! every declared default explicitly changes no value.

use crate::digests::digest;
use nyquist_sampling::{SamplerContext, SamplerParams, create_sampler, sampler_infos};

#[test]
fn every_sampler_is_created_from_its_declared_defaults() {
    let ctx = SamplerContext {
        resolution: [32, 32],
        seed: 5,
    };
    for info in sampler_infos() {
        let mut implicit = create_sampler(info.name, &SamplerParams::new(), ctx)
            .unwrap_or_else(|e| panic!("{}: {e}", info.name));
        let mut explicit_params = SamplerParams::new();
        for p in info.params {
            if let Some(v) = p.default.value() {
                explicit_params.set(p.name, v);
            }
        }
        let mut explicit = create_sampler(info.name, &explicit_params, ctx)
            .unwrap_or_else(|e| panic!("{} with its declared defaults: {e}", info.name));
        assert_eq!(
            implicit.samples_per_pixel(),
            explicit.samples_per_pixel(),
            "{}",
            info.name
        );
        assert_eq!(
            digest(&mut *implicit),
            digest(&mut *explicit),
            "{}: the declared defaults are not the ones the factory uses",
            info.name
        );
    }
}

#[test]
fn declarations_are_consistent() {
    for info in sampler_infos() {
        for (i, p) in info.params.iter().enumerate() {
            assert!(
                !info.params[..i].iter().any(|q| q.name == p.name),
                "{}: \"{}\" declared twice",
                info.name,
                p.name
            );
            assert_eq!(
                p.ty == "string",
                !p.choices.is_empty(),
                "{} {}",
                info.name,
                p.name
            );
            // A choice parameter's doc names every choice, and its default is one.
            for c in p.choices {
                assert!(p.doc.contains(c), "{} {}: doc omits {c}", info.name, p.name);
            }
            if !p.choices.is_empty() {
                assert!(p.choices.contains(&p.default.to_string().as_str()));
            }
        }
    }
}

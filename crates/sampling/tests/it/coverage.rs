//! Every registered sampler is tested: the property tests run over
//! `common::configurations()`, which is read from the registry, and this test
//! fails when a registered sampler lacks what those tests need to say
//! something about it (a row of expectations, a structure test, recorded
//! digests).

use crate::common::{self, EXPECTATIONS};
use crate::digests::EXPECTED;
use nyquist_sampling::{ParamDefault, ParamValue, sampler_infos};

/// The source of the named `#[test]` function, if one of the property-test
/// files has it.
fn test_body(name: &str) -> Option<&'static str> {
    let sources = [include_str!("patterns.rs"), include_str!("samplers.rs")];
    let head = format!("#[test]\nfn {name}()");
    sources.iter().find_map(|src| {
        let start = src.find(&head)?;
        let rest = &src[start + head.len()..];
        Some(&rest[..rest.find("\n#[test]").unwrap_or(rest.len())])
    })
}

#[test]
fn every_registered_sampler_has_property_coverage() {
    let configs = common::configurations();
    let mut missing = Vec::new();
    for info in sampler_infos() {
        let name = info.name;
        let Some(e) = EXPECTATIONS.iter().find(|e| e.sampler == name) else {
            missing.push(format!("{name}: no row in common::EXPECTATIONS"));
            continue;
        };
        if e.structure.is_empty() && e.no_structure_because.is_empty() {
            missing.push(format!("{name}: no structure test and no reason why"));
        }
        for t in e.structure {
            match test_body(t) {
                None => missing.push(format!("{name}: structure test {t} does not exist")),
                Some(body) if !body.contains(&format!("\"{name}\"")) => {
                    missing.push(format!("{name}: structure test {t} never creates it"))
                }
                Some(_) => {}
            }
        }
        let own: Vec<_> = configs.iter().filter(|(n, _)| *n == name).collect();
        if own.is_empty() {
            missing.push(format!("{name}: not in common::configurations()"));
        }
        for (n, params) in own {
            let lbl = common::label(n, params);
            if !EXPECTED.iter().any(|(l, _)| *l == lbl) {
                missing.push(format!("{lbl}: no recorded digest"));
            }
        }
        // Every value of every choice parameter is exercised.
        for p in info.params {
            for c in p.choices {
                let used = *c == p.default.to_string()
                    || configs.iter().any(|(n, ps)| {
                        *n == name
                            && ps
                                .iter()
                                .any(|(k, v)| *k == p.name && *v == ParamValue::Str(c.to_string()))
                    });
                if !used {
                    missing.push(format!("{name}: {}={c} is never tested", p.name));
                }
            }
        }
    }
    for e in EXPECTATIONS {
        if !sampler_infos().iter().any(|i| i.name == e.sampler) {
            missing.push(format!(
                "{}: a row for a sampler that is not registered",
                e.sampler
            ));
        }
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}

/// The configurations are every combination of the bool and choice values
/// (the count is the product of the choice counts), each once.
#[test]
fn configurations_are_every_combination_of_the_declared_choices() {
    let configs = common::configurations();
    for info in sampler_infos() {
        let want: usize = info
            .params
            .iter()
            .map(|p| match p.default {
                ParamDefault::Bool(_) => 2,
                ParamDefault::Str(_) => p.choices.len(),
                _ => 1,
            })
            .product();
        let got = configs.iter().filter(|(n, _)| *n == info.name).count();
        assert_eq!(got, want, "{}", info.name);
    }
    let labels: std::collections::HashSet<String> =
        configs.iter().map(|(n, p)| common::label(n, p)).collect();
    assert_eq!(labels.len(), configs.len());
}

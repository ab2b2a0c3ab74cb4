//! A render that fails does not stop the study: the report lists it and
//! the other images are measured as usual.

use crate::common::{self, tiny_scene};

use nyquist_study::{NyquistBackend, Study, run_loaded_study};

#[test]
fn failed_renders_are_reported_and_the_rest_is_measured() {
    let dir = tempfile::tempdir().unwrap();
    tiny_scene(dir.path());
    let text = r#"
[study]
name = "f"
title = "F"
[[sampler]]
label = "ok"
name = "random"
[[sampler]]
label = "bad"
name = "broken"
[[scene]]
id = "s"
path = "scene/tiny.pbrt"
pbrt_version = 3
resolution = [8, 8]
reference = { sampler = "ok", spp = 16 }
[[scene]]
id = "missing"
path = "scene/missing.pbrt"
pbrt_version = 3
reference = { sampler = "ok", spp = 16 }
[[experiment]]
id = "e"
title = "E"
scene = "s"
samplers = ["ok", "bad"]
spp = [1]
[[experiment]]
id = "m"
title = "M"
scene = "missing"
samplers = ["ok"]
spp = [1]
"#;
    let path = dir.path().join("f.toml");
    std::fs::write(&path, text).unwrap();
    let study = Study::load(&path).unwrap();
    let opts = common::quiet_options(dir.path().join("out"));
    let outcome = run_loaded_study(&study, &opts, &NyquistBackend::new()).unwrap();
    // the broken sampler, and the reference and image of the missing scene
    assert_eq!(outcome.failures.len(), 3, "{:?}", outcome.failures);
    let broken = outcome
        .failures
        .iter()
        .find(|(j, _)| j.contains("broken"))
        .expect("the broken sampler failed");
    assert!(broken.1.contains("broken"), "{broken:?}");
    assert!(
        outcome
            .failures
            .iter()
            .any(|(_, m)| m.contains("scene file not found")),
        "{:?}",
        outcome.failures
    );
    let rows: Vec<_> = outcome
        .summary
        .configs
        .iter()
        .filter(|c| c.experiment == "e")
        .collect();
    assert!(rows[0].seeds[0].rmse.is_some() && rows[0].seeds[0].error.is_none());
    assert!(
        rows[1].seeds[0].rmse.is_none()
            && rows[1].seeds[0]
                .error
                .as_deref()
                .unwrap()
                .contains("broken")
    );
    let html = std::fs::read_to_string(outcome.index_html).unwrap();
    assert!(html.contains("Renders that failed") && html.contains("broken"));
}

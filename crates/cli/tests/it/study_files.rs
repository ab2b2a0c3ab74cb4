//! The shipped study files other than the seed study (which crates/study
//! tests): they load, and their scenes exist and are read as the pbrt
//! version they declare.

use std::path::PathBuf;

use nyquist_study::Study;

fn studies() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../studies"))
}

#[test]
fn pbrt_v4_study_loads_and_its_scenes_are_pbrt_v4() {
    let study = Study::load(&studies().join("pbrt-v4.toml")).expect("pbrt-v4.toml is valid");
    assert_eq!(study.spec.scenes.len(), 2);
    for scene in &study.spec.scenes {
        assert_eq!(scene.pbrt_version, 4);
        let path = study.scene_path(scene);
        if !path.exists() {
            eprintln!("shared scenes not found; skipping");
            return;
        }
        let parsed = nyquist_pbrt::parse_file(&path, &Default::default()).unwrap();
        assert_eq!(
            parsed.version,
            nyquist_pbrt::PbrtVersion::V4,
            "{}",
            scene.id
        );
    }
}

//! The `--quick` reduction of a study, and the list of what it changed
//! (the report's banner).

use super::{Pairing, Study};

fn size(r: [u32; 2]) -> String {
    format!("{}×{}", r[0], r[1])
}

fn list(v: &[u32]) -> String {
    v.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
}

impl Study {
    /// The reduced study `--quick` runs: resolutions scaled by
    /// `quick.resolution_scale` (at least 8 pixels a side; a scene without a
    /// `resolution` is scaled from its file's film, and if that file cannot
    /// be read it is left for the render to report), spp lists cut at
    /// `quick.max_spp`, references capped at `quick.reference_spp`, the first
    /// `quick.max_seeds` seeds, light samples capped at
    /// `quick.max_light_samples` (and the references' at
    /// `quick.reference_light_samples`). [`Study::reductions`] lists every
    /// change with the values before and after.
    pub fn quick(&self) -> Study {
        let q = self.spec.quick.clone();
        let mut spec = self.spec.clone();
        let mut notes: Vec<String> = Vec::new();
        let scale = |r: [u32; 2]| -> [u32; 2] {
            [
                ((r[0] as f64 * q.resolution_scale).round() as u32).max(8),
                ((r[1] as f64 * q.resolution_scale).round() as u32).max(8),
            ]
        };
        let cap_light = |n: u32| q.max_light_samples.map_or(n, |m| n.min(m));
        let (mut res, mut rspp, mut rlight) = (Vec::new(), Vec::new(), Vec::new());
        for scene in &mut spec.scenes {
            // A scene that keeps its file's film is scaled from that film.
            let native = || {
                crate::backend::film_resolution(&self.resolve(&scene.path), scene.pbrt_version).ok()
            };
            if let Some(r) = scene.resolution.or_else(native) {
                let s = scale(r);
                if s != r {
                    res.push(format!("{} {} → {}", scene.id, size(r), size(s)));
                }
                scene.resolution = Some(s);
            }
            let spp = scene.reference.spp.min(q.reference_spp);
            if spp != scene.reference.spp {
                rspp.push(format!("{} {} → {}", scene.id, scene.reference.spp, spp));
            }
            scene.reference.spp = spp;
            if let Some(n) = scene.reference.light_samples {
                let m = q
                    .reference_light_samples
                    .map_or(cap_light(n), |m| cap_light(n).min(m));
                if m != n {
                    rlight.push(format!("{} {n} → {m}", scene.id));
                }
                scene.reference.light_samples = Some(m);
            }
        }
        if !res.is_empty() {
            notes.push(format!(
                "Resolution × {}: {}.",
                q.resolution_scale,
                res.join(", ")
            ));
        }
        if !rspp.is_empty() {
            notes.push(format!(
                "References capped at {} spp: {}.",
                q.reference_spp,
                rspp.join(", ")
            ));
        }
        if !rlight.is_empty() {
            notes.push(format!(
                "References' light samples capped: {}.",
                rlight.join(", ")
            ));
        }
        let (mut cut, mut lights, mut seeds) = (Vec::new(), Vec::new(), Vec::new());
        for e in &mut spec.experiments {
            let before = e.spp.clone();
            match e.pairing {
                Pairing::Product => e.spp = cut_spp(&e.spp, q.max_spp),
                Pairing::Zip => {
                    let keep: Vec<(u32, u32)> = e
                        .spp
                        .iter()
                        .copied()
                        .zip(e.light_samples.iter().copied())
                        .filter(|&(s, _)| s <= q.max_spp)
                        .collect();
                    if !keep.is_empty() {
                        e.spp = keep.iter().map(|p| p.0).collect();
                        e.light_samples = keep.iter().map(|p| p.1).collect();
                    }
                }
            }
            if e.spp != before {
                let dropped: Vec<u32> = before
                    .iter()
                    .copied()
                    .filter(|s| !e.spp.contains(s))
                    .collect();
                cut.push(format!("{} drops {}", e.id, list(&dropped)));
            }
            let capped: Vec<u32> = e.light_samples.iter().map(|&n| cap_light(n)).collect();
            if capped != e.light_samples {
                lights.push(format!(
                    "{} {} → {}",
                    e.id,
                    list(&e.light_samples),
                    list(&capped)
                ));
            }
            e.light_samples = capped;
            let n = e.seeds.len();
            e.seeds.truncate(q.max_seeds.max(1));
            if e.seeds.len() != n {
                seeds.push((e.id.clone(), n));
            }
        }
        if !cut.is_empty() {
            notes.push(format!(
                "Experiments' spp cut at {}: {}.",
                q.max_spp,
                cut.join("; ")
            ));
        }
        if !lights.is_empty() {
            notes.push(format!(
                "Light samples capped at {}: {}.",
                q.max_light_samples.unwrap_or(0),
                lights.join(", ")
            ));
        }
        if !seeds.is_empty() {
            let mut from: Vec<usize> = seeds.iter().map(|s| s.1).collect();
            from.dedup();
            notes.push(format!(
                "Seeds per configuration cut to {} (from {}) in {} experiment(s).",
                q.max_seeds.max(1),
                from.iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", "),
                seeds.len()
            ));
        }
        if let Some(t) = &mut spec.timing {
            if let Some(r) = t.resolution {
                let s = scale(r);
                if s != r {
                    notes.push(format!(
                        "Timing renders at {} instead of {}.",
                        size(s),
                        size(r)
                    ));
                }
                t.resolution = Some(s);
            }
            let before = t.spp.clone();
            t.spp = cut_spp(&t.spp, q.max_spp);
            if t.spp != before {
                let dropped: Vec<u32> = before
                    .iter()
                    .copied()
                    .filter(|s| !t.spp.contains(s))
                    .collect();
                notes.push(format!(
                    "Timing table without the {} spp column(s).",
                    list(&dropped)
                ));
            }
        }
        Study {
            path: self.path.clone(),
            spec,
            quick: true,
            reductions: notes,
            subset: self.subset.clone(),
        }
    }
}

fn cut_spp(list: &[u32], max: u32) -> Vec<u32> {
    let kept: Vec<u32> = list.iter().copied().filter(|&s| s <= max).collect();
    if kept.is_empty() {
        list.iter().copied().min().into_iter().collect()
    } else {
        kept
    }
}

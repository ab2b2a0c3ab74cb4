//! Validation of a parsed study file: cross references, ranges and the
//! title and caption templates; every error names the key.

use super::{Pairing, Study, unique};
use crate::error::StudyError;

impl Study {
    pub(crate) fn invalid(&self, message: String) -> StudyError {
        StudyError::Invalid {
            path: self.path.clone(),
            message,
        }
    }

    /// Checks cross references and ranges; errors name the key.
    pub fn validate(&self) -> Result<(), StudyError> {
        let s = &self.spec;
        unique(self, "sampler", s.samplers.iter().map(|x| &x.label))?;
        for x in &s.samplers {
            // The sample count is each experiment's spp (nyquist_sampling::set_spp gives it).
            if let Some(k) = nyquist_sampling::registry::COUNT_PARAMS
                .iter()
                .find(|k| x.params.contains_key(**k))
            {
                return Err(self.invalid(format!(
                    "sampler \"{}\": params.{k}: the sample count is not a sampler parameter here; each experiment's spp sets it",
                    x.label
                )));
            }
        }
        unique(self, "filter", s.filters.iter().map(|x| &x.label))?;
        unique(self, "scene", s.scenes.iter().map(|x| &x.id))?;
        unique(self, "experiment", s.experiments.iter().map(|x| &x.id))?;
        for id in s
            .scenes
            .iter()
            .map(|x| &x.id)
            .chain(s.experiments.iter().map(|x| &x.id))
        {
            if id.is_empty()
                || !id
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
            {
                return Err(self.invalid(format!(
                    "id \"{id}\": use letters, digits, '-' and '_' only"
                )));
            }
        }
        for scene in &s.scenes {
            let at = format!("scene \"{}\"", scene.id);
            if !(1..=4).contains(&scene.pbrt_version) {
                return Err(self.invalid(format!(
                    "{at}: pbrt_version = {}: expected 1, 2, 3 or 4",
                    scene.pbrt_version
                )));
            }
            if let Some([w, h]) = scene.resolution
                && (w == 0 || h == 0)
            {
                return Err(self.invalid(format!("{at}: resolution must be positive")));
            }
            if !(scene.cost_scale.is_finite() && scene.cost_scale > 0.0) {
                return Err(self.invalid(format!(
                    "{at}: cost_scale = {}: expected a positive number",
                    scene.cost_scale
                )));
            }
            self.check_sampler(
                &format!("{at}: reference.sampler"),
                &scene.reference.sampler,
            )?;
            if scene.reference.spp == 0 {
                return Err(self.invalid(format!("{at}: reference.spp must be at least 1")));
            }
            for (name, crop) in &scene.crops {
                if !window_ok(crop.window) {
                    return Err(self.invalid(format!(
                        "{at}: crops.{name}.window = {:?}: expected [x0, x1, y0, y1] with 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1",
                        crop.window
                    )));
                }
            }
        }
        for e in &s.experiments {
            let at = format!("experiment \"{}\"", e.id);
            let scene = self.scene(&e.scene).ok_or_else(|| {
                self.invalid(format!(
                    "{at}: scene = \"{}\" is not a [[scene]] id",
                    e.scene
                ))
            })?;
            if e.samplers.is_empty() {
                return Err(self.invalid(format!("{at}: samplers is empty")));
            }
            for l in &e.samplers {
                self.check_sampler(&format!("{at}: samplers"), l)?;
            }
            for l in &e.filters {
                self.check_filter(&format!("{at}: filters"), l)?;
            }
            if e.spp.is_empty() || e.spp.contains(&0) {
                return Err(self.invalid(format!(
                    "{at}: spp must be a non-empty list of positive counts"
                )));
            }
            if e.seeds.is_empty() {
                return Err(self.invalid(format!("{at}: seeds is empty")));
            }
            self.check_template(&format!("{at}: title"), &e.title)?;
            self.check_template(&format!("{at}: caption"), &e.caption)?;
            if e.light_samples.contains(&0) {
                return Err(self.invalid(format!("{at}: light_samples must be positive")));
            }
            if e.pairing == Pairing::Zip && e.light_samples.len() != e.spp.len() {
                return Err(self.invalid(format!(
                    "{at}: pairing = \"zip\" needs spp and light_samples of equal length ({} vs {})",
                    e.spp.len(),
                    e.light_samples.len()
                )));
            }
            if let Some(w) = e.crop_window
                && !window_ok(w)
            {
                return Err(self.invalid(format!(
                    "{at}: crop_window = {w:?}: expected [x0, x1, y0, y1] with 0 <= x0 < x1 <= 1 and 0 <= y0 < y1 <= 1"
                )));
            }
            for c in &e.crops {
                if !scene.crops.contains_key(c) {
                    return Err(self.invalid(format!(
                        "{at}: crops: \"{c}\" is not a crop of scene \"{}\"",
                        scene.id
                    )));
                }
            }
            for l in e.notes.keys() {
                if !e.samplers.contains(l) {
                    return Err(self.invalid(format!(
                        "{at}: notes.{l}: not one of this experiment's samplers"
                    )));
                }
            }
        }
        for (i, q) in s.questions.iter().enumerate() {
            let at = format!("question {}", i + 1);
            if q.experiments.is_empty() || q.baseline.is_empty() {
                return Err(
                    self.invalid(format!("{at}: experiments and baseline must not be empty"))
                );
            }
            for id in &q.experiments {
                let Some(e) = s.experiments.iter().find(|e| &e.id == id) else {
                    return Err(self.invalid(format!(
                        "{at}: experiments: \"{id}\" is not an [[experiment]] id{}",
                        nyquist_sampling::suggest::did_you_mean(
                            id,
                            s.experiments.iter().map(|e| e.id.as_str())
                        )
                    )));
                };
                for l in &q.baseline {
                    if !e.samplers.contains(l) {
                        return Err(self.invalid(format!(
                            "{at}: baseline: \"{l}\" is not a sampler of experiment \"{id}\""
                        )));
                    }
                }
                for n in &q.spp {
                    if !e.spp.contains(n) {
                        return Err(self.invalid(format!(
                            "{at}: spp: experiment \"{id}\" has no {n} spp level"
                        )));
                    }
                }
            }
        }
        if let Some(t) = &s.timing {
            self.check_template("timing: caption", &t.caption)?;
            if self.scene(&t.scene).is_none() {
                return Err(self.invalid(format!(
                    "timing: scene = \"{}\" is not a [[scene]] id",
                    t.scene
                )));
            }
            for l in &t.samplers {
                self.check_sampler("timing: samplers", l)?;
            }
            if let Some(f) = &t.filter {
                self.check_filter("timing: filter", f)?;
            }
            if t.spp.is_empty() || t.spp.contains(&0) {
                return Err(
                    self.invalid("timing: spp must be a non-empty list of positive counts".into())
                );
            }
        }
        if let Some(p) = &s.patterns {
            for l in &p.samplers {
                self.check_sampler("patterns: samplers", l)?;
            }
            if p.spp == 0 || p.pixels[0] == 0 || p.pixels[1] == 0 {
                return Err(self.invalid("patterns: spp and pixels must be positive".into()));
            }
        }
        Ok(())
    }

    /// A title or caption must be a valid minijinja template.
    fn check_template(&self, at: &str, text: &str) -> Result<(), StudyError> {
        let env = minijinja::Environment::new();
        env.template_from_str(text)
            .map(|_| ())
            .map_err(|e| self.invalid(format!("{at}: not a valid template: {e}")))
    }

    fn check_sampler(&self, at: &str, label: &str) -> Result<(), StudyError> {
        if self.sampler(label).is_none() {
            let known: Vec<&str> = self
                .spec
                .samplers
                .iter()
                .map(|s| s.label.as_str())
                .collect();
            return Err(self.invalid(format!(
                "{at}: \"{label}\" is not a [[sampler]] label (labels: {})",
                known.join(", ")
            )));
        }
        Ok(())
    }

    fn check_filter(&self, at: &str, label: &str) -> Result<(), StudyError> {
        if self.filter(label).is_none() {
            let known: Vec<&str> = self.spec.filters.iter().map(|s| s.label.as_str()).collect();
            return Err(self.invalid(format!(
                "{at}: \"{label}\" is not a [[filter]] label (labels: {})",
                known.join(", ")
            )));
        }
        Ok(())
    }
}

/// True for `[x0, x1, y0, y1]` with 0 ≤ x0 < x1 ≤ 1 and 0 ≤ y0 < y1 ≤ 1.
fn window_ok([x0, x1, y0, y1]: [f64; 4]) -> bool {
    let unit = |v: f64| (0.0..=1.0).contains(&v);
    unit(x0) && unit(x1) && unit(y0) && unit(y1) && x0 < x1 && y0 < y1
}

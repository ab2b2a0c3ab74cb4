//! `--experiment`: a study cut down to some of its experiments, sharing the
//! full study's cache (a job's key does not depend on the study file), so
//! that the part a question needs can be rendered and reported first.

use super::Study;
use crate::error::StudyError;

impl Study {
    /// The study restricted to the experiments `ids` (kept in the file's
    /// order). The timing table and the sample-pattern plots are left out,
    /// and so are the checks against another renderer of scenes no kept
    /// experiment uses; [`Study::subset`] lists what was kept for the
    /// report's banner. An unknown id is an error naming the known ones.
    pub fn only_experiments(&self, ids: &[String]) -> Result<Study, StudyError> {
        let known: Vec<&str> = self
            .spec
            .experiments
            .iter()
            .map(|e| e.id.as_str())
            .collect();
        for id in ids {
            if !known.contains(&id.as_str()) {
                return Err(self.invalid(format!(
                    "--experiment {id}: no such experiment{} (the study has: {})",
                    nyquist_sampling::suggest::did_you_mean(id, known.iter().copied()),
                    known.join(", ")
                )));
            }
        }
        let mut out = self.clone();
        out.spec.experiments.retain(|e| ids.contains(&e.id));
        let used: Vec<String> = out
            .spec
            .experiments
            .iter()
            .map(|e| e.scene.clone())
            .collect();
        for scene in &mut out.spec.scenes {
            if !used.contains(&scene.id) {
                scene.external_reference = None;
            }
        }
        for q in &mut out.spec.questions {
            q.experiments.retain(|e| ids.contains(e));
        }
        out.spec.questions.retain(|q| !q.experiments.is_empty());
        out.spec.timing = None;
        out.spec.patterns = None;
        out.subset = out.spec.experiments.iter().map(|e| e.id.clone()).collect();
        Ok(out)
    }
}

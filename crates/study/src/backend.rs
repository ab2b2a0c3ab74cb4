//! The interface between the study runner and whatever renders images.

use crate::error::StudyError;
use crate::job::{PluginConfig, RenderJob, RenderedImage};

/// Which sample values to draw in a sample-pattern plot.
#[derive(Clone, Debug, PartialEq)]
pub struct PatternRequest {
    /// The sampler and its parameters (without the sample count).
    pub sampler: PluginConfig,
    /// Samples per pixel.
    pub spp: u32,
    /// A block of `nx × ny` pixels starting at pixel (0, 0).
    pub pixels: [u32; 2],
    /// The two sample dimensions to draw (0, 1 = film position).
    pub dimensions: [u32; 2],
    /// Seed.
    pub seed: u64,
}

/// Something that turns a [`RenderJob`] into an image: the real renderer
/// (`backend_nyquist`, feature `nyquist`) or the synthetic test double
/// ([`crate::SyntheticBackend`]).
pub trait RenderBackend {
    /// A stable identifier of the backend and its version, part of every
    /// cache key: renders of different backends (or of a backend whose output
    /// changed) never mix.
    fn id(&self) -> String;

    /// Renders one job. Must be deterministic given the job.
    fn render(&self, job: &RenderJob) -> Result<RenderedImage, StudyError>;

    /// The points of a sample-pattern plot: for every pixel (px, py) of the
    /// block and every sample, (px + value of dimension a, py + value of
    /// dimension b). The default says the backend cannot.
    fn sample_points(&self, request: &PatternRequest) -> Result<Vec<[f32; 2]>, String> {
        let _ = request;
        Err(format!("backend {} cannot draw sample patterns", self.id()))
    }

    /// A sample-pattern plot drawn by the backend's own plotting code (the
    /// real backend uses nyquist-lab's scatter plots), as SVG. `None` (the
    /// default): the report draws [`RenderBackend::sample_points`] itself.
    fn pattern_svg(&self, request: &PatternRequest, label: &str) -> Option<Result<String, String>> {
        let _ = (request, label);
        None
    }

    /// Warnings collected while reading and building scenes so far (e.g. a
    /// material the renderer replaced), for the report. Default: none.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

//! nyquist-study: rendering studies (sampler × spp × filter grids) with cached references and an HTML report.

//! nyquist-lab: point-set metrics, convergence studies, plots and reports.

//! Piecewise-constant distributions for importance sampling.

/// A piecewise-constant density on [0, 1) with `n` equal cells.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    func: Vec<f32>,
    cdf: Vec<f32>,
    integral: f32,
    /// Per cell: [`Distribution1D::discrete_pmf`] and its reciprocal, computed
    /// once ([`Distribution1D::with_discrete_table`]; empty otherwise, so that
    /// an environment map's rows do not carry it).
    discrete: Vec<[f32; 2]>,
}

impl Distribution1D {
    /// From non-negative cell values (all zero: uniform).
    pub fn new(func: &[f32]) -> Self {
        let n = func.len().max(1);
        let func: Vec<f32> = if func.is_empty() {
            vec![1.0]
        } else {
            func.iter().map(|v| v.max(0.0)).collect()
        };
        let mut cdf = vec![0.0f32; n + 1];
        let mut acc = 0.0f64;
        for i in 0..n {
            acc += func[i] as f64 / n as f64;
            cdf[i + 1] = acc as f32;
        }
        let integral = acc as f32;
        if integral == 0.0 {
            for (i, c) in cdf.iter_mut().enumerate() {
                *c = i as f32 / n as f32;
            }
        } else {
            for c in cdf.iter_mut() {
                *c /= integral;
            }
        }
        Distribution1D {
            func,
            cdf,
            integral,
            discrete: Vec::new(),
        }
    }

    /// With each cell's discrete probability and its reciprocal tabulated
    /// (for a light choice, which asks for them at every shading point; the
    /// values are the same as computed on demand).
    pub fn with_discrete_table(mut self) -> Self {
        self.discrete = (0..self.func.len())
            .map(|i| self.discrete_entry(i))
            .collect();
        self
    }

    /// Cell `i`'s discrete probability and its reciprocal.
    #[inline]
    fn discrete_entry(&self, i: usize) -> [f32; 2] {
        let pmf = self.pdf_cell(i) / self.func.len() as f32;
        [pmf, 1.0 / pmf]
    }

    /// Number of cells.
    pub fn count(&self) -> usize {
        self.func.len()
    }

    /// ∫ f over [0, 1).
    pub fn integral(&self) -> f32 {
        self.integral
    }

    /// A point in [0, 1) with density `f(x)/∫f`; returns (x, density, cell).
    pub fn sample(&self, u: f32) -> (f32, f32, usize) {
        let n = self.func.len();
        let off = self.cell_of(u);
        let width = self.cdf[off + 1] - self.cdf[off];
        let du = if width > 0.0 {
            (u - self.cdf[off]) / width
        } else {
            0.0
        };
        let pdf = self.pdf_cell(off);
        (
            ((off as f32 + du) / n as f32).min(1.0 - f32::EPSILON / 2.0),
            pdf,
            off,
        )
    }

    /// A cell chosen with probability proportional to its value: (cell,
    /// probability, 1 / probability).
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let cell = self.cell_of(u);
        let [pmf, inv] = match self.discrete.get(cell) {
            Some(&e) => e,
            None => self.discrete_entry(cell),
        };
        (cell, pmf, inv)
    }

    /// The probability of cell `i` under [`Distribution1D::sample_discrete`].
    pub fn discrete_pmf(&self, i: usize) -> f32 {
        match self.discrete.get(i) {
            Some(e) => e[0],
            None => self.discrete_entry(i)[0],
        }
    }

    /// The last cell whose cdf is ≤ `u` (binary search).
    #[inline]
    fn cell_of(&self, u: f32) -> usize {
        let mut lo = 0usize;
        let mut hi = self.func.len();
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if self.cdf[mid] <= u {
                lo = mid
            } else {
                hi = mid
            }
        }
        lo
    }

    /// Density of cell `i`.
    pub fn pdf_cell(&self, i: usize) -> f32 {
        if self.integral > 0.0 {
            self.func[i] / self.integral
        } else {
            1.0
        }
    }

    /// Density at x in [0, 1).
    pub fn pdf(&self, x: f32) -> f32 {
        let i = ((x * self.func.len() as f32) as usize).min(self.func.len() - 1);
        self.pdf_cell(i)
    }
}

/// A piecewise-constant density on [0, 1)² (rows along v, cells along u).
#[derive(Clone, Debug)]
pub struct Distribution2D {
    conditional: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// From `func[v * nu + u]`.
    pub fn new(func: &[f32], nu: usize, nv: usize) -> Self {
        let conditional: Vec<Distribution1D> = (0..nv)
            .map(|v| Distribution1D::new(&func[v * nu..(v + 1) * nu]))
            .collect();
        let marg: Vec<f32> = conditional.iter().map(|c| c.integral()).collect();
        Distribution2D {
            conditional,
            marginal: Distribution1D::new(&marg),
        }
    }

    /// A point (u, v) and its density.
    pub fn sample(&self, u: [f32; 2]) -> ([f32; 2], f32) {
        let (v, pdf_v, row) = self.marginal.sample(u[1]);
        let (uu, pdf_u, _) = self.conditional[row].sample(u[0]);
        ([uu, v], pdf_u * pdf_v)
    }

    /// Density at (u, v).
    pub fn pdf(&self, p: [f32; 2]) -> f32 {
        let nv = self.conditional.len();
        let row = ((p[1] * nv as f32) as usize).min(nv - 1);
        self.marginal.pdf_cell(row) * self.conditional[row].pdf(p[0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_discrete_table_holds_the_values_computed_on_demand() {
        let func = [0.0, 3.5, 1.0, 0.25, 7.0, 0.0, 2.0];
        let plain = Distribution1D::new(&func);
        let table = Distribution1D::new(&func).with_discrete_table();
        let mut total = 0.0;
        for i in 0..func.len() {
            assert_eq!(
                plain.discrete_pmf(i).to_bits(),
                table.discrete_pmf(i).to_bits()
            );
            total += table.discrete_pmf(i) as f64;
        }
        assert!((total - 1.0).abs() < 1e-6, "probabilities sum to {total}");
        for k in 0..1000 {
            let u = k as f32 / 1000.0;
            let (a, b) = (plain.sample_discrete(u), table.sample_discrete(u));
            assert_eq!(
                (a.0, a.1.to_bits(), a.2.to_bits()),
                (b.0, b.1.to_bits(), b.2.to_bits())
            );
            assert!(func[a.0] > 0.0, "a cell of value 0 was chosen at u = {u}");
            assert!((a.1 * a.2 - 1.0).abs() <= 2.0 * f32::EPSILON);
        }
    }
}

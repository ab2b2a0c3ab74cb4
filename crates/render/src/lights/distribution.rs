//! Piecewise-constant distributions for importance sampling.

/// A piecewise-constant density on [0, 1) with `n` equal cells.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    func: Vec<f32>,
    cdf: Vec<f32>,
    integral: f32,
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
        }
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

    /// The last cell whose cdf is ≤ `u`.
    #[inline]
    fn cell_of(&self, u: f32) -> usize {
        last_cell_at_most(&self.cdf, u)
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

/// The last cell `i` of a cdf (`cdf.len() - 1` cells, `cdf[0] = 0`) with
/// `cdf[i] ≤ u`, by binary search.
#[inline]
fn last_cell_at_most(cdf: &[f32], u: f32) -> usize {
    let mut lo = 0usize;
    let mut hi = cdf.len() - 1;
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if cdf[mid] <= u { lo = mid } else { hi = mid }
    }
    lo
}

/// A choice of one of `n` cells with probability proportional to its value
/// (a light for a shading point), tabulated for sampling at every shading
/// point: [`Distribution1D`]'s cdf, then each cell's probability and its
/// reciprocal, in one allocation, so that a choice reads one or two cache
/// lines. Probabilities are [`Distribution1D::pdf_cell`] / n.
#[derive(Clone, Debug)]
pub struct DiscreteDistribution {
    /// `[cdf_0, …, cdf_n, pmf_0, 1/pmf_0, …, pmf_{n-1}, 1/pmf_{n-1}]`.
    table: Box<[f32]>,
}

impl DiscreteDistribution {
    /// From non-negative cell values (all zero: uniform), as
    /// [`Distribution1D::new`].
    pub fn new(func: &[f32]) -> Self {
        let d = Distribution1D::new(func);
        let n = d.count();
        let mut table = Vec::with_capacity(3 * n + 1);
        table.extend_from_slice(&d.cdf);
        for i in 0..n {
            let pmf = d.pdf_cell(i) / n as f32;
            table.extend_from_slice(&[pmf, 1.0 / pmf]);
        }
        DiscreteDistribution {
            table: table.into_boxed_slice(),
        }
    }

    /// Number of cells.
    #[inline]
    pub fn count(&self) -> usize {
        self.table.len() / 3
    }

    /// A cell chosen from `u` in [0, 1): (cell, probability, 1 / probability).
    #[inline]
    pub fn sample(&self, u: f32) -> (usize, f32, f32) {
        let n = self.count();
        let cell = last_cell_at_most(&self.table[..=n], u);
        let e = n + 1 + 2 * cell;
        (cell, self.table[e], self.table[e + 1])
    }

    /// The probability of cell `i` under [`DiscreteDistribution::sample`].
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        self.table[self.count() + 1 + 2 * i]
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
    fn the_discrete_table_holds_the_distributions_values() {
        let func = [0.0, 3.5, 1.0, 0.25, 7.0, 0.0, 2.0];
        let plain = Distribution1D::new(&func);
        let table = DiscreteDistribution::new(&func);
        let n = func.len();
        assert_eq!(table.count(), n);
        let mut total = 0.0;
        for i in 0..n {
            assert_eq!(
                table.pmf(i).to_bits(),
                (plain.pdf_cell(i) / n as f32).to_bits()
            );
            total += table.pmf(i) as f64;
        }
        assert!((total - 1.0).abs() < 1e-6, "probabilities sum to {total}");
        for k in 0..1000 {
            let u = k as f32 / 1000.0;
            let (cell, pmf, inv) = table.sample(u);
            // The cell whose cdf interval holds u, as Distribution1D::sample finds it.
            assert_eq!(cell, plain.sample(u).2);
            assert!(plain.cdf[cell] <= u && (u < plain.cdf[cell + 1] || cell == n - 1));
            assert_eq!(pmf.to_bits(), table.pmf(cell).to_bits());
            assert_eq!(inv.to_bits(), (1.0 / pmf).to_bits());
            assert!(func[cell] > 0.0, "a cell of value 0 was chosen at u = {u}");
        }
        // One cell, and all cells zero (uniform).
        assert_eq!(DiscreteDistribution::new(&[5.0]).sample(0.7), (0, 1.0, 1.0));
        let zero = DiscreteDistribution::new(&[0.0; 4]);
        assert_eq!(zero.sample(0.6), (2, 0.25, 4.0));
    }
}

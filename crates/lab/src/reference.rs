//! Reference point sets built from first principles (radical inverses,
//! Sobol's second generator matrix, jitter, grids): independent of the
//! sampling crate, for tests and for comparison plots.

use nyquist_sampling::rng::Pcg32;

/// Van der Corput radical inverse in base 2: the bits of `i` mirrored about
/// the binary point, `φ₂(i) = Σ_k a_k 2^{-k-1}` for `i = Σ_k a_k 2^k`.
pub fn radical_inverse_2(i: u32) -> f64 {
    i.reverse_bits() as f64 / 4_294_967_296.0
}

/// Radical inverse of `i` in integer base `b ≥ 2`, by exact digit
/// arithmetic (`φ_b(i) = Σ_k a_k b^{-k-1}` for the base-`b` digits `a_k`).
pub fn radical_inverse(b: u32, mut i: u64) -> f64 {
    let b64 = b as u64;
    let mut num = 0u64; // digits reversed, as an integer
    let mut den = 1u64;
    while i > 0 {
        num = num * b64 + i % b64;
        den *= b64;
        i /= b64;
    }
    num as f64 / den as f64
}

/// The 2D Hammersley set of `N = 2^m` points, `(i/N, φ₂(i))`, `0 ≤ i < N`.
pub fn hammersley_2d(m: u32) -> Vec<[f64; 2]> {
    let n = 1u32 << m;
    (0..n)
        .map(|i| [i as f64 / n as f64, radical_inverse_2(i)])
        .collect()
}

/// Direction numbers (as 32-bit fractions) of the second Sobol' dimension:
/// primitive polynomial `x + 1`, initial `m₁ = 1`, so `v₁ = 1/2` and
/// `v_j = v_{j−1} ⊕ (v_{j−1} / 2)` (Sobol' 1967; Joe & Kuo's tables list
/// the same dimension first after the identity).
fn sobol_second_directions() -> [u32; 32] {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    for j in 1..32 {
        v[j] = v[j - 1] ^ (v[j - 1] >> 1);
    }
    v
}

/// The second Sobol' coordinate of index `i` (unscrambled).
pub fn sobol_second(i: u32) -> f64 {
    let v = sobol_second_directions();
    let mut x = 0u32;
    for (j, vj) in v.iter().enumerate() {
        if i >> j & 1 == 1 {
            x ^= vj;
        }
    }
    x as f64 / 4_294_967_296.0
}

/// The first `2^m` points of the first two Sobol' dimensions,
/// `(φ₂(i), sobol₂(i))`: a (0, m, 2)-net in base 2 for every `m`.
pub fn sobol_2d(m: u32) -> Vec<[f64; 2]> {
    (0..1u32 << m)
        .map(|i| [radical_inverse_2(i), sobol_second(i)])
        .collect()
}

/// `n` independent uniform points from PCG32 with `seed`.
pub fn random_points(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut r = Pcg32::new(seed, 0x5eed);
    (0..n).map(|_| [r.uniform_f64(), r.uniform_f64()]).collect()
}

/// Jittered (stratified) points: one uniform point in each cell of an
/// `nx` × `ny` grid, cells in row order.
pub fn jittered(nx: u32, ny: u32, seed: u64) -> Vec<[f64; 2]> {
    let mut r = Pcg32::new(seed, 0x717);
    let mut out = Vec::with_capacity((nx * ny) as usize);
    for y in 0..ny {
        for x in 0..nx {
            out.push([
                (x as f64 + r.uniform_f64()) / nx as f64,
                (y as f64 + r.uniform_f64()) / ny as f64,
            ]);
        }
    }
    out
}

/// The centres of an `nx` × `ny` grid of cells, `((x + ½)/nx, (y + ½)/ny)`.
pub fn regular_grid(nx: u32, ny: u32) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity((nx * ny) as usize);
    for y in 0..ny {
        for x in 0..nx {
            out.push([(x as f64 + 0.5) / nx as f64, (y as f64 + 0.5) / ny as f64]);
        }
    }
    out
}

/// A Cranley–Patterson rotation: `(x + r) mod 1` in each coordinate.
pub fn cranley_patterson(points: &[[f64; 2]], r: [f64; 2]) -> Vec<[f64; 2]> {
    points
        .iter()
        .map(|p| [(p[0] + r[0]).fract(), (p[1] + r[1]).fract()])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radical_inverses_known_values() {
        assert_eq!(radical_inverse_2(1), 0.5);
        assert_eq!(radical_inverse_2(6), 0.375);
        assert_eq!(radical_inverse(2, 6), 0.375);
        assert_eq!(radical_inverse(3, 5), 7.0 / 9.0); // 5 = 12₃ → 0.21₃
        assert_eq!(radical_inverse(10, 123), 0.321);
    }

    #[test]
    fn sobol_second_dimension_known_prefix() {
        // Natural (not Gray-code) order: index i = Σ a_j 2^j ↦ ⊕ a_j v_{j+1}.
        let got: Vec<f64> = (0..8).map(sobol_second).collect();
        assert_eq!(got, vec![0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875]);
        // As a set, the published Gray-code-ordered prefix (Bratley & Fox 1988):
        // 0, 1/2, 3/4, 1/4, 3/8, 7/8, 5/8, 1/8.
        let mut sorted = got.clone();
        sorted.sort_by(f64::total_cmp);
        assert_eq!(sorted, (0..8).map(|k| k as f64 / 8.0).collect::<Vec<_>>());
    }
}

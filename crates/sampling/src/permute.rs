//! Random permutations of `0 … n-1` evaluated one element at a time, without
//! storing them: the shuffles of stratified and padded samplers.
//!
//! The idea is Kensler's ("Correlated Multi-Jittered Sampling", Pixar
//! technical memo 13-01, 2013): a seeded bijection of `[0, 2^k)` with
//! `2^k ≥ n`, applied repeatedly until the value falls below `n` ("cycle
//! walking"), is a bijection of `[0, n)`. The bijection here is a
//! four-round Feistel network on the two halves of the k bits (Luby &
//! Rackoff's construction), keyed by hashes of the seed.
//! Expected walks are short (< 2 steps) because `n > 2^(k-1)`.

use crate::owen::hash32;

/// Element `i` of the random permutation of `0 … n-1` chosen by `seed`
/// (`i ≥ n` is taken modulo `n`, so a sample index beyond a sampler's count
/// repeats its strata instead of failing).
///
/// ```
/// use nyquist_sampling::permute::permutation_element;
/// let mut p: Vec<u32> = (0..10).map(|i| permutation_element(i, 10, 7)).collect();
/// p.sort();
/// assert_eq!(p, (0..10).collect::<Vec<u32>>());
/// ```
#[inline]
pub fn permutation_element(i: u32, n: u32, seed: u32) -> u32 {
    if n <= 1 {
        return 0;
    }
    let i = if i < n { i } else { i % n };
    let bits = 32 - (n - 1).leading_zeros();
    let lo_bits = bits / 2;
    let lo_mask = (1u32 << lo_bits) - 1;
    let hi_mask = if bits - lo_bits == 32 {
        u32::MAX
    } else {
        (1u32 << (bits - lo_bits)) - 1
    };
    let s0 = hash32(seed);
    // Round keys: the hashed seed XOR fixed odd constants (the round
    // function hashes again, so related keys are enough).
    let keys = [s0, s0 ^ 0x68e3_1da5, s0 ^ 0xb529_7a4d, s0 ^ 0x1b87_3593];
    let mut x = i;
    loop {
        // A 4-round Feistel network on (hi, lo): each half XORed with a hash
        // of the other, so every round is invertible whatever the hash.
        let (mut hi, mut lo) = (x >> lo_bits, x & lo_mask);
        for k in keys {
            hi ^= hash32(lo ^ k) & hi_mask;
            lo ^= hash32(hi ^ k.rotate_left(16)) & lo_mask;
        }
        x = (hi << lo_bits) | lo;
        if x < n {
            return x;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_a_permutation_for_all_sizes() {
        for n in 1..=300u32 {
            for seed in [0u32, 1, 0xdead_beef] {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let p = permutation_element(i, n, seed) as usize;
                    assert!(!seen[p], "n {n} seed {seed}");
                    seen[p] = true;
                }
            }
        }
    }

    #[test]
    fn positions_are_uniform_over_seeds() {
        // Where element 0 lands, over many seeds: chi-square against uniform on 16 cells.
        let n = 16u32;
        let trials = 16000u32;
        let mut counts = [0u32; 16];
        for seed in 0..trials {
            counts[permutation_element(0, n, seed) as usize] += 1;
        }
        let e = trials as f64 / n as f64;
        let chi2: f64 = counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum();
        // 15 degrees of freedom: P(chi2 > 37.7) ≈ 0.001.
        assert!(chi2 < 37.7, "chi2 {chi2}: {counts:?}");
    }
}

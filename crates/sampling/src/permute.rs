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
//!
//! [`Permutation::fill`] computes a whole permutation at once — the samplers
//! cache one per pixel and dimension ([`crate::pixel_cache`]) — with far
//! fewer hashes than `n` element evaluations, and bit-identical results.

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
    Permutation::new(n, seed).element(i)
}

/// Length of the buffer [`Permutation::fill`] needs for a permutation of
/// `0 … n-1`: the Feistel domain `2^k ≥ n` plus the round tables
/// (`4 · (2^⌊k/2⌋ + 2^⌈k/2⌉)` entries), rounded up to a multiple of 8.
#[inline]
pub fn scratch_len(n: u32) -> usize {
    if n <= 1 {
        return 8;
    }
    let bits = 32 - (n - 1).leading_zeros();
    let (lo_bits, hi_bits) = (bits / 2, bits - bits / 2);
    ((1usize << bits) + 4 * ((1usize << lo_bits) + (1usize << hi_bits))).next_multiple_of(8)
}

/// The permutation of [`permutation_element`] with its round keys computed
/// once: evaluate it element by element ([`Permutation::element`]) or whole
/// ([`Permutation::fill`], batched so that the compiler vectorises the
/// Feistel rounds). Both give exactly `permutation_element(i, n, seed)`.
#[derive(Clone, Copy, Debug)]
pub struct Permutation {
    n: u32,
    lo_bits: u32,
    lo_mask: u32,
    hi_mask: u32,
    keys: [u32; 4],
}

impl Permutation {
    /// The permutation of `0 … n-1` chosen by `seed`.
    #[inline]
    pub fn new(n: u32, seed: u32) -> Self {
        let bits = if n <= 1 {
            0
        } else {
            32 - (n - 1).leading_zeros()
        };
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
        Permutation {
            n,
            lo_bits,
            lo_mask,
            hi_mask,
            keys,
        }
    }

    /// One pass of the 4-round Feistel network on (hi, lo), a bijection of
    /// `[0, 2^k)`: each half XORed with a hash of the other, so every round
    /// is invertible whatever the hash.
    #[inline(always)]
    fn feistel(&self, x: u32) -> u32 {
        let (mut hi, mut lo) = (x >> self.lo_bits, x & self.lo_mask);
        for k in self.keys {
            hi ^= hash32(lo ^ k) & self.hi_mask;
            lo ^= hash32(hi ^ k.rotate_left(16)) & self.lo_mask;
        }
        (hi << self.lo_bits) | lo
    }

    /// Element `i` (taken modulo `n`), by cycle walking.
    #[inline]
    pub fn element(&self, i: u32) -> u32 {
        let n = self.n;
        if n <= 1 {
            return 0;
        }
        let mut x = if i < n { i } else { i % n };
        loop {
            x = self.feistel(x);
            if x < n {
                return x;
            }
        }
    }

    /// Writes the whole permutation to `out[..n]` (`out[i]` = element `i`);
    /// `out.len()` must be at least [`scratch_len`]`(n)`, the rest of it is
    /// scratch.
    ///
    /// A Feistel round XORs one half with a hash of the other, and that half
    /// takes only `2^⌊k/2⌋` (or `2^⌈k/2⌉`) values: so each round's hashes are
    /// tabulated first — `4 · (2^⌊k/2⌋ + 2^⌈k/2⌉)` hashes in all instead of
    /// `8 · 2^k` — and the network is applied to the whole domain by table
    /// look-ups. Each element then cycle-walks through the resulting table.
    pub fn fill(&self, out: &mut [u32]) {
        let n = self.n as usize;
        if n <= 1 {
            if n == 1 {
                out[0] = 0;
            }
            return;
        }
        let lo_bits = self.lo_bits;
        let hi_bits = 32 - (self.n - 1).leading_zeros() - lo_bits;
        let domain = 1usize << (lo_bits + hi_bits);
        let (lo_n, hi_n) = (1usize << lo_bits, 1usize << hi_bits);
        let (table, rounds) = out[..scratch_len(self.n)].split_at_mut(domain);
        let (t_hi, rest) = rounds.split_at_mut(4 * lo_n);
        let t_lo = &mut rest[..4 * hi_n];
        // t_hi[r][lo] = what round r XORs into hi; t_lo[r][hi] into lo.
        for (r, &k) in self.keys.iter().enumerate() {
            for (lo, t) in t_hi[r * lo_n..(r + 1) * lo_n].iter_mut().enumerate() {
                *t = hash32(lo as u32 ^ k) & self.hi_mask;
            }
            let k2 = k.rotate_left(16);
            let row = &mut t_lo[r * hi_n..(r + 1) * hi_n];
            if self.lo_mask == 0 {
                row.fill(0);
            } else {
                for (hi, t) in row.iter_mut().enumerate() {
                    *t = hash32(hi as u32 ^ k2) & self.lo_mask;
                }
            }
        }
        for (x, y) in table.iter_mut().enumerate() {
            let (mut hi, mut lo) = (x >> lo_bits, x & self.lo_mask as usize);
            for r in 0..4 {
                hi ^= t_hi[r * lo_n + lo] as usize;
                lo ^= t_lo[r * hi_n + hi] as usize;
            }
            *y = ((hi << lo_bits) | lo) as u32;
        }
        // In place: a walk reads its own entry first, then only entries
        // ≥ n, which are never overwritten.
        for i in 0..n {
            let mut x = table[i];
            while x as usize >= n {
                x = table[x as usize];
            }
            table[i] = x;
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

    /// The original one-element-per-call formulation, kept as the reference
    /// that the precomputed-key and batched versions must match bit for bit.
    fn reference_element(i: u32, n: u32, seed: u32) -> u32 {
        if n <= 1 {
            return 0;
        }
        let i = if i < n { i } else { i % n };
        let bits = 32 - (n - 1).leading_zeros();
        let lo_bits = bits / 2;
        let lo_mask = (1u32 << lo_bits) - 1;
        let hi_mask = (1u32 << (bits - lo_bits)) - 1;
        let s0 = hash32(seed);
        let keys = [s0, s0 ^ 0x68e3_1da5, s0 ^ 0xb529_7a4d, s0 ^ 0x1b87_3593];
        let mut x = i;
        loop {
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

    #[test]
    fn whole_permutations_equal_the_elements() {
        let mut buf = vec![0u32; scratch_len(1 << 17)];
        for n in (0..=300u32).chain([511, 512, 513, 1000, 4095, 4096, 1 << 17]) {
            for seed in [0u32, 1, 0xdead_beef, 0x8000_0001] {
                let p = Permutation::new(n, seed);
                assert!(buf.len() >= scratch_len(n));
                p.fill(&mut buf);
                for i in 0..n {
                    let e = reference_element(i, n, seed);
                    assert_eq!(permutation_element(i, n, seed), e);
                    assert_eq!(buf[i as usize], e, "n {n} seed {seed} i {i}");
                    assert_eq!(p.element(i), e);
                    assert_eq!(p.element(i + 3 * n), e); // modulo n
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

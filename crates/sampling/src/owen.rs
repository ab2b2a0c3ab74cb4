//! Owen scrambling (nested uniform scrambling) of base-2 fractions.
//!
//! **Definition** (Owen 1995, "Randomly permuted (t,m,s)-nets and
//! (t,s)-sequences"): digit `k` of the point (k = 0 is the 1/2 digit) is
//! flipped by an independent random bit chosen per *node* of the binary tree
//! of digit prefixes, i.e. per value of the digits `0 … k-1`. Nested scrambling
//! maps every elementary interval onto an elementary interval of the same
//! shape, so (t,m,s)-nets stay nets, and each point becomes uniform on [0,1).
//!
//! * [`exact_owen_scramble`] draws each node's bit from a 64-bit hash of
//!   (seed, depth, prefix): a literal implementation, slow (32 hashes), for tests.
//! * [`fast_owen_scramble`] is the hash-based approximation of Laine & Karras
//!   ("Stratified sampling for stochastic transparency", 2011) as improved by
//!   Burley ("Practical Hash-based Owen Scrambling", JCGT 9(4), 2020): on the
//!   bit-reversed value, `x += seed` and `x ^= x · c` with even constants `c`
//!   only ever change a bit as a function of the bits below it, which — read
//!   in the original bit order — is exactly a nested scramble; the randomness
//!   per node is approximate. Constants are those of Burley's paper.
//!
//! [`sobol_owen`] combines them with [`crate::sobol`]: an Owen-scrambled Sobol'
//! sample in one table walk, one scramble, one bit reversal.

use crate::rng::hash_keys;
use crate::sobol::SOBOL_REVERSED;

/// 32-bit integer hash (the MurmurHash3 finaliser of Appleby), used to derive
/// independent scramble seeds.
#[inline]
pub fn hash32(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x85eb_ca6b);
    x ^= x >> 13;
    x = x.wrapping_mul(0xc2b2_ae35);
    x ^ (x >> 16)
}

/// The Laine–Karras / Burley permutation on a **bit-reversed** value: a nested
/// scramble in the reversed bit order (see the module docs).
#[inline(always)]
pub fn laine_karras_permutation(mut x: u32, seed: u32) -> u32 {
    x = x.wrapping_add(seed);
    x ^= x.wrapping_mul(0x6c50_b47c);
    x ^= x.wrapping_mul(0xb82f_1e52);
    x ^= x.wrapping_mul(0xc7af_e638);
    x ^= x.wrapping_mul(0x8d22_f6e6);
    x
}

/// Fast hash-based Owen scramble of a 32-bit fraction.
///
/// ```
/// use nyquist_sampling::owen::fast_owen_scramble;
/// // Nested: values sharing their top 8 bits still share them after scrambling.
/// let (a, b) = (0xab00_0001u32, 0xabff_fff0u32);
/// assert_eq!(fast_owen_scramble(a, 9) >> 24, fast_owen_scramble(b, 9) >> 24);
/// ```
#[inline]
pub fn fast_owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras_permutation(x.reverse_bits(), hash32(seed)).reverse_bits()
}

/// Exact nested uniform scramble: bit `k` flipped by a hashed random bit of
/// (seed, k, the top `k` bits). Slow; for tests and reference.
pub fn exact_owen_scramble(x: u32, seed: u64) -> u32 {
    let mut out = x;
    for k in 0..32u32 {
        let prefix = if k == 0 { 0 } else { (x >> (32 - k)) as u64 };
        let flip = hash_keys(seed, &[k as u64, prefix]) >> 63;
        out ^= (flip as u32) << (31 - k);
    }
    out
}

/// Owen-scrambled Sobol' point `index` of dimension `dim`
/// (`dim < SOBOL_DIMENSIONS`, index below 2^32) as a 32-bit fraction, with the
/// fast scramble seeded by `seed` (hashed with `dim`). The pbrt-v4 style
/// (`SobolSample` with `FastOwenScrambler`): no index shuffling.
///
/// ```
/// use nyquist_sampling::owen::sobol_owen;
/// // The first 2^k points stay a stratified 1D set after scrambling.
/// let mut cells: Vec<u32> = (0..16).map(|i| sobol_owen(i, 3, 77) >> 28).collect();
/// cells.sort();
/// assert_eq!(cells, (0..16).collect::<Vec<u32>>());
/// ```
#[inline]
pub fn sobol_owen(index: u32, dim: u32, seed: u32) -> u32 {
    let cols = &SOBOL_REVERSED[dim as usize];
    let mut rev = 0u32;
    let mut i = index;
    while i != 0 {
        rev ^= cols[i.trailing_zeros() as usize];
        i &= i - 1;
    }
    laine_karras_permutation(rev, hash32(seed ^ dim.wrapping_mul(0x9e37_79b9))).reverse_bits()
}

/// [`sobol_owen`] as `f32` in [0, 1).
#[inline]
pub fn sobol_owen_f32(index: u32, dim: u32, seed: u32) -> f32 {
    crate::radical_inverse::bits_to_f32(sobol_owen(index, dim, seed))
}

/// Owen-scrambled Sobol' with the sequence order shuffled too (Burley 2020
/// §4: the index is itself Owen-scrambled, so that different seeds give
/// different point orders, as `sobol_burley::sample` does). Only the low 16
/// index bits are scrambled (index bits ≥ 16 pass unchanged; still a nested
/// scramble, hence a bijection): indices are shuffled within aligned blocks
/// of 2^16, which map to aligned blocks of 2^16 Sobol' indices, so every
/// aligned power-of-two block of shuffled indices is still a net.
#[inline]
pub fn sobol_owen_shuffled(index: u32, dim: u32, seed: u32) -> u32 {
    let cols = &SOBOL_REVERSED[dim as usize];
    // Shuffled index, kept in reversed bit order: bit 31 - j of `x` is bit j.
    let rev_index = index.reverse_bits();
    let scrambled = laine_karras_permutation(rev_index, hash32(seed ^ 0x5bd1_e995));
    let mut x = (scrambled & 0xffff_0000) | (rev_index & 0x0000_ffff);
    let mut rev = 0u32;
    while x != 0 {
        let lz = x.leading_zeros();
        rev ^= cols[lz as usize];
        x &= !(0x8000_0000u32 >> lz);
    }
    laine_karras_permutation(rev, hash32(seed ^ dim.wrapping_mul(0x9e37_79b9))).reverse_bits()
}

/// How a base-2 sample value is randomised (pbrt-v4's `RandomizeStrategy`,
/// with its scene-file names).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Randomization {
    /// `none`: the plain value.
    None,
    /// `permutedigits`: a random permutation of each digit, which in base 2
    /// is an XOR with random bits (a digital shift).
    PermuteDigits,
    /// `fastowen`: the hash-based Owen scramble [`fast_owen_scramble`].
    FastOwen,
    /// `owen`: the exact nested uniform scramble [`exact_owen_scramble`].
    Owen,
}

impl Randomization {
    /// The scene-file names, in enum order.
    pub const NAMES: [&'static str; 4] = ["none", "permutedigits", "fastowen", "owen"];

    /// From an index into [`Randomization::NAMES`].
    pub fn from_index(i: usize) -> Self {
        [Self::None, Self::PermuteDigits, Self::FastOwen, Self::Owen][i.min(3)]
    }

    /// Sobol' point `index` of dimension `dim`, randomised with `seed`: the
    /// same value as `self.apply(sobol_u32(index, dim, 0), seed)`, computed
    /// for `fastowen` from the bit-reversed tables (one reversal fewer).
    #[inline]
    pub fn sobol(self, index: u64, dim: usize, seed: u32) -> u32 {
        if self == Randomization::FastOwen && index >> 32 == 0 {
            let cols = &SOBOL_REVERSED[dim];
            let mut rev = 0u32;
            let mut i = index as u32;
            while i != 0 {
                rev ^= cols[i.trailing_zeros() as usize];
                i &= i - 1;
            }
            return laine_karras_permutation(rev, hash32(seed)).reverse_bits();
        }
        self.apply(crate::sobol::sobol_u32(index, dim, 0), seed)
    }

    /// Randomises the 32-bit fraction `x` with `seed`.
    #[inline]
    pub fn apply(self, x: u32, seed: u32) -> u32 {
        match self {
            Randomization::None => x,
            Randomization::PermuteDigits => x ^ hash32(seed ^ 0x2545_f491),
            Randomization::FastOwen => fast_owen_scramble(x, seed),
            Randomization::Owen => exact_owen_scramble(x, seed as u64),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base2::is_02_net;
    use crate::rng::Pcg32;
    use crate::sobol::sobol_u32;

    fn nested_check(scramble: impl Fn(u32) -> u32) {
        let mut rng = Pcg32::new(11, 12);
        for _ in 0..2000 {
            let x = rng.next_u32();
            let k = rng.below(32) + 1;
            // A value with the same top (k-1) bits but other low bits.
            let keep = if k == 1 { 0 } else { !0u32 << (33 - k) };
            let y = (x & keep) | (rng.next_u32() & !keep);
            let (sx, sy) = (scramble(x), scramble(y));
            // Same prefix in, same prefix out.
            assert_eq!(sx & keep, sy & keep);
            // Bit k-1 of the output is bit k-1 of the input XOR a function of the prefix.
            let bit = 1u32 << (32 - k);
            assert_eq!((sx ^ x) & bit, (sy ^ y) & bit);
        }
    }

    #[test]
    fn scrambles_are_nested() {
        nested_check(|x| fast_owen_scramble(x, 12345));
        nested_check(|x| exact_owen_scramble(x, 12345));
    }

    #[test]
    fn scrambles_keep_nets() {
        for m in 0..=12u32 {
            for seed in [1u32, 99] {
                let fast: Vec<[u32; 2]> = (0..1u64 << m)
                    .map(|i| {
                        [
                            fast_owen_scramble(sobol_u32(i, 0, 0), seed),
                            fast_owen_scramble(sobol_u32(i, 1, 0), seed + 1),
                        ]
                    })
                    .collect();
                assert!(is_02_net(&fast, m), "fast, m = {m}");
                let via: Vec<[u32; 2]> = (0..1u32 << m)
                    .map(|i| [sobol_owen(i, 0, seed), sobol_owen(i, 1, seed)])
                    .collect();
                assert!(is_02_net(&via, m), "sobol_owen, m = {m}");
                let shuf: Vec<[u32; 2]> = (0..1u32 << m)
                    .map(|i| {
                        [
                            sobol_owen_shuffled(i, 0, seed),
                            sobol_owen_shuffled(i, 1, seed),
                        ]
                    })
                    .collect();
                assert!(is_02_net(&shuf, m), "shuffled, m = {m}");
                // The shuffle maps indices 0 … 2^m - 1 onto one aligned block of
                // 2^m Sobol' indices (the same values as sobol_owen there).
                let mut block: Vec<u32> = (0..1u32 << m)
                    .map(|i| sobol_owen_shuffled(i, 0, seed))
                    .collect();
                block.sort();
                let found = (0..1u32 << (16 - m)).any(|b| {
                    let mut plain: Vec<u32> = (0..1u32 << m)
                        .map(|i| sobol_owen((b << m) | i, 0, seed))
                        .collect();
                    plain.sort();
                    plain == block
                });
                assert!(found, "m = {m}: shuffled indices are not an aligned block");
            }
        }
        for m in [4u32, 8, 12] {
            let exact: Vec<[u32; 2]> = (0..1u64 << m)
                .map(|i| {
                    [
                        exact_owen_scramble(sobol_u32(i, 0, 0), 5),
                        exact_owen_scramble(sobol_u32(i, 1, 0), 6),
                    ]
                })
                .collect();
            assert!(is_02_net(&exact, m), "exact, m = {m}");
        }
    }

    #[test]
    fn scrambled_bits_are_balanced() {
        // For a fixed point, each of the top 12 output bits is 1 for about half the seeds.
        for scramble in [
            &(|x: u32, s: u32| fast_owen_scramble(x, s)) as &dyn Fn(u32, u32) -> u32,
            &|x: u32, s: u32| exact_owen_scramble(x, s as u64),
        ] {
            for x in [0u32, 0x8000_0000, 0x1234_5678] {
                let n = 4000u32;
                for bit in 0..12 {
                    let ones = (0..n)
                        .filter(|&s| scramble(x, s) >> (31 - bit) & 1 == 1)
                        .count();
                    // binomial(4000, 1/2): sd ≈ 32; allow 5 sd.
                    assert!(
                        (ones as i64 - 2000).abs() < 160,
                        "x {x:#x} bit {bit}: {ones}"
                    );
                }
            }
        }
    }

    #[test]
    fn randomized_sobol_fast_path_matches_the_definition() {
        for r in [
            Randomization::None,
            Randomization::PermuteDigits,
            Randomization::FastOwen,
        ] {
            for dim in [0usize, 1, 9] {
                for i in [0u64, 1, 5, 1000, (1 << 32) - 1, 1 << 32, (1 << 40) + 3] {
                    assert_eq!(r.sobol(i, dim, 77), r.apply(sobol_u32(i, dim, 0), 77));
                }
            }
        }
    }

    #[test]
    fn sobol_owen_matches_scrambled_sobol() {
        // sobol_owen is the reversed-table form of scrambling the plain Sobol' value.
        for dim in [0u32, 1, 5, 1000] {
            for i in [0u32, 1, 2, 77, 65535, 1 << 31] {
                let seed = 42u32;
                let s = hash32(seed ^ dim.wrapping_mul(0x9e37_79b9));
                let plain = sobol_u32(i as u64, dim as usize, 0);
                let want = laine_karras_permutation(plain.reverse_bits(), s).reverse_bits();
                assert_eq!(sobol_owen(i, dim, seed), want);
            }
        }
    }
}

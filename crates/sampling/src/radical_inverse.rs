//! Radical inverses in prime bases: plain, folded (Hammersley–Zaremba) and
//! digit-permuted (pbrt-v3's scrambled Halton).
//!
//! **Definition** (van der Corput 1935; Halton 1960). Write the index
//! `i = Σ_j a_j b^j` in base `b`. The radical inverse mirrors the digits at the
//! radix point: `Φ_b(i) = Σ_j a_j b^{-j-1}`.
//!
//! **Folded radical inverse** (Hammersley 1960, Zaremba 1968; in pbrt-v1 as
//! `FoldedRadicalInverse`): every digit position `j` — including the
//! infinitely many zero digits above the index's most significant digit — is
//! replaced by `(a_j + j) mod b`: `Ψ_b(i) = Σ_{j≥0} ((a_j + j) mod b) b^{-j-1}`.
//! The tail is never zero (`Ψ_2(0) = 0.0101…₂ = 1/3`); it is summed here
//! until what remains of it is below 2^-72.
//!
//! **Scrambled radical inverse** (Braaten & Weller 1979; Faure 1992; pbrt-v3
//! §7.4.2): a permutation `σ` of the digits `0 … b-1` is applied to every
//! digit, again including the infinite tail of zeros, which becomes the
//! geometric series `σ(0) Σ_{j≥L} b^{-j-1} = σ(0) / ((b-1) b^L)`:
//! `Φ_b^σ(i) = Σ_{j<L} σ(a_j) b^{-j-1} + σ(0) / ((b-1) b^L)`.
//!
//! **Exactness.** All three are computed with integer digit arithmetic: the
//! reversed digits `R` and the power `D = b^L` are integers (u64/u128), and the
//! result is the fixed-point fraction `⌊R · 2^64 / D⌋` (or `⌊R · 2^32 / D⌋`),
//! obtained by exact integer long division. The float conversions round
//! toward zero, so the result is in [0, 1) and never rounds up to 1.0 in `f32`
//! or `f64`.

use crate::primes::{PRIME_COUNT, PRIME_SUMS, PRIMES};
use crate::rng::Pcg32;

/// `⌊r · 2^64 / d⌋` for `r < d < 2^96`, by two exact 32-bit long-division steps.
#[inline]
fn fraction_bits64(r: u128, d: u128) -> u64 {
    debug_assert!(r < d);
    let n1 = r << 32;
    let q1 = n1 / d;
    let n2 = (n1 - q1 * d) << 32;
    let q2 = n2 / d;
    ((q1 as u64) << 32) | q2 as u64
}

/// `⌊r · 2^32 / d⌋` for `r < d`, using a 64-bit division when `d ≤ 2^32`.
#[inline]
fn fraction_bits32(r: u128, d: u128) -> u32 {
    if d <= 1 << 32 {
        (((r as u64) << 32) / d as u64) as u32
    } else {
        (fraction_bits64(r, d) >> 32) as u32
    }
}

/// The reversed digits `R` and `D = b^L` of `i` in base `b` (L = number of digits).
#[inline]
fn reversed_digits(base: u64, mut i: u64) -> (u128, u128) {
    if i < 1 << 50 {
        // b^L ≤ b · i < 2^63: all in u64.
        let (mut r, mut d) = (0u64, 1u64);
        while i != 0 {
            let next = i / base;
            r = r * base + (i - next * base);
            d *= base;
            i = next;
        }
        (r as u128, d as u128)
    } else {
        let (mut r, mut d) = (0u128, 1u128);
        let b = base as u128;
        while i != 0 {
            let next = i / base;
            r = r * b + (i - next * base) as u128;
            d *= b;
            i = next;
        }
        (r, d)
    }
}

/// Converts a 32-bit binary fraction to `f32` in [0, 1), rounding toward zero.
#[inline]
pub fn bits_to_f32(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// Converts a 64-bit binary fraction to `f64` in [0, 1), rounding toward zero.
#[inline]
pub fn bits_to_f64(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// `⌊Φ_b(i) · 2^64⌋` with `b = PRIMES[base_index]`: the exact radical inverse
/// as a 64-bit binary fraction.
///
/// ```
/// use nyquist_sampling::radical_inverse::radical_inverse_bits;
/// assert_eq!(radical_inverse_bits(0, 1), 1 << 63); // Φ_2(1) = 1/2
/// ```
pub fn radical_inverse_bits(base_index: usize, i: u64) -> u64 {
    if base_index == 0 {
        return i.reverse_bits();
    }
    let (r, d) = reversed_digits(PRIMES[base_index] as u64, i);
    fraction_bits64(r, d)
}

/// Reversed digits and `b^L` for a compile-time base (division by a constant
/// compiles to a multiplication), for `i < 2^50`.
#[inline(always)]
fn digits_const<const B: u64>(mut i: u64) -> (u128, u128) {
    let (mut r, mut d) = (0u64, 1u64);
    while i != 0 {
        let next = i / B;
        r = r * B + (i - next * B);
        d *= B;
        i = next;
    }
    (r as u128, d as u128)
}

/// `⌊Φ_b(i) · 2^32⌋` with `b = PRIMES[base_index]` (the fast path of the
/// samplers; the first 32 bases divide by compile-time constants).
#[inline]
pub fn radical_inverse_u32(base_index: usize, i: u64) -> u32 {
    if base_index == 0 {
        return (i.reverse_bits() >> 32) as u32;
    }
    let (r, d) = if i < 1 << 50 {
        match base_index {
            1 => digits_const::<3>(i),
            2 => digits_const::<5>(i),
            3 => digits_const::<7>(i),
            4 => digits_const::<11>(i),
            5 => digits_const::<13>(i),
            6 => digits_const::<17>(i),
            7 => digits_const::<19>(i),
            8 => digits_const::<23>(i),
            9 => digits_const::<29>(i),
            10 => digits_const::<31>(i),
            11 => digits_const::<37>(i),
            12 => digits_const::<41>(i),
            13 => digits_const::<43>(i),
            14 => digits_const::<47>(i),
            15 => digits_const::<53>(i),
            16 => digits_const::<59>(i),
            17 => digits_const::<61>(i),
            18 => digits_const::<67>(i),
            19 => digits_const::<71>(i),
            20 => digits_const::<73>(i),
            21 => digits_const::<79>(i),
            22 => digits_const::<83>(i),
            23 => digits_const::<89>(i),
            24 => digits_const::<97>(i),
            25 => digits_const::<101>(i),
            26 => digits_const::<103>(i),
            27 => digits_const::<107>(i),
            28 => digits_const::<109>(i),
            29 => digits_const::<113>(i),
            30 => digits_const::<127>(i),
            31 => digits_const::<131>(i),
            _ => reversed_digits(PRIMES[base_index] as u64, i),
        }
    } else {
        reversed_digits(PRIMES[base_index] as u64, i)
    };
    fraction_bits32(r, d)
}

/// The radical inverse `Φ_b(i)`, `b = PRIMES[base_index]`, as `f64` in [0, 1).
///
/// ```
/// use nyquist_sampling::radical_inverse::radical_inverse;
/// assert!((radical_inverse(1, 5) - 7.0 / 9.0).abs() < 2.5e-16); // 5 = 12₃ → 0.21₃
/// assert_eq!(radical_inverse(0, 6), 0.375); // 6 = 110₂ → 0.011₂
/// ```
pub fn radical_inverse(base_index: usize, i: u64) -> f64 {
    bits_to_f64(radical_inverse_bits(base_index, i))
}

/// The radical inverse as `f32` in [0, 1) (24 significant bits, rounded toward zero).
#[inline]
pub fn radical_inverse_f32(base_index: usize, i: u64) -> f32 {
    bits_to_f32(radical_inverse_u32(base_index, i))
}

/// `⌊Ψ_b(i) · 2^64⌋`: the folded radical inverse (see the module docs) as a
/// 64-bit binary fraction, its infinite digit tail summed until the rest is
/// below 2^-72 (so the result is exact or one unit of 2^-64 low).
pub fn folded_radical_inverse_bits(base_index: usize, mut i: u64) -> u64 {
    let b = PRIMES[base_index] as u64;
    let (mut r, mut d) = (0u128, 1u128);
    let mut j = 0u64;
    while i != 0 || d < 1 << 72 {
        let next = i / b;
        let digit = (i - next * b + j % b) % b;
        r = r * b as u128 + digit as u128;
        d *= b as u128;
        i = next;
        j += 1;
    }
    fraction_bits64(r, d)
}

/// The folded radical inverse `Ψ_b(i)` as `f64` in [0, 1).
///
/// ```
/// use nyquist_sampling::radical_inverse::folded_radical_inverse;
/// // 0 has digits 0, 0, 0, … which fold to 0, 1, 0, 1, …: 0.0101…₂ = 1/3.
/// assert!((folded_radical_inverse(0, 0) - 1.0 / 3.0).abs() < 2.5e-16);
/// ```
pub fn folded_radical_inverse(base_index: usize, i: u64) -> f64 {
    bits_to_f64(folded_radical_inverse_bits(base_index, i))
}

/// `⌊Ψ_b(i) · 2^32⌋`, the tail summed until the rest is below 2^-40 (so the
/// result is exact or one unit of 2^-32 low).
#[inline]
pub fn folded_radical_inverse_u32(base_index: usize, mut i: u64) -> u32 {
    if i >= 1 << 50 {
        return (folded_radical_inverse_bits(base_index, i) >> 32) as u32;
    }
    let b = PRIMES[base_index] as u64;
    // d stays below max(b · i, 2^40 · b) < 2^63.
    let (mut r, mut d) = (0u64, 1u64);
    let mut j = 0u64;
    while i != 0 || d < 1 << 40 {
        let next = i / b;
        let mut digit = i - next * b + j;
        if digit >= b {
            digit -= b;
        }
        r = r * b + digit;
        d *= b;
        i = next;
        j += 1;
        if j == b {
            j = 0;
        }
    }
    (((r as u128) << 32) / d as u128) as u32
}

/// `⌊Φ_b^σ(i) · 2^64⌋` for the digit permutation `perm` (σ, of length b),
/// including the permuted infinite tail (see the module docs). The single
/// case where the value would be exactly 1 (`i = 0` and `σ(0) = b-1`, digits
/// b-1 forever) returns the largest fraction below 1.
pub fn scrambled_radical_inverse_bits(base_index: usize, i: u64, perm: &[u16]) -> u64 {
    let (r, d) = scrambled_parts(base_index, i, perm);
    if r >= d {
        return u64::MAX;
    }
    fraction_bits64(r, d)
}

/// `⌊Φ_b^σ(i) · 2^32⌋` (see [`scrambled_radical_inverse_bits`]).
#[inline]
pub fn scrambled_radical_inverse_u32(base_index: usize, i: u64, perm: &[u16]) -> u32 {
    let (r, d) = scrambled_parts(base_index, i, perm);
    if r >= d {
        return u32::MAX;
    }
    fraction_bits32(r, d)
}

/// `⌊Φ_b^σ(i) · 2^32⌋` for a digit permutation given as a function (e.g. a
/// hashed permutation, [`crate::permute::permutation_element`], for bases
/// without a stored table). Same definition and tail as
/// [`scrambled_radical_inverse_bits`].
pub fn scrambled_radical_inverse_u32_with(
    base_index: usize,
    mut i: u64,
    perm: impl Fn(u32) -> u32,
) -> u32 {
    let b = PRIMES[base_index] as u64;
    let (mut r, mut d) = (0u128, 1u128);
    while i != 0 {
        let next = i / b;
        r = r * b as u128 + perm((i - next * b) as u32) as u128;
        d *= b as u128;
        i = next;
    }
    let (num, den) = (r * (b - 1) as u128 + perm(0) as u128, d * (b - 1) as u128);
    if num >= den {
        return u32::MAX;
    }
    fraction_bits32(num, den)
}

/// Numerator and denominator of Φ_b^σ(i) = (R (b-1) + σ(0)) / (b^L (b-1)).
#[inline]
fn scrambled_parts(base_index: usize, i: u64, perm: &[u16]) -> (u128, u128) {
    let b = PRIMES[base_index] as u64;
    debug_assert_eq!(perm.len(), b as usize);
    let (r, d) = if i < 1 << 50 {
        match base_index {
            0 => permuted_digits_const::<2>(i, perm),
            1 => permuted_digits_const::<3>(i, perm),
            2 => permuted_digits_const::<5>(i, perm),
            3 => permuted_digits_const::<7>(i, perm),
            4 => permuted_digits_const::<11>(i, perm),
            5 => permuted_digits_const::<13>(i, perm),
            6 => permuted_digits_const::<17>(i, perm),
            7 => permuted_digits_const::<19>(i, perm),
            8 => permuted_digits_const::<23>(i, perm),
            9 => permuted_digits_const::<29>(i, perm),
            10 => permuted_digits_const::<31>(i, perm),
            11 => permuted_digits_const::<37>(i, perm),
            12 => permuted_digits_const::<41>(i, perm),
            13 => permuted_digits_const::<43>(i, perm),
            14 => permuted_digits_const::<47>(i, perm),
            15 => permuted_digits_const::<53>(i, perm),
            16 => permuted_digits_const::<59>(i, perm),
            17 => permuted_digits_const::<61>(i, perm),
            18 => permuted_digits_const::<67>(i, perm),
            19 => permuted_digits_const::<71>(i, perm),
            20 => permuted_digits_const::<73>(i, perm),
            21 => permuted_digits_const::<79>(i, perm),
            22 => permuted_digits_const::<83>(i, perm),
            23 => permuted_digits_const::<89>(i, perm),
            24 => permuted_digits_const::<97>(i, perm),
            25 => permuted_digits_const::<101>(i, perm),
            26 => permuted_digits_const::<103>(i, perm),
            27 => permuted_digits_const::<107>(i, perm),
            28 => permuted_digits_const::<109>(i, perm),
            29 => permuted_digits_const::<113>(i, perm),
            30 => permuted_digits_const::<127>(i, perm),
            31 => permuted_digits_const::<131>(i, perm),
            _ => permuted_digits(b, i, perm),
        }
    } else {
        permuted_digits(b, i, perm)
    };
    (r * (b - 1) as u128 + perm[0] as u128, d * (b - 1) as u128)
}

#[inline]
fn permuted_digits(b: u64, mut i: u64, perm: &[u16]) -> (u128, u128) {
    let (mut r, mut d) = (0u128, 1u128);
    while i != 0 {
        let next = i / b;
        r = r * b as u128 + perm[(i - next * b) as usize] as u128;
        d *= b as u128;
        i = next;
    }
    (r, d)
}

/// [`permuted_digits`] for a compile-time base, `i < 2^50`.
#[inline(always)]
fn permuted_digits_const<const B: u64>(mut i: u64, perm: &[u16]) -> (u128, u128) {
    let (mut r, mut d) = (0u64, 1u64);
    while i != 0 {
        let next = i / B;
        r = r * B + perm[(i - next * B) as usize] as u64;
        d *= B;
        i = next;
    }
    (r as u128, d as u128)
}

/// The index whose first `n_digits` base-`b` digits, mirrored, read `digits`:
/// the inverse of the radical inverse on `n_digits`-digit fractions. For
/// `x = Σ_{t<n} a_t b^{n-1-t}` it returns `Σ_t a_t b^t`.
///
/// ```
/// use nyquist_sampling::radical_inverse::inverse_radical_inverse;
/// assert_eq!(inverse_radical_inverse(2, 0b110, 3), 0b011);
/// ```
pub fn inverse_radical_inverse(base: u64, mut digits: u64, n_digits: u32) -> u64 {
    let mut index = 0;
    for _ in 0..n_digits {
        let next = digits / base;
        index = index * base + (digits - next * base);
        digits = next;
    }
    index
}

/// One random digit permutation per prime base (pbrt-v3's
/// `ComputeRadicalInversePermutations`): permutation `k` permutes `0 … p_k - 1`
/// and is drawn by Fisher–Yates shuffling from a PCG32 stream of `seed`.
#[derive(Clone, Debug)]
pub struct DigitPermutations {
    table: Vec<u16>,
    n_bases: usize,
}

impl DigitPermutations {
    /// Permutations for the first `n_bases` primes (at most 1000).
    pub fn new(seed: u64, n_bases: usize) -> Self {
        let n_bases = n_bases.min(PRIME_COUNT);
        let total = if n_bases == 0 {
            0
        } else {
            (PRIME_SUMS[n_bases - 1] + PRIMES[n_bases - 1]) as usize
        };
        let mut table = Vec::with_capacity(total);
        let mut rng = Pcg32::new(seed, 0x00d1_61e5);
        for &b in &PRIMES[..n_bases] {
            let start = table.len();
            table.extend(0..b as u16);
            for k in (1..b as usize).rev() {
                let j = rng.below(k as u32 + 1) as usize;
                table.swap(start + k, start + j);
            }
        }
        DigitPermutations { table, n_bases }
    }

    /// Number of bases with a permutation.
    pub fn len(&self) -> usize {
        self.n_bases
    }

    /// Whether no permutation is held.
    pub fn is_empty(&self) -> bool {
        self.n_bases == 0
    }

    /// The permutation of base `PRIMES[base_index]`.
    #[inline]
    pub fn get(&self, base_index: usize) -> &[u16] {
        let s = PRIME_SUMS[base_index] as usize;
        &self.table[s..s + PRIMES[base_index] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact rational reference: Φ_b(i) as (numerator, denominator).
    fn exact(b: u64, mut i: u64) -> (u128, u128) {
        let (mut r, mut d) = (0u128, 1u128);
        while i > 0 {
            r = r * b as u128 + (i % b) as u128;
            d *= b as u128;
            i /= b;
        }
        (r, d)
    }

    #[test]
    fn known_values() {
        assert_eq!(radical_inverse(0, 0), 0.0);
        assert_eq!(radical_inverse(0, 1), 0.5);
        assert_eq!(radical_inverse(0, 2), 0.25);
        assert_eq!(radical_inverse(0, 3), 0.75);
        assert_eq!(radical_inverse(0, 11), 0.8125); // 1011₂ → 0.1101₂
        // base 3: 5 = 12₃ → 0.21₃ = 7/9
        assert!((radical_inverse(1, 5) - 7.0 / 9.0).abs() < 2.5e-16);
        assert_eq!(radical_inverse_bits(1, 5), ((7u128 << 64) / 9) as u64);
        assert_eq!(radical_inverse_bits(2, 7), ((11u128 << 64) / 25) as u64);
        // base 5: 7 = 12₅ → 0.21₅ = 11/25
        assert!((radical_inverse(2, 7) - 11.0 / 25.0).abs() < 2.5e-16);
        // base 7919, index 7918 → 7918/7919
        assert_eq!(
            radical_inverse_u32(999, 7918),
            ((7918u64 << 32) / 7919) as u32
        );
    }

    #[test]
    fn bits_are_exact_floors() {
        let mut rng = Pcg32::new(3, 4);
        for bi in [0usize, 1, 2, 6, 7, 50, 999] {
            let b = PRIMES[bi] as u64;
            for _ in 0..2000 {
                let i = ((rng.next_u32() as u64) << 32 | rng.next_u32() as u64) >> (rng.below(60));
                let (r, d) = exact(b, i);
                // floor(r 2^32 / d) computed with big integers via f64-free u128 (d < 2^77 here).
                let want32 = if d < 1 << 96 {
                    ((r << 32) / d) as u32
                } else {
                    unreachable!()
                };
                assert_eq!(radical_inverse_u32(bi, i), want32, "base {b} i {i}");
                assert_eq!((radical_inverse_bits(bi, i) >> 32) as u32, want32);
            }
        }
    }

    #[test]
    fn never_one_near_the_top() {
        for bi in [0usize, 1, 2, 10, 999] {
            let b = PRIMES[bi] as u64;
            // b^k - 1 has all digits b-1: Φ = 1 - b^-k, the closest to 1 there is.
            let mut n = b - 1;
            while n < u64::MAX / b {
                let f = radical_inverse_f32(bi, n);
                let d = radical_inverse(bi, n);
                assert!(f < 1.0 && d < 1.0, "base {b} index {n}: {f} {d}");
                n = n * b + (b - 1);
            }
            assert!(radical_inverse(bi, u64::MAX) < 1.0);
            assert!(folded_radical_inverse(bi, u64::MAX) < 1.0);
        }
    }

    #[test]
    fn folded_values() {
        // Ψ_2(0) = 0.010101…₂ = 1/3 (infinite tail, not truncated to 0).
        assert!((folded_radical_inverse(0, 0) - 1.0 / 3.0).abs() < 2.5e-16);
        // Ψ_2(1): digits 1, then tail positions 1,2,3,… fold to 1,0,1,0,…:
        // 0.1101010…₂ = 1/2 + 1/4 · (2/3) = 2/3 + 1/6 = 5/6.
        assert!((folded_radical_inverse(0, 1) - 5.0 / 6.0).abs() < 2.5e-16);
        // Ψ_3(0) = 0.012012…₃ = (0·9 + 1·3 + 2) / 26 = 5/26.
        assert!((folded_radical_inverse(1, 0) - 5.0 / 26.0).abs() < 2.5e-16);
        // Ψ_3(2) = digits (2+0)%3=2, then 1, 2, 0, 1, 2, … = 0.2 + 0.0(120)…₃
        // = 2/3 + (1/3)·( (1·9 + 2·3 + 0) / 26 ) = 2/3 + 15/78 = 67/78.
        assert!((folded_radical_inverse(1, 2) - 67.0 / 78.0).abs() < 2.5e-16);
    }

    #[test]
    fn folded_u32_agrees_with_bits() {
        for bi in [0usize, 1, 3, 200, 999] {
            for i in (0..3000u64).chain([1 << 40, (1 << 49) + 12345]) {
                let a = folded_radical_inverse_u32(bi, i) as i64;
                let b = (folded_radical_inverse_bits(bi, i) >> 32) as i64;
                assert!((a - b).abs() <= 1, "base index {bi}, i {i}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn fast_paths_match_the_definition() {
        // Every base with a compile-time divisor and a few beyond, small and huge indices.
        let perms = DigitPermutations::new(99, 40);
        let mut rng = Pcg32::new(8, 9);
        for bi in 0..40usize {
            let b = PRIMES[bi] as u128;
            let perm = perms.get(bi);
            for k in 0..300 {
                let i = if k % 3 == 0 {
                    u64::MAX - rng.next_u32() as u64
                } else {
                    ((rng.next_u32() as u64) << 32 | rng.next_u32() as u64) >> rng.below(64)
                };
                // Definition, digit by digit.
                let (mut r, mut d, mut rs, mut x) = (0u128, 1u128, 0u128, i as u128);
                while x > 0 {
                    r = r * b + x % b;
                    rs = rs * b + perm[(x % b) as usize] as u128;
                    d *= b;
                    x /= b;
                }
                let want = (r << 32) / d;
                assert_eq!(radical_inverse_u32(bi, i) as u128, want, "base {b} i {i}");
                let (num, den) = (rs * (b - 1) + perm[0] as u128, d * (b - 1));
                let want_s = if num >= den {
                    u32::MAX as u128
                } else {
                    (num << 32) / den
                };
                assert_eq!(
                    scrambled_radical_inverse_u32(bi, i, perm) as u128,
                    want_s,
                    "scrambled base {b} i {i}"
                );
            }
        }
    }

    #[test]
    fn scrambled_identity_permutation_adds_nothing() {
        // With σ = identity, σ(0) = 0 and the tail vanishes: Φ^σ = Φ.
        for bi in [1usize, 4, 30] {
            let id: Vec<u16> = (0..PRIMES[bi] as u16).collect();
            for i in 0..500u64 {
                assert_eq!(
                    scrambled_radical_inverse_bits(bi, i, &id),
                    radical_inverse_bits(bi, i)
                );
            }
        }
    }

    #[test]
    fn scrambled_tail_is_geometric() {
        // base 3, σ = (2, 0, 1): Φ^σ(0) = 0.222…₃ → 1, clamped below 1.
        let p = [2u16, 0, 1];
        assert_eq!(scrambled_radical_inverse_bits(1, 0, &p), u64::MAX);
        // σ = (1, 2, 0): Φ^σ(0) = 0.111…₃ = 1/2; Φ^σ(1) = 0.2111…₃ = 2/3 + 1/6 = 5/6.
        let p = [1u16, 2, 0];
        assert_eq!(scrambled_radical_inverse_bits(1, 0, &p), 1 << 63);
        let v = bits_to_f64(scrambled_radical_inverse_bits(1, 1, &p));
        assert!((v - 5.0 / 6.0).abs() < 2.5e-16);
    }

    #[test]
    fn functional_permutation_matches_the_table() {
        let perms = DigitPermutations::new(3, 30);
        for bi in [0usize, 1, 7, 29] {
            let p = perms.get(bi);
            for i in [0u64, 1, 2, 99, 123_456_789, u64::MAX] {
                assert_eq!(
                    scrambled_radical_inverse_u32_with(bi, i, |d| p[d as usize] as u32),
                    scrambled_radical_inverse_u32(bi, i, p)
                );
            }
        }
    }

    #[test]
    fn permutations_are_permutations() {
        let perms = DigitPermutations::new(7, 50);
        assert_eq!(perms.len(), 50);
        for k in 0..50 {
            let mut p: Vec<u16> = perms.get(k).to_vec();
            p.sort();
            assert_eq!(p, (0..PRIMES[k] as u16).collect::<Vec<_>>());
        }
    }

    #[test]
    fn inverse_round_trip() {
        for b in [2u64, 3, 5, 7] {
            let n = 5;
            let bn = b.pow(n);
            for x in 0..bn {
                let i = inverse_radical_inverse(b, x, n);
                assert!(i < bn);
                // Φ_b(i) · b^n = x exactly.
                let (r, d) = exact(b, i);
                assert_eq!(r * bn as u128, x as u128 * d);
            }
        }
    }
}

//! The first 1000 prime numbers (2 … 7919), the bases of the radical inverses
//! used by Halton and Hammersley points.
//!
//! Computed at compile time by trial division, so the table cannot contain a
//! transcription error; tests check known values (the 1000th prime is 7919).

/// How many primes [`PRIMES`] holds.
pub const PRIME_COUNT: usize = 1000;

/// The first [`PRIME_COUNT`] primes in increasing order: `PRIMES[0] = 2`,
/// `PRIMES[1] = 3`, …, `PRIMES[999] = 7919`.
pub static PRIMES: [u32; PRIME_COUNT] = compute_primes();

const fn compute_primes() -> [u32; PRIME_COUNT] {
    let mut out = [0u32; PRIME_COUNT];
    let mut count = 0;
    let mut n = 2u32;
    while count < PRIME_COUNT {
        let mut is_prime = true;
        let mut k = 0;
        while k < count {
            let p = out[k];
            if p * p > n {
                break;
            }
            if n % p == 0 {
                is_prime = false;
                break;
            }
            k += 1;
        }
        if is_prime {
            out[count] = n;
            count += 1;
        }
        n += 1;
    }
    out
}

/// `PRIME_SUMS[i]` = sum of `PRIMES[..i]`: the offset of base `PRIMES[i]`'s
/// digit permutation in a table holding one permutation per base.
pub static PRIME_SUMS: [u32; PRIME_COUNT] = compute_sums();

const fn compute_sums() -> [u32; PRIME_COUNT] {
    let p = compute_primes();
    let mut out = [0u32; PRIME_COUNT];
    let mut i = 1;
    while i < PRIME_COUNT {
        out[i] = out[i - 1] + p[i - 1];
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_primes() {
        assert_eq!(&PRIMES[..10], &[2, 3, 5, 7, 11, 13, 17, 19, 23, 29]);
        assert_eq!(PRIMES[99], 541);
        assert_eq!(PRIMES[999], 7919);
        assert!(PRIMES.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(PRIME_SUMS[3], 2 + 3 + 5);
    }
}

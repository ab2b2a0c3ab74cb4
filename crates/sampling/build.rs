//! Turns the embedded Joe–Kuo direction numbers (data/new-joe-kuo-6.21201.first1024)
//! into Sobol' generator matrices, written to `$OUT_DIR/sobol_matrices.rs`.
//!
//! For dimension d with primitive polynomial of degree s, interior coefficients
//! a_1 … a_{s-1} (bits of `a`, most significant first) and initial direction
//! numbers m_1 … m_s, further direction numbers follow Bratley & Fox (1988):
//! m_k = 2 a_1 m_{k-1} ⊕ 4 a_2 m_{k-2} ⊕ … ⊕ 2^{s-1} a_{s-1} m_{k-s+1} ⊕ 2^s m_{k-s} ⊕ m_{k-s}.
//! Column k (k = 1, 2, …) of the generator matrix is v_k = m_k / 2^k, stored here
//! as the 32 most significant bits of its binary fraction. The first dimension
//! (Van der Corput) has m_k = 1.

use std::fmt::Write as _;

const COLUMNS: usize = 64;

fn main() {
    let path = "data/new-joe-kuo-6.21201.first1024";
    println!("cargo:rerun-if-changed={path}");
    println!("cargo:rerun-if-changed=build.rs");
    let text = std::fs::read_to_string(path).expect("embedded direction numbers are readable");
    let mut dims: Vec<[u32; COLUMNS]> = Vec::new();
    // Dimension 1: the identity matrix (m_k = 1).
    let mut first = [0u32; COLUMNS];
    for (k, c) in first.iter_mut().enumerate().take(32) {
        *c = 1u32 << (31 - k);
    }
    dims.push(first);
    for line in text.lines().skip(1) {
        let f: Vec<u64> = line
            .split_whitespace()
            .map(|t| t.parse().expect("direction-number file holds integers"))
            .collect();
        if f.is_empty() {
            continue;
        }
        let s = f[1] as usize;
        let a = f[2];
        let mut m: Vec<u128> = f[3..3 + s].iter().map(|&v| v as u128).collect();
        for k in s..COLUMNS {
            let mut v = m[k - s] ^ (m[k - s] << s);
            for j in 1..s {
                if (a >> (s - 1 - j)) & 1 == 1 {
                    v ^= m[k - j] << j;
                }
            }
            m.push(v);
        }
        let mut cols = [0u32; COLUMNS];
        for (k, c) in cols.iter_mut().enumerate() {
            // v_{k+1} = m_{k+1} / 2^{k+1}; keep 32 fraction bits.
            let kk = k as i32 + 1;
            *c = if kk <= 32 {
                (m[k] << (32 - kk)) as u32
            } else {
                (m[k] >> (kk - 32)) as u32
            };
        }
        dims.push(cols);
    }
    let mut out = String::new();
    writeln!(
        out,
        "/// Number of Sobol' dimensions in [`SOBOL_MATRICES`]."
    )
    .unwrap();
    writeln!(out, "pub const SOBOL_DIMENSIONS: usize = {};", dims.len()).unwrap();
    writeln!(
        out,
        "/// Number of columns (index bits) per generator matrix."
    )
    .unwrap();
    writeln!(out, "pub const SOBOL_COLUMNS: usize = {COLUMNS};").unwrap();
    writeln!(
        out,
        "/// Sobol' generator matrices: `SOBOL_MATRICES[d][j]` is the column for index bit j of\n/// dimension d, as a 32-bit binary fraction (most significant bit = 1/2)."
    )
    .unwrap();
    writeln!(
        out,
        "pub static SOBOL_MATRICES: [[u32; {COLUMNS}]; {}] = [",
        dims.len()
    )
    .unwrap();
    for d in &dims {
        out.push('[');
        for c in d {
            write!(out, "{c:#x},").unwrap();
        }
        out.push_str("],\n");
    }
    out.push_str("];\n");
    writeln!(
        out,
        "/// The first 32 columns of [`SOBOL_MATRICES`] with every column bit-reversed\n/// (bit 0 = 1/2): the Sobol' point comes out bit-reversed, ready for a\n/// Laine–Karras-style Owen scramble."
    )
    .unwrap();
    writeln!(
        out,
        "pub static SOBOL_REVERSED: [[u32; 32]; {}] = [",
        dims.len()
    )
    .unwrap();
    for d in &dims {
        out.push('[');
        for c in &d[..32] {
            write!(out, "{:#x},", c.reverse_bits()).unwrap();
        }
        out.push_str("],\n");
    }
    out.push_str("];\n");
    let dest = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("sobol_matrices.rs");
    std::fs::write(dest, out).expect("OUT_DIR is writable");
}

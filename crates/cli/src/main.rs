//! The `nyquist` command line.

fn main() {
    println!("nyquist: under construction");
}

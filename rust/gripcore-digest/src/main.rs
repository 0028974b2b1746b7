//! Prints the digest of [`gripcore_digest::digest`]; `.ci/run` compares the output of the
//! default build (the core without `std`, as firmware builds it) with `--features std`.

fn main() {
    println!("{:#018x}", gripcore_digest::digest());
}

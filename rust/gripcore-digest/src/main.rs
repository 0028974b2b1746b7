//! Prints the digest of [`gripcore_digest::digest`]; `.ci/run` compares the output of the
//! default build (the core without `std`, as firmware builds it) with `--features std`.
//! With the argument `firmware`, the digest of the firmware loops
//! ([`gripcore_digest::firmware_digest`]), which the C example computes through the C API.

fn main() {
    match std::env::args().nth(1).as_deref() {
        Some("firmware") => println!("{:#018x}", gripcore_digest::firmware_digest()),
        _ => println!("{:#018x}", gripcore_digest::digest()),
    }
}

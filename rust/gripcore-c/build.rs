//! Writes `include/gripcore.h` from the `extern "C"` items of this crate (cbindgen, as a
//! library), only when its text changes; `.ci/run` fails when the committed header is not
//! the generated one.

use std::path::Path;

fn main() {
    let crate_dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-changed=include/gripcore.h");
    let config = match cbindgen::Config::from_file(Path::new(&crate_dir).join("cbindgen.toml")) {
        Ok(c) => c,
        Err(e) => {
            println!("cargo:warning=cbindgen.toml: {e}");
            return;
        }
    };
    match cbindgen::generate_with_config(&crate_dir, config) {
        Ok(bindings) => {
            bindings.write_to_file(Path::new(&crate_dir).join("include/gripcore.h"));
        }
        Err(e) => println!("cargo:warning=cbindgen could not write include/gripcore.h: {e}"),
    }
}

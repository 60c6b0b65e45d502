//! Generates the C header `include/northfinder.h` from the crate's source with cbindgen.
//!
//! The header is committed. By default a stale one is rewritten (and cargo warns: commit it);
//! with `NORTHFINDER_FFI_CHECK_HEADER=1` (what `run-c-test.sh` sets) a stale or missing header
//! fails the build instead, so CI catches an API change whose header was not committed. Either
//! way the generated text is also written to `$OUT_DIR/northfinder.h`.

use std::path::PathBuf;
use std::{env, fs};

fn main() {
    let dir = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=cbindgen.toml");
    println!("cargo:rerun-if-changed=include/northfinder.h");
    println!("cargo:rerun-if-env-changed=NORTHFINDER_FFI_CHECK_HEADER");

    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("cbindgen.toml: {e}"));
    // The crate's root file (cbindgen follows its `mod` declarations): no `cargo metadata`, so
    // no nested cargo inside the build.
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen: {e}"));
    let mut text = Vec::new();
    bindings.write(&mut text);
    fs::write(out.join("northfinder.h"), &text).expect("write $OUT_DIR/northfinder.h");

    let header = dir.join("include/northfinder.h");
    let committed = fs::read(&header).ok();
    if committed.as_deref() == Some(&text[..]) {
        return;
    }
    if env::var_os("NORTHFINDER_FFI_CHECK_HEADER").is_some_and(|v| v == "1") {
        panic!(
            "{} {} the header cbindgen generates from the source (in $OUT_DIR/northfinder.h): \
             build once without NORTHFINDER_FFI_CHECK_HEADER=1 to regenerate it, and commit it",
            header.display(),
            if committed.is_some() {
                "differs from"
            } else {
                "is missing, not"
            }
        );
    }
    fs::create_dir_all(header.parent().expect("include/")).expect("create include/");
    fs::write(&header, &text).expect("write include/northfinder.h");
    println!("cargo:warning=include/northfinder.h regenerated: commit it");
}

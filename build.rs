//! Generates Rust bindings for Debian's MuJoCo 2.2.2 (`libmujoco-dev`) with bindgen and links
//! `libmujoco`. When the headers or libclang are missing, the build stops with one line that
//! names the Debian packages to install, instead of a bindgen backtrace.

use std::path::{Path, PathBuf};

const HINT: &str = "install them with `bash scripts/setup.sh` (or `sudo apt-get install libmujoco-dev libclang-dev`)";

fn fail(what: &str) -> ! {
    eprintln!("error: {what}: {HINT}");
    std::process::exit(1);
}

fn header_dir() -> PathBuf {
    let candidates = [
        std::env::var("MUJOCO_INCLUDE_DIR").ok().map(PathBuf::from),
        Some(PathBuf::from("/usr/include")),
        Some(PathBuf::from("/usr/local/include")),
    ];
    for dir in candidates.into_iter().flatten() {
        if dir.join("mujoco/mujoco.h").is_file() {
            return dir;
        }
    }
    fail("MuJoCo headers (mujoco/mujoco.h) not found; Debian package libmujoco-dev is missing")
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=MUJOCO_INCLUDE_DIR");
    let include = header_dir();
    println!("cargo:rustc-link-lib=dylib=mujoco");
    if let Ok(dir) = std::env::var("MUJOCO_LIB_DIR") {
        println!("cargo:rustc-link-search=native={dir}");
    }
    let header = include.join("mujoco/mujoco.h");
    let include_arg = format!("-I{}", include.display());
    // bindgen panics when libclang cannot be loaded: turn that into the one-line hint.
    std::panic::set_hook(Box::new(|_| {}));
    let generated = std::panic::catch_unwind(|| {
        bindgen::Builder::default()
            .header(header.to_string_lossy().into_owned())
            .clang_arg(include_arg)
            .allowlist_function("mj.*")
            .allowlist_type("mj.*")
            .allowlist_var("mj.*")
            .prepend_enum_name(false)
            .layout_tests(false)
            .generate()
    });
    let _ = std::panic::take_hook();
    let bindings = match generated {
        Ok(Ok(b)) => b,
        Ok(Err(e)) => fail(&format!(
            "bindgen could not parse {} ({e}); libclang-dev may be missing",
            header.display()
        )),
        Err(_) => fail("libclang could not be loaded; Debian package libclang-dev is missing"),
    };
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_else(|_| ".".into()));
    if let Err(e) = bindings.write_to_file(Path::new(&out).join("bindings.rs")) {
        fail(&format!("cannot write the MuJoCo bindings: {e}"));
    }
}

//! Emits `cfg(sundials_version_major = "6" | "7")` for the SUNDIALS that `sundials-sys`
//! links, read from `sundials_config.h` (the directory in `SUNDIALS_INCLUDE_DIR`, else the
//! usual system prefixes). When no header is found, `sundials-sys` builds its vendored
//! SUNDIALS, which is 7.x.

use std::path::PathBuf;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(sundials_version_major, values(\"6\", \"7\"))");
    println!("cargo::rerun-if-env-changed=SUNDIALS_INCLUDE_DIR");
    let mut dirs: Vec<PathBuf> = Vec::new();
    if let Ok(d) = std::env::var("SUNDIALS_INCLUDE_DIR") {
        dirs.push(d.into());
    }
    dirs.push("/usr/include".into());
    dirs.push("/usr/local/include".into());
    let mut major = String::from("7");
    for d in dirs {
        let header = d.join("sundials").join("sundials_config.h");
        let Ok(text) = std::fs::read_to_string(&header) else {
            continue;
        };
        println!("cargo::rerun-if-changed={}", header.display());
        if let Some(v) = text.lines().find_map(|l| {
            l.trim()
                .strip_prefix("#define SUNDIALS_VERSION_MAJOR")
                .map(|v| v.trim().to_string())
        }) {
            major = v;
            break;
        }
    }
    println!("cargo::rustc-cfg=sundials_version_major=\"{major}\"");
}

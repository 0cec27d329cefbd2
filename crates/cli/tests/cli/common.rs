//! Running the binary and reading its output.

use std::process::{Command, Output};

/// Runs `etact` with `args`.
pub fn etact(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_etact"))
        .args(args)
        .output()
        .expect("run etact")
}

/// Path of a shipped data file.
pub fn data(name: &str) -> String {
    format!("{}/../../data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The JSON on standard output of a successful run.
pub fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON output")
}

/// A fresh directory for one test's files.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("etact-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// Runs `etact` with `args`, which must succeed; its standard output.
pub fn run_ok(args: &[&str]) -> String {
    let out = etact(args);
    assert!(
        out.status.success(),
        "etact {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

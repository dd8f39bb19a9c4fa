//! Building and running the C programs of `tests/c` against the static library.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

pub mod recording;
pub mod stepping;

use std::path::{Path, PathBuf};
use std::process::Command;

/// The crate's static library, which cargo builds beside the test binary (in `deps`).
pub fn staticlib() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    [deps, deps.parent().unwrap()]
        .iter()
        .map(|d| d.join("libfrsmc_law_ffi.a"))
        .find(|p| p.exists())
        .unwrap_or_else(|| panic!("libfrsmc_law_ffi.a not built beside {}", deps.display()))
}

/// Compiles `tests/c/<name>.c` with the header and the static library, under
/// AddressSanitizer and UBSan when gcc has them (said on stderr when it does not).
pub fn build_c(name: &str, out_dir: &Path) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let src = dir.join("tests/c").join(format!("{name}.c"));
    let exe = out_dir.join(name);
    let compile = |sanitize: bool| {
        let mut cmd = Command::new("gcc");
        cmd.args(["-std=c11", "-O1", "-g", "-Wall", "-Wextra", "-Werror"]);
        if sanitize {
            cmd.args(["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer"]);
        }
        cmd.arg("-I").arg(dir.join("include")).arg(&src).arg(staticlib());
        cmd.args(["-lpthread", "-ldl", "-lm", "-o"]).arg(&exe);
        cmd.output().expect("gcc runs")
    };
    let out = compile(true);
    if !out.status.success() {
        eprintln!("gcc without sanitizers ({})", String::from_utf8_lossy(&out.stderr));
        let out = compile(false);
        assert!(out.status.success(), "gcc failed:\n{}", String::from_utf8_lossy(&out.stderr));
    }
    exe
}

/// A fresh scratch folder under the target directory.
pub fn scratch(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().join(format!("c-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

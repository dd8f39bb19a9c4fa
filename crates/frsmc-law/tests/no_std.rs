//! `frsmc-law` is `no_std` and no dependency turns `std` on (issue 23: the crate must build for
//! a vehicle computer without an operating system). No other target can be installed here,
//! so this reads the crate root and cargo's resolved features instead of cross-compiling.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::process::Command;

#[test]
fn the_crate_is_no_std() {
    let root = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    assert!(root.lines().any(|l| l.trim() == "#![no_std]"), "src/lib.rs lost #![no_std]");
    assert!(
        !root.contains("extern crate std") && !root.contains("extern crate alloc"),
        "src/lib.rs links std or alloc"
    );
}

#[test]
fn no_dependency_enables_std() {
    let out = Command::new(env!("CARGO"))
        .args(["tree", "-p", "frsmc-law", "-e", "features,normal", "--prefix", "none", "--offline"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo tree runs");
    assert!(out.status.success(), "cargo tree failed: {}", String::from_utf8_lossy(&out.stderr));
    let tree = String::from_utf8(out.stdout).unwrap();
    assert!(tree.contains("nalgebra") && tree.contains("libm"), "unexpected tree:\n{tree}");
    let std_features: Vec<&str> =
        tree.lines().filter(|l| l.contains("feature \"std\"") || l.contains("feature \"alloc\"")).collect();
    assert!(std_features.is_empty(), "dependencies of frsmc-law enable std or alloc:\n{}", std_features.join("\n"));
}

/// The crate's one `unsafe` block is the SSE2 square root of a lane of four (x86-64 only, the
/// simulator's lanes); a second one, anywhere, must be argued for here.
#[test]
fn one_unsafe_block_only() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut blocks = Vec::new();
    let mut dirs = vec![src];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                for (i, line) in text.lines().enumerate() {
                    let code = line.split("//").next().unwrap_or("");
                    if code.contains("unsafe {") || code.contains("unsafe fn") || code.contains("unsafe impl") {
                        blocks.push(format!("{}:{}", path.display(), i + 1));
                    }
                }
            }
        }
    }
    assert_eq!(blocks.len(), 1, "unsafe code in frsmc-law: {blocks:?}");
    assert!(blocks[0].contains("elementary.rs"), "unsafe code in frsmc-law: {blocks:?}");
}

//! Helpers to run the `spamd` binary.

use std::process::{Command, Output};

/// Runs `spamd` with `args`, returning its output.
pub fn spamd(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_spamd"))
        .args(args)
        .output()
        .expect("spawn spamd")
}

/// Runs `spamd`, asserts success and parses stdout as JSON.
pub fn spamd_json(args: &[&str]) -> serde_json::Value {
    let out = spamd(args);
    assert!(
        out.status.success(),
        "spamd {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

/// Asserts `spamd args` fails with exit code 2, a stderr mentioning every
/// needle, and no panic.
pub fn assert_input_error(args: &[&str], needles: &[&str]) {
    let out = spamd(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "spamd {args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for n in needles {
        assert!(
            stderr.contains(n),
            "stderr of {args:?} lacks {n:?}: {stderr}"
        );
    }
}

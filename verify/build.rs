//! Records the git revision the binary was built from (reports name it; "unknown" outside a checkout).

use std::path::Path;
use std::process::Command;

fn main() {
    let git_dir = Path::new("../.git");
    println!("cargo:rerun-if-changed=../.git/HEAD");
    if let Ok(head) = std::fs::read_to_string(git_dir.join("HEAD"))
        && let Some(reference) = head.trim().strip_prefix("ref: ")
    {
        println!("cargo:rerun-if-changed=../.git/{reference}");
    }
    println!("cargo:rerun-if-env-changed=HOVERPROOF_GIT_REVISION");
    let revision = std::env::var("HOVERPROOF_GIT_REVISION").ok().or_else(|| {
        Command::new("git")
            .args(["rev-parse", "--short=12", "HEAD"])
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
            .map(|s| s.trim().to_string())
    });
    println!(
        "cargo:rustc-env=HOVERPROOF_GIT_REVISION={}",
        revision.unwrap_or_else(|| "unknown".into())
    );
}

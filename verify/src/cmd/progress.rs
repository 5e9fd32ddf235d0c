//! Progress on stderr for the commands that can run more than a couple of seconds (issue 18: a
//! 95 s `audit --budget 10000` was silent). Drawn only when stderr is a terminal: in pipes, files
//! and tests the bars are hidden, so the output bytes do not change.

use std::io::IsTerminal as _;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// True when progress may be drawn (stderr is a terminal).
pub fn visible() -> bool {
    std::io::stderr().is_terminal()
}

/// A bar of `len` steps counted in `unit` ("claims", "runs"), drawn only on a terminal.
pub fn bar(len: u64, unit: &str) -> ProgressBar {
    let target = if visible() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let p = ProgressBar::with_draw_target(Some(len), target);
    let template = format!("{{bar:40}} {{pos}}/{{len}} {unit} · {{elapsed}} · eta {{eta}}");
    p.set_style(ProgressStyle::with_template(&template).expect("a valid template"));
    p
}

/// A spinner with `message`, drawn only on a terminal (for work with no step count).
pub fn spinner(message: &str) -> ProgressBar {
    if !visible() {
        return ProgressBar::hidden();
    }
    let p = ProgressBar::new_spinner();
    p.set_message(message.to_string());
    p.enable_steady_tick(Duration::from_millis(120));
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hidden_when_stderr_is_not_a_terminal() {
        // `cargo test` captures stderr: nothing may be drawn.
        if !visible() {
            assert!(bar(10, "claims").is_hidden());
            assert!(spinner("x").is_hidden());
        }
    }
}

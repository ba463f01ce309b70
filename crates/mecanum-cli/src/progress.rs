//! The one progress bar of the long commands (`tune`, `robustness`, `compare-tuners`): drawn
//! on standard error only when it is a terminal, so that scripts and logs get nothing there.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// A bar over `total` units of `unit` (e.g. "runs"), with the elapsed time and the time left;
/// `with_message` adds `{msg}` after a label (`best`), for a value the command updates. Hidden
/// (every call a no-op) when standard error is not a terminal. The line stays under 80 columns
/// for the commands' default budgets, so that it does not wrap on a default terminal.
pub fn progress_bar(total: u64, unit: &str, with_message: Option<&str>) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    let message = with_message.map_or_else(String::new, |label| format!(", {label} {{msg}}"));
    let template =
        format!("{{elapsed_precise}} [{{bar:20}}] {{pos}}/{{len}} {unit}, ETA {{eta}}{message}");
    // The template is built from constants; should indicatif reject it, keep its default style.
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

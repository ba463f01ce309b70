//! For unit tests about other keys: scenario text that names the paper's robot and a
//! trajectory, as every scenario must, where the test's text leaves them out.

/// `text` with `preset = "paper"` in its `[robot]` table (the table is added at the end when
/// there is none) and an empty `[trajectory]` (the paper's circle) added when it has none.
/// Only `[robot]` and `[trajectory]` table headers are recognized: a test that writes the
/// tables another way gets them added again, and its TOML fails to parse (no silent change).
pub(crate) fn naming_the_paper_robot(text: &str) -> String {
    let has = |header: &str| text.lines().any(|line| line.trim() == header);
    let mut out = if has("[robot]") {
        text.lines()
            .map(|line| {
                if line.trim() == "[robot]" {
                    format!("{line}\npreset = \"paper\"\n")
                } else {
                    format!("{line}\n")
                }
            })
            .collect()
    } else {
        format!("{text}\n[robot]\npreset = \"paper\"\n")
    };
    if !has("[trajectory]") {
        out.push_str("\n[trajectory]\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn adds_what_is_missing_and_keeps_the_rest() {
        assert_eq!(
            naming_the_paper_robot("name = \"x\"\n"),
            "name = \"x\"\n\n[robot]\npreset = \"paper\"\n\n[trajectory]\n"
        );
        let both = "[robot]\nplatform_mass = 9\n[trajectory]\nkind = \"line\"\n";
        assert_eq!(
            naming_the_paper_robot(both),
            "[robot]\npreset = \"paper\"\nplatform_mass = 9\n[trajectory]\nkind = \"line\"\n"
        );
    }
}

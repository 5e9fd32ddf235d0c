//! The labels the thesis prints, read from its text.
//!
//! The OCR'd LaTeX marks an equation number in three ways: `\quad (2.3)`, `\tag{6.37}` and
//! `(\text{A.1})` (the appendix form, usually after `\quad`). A reference in prose ("see (5.4)")
//! has none of these markers, so only labels are found. Environments (Definition, Proposition,
//! Remark, Theorem, Table) are labelled where a line starts with the word and its number followed
//! by a title in parentheses or a full stop.

use std::path::PathBuf;

/// What a label labels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LabelKind {
    /// A numbered equation.
    Equation,
    /// `Definition N.M`.
    Definition,
    /// `Proposition N.M`.
    Proposition,
    /// `Remark N`.
    Remark,
    /// `Theorem X.N`.
    Theorem,
    /// `Table N.M`.
    Table,
}

/// One label found in the thesis.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    /// The registry id it must have: "(6.28)", "Def 3.1", "Prop 6.1", "Remark 4", "Theorem B.1", "Table 7.1".
    pub id: String,
    /// What it labels.
    pub kind: LabelKind,
    /// Chapter or appendix: "2".."8", "A".."E".
    pub chapter: String,
    /// 1-based line of the thesis text.
    pub line: usize,
}

/// The thesis text: `$HOVERPROOF_THESIS`, else `<workspace root>/../shared/thesis.txt`.
pub fn thesis_path() -> PathBuf {
    match std::env::var_os("HOVERPROOF_THESIS") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/thesis.txt"
        )),
    }
}

/// The title the thesis text must open with (compared with whitespace and case normalised).
pub const THESIS_TITLE: &str =
    "Nonlinear geometric control of partially-coupled underactuated floating vehicles";

/// FNV-1a (64 bit) of the sorted, deduplicated label ids of the real thesis (`/work/shared/thesis.txt`,
/// the OCR'd LaTeX), one per line: [`label_fingerprint`]. A hash of the label set rather than of the
/// file, so an OCR variant with other hats or spacing still passes if it prints the same labels, while
/// an unrelated file (or a different thesis) does not. Regenerate with
/// `cargo test -p verify --lib labels::tests::fingerprint_of_the_real_thesis -- --nocapture`.
pub const THESIS_LABEL_FINGERPRINT: u64 = 0x770f_8369_16c7_dc00;

/// The fingerprint of a text's label set (see [`THESIS_LABEL_FINGERPRINT`]).
pub fn label_fingerprint(text: &str) -> u64 {
    let mut ids: Vec<String> = thesis_labels(text).into_iter().map(|l| l.id).collect();
    ids.sort();
    ids.dedup();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in ids.join("\n").bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Why `text` is not the thesis (None if it is): its title and its label set are checked.
pub fn not_the_thesis(text: &str) -> Option<String> {
    let norm = |s: &str| {
        s.split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .to_lowercase()
    };
    let title = thesis_title(text);
    if !norm(title).contains(&norm(THESIS_TITLE)) {
        let shown: String = title.chars().take(60).collect();
        return Some(format!(
            "its first line is {:?}, not the thesis title",
            escape_controls(&shown)
        ));
    }
    let f = label_fingerprint(text);
    if f != THESIS_LABEL_FINGERPRINT {
        return Some(format!(
            "its label set ({} labels, fingerprint {f:016x}) is not the thesis's ({THESIS_LABEL_FINGERPRINT:016x})",
            thesis_labels(text).len()
        ));
    }
    None
}

static REJECTED: std::sync::OnceLock<String> = std::sync::OnceLock::new();

/// Why the thesis text is unavailable, for the summaries of the claims about the text.
pub fn unavailable_reason() -> String {
    match REJECTED.get() {
        Some(why) => why.clone(),
        None => format!(
            "thesis text not found at {} (set HOVERPROOF_THESIS)",
            thesis_path().display()
        ),
    }
}

/// Reads the thesis text from [`thesis_path`] and checks it is the thesis ([`not_the_thesis`]);
/// another file is refused (InvalidData), with a warning on stderr once per process, so the claims
/// about the text are `not_checked` instead of judged against the wrong text (issue 18).
pub fn load_thesis() -> std::io::Result<String> {
    let path = thesis_path();
    let text = std::fs::read_to_string(&path)?;
    match not_the_thesis(&text) {
        None => Ok(text),
        Some(why) => {
            let why = format!("{} is not the thesis: {why}", path.display());
            if REJECTED.set(why.clone()).is_ok() {
                eprintln!("hoverproof: warning: {why}; claims about the text are not_checked");
            }
            Err(std::io::Error::new(std::io::ErrorKind::InvalidData, why))
        }
    }
}

/// Every label, in order of appearance.
pub fn thesis_labels(text: &str) -> Vec<Label> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        for number in equation_numbers(line) {
            out.push(Label {
                id: format!("({number})"),
                kind: LabelKind::Equation,
                chapter: number.split('.').next().unwrap_or_default().to_string(),
                line: line_no,
            });
        }
        if let Some(label) = environment_label(line, line_no) {
            out.push(label);
        }
    }
    out
}

/// The title line of the thesis (first non-empty line).
pub fn thesis_title(text: &str) -> &str {
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .unwrap_or("")
}

/// An equation number "N.M" with N a digit 1–9 or a letter A–Z and M one or more digits.
fn is_equation_number(s: &str) -> bool {
    let Some((head, tail)) = s.split_once('.') else {
        return false;
    };
    let head_ok = head.len() == 1
        && head
            .chars()
            .all(|c| c.is_ascii_digit() || c.is_ascii_uppercase());
    head_ok && !tail.is_empty() && tail.chars().all(|c| c.is_ascii_digit())
}

fn equation_numbers(line: &str) -> Vec<String> {
    let mut found: Vec<(usize, String)> = Vec::new();
    // `\tag{6.37}`
    for (pos, _) in line.match_indices("\\tag{") {
        let rest = &line[pos + 5..];
        if let Some(end) = rest.find('}')
            && is_equation_number(rest[..end].trim())
        {
            found.push((pos, rest[..end].trim().to_string()));
        }
    }
    // `(\text{A.1})`, with or without a preceding `\quad`
    for (pos, _) in line.match_indices("(\\text{") {
        let rest = &line[pos + 7..];
        if let Some(end) = rest.find("})")
            && is_equation_number(rest[..end].trim())
        {
            found.push((pos, rest[..end].trim().to_string()));
        }
    }
    // `\quad (2.3)` (also `\qquad (2.3)`)
    for (pos, _) in line.match_indices("quad") {
        let rest = line[pos + 4..].trim_start();
        if let Some(inner) = rest.strip_prefix('(')
            && let Some(end) = inner.find(')')
            && is_equation_number(inner[..end].trim())
        {
            found.push((pos, inner[..end].trim().to_string()));
        }
    }
    found.sort_by_key(|(p, _)| *p);
    found.into_iter().map(|(_, n)| n).collect()
}

fn environment_label(line: &str, line_no: usize) -> Option<Label> {
    let line = line.trim_start();
    const WORDS: [(&str, &str, LabelKind); 5] = [
        ("Definition", "Def", LabelKind::Definition),
        ("Proposition", "Prop", LabelKind::Proposition),
        ("Remark", "Remark", LabelKind::Remark),
        ("Theorem", "Theorem", LabelKind::Theorem),
        ("Table", "Table", LabelKind::Table),
    ];
    for (word, short, kind) in WORDS {
        let Some(rest) = line.strip_prefix(word).and_then(|r| r.strip_prefix(' ')) else {
            continue;
        };
        let token: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '.')
            .collect();
        let after = &rest[token.len()..];
        let (number, titled) = match token.strip_suffix('.') {
            Some(n) => (n.to_string(), true),
            None => (token.clone(), after.starts_with(" (")),
        };
        let well_formed = !number.is_empty()
            && number
                .split('.')
                .all(|p| !p.is_empty() && p.chars().all(|c| c.is_ascii_alphanumeric()))
            && number.chars().last().is_some_and(|c| c.is_ascii_digit());
        if titled && well_formed {
            let chapter = number.split('.').next().unwrap_or_default().to_string();
            return Some(Label {
                id: format!("{short} {number}"),
                kind,
                chapter,
                line: line_no,
            });
        }
    }
    None
}

/// Replaces control characters (and the Unicode bidi overrides) of user-supplied text by escapes, so
/// a platform or scenario name cannot move the cursor, clear the terminal or fake a line.
pub fn escape_controls(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c.is_control()
            || ('\u{202a}'..='\u{202e}').contains(&c)
            || ('\u{2066}'..='\u{2069}').contains(&c)
        {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_marker_form_is_found_and_references_are_not() {
        let text = "$$a = b, \\quad (2.3)$$\n\
                    $$x \\tag{6.37}$$\n\
                    $$S(v) \\quad (\\text{A.1})$$\n\
                    as shown in (5.4) and (\\text{B.2}) is a label but see (6.1) is not\n\
                    Definition 3.1 (First classification). *A GTM*\n\
                    Remark 3. *For simplicity*\n\
                    Table 7.1. Quadrotor parameters\n\
                    Definition (3.2) in prose\n\
                    Proposition 4.2 we saw is not a label";
        let ids: Vec<String> = thesis_labels(text).into_iter().map(|l| l.id).collect();
        assert_eq!(
            ids,
            [
                "(2.3)",
                "(6.37)",
                "(A.1)",
                "(B.2)",
                "Def 3.1",
                "Remark 3",
                "Table 7.1"
            ]
        );
    }

    #[test]
    fn fingerprint_of_the_real_thesis() {
        let real = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../shared/thesis.txt"
        ));
        let Ok(real) = real else {
            eprintln!("thesis text not found: skipped");
            return;
        };
        let f = label_fingerprint(&real);
        println!(
            "THESIS_LABEL_FINGERPRINT = 0x{f:016x} ({} labels)",
            thesis_labels(&real).len()
        );
        assert_eq!(not_the_thesis(&real), None, "the real thesis passes");
        // An OCR variant: other spacing and lost hats, same labels — still the thesis.
        let variant = real.replace("\\hat{", "{").replace("  ", " ");
        assert_eq!(not_the_thesis(&variant), None);
        // Negative controls: an unrelated file, the right title on another text, one label missing.
        assert!(not_the_thesis("hello\nworld").is_some());
        assert!(not_the_thesis(&format!("{THESIS_TITLE}\n$$x \\quad (1.1)$$")).is_some());
        let dropped = real
            .replacen("\\tag{6.37}", "", 1)
            .replacen("\\quad (6.37)", "", 1);
        if dropped != real {
            assert!(
                not_the_thesis(&dropped).is_some(),
                "a label less is another text"
            );
        }
    }

    #[test]
    fn appendix_theorem_numbers_parse() {
        let l = thesis_labels("Theorem B.1 (Direct Method of Lyapunov). *Consider*");
        assert_eq!(l[0].id, "Theorem B.1");
        assert_eq!(l[0].chapter, "B");
    }
}

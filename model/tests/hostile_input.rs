//! Hostile input (issue 9): arbitrary strings and mutated valid files fed to every loader of the
//! model crate — [`Platform::from_toml`], [`Scenario::from_toml`], [`Gains::parse_csv`]. Never a
//! panic, never a hang; every rejection names a field; everything accepted is usable (finite F1, F2,
//! an invertible J, a round trip through TOML).
//!
//! 256 cases per property by default (seeded: the same cases every run). The deep run of
//! docs/robustness.md sets `HOVERPROOF_DEEP=1` for 1,000,000 cases per property.

use model::allocation::Allocation;
use model::dynamics::Plant;
use model::simulation::{BUILTIN_SCENARIOS, Scenario};
use model::{Gains, ModelError, Platform};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// The case count and seed of every property here.
fn config() -> Config {
    let deep = std::env::var_os("HOVERPROOF_DEEP").is_some();
    Config {
        cases: if deep { 1_000_000 } else { 256 },
        rng_seed: RngSeed::Fixed(0x4856_5052),
        failure_persistence: None,
        ..Config::default()
    }
}

const LAYOUT_PLATFORM: &str = r#"
name = "quad"
mass = 3.0
inertia = [[0.05, 0, 0], [0, 0.052, 0], [0, 0, 0.08]]
[layout]
n = 4
arm_length = 0.525
alpha_deg = 35.0
beta_deg = 25.0
thrust_coefficient = 0.01
drag_coefficient = 0.002
thrust_max = 15.0
"#;

const EXAMPLE_PLATFORMS: [&str; 6] = [
    include_str!("../../examples/platforms/standard_hexarotor.toml"),
    include_str!("../../examples/platforms/standard_quadrotor.toml"),
    include_str!("../../examples/platforms/star_hexarotor_tilted.toml"),
    include_str!("../../examples/platforms/thesis_quadrotor.toml"),
    include_str!("../../examples/platforms/tilted_pentarotor.toml"),
    include_str!("../../examples/platforms/y_hexarotor.toml"),
];

const EXAMPLE_SCENARIOS: [&str; 3] = [
    include_str!("../../examples/scenarios/7.3.1.toml"),
    include_str!("../../examples/scenarios/7.3.2.toml"),
    include_str!("../../examples/scenarios/7.3.3.toml"),
];

/// Valid platform files: the layout form, the explicit-rotor form and every example.
fn platform_corpus() -> Vec<String> {
    let mut c = vec![
        LAYOUT_PLATFORM.to_string(),
        Platform::thesis_quadrotor().to_toml(),
    ];
    c.extend(EXAMPLE_PLATFORMS.iter().map(|s| s.to_string()));
    c
}

/// Valid scenario files: the examples and the built-ins as written by `to_toml`.
fn scenario_corpus() -> Vec<String> {
    let mut c: Vec<String> = EXAMPLE_SCENARIOS.iter().map(|s| s.to_string()).collect();
    c.extend(
        BUILTIN_SCENARIOS
            .iter()
            .map(|n| Scenario::builtin(n).unwrap().to_toml()),
    );
    c
}

/// What replaces a number: the values a careless or malicious file holds.
const REPLACEMENTS: [&str; 20] = [
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "-0.0",
    "1e400",
    "-1e400",
    "\"x\"",
    "1e-320",
    "1e308",
    "-1e308",
    "18446744073709551615",
    "9223372036854775807",
    "4294967296",
    "13",
    "[]",
    "true",
    "{}",
    "1e-300",
];

/// Byte ranges of the numeric literals in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            || (matches!(b[i], b'-' | b'+') && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let inside_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !inside_word {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || matches!(b[i], b'.' | b'e' | b'E' | b'_' | b'-' | b'+'))
            {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// One mutation of a text file.
#[derive(Clone, Debug)]
enum Mutation {
    DropLine(usize),
    DuplicateLine(usize),
    ReplaceNumber(usize, usize),
    InsertUnknownKey(usize, usize),
    Truncate(usize),
    SwapLines(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DropLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), 0..REPLACEMENTS.len()).prop_map(|(i, r)| Mutation::ReplaceNumber(i, r)),
        (any::<usize>(), 0..4usize).prop_map(|(i, k)| Mutation::InsertUnknownKey(i, k)),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), any::<usize>()).prop_map(|(i, j)| Mutation::SwapLines(i, j)),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<&str> = text.lines().collect();
    let nl = lines.len().max(1);
    match *m {
        Mutation::DropLine(i) => {
            if !lines.is_empty() {
                lines.remove(i % nl);
            }
            lines.join("\n")
        }
        Mutation::DuplicateLine(i) => {
            if !lines.is_empty() {
                let l = lines[i % nl];
                lines.insert(i % nl, l);
            }
            lines.join("\n")
        }
        Mutation::SwapLines(i, j) => {
            if !lines.is_empty() {
                lines.swap(i % nl, j % nl);
            }
            lines.join("\n")
        }
        Mutation::InsertUnknownKey(i, k) => {
            let extra = [
                "bogus_key = 1",
                "[bogus_table]",
                "mass_kg = 3.0",
                "[[rotor]]",
            ][k];
            lines.insert(i % (lines.len() + 1), extra);
            lines.join("\n")
        }
        Mutation::ReplaceNumber(i, r) => {
            let spans = numbers(text);
            if spans.is_empty() {
                return text.to_string();
            }
            let (s, e) = spans[i % spans.len()];
            format!("{}{}{}", &text[..s], REPLACEMENTS[r], &text[e..])
        }
        Mutation::Truncate(k) => {
            let cut = k % (text.len() + 1);
            String::from_utf8_lossy(&text.as_bytes()[..cut]).into_owned()
        }
    }
}

/// A rejection must name what is wrong: a field (or, for a file no parser can read, a byte offset).
fn assert_names_a_field(e: &ModelError, text: &str) {
    let msg = e.to_string();
    assert!(
        !e.field().is_empty(),
        "error names no field: {msg}\n--- input ---\n{text}"
    );
    assert!(
        e.field() != "toml" || msg.contains("at byte"),
        "a TOML error names neither a key nor a position: {msg}\n--- input ---\n{text}"
    );
    // The field is a key (possibly dotted or indexed), not a value: `n = -4` must name `layout.n`,
    // not `-4`. Unknown keys are quoted back as written, whatever their characters.
    let f = e.field();
    let key_like = f.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && f.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_.-[]".contains(c));
    assert!(
        key_like || msg.contains("unknown field") || msg.contains("duplicate field"),
        "error names {f:?}, not a key: {msg}\n--- input ---\n{text}"
    );
}

/// An accepted platform is usable downstream: finite F1, F2, F2†, an invertible J (the plant and
/// controller constructors would otherwise panic), and it reads back from its own TOML.
fn assert_usable_platform(p: &Platform) {
    let a = Allocation::new(p);
    assert!(
        a.f1.iter().chain(a.f2.iter()).all(|x| x.is_finite()),
        "accepted platform with non-finite F: {p:?}"
    );
    assert!(
        a.f2_pinv.iter().all(|x| x.is_finite()),
        "non-finite F2† for {p:?}"
    );
    let plant = Plant::new(p, &a);
    assert!(plant.inertia_inv.iter().all(|x| x.is_finite()));
    assert!((p.mass * p.gravity).is_finite(), "m g overflows: {p:?}");
    let back = Platform::from_toml(&p.to_toml())
        .unwrap_or_else(|e| panic!("accepted platform does not read back: {e}\n{}", p.to_toml()));
    assert_eq!(back.rotors.len(), p.rotors.len());
}

fn check_platform(text: &str) {
    match Platform::from_toml(text) {
        Ok(p) => assert_usable_platform(&p),
        Err(e) => assert_names_a_field(&e, text),
    }
}

fn check_scenario(text: &str) {
    match Scenario::from_toml(text) {
        Ok(s) => {
            let back = Scenario::from_toml(&s.to_toml())
                .unwrap_or_else(|e| panic!("accepted scenario does not read back: {e}"));
            assert_eq!(back, s);
        }
        Err(e) => assert_names_a_field(&e, text),
    }
}

fn check_gains(text: &str) {
    match Gains::parse_csv(text) {
        Ok(g) => {
            assert!(g.validate().is_ok());
            for v in [g.kp, g.kv, g.kr, g.kw] {
                assert!(v.is_finite() && v > 0.0);
            }
        }
        Err(e) => {
            assert!(e.field().starts_with("gains"), "{e}");
        }
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn platform_loader_survives_arbitrary_strings(text in any::<String>()) {
        check_platform(&text);
    }

    #[test]
    fn platform_loader_survives_toml_like_noise(text in "[a-z_\\[\\]=0-9.,\" \n{}-]{0,300}") {
        check_platform(&text);
    }

    #[test]
    fn platform_loader_survives_mutated_files(
        which in any::<usize>(),
        ms in proptest::collection::vec(mutation(), 1..4),
    ) {
        let corpus = platform_corpus();
        let mut text = corpus[which % corpus.len()].clone();
        for m in &ms {
            text = apply(&text, m);
        }
        check_platform(&text);
    }

    #[test]
    fn scenario_loader_survives_arbitrary_strings(text in any::<String>()) {
        check_scenario(&text);
    }

    #[test]
    fn scenario_loader_survives_mutated_files(
        which in any::<usize>(),
        ms in proptest::collection::vec(mutation(), 1..4),
    ) {
        let corpus = scenario_corpus();
        let mut text = corpus[which % corpus.len()].clone();
        for m in &ms {
            text = apply(&text, m);
        }
        check_scenario(&text);
    }

    #[test]
    fn gains_parser_survives_arbitrary_strings(text in any::<String>()) {
        check_gains(&text);
    }

    #[test]
    fn gains_parser_survives_number_like_noise(
        parts in proptest::collection::vec(
            prop_oneof![
                "[-+]?[0-9]{0,4}(\\.[0-9]{0,4})?([eE][-+]?[0-9]{1,4})?",
                Just("nan".to_string()),
                Just("inf".to_string()),
                Just("-inf".to_string()),
                Just(" ".to_string()),
                Just("".to_string()),
            ],
            0..7,
        ),
    ) {
        check_gains(&parts.join(","));
    }
}

/// Specific files a fuzzer would take long to reach, each with the field it must name.
#[test]
fn hand_picked_hostile_platforms_name_their_field() {
    let cases: Vec<(String, &str)> = vec![
        // n so large that building the rotor list first would exhaust memory (a hang, not an error).
        (
            LAYOUT_PLATFORM.replace("n = 4", "n = 1000000000000"),
            "layout.n",
        ),
        (
            LAYOUT_PLATFORM.replace("n = 4", "n = 18446744073709551615"),
            "layout.n",
        ),
        (LAYOUT_PLATFORM.replace("n = 4", "n = -4"), "layout.n"),
        // Positive definite but so small that J⁻¹ overflows.
        (
            LAYOUT_PLATFORM.replace(
                "[[0.05, 0, 0], [0, 0.052, 0], [0, 0, 0.08]]",
                "[[1e-200, 0, 0], [0, 1e-200, 0], [0, 0, 1e-200]]",
            ),
            "inertia",
        ),
        // Arm so long that the moment columns c_f p × z overflow: outside the supported scales now.
        (
            LAYOUT_PLATFORM
                .replace("arm_length = 0.525", "arm_length = 1e308")
                .replace("thrust_coefficient = 0.01", "thrust_coefficient = 1e10"),
            "layout.arm_length",
        ),
        // m g overflows: the mass is outside the supported scales.
        (
            LAYOUT_PLATFORM.replace("mass = 3.0", "mass = 1e308\ngravity = 1e308"),
            "mass",
        ),
        // Issue 18: the arm and c_f at which the SVD of the rank analysis never converged.
        (
            LAYOUT_PLATFORM.replace("arm_length = 0.525", "arm_length = 1e160"),
            "layout.arm_length",
        ),
        (
            LAYOUT_PLATFORM.replace("thrust_coefficient = 0.01", "thrust_coefficient = 1e160"),
            "layout.thrust_coefficient",
        ),
        // Issue 18: a subnormal mass was accepted.
        (
            LAYOUT_PLATFORM.replace("mass = 3.0", "mass = 1e-320"),
            "mass",
        ),
        (
            LAYOUT_PLATFORM.replace("mass = 3.0", "mass = \"3\""),
            "mass",
        ),
        // Minimal case of the 10⁶-case deep run (2026-12-15): a `[]` header is no table name.
        ("[]\na=0=".to_string(), "toml"),
    ];
    for (text, field) in cases {
        let e = Platform::from_toml(&text).expect_err(&text);
        assert_eq!(e.field(), field, "{e}");
    }
    // An axis whose norm overflows must not be normalised to zero silently.
    let mut t = Platform::thesis_quadrotor().to_toml();
    let first_axis = t.find("axis = [").unwrap();
    let end = first_axis + t[first_axis..].find(']').unwrap() + 1;
    t.replace_range(first_axis..end, "axis = [1e308, 1e308, 1e308]");
    let e = Platform::from_toml(&t).unwrap_err();
    assert_eq!(e.field(), "rotor[1].axis", "{e}");
}

/// Every rule of `Gains::parse_csv` names the gain it breaks.
#[test]
fn hand_picked_hostile_gains_name_their_field() {
    for (text, field) in [
        ("1,2,3", "gains"),
        ("1,2,3,4,5", "gains"),
        ("", "gains"),
        ("0,1,1,1", "gains.kp"),
        ("1,nan,1,1", "gains.kv"),
        ("1,1,1e400,1", "gains.kr"),
        ("1,1,1,-inf", "gains.kw"),
        ("1,1,1,x", "gains.kw"),
    ] {
        assert_eq!(Gains::parse_csv(text).unwrap_err().field(), field, "{text}");
    }
    assert!(Gains::parse_csv(" 1e-9 , 1e9 ,1,1").is_ok());
}

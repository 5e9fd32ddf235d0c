//! The registry content, one module per chapter, each listing its claims in the order the thesis
//! states them. Every label the thesis prints has an entry (the test `tests/registry.rs` reads the
//! thesis and checks it), plus the unnumbered claims that carry weight.

/// A check with the name it is written under: `check!(flow::eq_d_6)`. The name lets
/// `tests/check_names.rs` find the check's `///` line and hold it to the label.
macro_rules! check {
    ($($segment:ident)::+) => {
        $crate::registry::Check::new($($segment)::+, stringify!($($segment)::+))
    };
}

mod appendices;
mod ch2;
mod ch3;
mod ch4;
mod ch5;
mod ch6;
mod ch7;

use super::{Check, Claim, ClaimKind};

/// Short names for the kinds, so that each entry reads as one line of a table.
pub(super) mod kind {
    use super::ClaimKind;
    pub const DEF: ClaimKind = ClaimKind::Definition;
    pub const IDENT: ClaimKind = ClaimKind::Identity;
    pub const INEQ: ClaimKind = ClaimKind::Inequality;
    pub const STEP: ClaimKind = ClaimKind::DerivationStep;
    pub const COND: ClaimKind = ClaimKind::Condition;
    pub const NUM: ClaimKind = ClaimKind::NumericClaim;
    pub const BACK: ClaimKind = ClaimKind::BackgroundResult;
}

/// One entry.
pub(super) fn c(
    id: &str,
    kind: ClaimKind,
    section: &'static str,
    statement: &'static str,
    check: Check,
) -> Claim {
    Claim::new(id, kind, section, statement, check)
}

/// The whole registry in thesis order.
pub(super) fn all() -> Vec<Claim> {
    [
        ch2::claims(),
        ch3::claims(),
        ch4::claims(),
        ch5::claims(),
        ch6::claims(),
        ch7::claims(),
        appendices::claims(),
    ]
    .concat()
}

use super::*;

#[test]
fn placeholder_compiles() {
    let a = Iv::from_f64(1.0);
    assert!(a.is_bounded());
}

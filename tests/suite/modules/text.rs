//! `text`'s own tests.

use javelin::testing::text::*;

#[test]
fn control_characters_are_escaped_for_printing() {
    assert_eq!(printable("Apollo"), "Apollo");
    assert_eq!(printable("a\u{1b}[31mred"), "a\\u{1b}[31mred");
    assert_eq!(printable("légère"), "légère");
    assert_eq!(printable("Apollo \u{202e}gnp.exe"), "Apollo \\u{202e}gnp.exe");
    assert!(text_problem("Apollo \u{2067}x").is_some_and(|p| p.contains("bidirectional control U+2067")));
    assert!(text_problem("Aérodyne 600 g").is_none());
}

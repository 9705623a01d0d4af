//! `text`'s own tests.

use javelin::testing::text::*;

#[test]
fn control_characters_are_escaped_for_printing() {
    assert_eq!(printable("Apollo"), "Apollo");
    assert_eq!(printable("a\u{1b}[31mred"), "a\\u{1b}[31mred");
    assert_eq!(printable("légère"), "légère");
    assert_eq!(printable("Apollo \u{202e}gnp.exe"), "Apollo \\u{202e}gnp.exe");
    assert_eq!(text_problem("Apollo \u{2067}x"), Some(TextProblem::Bidi('\u{2067}')));
    assert_eq!(text_problem("Aérodyne 600 g"), None);
}

#[test]
fn a_text_problem_is_found_as_data_and_worded_once() {
    // A control character is found before a bidirectional control, and both before the length.
    let long = "x".repeat(MAX_TEXT_CHARS + 1);
    assert_eq!(text_problem(&format!("{long}\u{202e}\t")), Some(TextProblem::Control('\t')));
    assert_eq!(text_problem(&format!("{long}\u{202e}")), Some(TextProblem::Bidi('\u{202e}')));
    assert_eq!(text_problem(&long), Some(TextProblem::TooLong { chars: MAX_TEXT_CHARS + 1 }));
    // Characters are counted, not bytes: 200 accented letters are not too long.
    assert_eq!(text_problem(&"é".repeat(MAX_TEXT_CHARS)), None);
    // The words, pinned.
    assert_eq!(
        TextProblem::Control('\u{1b}').to_string(),
        "contains the control character U+001B; names are printable text"
    );
    assert_eq!(
        TextProblem::Bidi('\u{202e}').to_string(),
        "contains the bidirectional control U+202E, which reorders the text around it on a terminal; names are \
            printable text"
    );
    assert_eq!(TextProblem::TooLong { chars: 201 }.to_string(), "is 201 characters long; at most 200");
}

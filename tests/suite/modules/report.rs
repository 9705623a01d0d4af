//! `report`'s own tests.

use javelin::report::*;

#[test]
fn days_invert_the_calendar() {
    assert_eq!(days("1970-01-01"), Some(0));
    assert_eq!(days("2000-02-29").map(|d| utc(d * 86_400 + 45_240)), Some("2000-02-29 12:34 UTC".into()));
    assert_eq!(days("2026-12-17"), Some(1_797_465_600 / 86_400));
    assert_eq!(days("2026-13-01"), None);
    assert_eq!(days("yesterday"), None);
}

#[test]
fn dates_are_the_calendar_s() {
    assert_eq!(utc(0), "1970-01-01 00:00 UTC");
    // 2000-02-29 (a leap day of a century year) 12:34.
    assert_eq!(utc(951_827_640), "2000-02-29 12:34 UTC");
    assert_eq!(utc(1_797_465_600), "2026-12-17 00:00 UTC");
    assert_eq!(utc(-86_400), "1969-12-31 00:00 UTC");
}

#[test]
fn html_escapes_and_markdown_keeps_table_cells() {
    let d = Document {
        title: "A <b> & c".into(),
        made: "now".into(),
        blocks: vec![Block::Table { head: vec!["a|b".into()], rows: vec![vec!["1".into()]], text_columns: vec![] }],
    };
    let html = d.html().unwrap();
    assert!(html.contains("A &lt;b&gt; &amp; c") && !html.contains("<b>"));
    let md = String::from_utf8(d.markdown().unwrap().remove(0).1).unwrap();
    assert!(md.contains("| a\\|b |\n|---:|\n| 1 |"), "{md}");
}

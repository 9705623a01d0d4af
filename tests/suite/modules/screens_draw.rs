//! `screens::draw`'s own tests.

use javelin::testing::fb::{Frame, colour as c};
use javelin::testing::screens::draw::*;

#[test]
fn five_points_cover_the_data_with_a_nice_step() {
    for (lo, hi) in [(0.0, 3.98), (-31.2, 35.0), (0.013, 0.052), (90.0, 90.0), (-250.0, 10.0)] {
        let p = five_points(lo, hi);
        assert!(p[0] <= lo && p[4] >= hi, "{lo}..{hi}: {p:?}");
        let step = p[1] - p[0];
        assert!(p.windows(2).all(|w| ((w[1] - w[0]) - step).abs() < 1e-9));
        let span = (hi - lo).max(0.2 * hi.abs().max(1.0));
        assert!((p[4] - p[0]) <= 3.0 * span, "{lo}..{hi}: {p:?} not too wide");
    }
    assert_eq!(label(2.5, 0.5), "2.5");
    assert_eq!(label(20.0, 5.0), "20");
    assert_eq!(label(12.5, 7.5), "12.5");
    assert_eq!(label(-2.5, 7.5), "-2.5");
    assert_eq!(label(0.0, 0.25), "0.00");
}

#[test]
fn wrap_counts_characters_not_bytes() {
    // Issue 10, item 4: slicing by bytes panicked inside the 'é' of a European file name.
    let m = "models/prototype-légère-à-grande-portée-expérimentale.toml:3: javelin.mass_kg: must be a finite number";
    for width in [10, 20, 30, 76] {
        let l = wrap(m, width);
        assert!(l.iter().all(|x| x.chars().count() <= width), "{width}: {l:?}");
    }
    let mut f = Frame::new();
    message_line(&mut f, m, (c::RED, c::BLACK));
    assert_eq!(wrap("légère", 3), vec!["lég"]);
}

/// The key goes to the corner that hides fewest points: top right, unless a curve ends there (the
/// optimiser's range after each stage levels off at the top right).
#[test]
fn the_key_moves_off_a_curve_that_ends_top_right() {
    let key_at = |pts: &[(f64, f64)]| {
        let mut f = Frame::new();
        plot(
            &mut f,
            [60, 62, 300, 186],
            "stage",
            "R",
            &[Curve { name: "best R".into(), colour: c::YELLOW, points: pts, stroke: Stroke::Solid }],
        );
        let (_, t) = f.texts().find(|(s, _)| *s == "best R").expect("the key");
        (t.x, t.y)
    };
    let falling: Vec<(f64, f64)> = (0..=10).map(|i| (f64::from(i), 10.0 - f64::from(i))).collect();
    let (x, y) = key_at(&falling);
    assert!(x > 180 && y < 80, "top right for a falling curve: {x},{y}");
    let levelling: Vec<(f64, f64)> = (0..=10).map(|i| (f64::from(i), 10.0 - 10.0 / f64::from(i + 1))).collect();
    let (x, y) = key_at(&levelling);
    assert!(y > 150, "the key leaves the top for a curve that levels off there: {x},{y}");
}

#[test]
fn wrap_keeps_lines_short() {
    let l = wrap("the quick brown fox jumps over the lazy dog", 10);
    assert!(l.iter().all(|x| x.len() <= 10));
    assert_eq!(l.join(" "), "the quick brown fox jumps over the lazy dog");
}

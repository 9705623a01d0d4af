//! `report::contour`'s own tests.

use javelin::report::contour::*;

/// The plane v = x: the level 0.5 is the vertical line x = 0.5 across every row of cells.
#[test]
fn a_plane_crosses_a_level_on_a_straight_line() {
    let xs = [0.0, 1.0, 2.0];
    let ys = [0.0, 1.0, 2.0];
    let values: Vec<Option<f64>> = (0..9).map(|k| Some(xs[k % 3])).collect();
    let s = segments(&xs, &ys, &values, 0.5);
    assert_eq!(s.len(), 2);
    for (a, b) in s {
        assert!((a.0 - 0.5).abs() < 1e-12 && (b.0 - 0.5).abs() < 1e-12, "{a:?} {b:?}");
    }
}

/// The cone v = r: the level 1 crosses each cell edge where the interpolated value is 1, within the
/// grid's resolution of the circle.
#[test]
fn a_cone_gives_a_circle() {
    let n = 41;
    let g: Vec<f64> = (0..n).map(|k| -2.0 + 4.0 * k as f64 / (n - 1) as f64).collect();
    let values: Vec<Option<f64>> = (0..n * n).map(|k| Some(g[k % n].hypot(g[k / n]))).collect();
    let s = segments(&g, &g, &values, 1.0);
    assert!(s.len() > 20);
    for (a, _) in &s {
        assert!((a.0.hypot(a.1) - 1.0).abs() < 0.01, "{a:?}");
    }
}

#[test]
fn missing_corners_draw_nothing() {
    let values = vec![Some(0.0), None, Some(1.0), Some(1.0)];
    assert!(segments(&[0.0, 1.0], &[0.0, 1.0], &values, 0.5).is_empty());
}

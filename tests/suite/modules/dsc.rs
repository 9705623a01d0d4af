//! `dsc`'s own tests.

use javelin::testing::dsc::*;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[test]
fn palmer_directions_are_orthonormal_and_survive_zero_moves() {
    let d = vec![vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0], vec![0.0, 0.0, 1.0]];
    for a in [[0.3, -1.2, 0.5], [0.0, 2.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.7], [0.5, 0.0, -0.25]] {
        let e = palmer(&d, &a);
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((dot(&e[i], &e[j]) - want).abs() < 1e-12, "{a:?}: <e{i}, e{j}>");
            }
        }
        // The first direction is the stage's total move.
        let norm = a.iter().map(|v| v * v).sum::<f64>().sqrt();
        for k in 0..3 {
            assert!((e[0][k] - a[k] / norm).abs() < 1e-12);
        }
    }
}

/// The line search fits a parabola through three points: on a parabola its first stage lands on the vertex.
#[test]
fn the_first_stage_on_a_parabola_lands_on_the_vertex() {
    let r = minimise(|x: &[f64]| (x[0] - 3.3).powi(2), &[0.0], &DscOptions::default());
    let (x, f) = &r.path[1];
    assert!((x[0] - 3.3).abs() < 1e-12 && *f < 1e-20, "x = {x:?}");
}

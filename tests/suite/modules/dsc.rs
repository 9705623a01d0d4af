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

// The search as first written: the resumable [`Search`] must ask for the same points in the same order and
// end at the same bits (the same evaluations, stages, path and stop), whatever the function and budget.
mod reference {
    use javelin::testing::dsc::{DscOptions, DscResult, Stop, palmer};

    struct Counted<F> {
        f: F,
        evaluations: usize,
        budget: usize,
    }

    impl<F: FnMut(&[f64]) -> f64> Counted<F> {
        fn eval(&mut self, x: &[f64]) -> f64 {
            self.evaluations += 1;
            let v = (self.f)(x);
            if v.is_nan() { f64::INFINITY } else { v }
        }
        fn exhausted(&self) -> bool {
            self.evaluations >= self.budget
        }
    }

    fn along(x: &[f64], d: &[f64], t: f64) -> Vec<f64> {
        x.iter().zip(d).map(|(a, b)| a + t * b).collect()
    }

    /// Line search from `x` (value `fx`) along unit direction `d` with step `s`: returns the distance moved
    /// and the value there.
    fn line_search<F: FnMut(&[f64]) -> f64>(c: &mut Counted<F>, x: &[f64], fx: f64, d: &[f64], s: f64) -> (f64, f64) {
        // Find the downhill sense.
        let mut h = s;
        let mut f1 = c.eval(&along(x, d, h));
        if f1 >= fx {
            if c.exhausted() {
                return (0.0, fx);
            }
            let fm = c.eval(&along(x, d, -h));
            if fm >= fx {
                // x is best of three equally spaced points: fit through (-h, fm), (0, fx), (h, f1).
                return fit_and_pick(c, x, d, [-h, 0.0, h], [fm, fx, f1]);
            }
            h = -h;
            f1 = fm;
        }
        // Now f(h) < f(0): double until worse. Positions p0 = 0, p1 = h, p2 = 3h, p3 = 7h, ...
        let (mut p_prev, mut f_prev) = (0.0, fx);
        let (mut p_cur, mut f_cur) = (h, f1);
        let mut step = h;
        loop {
            if c.exhausted() {
                return (p_cur, f_cur);
            }
            step *= 2.0;
            let p_next = p_cur + step;
            let f_next = c.eval(&along(x, d, p_next));
            if f_next >= f_cur {
                // Points p_prev, p_cur, p_next have spacings step/2 and step. The midpoint of the last pair makes
                // four equally spaced points; keep the three centred on the better of p_cur and the midpoint.
                if c.exhausted() {
                    return (p_cur, f_cur);
                }
                let p_mid = p_cur + step / 2.0;
                let f_mid = c.eval(&along(x, d, p_mid));
                return if f_mid < f_cur {
                    fit_and_pick(c, x, d, [p_cur, p_mid, p_next], [f_cur, f_mid, f_next])
                } else {
                    fit_and_pick(c, x, d, [p_prev, p_cur, p_mid], [f_prev, f_cur, f_mid])
                };
            }
            (p_prev, f_prev) = (p_cur, f_cur);
            (p_cur, f_cur) = (p_next, f_next);
        }
    }

    /// Quadratic through three equally spaced points whose middle one is best; evaluates the vertex and
    /// returns it if better than the middle point, else the middle point.
    fn fit_and_pick<F: FnMut(&[f64]) -> f64>(
        c: &mut Counted<F>,
        x: &[f64],
        d: &[f64],
        p: [f64; 3],
        f: [f64; 3],
    ) -> (f64, f64) {
        let h = p[1] - p[0];
        let curvature = f[0] - 2.0 * f[1] + f[2];
        let (best_p, best_f) = (p[1], f[1]);
        if !(curvature.is_finite() && curvature > 0.0) || c.exhausted() {
            return (best_p, best_f);
        }
        let vertex = p[1] + h * (f[0] - f[2]) / (2.0 * curvature);
        let fv = c.eval(&along(x, d, vertex));
        if fv < best_f { (vertex, fv) } else { (best_p, best_f) }
    }

    /// The search as it was first written (recursive line searches calling the function), kept as the
    /// reference the resumable `Search` must follow point for point.
    pub fn reference_minimise<F: FnMut(&[f64]) -> f64>(f: F, x0: &[f64], opts: &DscOptions) -> DscResult {
        let n = x0.len();
        let mut c = Counted { f, evaluations: 0, budget: opts.max_evaluations.max(1) };
        let mut x = x0.to_vec();
        let mut fx = c.eval(&x);
        let mut dirs: Vec<Vec<f64>> =
            (0..n).map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect();
        let mut step = opts.initial_step;
        let mut path = vec![(x.clone(), fx)];
        let mut stages = 0;
        let stop = loop {
            if step < opts.step_tolerance {
                break Stop::StepTolerance;
            }
            if c.exhausted() {
                break Stop::Budget;
            }
            let start = x.clone();
            let mut moves = vec![0.0; n];
            for i in 0..n {
                if c.exhausted() {
                    break;
                }
                let (t, ft) = line_search(&mut c, &x, fx, &dirs[i], step);
                if ft < fx {
                    x = along(&x, &dirs[i], t);
                    fx = ft;
                    moves[i] = t;
                }
            }
            stages += 1;
            path.push((x.clone(), fx));
            let moved: f64 = x.iter().zip(&start).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
            if moved < step {
                step *= opts.shrink;
            }
            if moved > 0.0 {
                dirs = palmer(&dirs, &moves);
            }
        };
        DscResult { x, value: fx, evaluations: c.evaluations, stages, path, stop }
    }
}

fn rosenbrock(x: &[f64]) -> f64 {
    (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
}

/// A bumpy bowl in three variables, with a region that cannot be evaluated (NaN) and one of infinity.
fn bumpy(x: &[f64]) -> f64 {
    if x[0] > 2.5 {
        return f64::NAN;
    }
    if x[1] < -3.0 {
        return f64::INFINITY;
    }
    (x[0] - 1.0).powi(2) + 3.0 * (x[1] + 0.5).powi(2) + 0.5 * (x[2] - 2.0).powi(4) + 0.1 * (5.0 * x[0]).sin()
}

#[test]
fn the_resumable_search_asks_for_the_points_the_first_search_asked_for() {
    type F = fn(&[f64]) -> f64;
    let cases: [(F, Vec<f64>); 4] = [
        (rosenbrock, vec![-1.2, 1.0]),
        (bumpy, vec![0.0, 0.0, 0.0]),
        (bumpy, vec![2.4, -2.9, 5.0]),
        (|x: &[f64]| (x[0] - 3.3).powi(2), vec![0.0]),
    ];
    for (f, x0) in &cases {
        for (step, budget, shrink) in
            [(0.1, 10_000, 0.1), (1.0, 7, 0.1), (0.5, 40, 0.2), (2.0, 1, 0.1), (1.0, 300, 0.5)]
        {
            let opts = DscOptions { initial_step: step, step_tolerance: 1e-6, max_evaluations: budget, shrink };
            let mut want = Vec::new();
            let r0 = reference::reference_minimise(
                |x: &[f64]| {
                    want.push(x.to_vec());
                    f(x)
                },
                x0,
                &opts,
            );
            let mut got = Vec::new();
            let mut s = Search::new(x0, &opts);
            while let Some(p) = s.point() {
                got.push(p.to_vec());
                let v = f(p);
                s.tell(v);
            }
            let r1 = s.result();
            assert_eq!(got, want, "{x0:?} {opts:?}: the points asked for");
            let bits = |r: &DscResult| {
                (
                    r.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    r.value.to_bits(),
                    r.evaluations,
                    r.stages,
                    r.stop,
                )
            };
            assert_eq!(bits(&r1), bits(&r0), "{x0:?} {opts:?}");
            assert_eq!(r1.path.len(), r0.path.len());
            assert_eq!(minimise(f, x0, &opts), r1, "minimise is the resumable search");
        }
    }
}

/// The likely points a search names are mostly points it then asks for (else flying them ahead is waste):
/// on Rosenbrock's valley, more than a third of them.
#[test]
fn the_likely_points_are_mostly_asked_for_later() {
    let opts = DscOptions { initial_step: 1.0, step_tolerance: 0.02, max_evaluations: 300, shrink: 0.1 };
    let key = |p: &[f64]| p.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
    let mut s = Search::new(&[-1.2, 1.0], &opts);
    let (mut likely, mut asked) = (std::collections::HashSet::new(), std::collections::HashSet::new());
    while let Some(p) = s.point() {
        asked.insert(key(p));
        for l in s.likely() {
            likely.insert(key(l));
        }
        let v = rosenbrock(p);
        s.tell(v);
    }
    let used = likely.iter().filter(|l| asked.contains(*l)).count();
    assert!(likely.len() > 10 && 3 * used > likely.len(), "{used} of {} likely points asked for", likely.len());
    assert!(s.likely().is_empty() && s.point().is_none(), "a stopped search asks for nothing");
}

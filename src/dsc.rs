//! The Davies-Swann-Campey direct search (Box, Davies and Swann 1969), generic over n variables.
//!
//! Each stage searches along n orthonormal directions in turn: a step, doubled until the function gets
//! worse, then a quadratic through the last three equally spaced points (falling back to the best point
//! when the fit is worse). After a stage the directions are rebuilt by Gram-Schmidt in Palmer's form
//! (Computer Journal 12, 1969), which keeps working when some directions moved by zero. A stage that moves
//! less than one step shrinks the step; the search stops at a step tolerance or an evaluation budget.
//!
//! It minimises; maximise by negating. Points where the function cannot be evaluated return
//! `f64::INFINITY` and are simply worse. This module knows nothing of javelins.

use serde::Serialize;

/// Settings of a search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DscOptions {
    /// First step length, in the (scaled) variables.
    pub initial_step: f64,
    /// Stop when the step falls below this.
    pub step_tolerance: f64,
    /// Stop after this many function evaluations.
    pub max_evaluations: usize,
    /// Factor applied to the step when a stage moves less than one step.
    pub shrink: f64,
}

impl Default for DscOptions {
    fn default() -> Self {
        DscOptions { initial_step: 0.1, step_tolerance: 1e-8, max_evaluations: 10_000, shrink: 0.1 }
    }
}

/// Why a search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stop {
    /// The step fell below the tolerance.
    StepTolerance,
    /// The evaluation budget ran out.
    Budget,
}

/// The outcome of a search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DscResult {
    /// The best point found.
    pub x: Vec<f64>,
    /// The function there.
    pub value: f64,
    /// Function evaluations used.
    pub evaluations: usize,
    /// Stages completed.
    pub stages: usize,
    /// The best point and value after each stage, starting with the start point (for progress screens).
    pub path: Vec<(Vec<f64>, f64)>,
    /// Why it stopped.
    pub stop: Stop,
}

struct Counted<'h, F> {
    f: F,
    evaluations: usize,
    budget: usize,
    hint: &'h mut dyn FnMut(&[Vec<f64>]),
}

impl<F: FnMut(&[f64]) -> f64> Counted<'_, F> {
    fn eval(&mut self, x: &[f64]) -> f64 {
        self.evaluations += 1;
        let v = (self.f)(x);
        if v.is_nan() { f64::INFINITY } else { v }
    }
    fn exhausted(&self) -> bool {
        self.evaluations >= self.budget
    }
    /// Tells the objective the points the search asks for next and those it may ask for after them.
    fn hint(&mut self, points: &[Vec<f64>]) {
        (self.hint)(points);
    }
}

fn along(x: &[f64], d: &[f64], t: f64) -> Vec<f64> {
    x.iter().zip(d).map(|(a, b)| a + t * b).collect()
}

/// Line search from `x` (value `fx`) along unit direction `d` with step `s`: returns the distance moved
/// and the value there.
fn line_search<F: FnMut(&[f64]) -> f64>(c: &mut Counted<'_, F>, x: &[f64], fx: f64, d: &[f64], s: f64) -> (f64, f64) {
    // Find the downhill sense.
    let mut h = s;
    // Next: +h; then -h (if +h is worse) or +3h (the first doubling, computed as the loop below does).
    c.hint(&[along(x, d, h), along(x, d, -h), along(x, d, h + h * 2.0)]);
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
        // Next: p_next; then the midpoint (if it is worse) or the next doubling.
        c.hint(&[along(x, d, p_next), along(x, d, p_cur + step / 2.0), along(x, d, p_next + step * 2.0)]);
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
    c: &mut Counted<'_, F>,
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
    c.hint(&[along(x, d, vertex)]);
    let fv = c.eval(&along(x, d, vertex));
    if fv < best_f { (vertex, fv) } else { (best_p, best_f) }
}

/// New orthonormal directions from the old ones `d` and the distances `a` moved along them, by Palmer's
/// form of Gram-Schmidt: the first new direction is the stage's total move, and directions whose tail of
/// moves is zero are kept as they were.
pub fn palmer(d: &[Vec<f64>], a: &[f64]) -> Vec<Vec<f64>> {
    let n = d.len();
    // t[i] = sum_{j >= i} a_j^2 = |A_i|^2 for orthonormal d, with A_i = sum_{j >= i} a_j d_j.
    let mut t = vec![0.0; n + 1];
    for i in (0..n).rev() {
        t[i] = t[i + 1] + a[i] * a[i];
    }
    let mut big_a = vec![vec![0.0; d[0].len()]; n + 1];
    for i in (0..n).rev() {
        big_a[i] = big_a[i + 1].iter().zip(&d[i]).map(|(s, di)| s + a[i] * di).collect();
    }
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        if t[i] <= 0.0 {
            out.push(d[i].clone());
        } else if i == 0 {
            let norm = t[0].sqrt();
            out.push(big_a[0].iter().map(|v| v / norm).collect());
        } else if t[i - 1] <= 0.0 {
            out.push(d[i].clone());
        } else {
            let denom = (t[i - 1] * t[i]).sqrt();
            out.push(big_a[i].iter().zip(&d[i - 1]).map(|(ai, di)| (a[i - 1] * ai - di * t[i]) / denom).collect());
        }
    }
    out
}

/// Minimises `f` from `x0`.
pub fn minimise<F: FnMut(&[f64]) -> f64>(f: F, x0: &[f64], opts: &DscOptions) -> DscResult {
    minimise_hinted(f, &mut |_| {}, x0, opts)
}

/// [`minimise`], telling `hint` before each evaluation the point it is about to ask `f` for, first, and the
/// points it may ask for after it (the other sense of a line, the next doubling, the midpoint), so that an
/// objective that evaluates many points at once can evaluate them together. The search is the same: it asks
/// for the same points in the same order and counts only those as evaluations.
pub fn minimise_hinted<F: FnMut(&[f64]) -> f64>(
    f: F,
    hint: &mut dyn FnMut(&[Vec<f64>]),
    x0: &[f64],
    opts: &DscOptions,
) -> DscResult {
    let n = x0.len();
    let mut c = Counted { f, evaluations: 0, budget: opts.max_evaluations.max(1), hint };
    let mut x = x0.to_vec();
    c.hint(std::slice::from_ref(&x));
    let mut fx = c.eval(&x);
    let mut dirs: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect();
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

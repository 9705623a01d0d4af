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
//!
//! The search is a value ([`Search`]) that asks for one point at a time and is told its value, so that
//! many searches can be stepped together and their points evaluated at once (a batch of flights), each
//! search asking for the same points in the same order as [`minimise`]; with each point it names the points
//! it may ask for after it ([`Search::likely`]), which such an objective may evaluate ahead.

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

fn along(x: &[f64], d: &[f64], t: f64) -> Vec<f64> {
    x.iter().zip(d).map(|(a, b)| a + t * b).collect()
}

/// A point and its value, as distances along a line search's direction.
type At = (f64, f64);

/// What the point asked for is, within the search: the step through which the search goes on when told
/// its value.
#[derive(Debug, Clone, Copy)]
enum Asked {
    /// The start point.
    Start,
    /// A line search's first point, `h` along the direction.
    First { h: f64 },
    /// Its other sense, `-h` (the first point was no better).
    Back { h: f64, f1: f64 },
    /// A doubled step from `cur` (after `prev`), `step` long, to `next`.
    Double { prev: At, cur: At, step: f64, next: f64 },
    /// The midpoint of the last doubled step (the doubling got worse at `next`).
    Mid { prev: At, cur: At, next: At, mid: f64 },
    /// The vertex of the parabola through three points whose best is `best`.
    Vertex { best: At, vertex: f64 },
    /// Nothing: the search has stopped.
    Nothing,
}

/// A search in progress: the point it asks for next ([`Search::point`]), told its value with
/// [`Search::tell`], until it stops ([`Search::result`]).
#[derive(Debug, Clone)]
pub struct Search {
    opts: DscOptions,
    budget: usize,
    evaluations: usize,
    x: Vec<f64>,
    fx: f64,
    dirs: Vec<Vec<f64>>,
    step: f64,
    path: Vec<(Vec<f64>, f64)>,
    stages: usize,
    /// The stage's start point, the distances moved along each direction, and the direction searched.
    start: Vec<f64>,
    moves: Vec<f64>,
    i: usize,
    /// The point asked for, what it is, and the points likely after it.
    point: Vec<f64>,
    asked: Asked,
    likely: Vec<Vec<f64>>,
    stop: Option<Stop>,
}

impl Search {
    /// A search from `x0`; it asks for `x0` first.
    pub fn new(x0: &[f64], opts: &DscOptions) -> Search {
        let n = x0.len();
        let mut s = Search {
            opts: opts.clone(),
            budget: opts.max_evaluations.max(1),
            evaluations: 0,
            x: x0.to_vec(),
            fx: f64::INFINITY,
            dirs: (0..n).map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect()).collect(),
            step: opts.initial_step,
            path: Vec::new(),
            stages: 0,
            start: x0.to_vec(),
            moves: vec![0.0; n],
            i: 0,
            point: Vec::new(),
            asked: Asked::Nothing,
            likely: Vec::new(),
            stop: None,
        };
        s.ask(x0.to_vec(), Asked::Start, Vec::new());
        s
    }

    /// The point whose value the search needs next; `None` once it has stopped.
    pub fn point(&self) -> Option<&[f64]> {
        self.stop.is_none().then_some(&self.point[..])
    }

    /// The points the search may ask for after [`Search::point`] (the other sense of a line, the next
    /// doubling, the midpoint), the likeliest first: an objective that evaluates many points at once may
    /// evaluate them with it. They are a guess, never counted as evaluations.
    pub fn likely(&self) -> &[Vec<f64>] {
        if self.stop.is_none() { &self.likely } else { &[] }
    }

    /// Tells the search the value at [`Search::point`] (NaN counts as infinity); it goes on to its next
    /// point or stops.
    pub fn tell(&mut self, value: f64) {
        if self.stop.is_some() {
            return;
        }
        let v = if value.is_nan() { f64::INFINITY } else { value };
        match std::mem::replace(&mut self.asked, Asked::Nothing) {
            Asked::Start => {
                self.fx = v;
                self.path.push((self.x.clone(), v));
                self.begin_stage();
            }
            Asked::First { h } => {
                if v < self.fx {
                    // Downhill: double until worse. Positions 0, h, 3h, 7h, ...
                    self.double((0.0, self.fx), (h, v), h);
                } else if self.exhausted() {
                    self.line_done(0.0, self.fx);
                } else {
                    // Next: -h; then the first doubling that way (computed as `double` does).
                    let likely = vec![self.along(-h + -h * 2.0)];
                    let p = self.along(-h);
                    self.ask(p, Asked::Back { h, f1: v }, likely);
                }
            }
            Asked::Back { h, f1 } => {
                if v >= self.fx {
                    // The start is best of three equally spaced points: fit through them.
                    self.fit([-h, 0.0, h], [v, self.fx, f1]);
                } else {
                    self.double((0.0, self.fx), (-h, v), -h);
                }
            }
            Asked::Double { prev, cur, step, next } => {
                if v < cur.1 {
                    self.double(cur, (next, v), step);
                } else if self.exhausted() {
                    self.line_done(cur.0, cur.1);
                } else {
                    // Points prev, cur, next have spacings step/2 and step. The midpoint of the last pair makes
                    // four equally spaced points; keep the three centred on the better of cur and the midpoint.
                    let mid = cur.0 + step / 2.0;
                    let p = self.along(mid);
                    self.ask(p, Asked::Mid { prev, cur, next: (next, v), mid }, Vec::new());
                }
            }
            Asked::Mid { prev, cur, next, mid } => {
                if v < cur.1 {
                    self.fit([cur.0, mid, next.0], [cur.1, v, next.1]);
                } else {
                    self.fit([prev.0, cur.0, mid], [prev.1, cur.1, v]);
                }
            }
            Asked::Vertex { best, vertex } => {
                if v < best.1 {
                    self.line_done(vertex, v);
                } else {
                    self.line_done(best.0, best.1);
                }
            }
            Asked::Nothing => {}
        }
    }

    /// The outcome (the search so far, if it has not stopped: then its stop is the budget's).
    pub fn result(self) -> DscResult {
        DscResult {
            x: self.x,
            value: self.fx,
            evaluations: self.evaluations,
            stages: self.stages,
            path: self.path,
            stop: self.stop.unwrap_or(Stop::Budget),
        }
    }

    fn exhausted(&self) -> bool {
        self.evaluations >= self.budget
    }

    fn ask(&mut self, point: Vec<f64>, asked: Asked, likely: Vec<Vec<f64>>) {
        self.evaluations += 1;
        self.point = point;
        self.asked = asked;
        self.likely = likely;
    }

    /// The point `t` along the current direction from the current point.
    fn along(&self, t: f64) -> Vec<f64> {
        along(&self.x, &self.dirs[self.i], t)
    }

    /// A new stage, or the stop.
    fn begin_stage(&mut self) {
        if self.step < self.opts.step_tolerance {
            self.stop = Some(Stop::StepTolerance);
        } else if self.exhausted() {
            self.stop = Some(Stop::Budget);
        } else {
            self.start = self.x.clone();
            self.moves = vec![0.0; self.x.len()];
            self.i = 0;
            self.begin_line();
        }
    }

    /// The line search along direction `i`, or the stage's end.
    fn begin_line(&mut self) {
        if self.i < self.x.len() && !self.exhausted() {
            let h = self.step;
            // Next: +h; then -h (if +h is worse) or +3h (the first doubling, computed as `double` does).
            let likely = vec![self.along(-h), self.along(h + h * 2.0)];
            let p = self.along(h);
            self.ask(p, Asked::First { h }, likely);
            return;
        }
        self.stages += 1;
        self.path.push((self.x.clone(), self.fx));
        let moved: f64 = self.x.iter().zip(&self.start).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
        if moved < self.step {
            self.step *= self.opts.shrink;
        }
        if moved > 0.0 {
            self.dirs = palmer(&self.dirs, &self.moves);
        }
        self.begin_stage();
    }

    /// The next doubled step from `cur` (after `prev`; the last step `step` long).
    fn double(&mut self, prev: At, cur: At, step: f64) {
        if self.exhausted() {
            return self.line_done(cur.0, cur.1);
        }
        let step = step * 2.0;
        let next = cur.0 + step;
        // Next: the doubled point; then the midpoint (if it is worse) or the next doubling.
        let likely = vec![self.along(cur.0 + step / 2.0), self.along(next + step * 2.0)];
        let p = self.along(next);
        self.ask(p, Asked::Double { prev, cur, step, next }, likely);
    }

    /// Quadratic through three equally spaced points whose middle one is best: asks for the vertex, or ends
    /// the line at the middle point.
    fn fit(&mut self, p: [f64; 3], f: [f64; 3]) {
        let h = p[1] - p[0];
        let curvature = f[0] - 2.0 * f[1] + f[2];
        if !(curvature.is_finite() && curvature > 0.0) || self.exhausted() {
            return self.line_done(p[1], f[1]);
        }
        let vertex = p[1] + h * (f[0] - f[2]) / (2.0 * curvature);
        let point = self.along(vertex);
        // Next: the vertex; then the next line's first points (+h and -h along the next direction, as
        // `begin_line` computes them) from the vertex, if it is better, and from the line's best point.
        let mut likely = Vec::new();
        if let Some(next) = self.dirs.get(self.i + 1) {
            let kept = if f[1] < self.fx { self.along(p[1]) } else { self.x.clone() };
            for from in [point.clone(), kept] {
                likely.push(along(&from, next, self.step));
                likely.push(along(&from, next, -self.step));
            }
        }
        self.ask(point, Asked::Vertex { best: (p[1], f[1]), vertex }, likely);
    }

    /// The line search moved `t` to a value `ft`: keep it if better, then the next direction.
    fn line_done(&mut self, t: f64, ft: f64) {
        if ft < self.fx {
            self.x = self.along(t);
            self.fx = ft;
            self.moves[self.i] = t;
        }
        self.i += 1;
        self.begin_line();
    }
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
pub fn minimise<F: FnMut(&[f64]) -> f64>(mut f: F, x0: &[f64], opts: &DscOptions) -> DscResult {
    let mut s = Search::new(x0, opts);
    while let Some(p) = s.point() {
        let v = f(p);
        s.tell(v);
    }
    s.result()
}

//! The DSC search on textbook functions, cross-checked against Nelder-Mead, and the best release of a
//! thrower against an exhaustive grid refined locally.
use javelin::catalog;
use javelin::flight::{End, Environment, Release};
use javelin::inputs::Var;
use javelin::optimise::{self, Axis, OptimiseOptions, range_of};
use javelin::testing::dsc::{DscOptions, minimise};
use std::sync::atomic::{AtomicUsize, Ordering};

fn rosenbrock(x: &[f64]) -> f64 {
    100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2)
}

/// A quadratic rotated by 30 degrees with axes scaled 1 : 100, minimum at (2, -1).
fn skewed(x: &[f64]) -> f64 {
    let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
    let (dx, dy) = (x[0] - 2.0, x[1] + 1.0);
    let (p, q) = (c * dx + s * dy, -s * dx + c * dy);
    p * p + 100.0 * q * q
}

/// Flat along x[2]: the minimum is the line (1, -2, anything).
fn flat(x: &[f64]) -> f64 {
    (x[0] - 1.0).powi(2) + 3.0 * (x[1] + 2.0).powi(2)
}

/// A short textbook Nelder-Mead (standard coefficients) for the cross-check of evaluation counts.
fn nelder_mead(f: impl Fn(&[f64]) -> f64, x0: &[f64], tol: f64, max: usize) -> (Vec<f64>, usize) {
    let n = x0.len();
    let evals = std::cell::Cell::new(0usize);
    let eval = |x: &[f64]| {
        evals.set(evals.get() + 1);
        f(x)
    };
    let mut simplex: Vec<(Vec<f64>, f64)> = vec![(x0.to_vec(), eval(x0))];
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += 0.1;
        let fx = eval(&x);
        simplex.push((x, fx));
    }
    while evals.get() < max {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = simplex.iter().map(|p| (p.1 - simplex[0].1).abs()).fold(0.0, f64::max);
        let size = simplex
            .iter()
            .map(|p| p.0.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        if spread < tol * tol && size < tol {
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|j| simplex[..n].iter().map(|p| p.0[j]).sum::<f64>() / n as f64).collect();
        let worst = simplex[n].clone();
        let at = |t: f64| -> Vec<f64> { (0..n).map(|j| centroid[j] + t * (worst.0[j] - centroid[j])).collect() };
        let xr = at(-1.0);
        let fr = eval(&xr);
        if fr < simplex[0].1 {
            let xe = at(-2.0);
            let fe = eval(&xe);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let xc = if fr < worst.1 { at(-0.5) } else { at(0.5) };
            let fc = eval(&xc);
            if fc < worst.1.min(fr) {
                simplex[n] = (xc, fc);
            } else {
                let best = simplex[0].0.clone();
                for p in simplex.iter_mut().skip(1) {
                    p.0 = (0..n).map(|j| best[j] + 0.5 * (p.0[j] - best[j])).collect();
                    p.1 = eval(&p.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    (simplex[0].0.clone(), evals.get())
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn dsc_finds_the_bottom_of_rosenbrocks_valley() {
    let opts = DscOptions { initial_step: 0.1, step_tolerance: 1e-9, ..DscOptions::default() };
    let r = minimise(rosenbrock, &[-1.2, 1.0], &opts);
    assert!(dist(&r.x, &[1.0, 1.0]) < 1e-6, "{:?} after {} evaluations", r.x, r.evaluations);
    let (nm, nm_evals) = nelder_mead(rosenbrock, &[-1.2, 1.0], 1e-9, 20_000);
    assert!(dist(&nm, &[1.0, 1.0]) < 1e-5, "the cross-check itself converges: {nm:?}");
    println!("Rosenbrock: DSC {} evaluations, Nelder-Mead {nm_evals}", r.evaluations);
    assert!(r.evaluations < 2 * nm_evals, "DSC {} vs Nelder-Mead {nm_evals}", r.evaluations);
    // The path starts at the start and never gets worse.
    assert_eq!(r.path[0].0, vec![-1.2, 1.0]);
    assert!(r.path.windows(2).all(|w| w[1].1 <= w[0].1));
}

#[test]
fn dsc_follows_a_rotated_badly_scaled_quadratic() {
    let opts = DscOptions { initial_step: 0.5, step_tolerance: 1e-9, ..DscOptions::default() };
    let r = minimise(skewed, &[-3.0, 4.0], &opts);
    assert!(dist(&r.x, &[2.0, -1.0]) < 1e-6, "{:?}", r.x);
    let (_, nm_evals) = nelder_mead(skewed, &[-3.0, 4.0], 1e-9, 20_000);
    println!("skewed quadratic: DSC {} evaluations, Nelder-Mead {nm_evals}", r.evaluations);
    assert!(r.evaluations < 2 * nm_evals);
}

#[test]
fn dsc_survives_a_flat_direction() {
    let opts = DscOptions { initial_step: 0.3, step_tolerance: 1e-9, ..DscOptions::default() };
    let r = minimise(flat, &[4.0, 3.0, 7.0], &opts);
    assert!(r.value < 1e-12 && (r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] + 2.0).abs() < 1e-6, "{:?}", r.x);
    assert!((r.x[2] - 7.0).abs() < 1.0, "the flat direction is not wandered along: {}", r.x[2]);
}

#[test]
fn dsc_stops_at_its_budget_and_treats_failures_as_worse() {
    let opts = DscOptions { max_evaluations: 25, step_tolerance: 1e-12, ..DscOptions::default() };
    let r = minimise(rosenbrock, &[-1.2, 1.0], &opts);
    assert!(r.evaluations <= 25 + 1);
    assert_eq!(r.stop, javelin::testing::dsc::Stop::Budget);
    // Infeasible beyond x > 0.5: the search stays in the feasible part.
    let walled = |x: &[f64]| if x[0] > 0.5 { f64::NAN } else { (x[0] - 2.0).powi(2) };
    let r = minimise(walled, &[0.0], &DscOptions::default());
    assert!(r.x[0] <= 0.5 && r.x[0] > 0.45, "{:?}", r.x);
}

/// The best range by brute force: a coarse grid, then three finer grids around the best point.
fn exhaustive(model: &dyn javelin::aero::AeroModel, base: &Release) -> (f64, [f64; 3]) {
    let env = Environment::default();
    let range = |a: f64, k: f64, q: f64| {
        let r = Release { angle_deg: a, attack_deg: k, pitch_rate_dps: q, ..*base };
        range_of(model, &r, &env).map_or(f64::NEG_INFINITY, |x| x.0)
    };
    let mut best = (f64::NEG_INFINITY, [0.0; 3]);
    for a in (20..=45).map(f64::from) {
        for k in (-6..=14).map(f64::from) {
            for q in (-4..=10).map(|i| f64::from(i) * 5.0) {
                let r = range(a, k, q);
                if r > best.0 {
                    best = (r, [a, k, q]);
                }
            }
        }
    }
    let mut h = [0.5, 0.5, 2.5];
    for _ in 0..5 {
        let c = best.1;
        for i in -2..=2 {
            for j in -2..=2 {
                for l in -2..=2 {
                    let p = [c[0] + f64::from(i) * h[0], c[1] + f64::from(j) * h[1], c[2] + f64::from(l) * h[2]];
                    let r = range(p[0], p[1], p[2]);
                    if r > best.0 {
                        best = (r, p);
                    }
                }
            }
        }
        h = h.map(|v| v / 2.0);
    }
    best
}

#[test]
fn the_optimum_release_is_within_a_centimetre_of_the_best_in_at_most_300_flights() {
    for (name, vn, z0) in [("apollo-men-800", 30.0, 1.8), ("aerodyne-ladies-600", 25.0, 1.7)] {
        let m = catalog::bundled(name).unwrap();
        let input = Release { speed_mps: vn, height_m: z0, ..Release::default() };
        let o = optimise::optimise(&*m, &input, &Environment::default(), &OptimiseOptions::default()).unwrap();
        let (best, at) = exhaustive(&*m, &input);
        println!("{name}: DSC {:.4} m in {} flights, grid {best:.4} m at {at:?}", o.optimum.range_m, o.evaluations);
        assert!(o.evaluations <= 300);
        assert!(o.optimum.range_m > best - 0.01, "{name}: {} vs {best}", o.optimum.range_m);
        assert!(o.gain_m > 0.0 && (o.gain_m - (o.optimum.range_m - o.input.range_m)).abs() < 1e-12);
        // At the optimum the free variables' sensitivities are near zero; at the input the angle's is not.
        for s in &o.optimum.sensitivity {
            if matches!(s.var, Var::Angle | Var::Attack) {
                assert!(s.m_per_unit.abs() < 0.05, "{name}: dR/d{} = {} at the optimum", s.var, s.m_per_unit);
            }
        }
        let speed = o.input.sensitivity.iter().find(|s| s.var == Var::Speed).unwrap();
        assert!(speed.m_per_unit > 3.0 && speed.unit == "m/s");
    }
}

#[test]
fn held_variables_stay_and_valid_only_keeps_the_tip_first() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let input = Release { pitch_rate_dps: -15.0, ..Release::default() };
    let opts = OptimiseOptions { hold: vec![Var::PitchRate, Var::Attack], ..OptimiseOptions::default() };
    let o = optimise::optimise(&*m, &input, &Environment::default(), &opts).unwrap();
    assert_eq!((o.optimum.pitch_rate_dps, o.optimum.attack_deg), (-15.0, 0.0));
    assert!(o.optimum.angle_deg != 35.0 && o.gain_m > 0.0);
    // The old-rules javelin, thrown nose-high, lands flat; with valid_only the optimum lands tip first.
    let old = catalog::bundled("old-rules-men-800").unwrap();
    let opts = OptimiseOptions { valid_only: true, ..OptimiseOptions::default() };
    let o = optimise::optimise(&*old, &Release::default(), &Environment::default(), &opts).unwrap();
    assert_eq!(o.optimum.first_contact, End::Tip);
}

#[test]
fn an_unthrowable_start_is_a_clear_error() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let bad = Release { height_m: 0.3, angle_deg: 45.0, ..Release::default() };
    let e = optimise::optimise(&*m, &bad, &Environment::default(), &OptimiseOptions::default()).unwrap_err();
    assert!(e.to_string().contains("cannot be flown"), "{e}");
}

#[test]
fn range_maps_cover_the_grid_in_parallel_and_report_progress() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let x = Axis { var: Var::Angle, from: 25.0, to: 45.0, n: 11 };
    let y = Axis { var: Var::Attack, from: -5.0, to: 15.0, n: 9 };
    let done = AtomicUsize::new(0);
    let map = optimise::range_map(
        &*m,
        &Environment::default(),
        &optimise::MapGrid { base: Release::default(), x, y },
        optimise::MapPitchRate::AsGiven,
        &|d, total| {
            assert_eq!(total, 9);
            done.fetch_max(d, Ordering::Relaxed);
        },
    )
    .unwrap();
    assert_eq!(done.load(Ordering::Relaxed), 9);
    assert_eq!(map.range_m.len(), 99);
    assert_eq!(map.flights, 99);
    for j in 0..y.n {
        for i in 0..x.n {
            let r = Release { angle_deg: x.value(i), attack_deg: y.value(j), ..Release::default() };
            let want = range_of(&*m, &r, &Environment::default()).map(|v| v.0);
            // The map flies in batches: the single flight's range to a micrometre.
            match (map.at(i, j), want) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-6, "cell ({i}, {j}): {a} vs {b}"),
                (a, b) => assert_eq!(a, b, "cell ({i}, {j})"),
            }
        }
    }
    let (i, j, best) = map.best().unwrap();
    assert!(map.range_m.iter().flatten().all(|&r| r <= best));
    assert_eq!(map.at(i, j), Some(best));
    // With q optimised at each point every cell is at least as far as with q fixed.
    let q = optimise::range_map(
        &*m,
        &Environment::default(),
        &optimise::MapGrid { base: Release::default(), x, y },
        optimise::MapPitchRate::Optimised,
        &|_, _| {},
    )
    .unwrap();
    for k in 0..99 {
        assert!(q.range_m[k].unwrap() >= map.range_m[k].unwrap() - 1e-6);
    }
    assert!(q.pitch_rate_dps.is_some());
}

#[test]
fn a_q_optimised_map_finds_each_cells_best_pitch_rate() {
    // The map searches a row's cells together in batches; each cell must get what a search of its own finds.
    let env = Environment::default();
    for name in ["apollo-men-800", "old-rules-men-800"] {
        let m = catalog::bundled(name).unwrap();
        let x = Axis { var: Var::Angle, from: 20.0, to: 48.0, n: 8 };
        let y = Axis { var: Var::Attack, from: -10.0, to: 20.0, n: 11 };
        let map = optimise::range_map(
            &*m,
            &env,
            &optimise::MapGrid { base: Release::default(), x, y },
            optimise::MapPitchRate::Optimised,
            &|_, _| {},
        )
        .unwrap();
        let qs = map.pitch_rate_dps.clone().unwrap();
        for j in 0..y.n {
            for i in 0..x.n {
                let cell = Release { angle_deg: x.value(i), attack_deg: y.value(j), ..Release::default() };
                let (best, _, _) = optimise::search(&*m, &cell, &env, &[Var::PitchRate], optimise::Accept::Any, 400);
                let own = range_of(&*m, &best, &env).unwrap().0;
                let got = map.at(i, j).unwrap();
                assert!(
                    got > own - 1e-3,
                    "{name} cell ({i}, {j}): map {got} at q {}, own search {own} at q {}",
                    qs[j * x.n + i],
                    best.pitch_rate_dps
                );
                let at_q = range_of(&*m, &Release { pitch_rate_dps: qs[j * x.n + i], ..cell }, &env).unwrap().0;
                assert!((at_q - got).abs() < 1e-6, "the map's range is the range at its q");
            }
        }
        // The same map on one thread as on all.
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let one = pool.install(|| {
            optimise::range_map(
                &*m,
                &env,
                &optimise::MapGrid { base: Release::default(), x, y },
                optimise::MapPitchRate::Optimised,
                &|_, _| {},
            )
            .unwrap()
        });
        assert_eq!(one, map);
    }
}

#[test]
fn map_axes_parse_and_refuse_nonsense() {
    let a = Axis::new(Var::Angle, 20.0, 50.0, 31).unwrap();
    assert_eq!((a.var, a.from, a.to, a.n), (Var::Angle, 20.0, 50.0, 31));
    assert_eq!(a.value(30), 50.0);
    assert!(Axis::new(Var::Attack, -10.0, 20.0, 5).is_ok());
    use javelin::inputs::GridError;
    assert!(matches!(Axis::new(Var::Angle, 20.0, 50.0, 1), Err(GridError::Points { n: 1, .. })));
    assert!(matches!(Axis::new(Var::Angle, 20.0, 20.0, 5), Err(GridError::Order { .. })));
    assert!(matches!(Axis::new(Var::Angle, 20.0, 95.0, 5), Err(GridError::Outside(p)) if p.value == 95.0));
    // The text forms are the command line's: `map --x` says what was wrong with each.
    for (bad, says) in [
        ("angle:20:50", "expected VAR:FROM:TO:N"),
        ("colour:1:2:3", "unknown variable 'colour'"),
        ("angle:x:50:3", "FROM 'x' is not a finite number"),
        ("angle:20:50:1", "N must be 2 to 1001, found 1"),
        ("angle:20:20:5", "FROM and TO must be different"),
    ] {
        let o = crate::common::run_javelin(&["map", "--x", bad, "--y", "attack:0:5:2"], 30);
        assert_eq!(o.status.code(), Some(2), "{bad}: a value of the wrong form is a usage error");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(says), "{bad}: {e}");
    }
    let m = catalog::bundled("apollo-men-800").unwrap();
    let same = Axis { var: Var::Angle, from: 20.0, to: 40.0, n: 3 };
    assert!(
        optimise::range_map(
            &*m,
            &Environment::default(),
            &optimise::MapGrid { base: Release::default(), x: same, y: same },
            optimise::MapPitchRate::AsGiven,
            &|_, _| {}
        )
        .is_err()
    );
}

/// A progress that asks the work to stop once `after` units are done.
struct StopAfter(AtomicUsize, usize);

impl javelin::progress::Progress for StopAfter {
    fn done(&self, done: usize, _total: usize) {
        self.0.fetch_max(done, Ordering::Relaxed);
    }
    fn cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed) >= self.1
    }
}

#[test]
fn maps_and_spreads_stop_when_they_are_no_longer_wanted() {
    let m = catalog::bundled("apollo-men-800").unwrap();
    let env = Environment::default();
    let x = Axis { var: Var::Angle, from: 20.0, to: 50.0, n: 101 };
    let y = Axis { var: Var::Attack, from: -10.0, to: 20.0, n: 101 };
    for opt_q in [optimise::MapPitchRate::AsGiven, optimise::MapPitchRate::Optimised] {
        let stop = StopAfter(AtomicUsize::new(0), 3);
        let r = optimise::range_map(&*m, &env, &optimise::MapGrid { base: Release::default(), x, y }, opt_q, &stop);
        assert_eq!(r.unwrap_err(), optimise::MapError::Cancelled);
        let rows = stop.0.load(Ordering::Relaxed);
        assert!(rows < 20, "q {opt_q:?}: {rows} of 101 rows were computed after the cancel");
    }
    let stop = StopAfter(AtomicUsize::new(0), 1);
    let sd = javelin::spread::DEFAULT_SD;
    let e = javelin::spread::spread(
        &*m,
        &Release::default(),
        &env,
        javelin::spread::Draws { sd: &sd, n: 1_000_000, seed: 1 },
        &stop,
    )
    .unwrap_err();
    assert!(e.to_string().contains("cancelled"));
    // The first chunk done asks to stop; the chunks already started then finish (one a thread of the pool,
    // each looking before it starts), and no more: far fewer than the million asked for.
    let done = stop.0.load(Ordering::Relaxed);
    let chunk = javelin::spread::PROGRESS_CHUNK;
    assert!((chunk..20 * chunk).contains(&done), "{done} of 1 000 000 draws were flown after the cancel");
    // A screen's job cancels its work when it is dropped: a new map request replaces the old one.
    let done = std::sync::Arc::new(std::sync::Mutex::new(None));
    let seen = done.clone();
    let job = javelin::testing::screens::Job::start(javelin::testing::screens::Compute::Background, 101, move |p| {
        let r = optimise::range_map(
            &*catalog::bundled("apollo-men-800").unwrap(),
            &Environment::default(),
            &optimise::MapGrid { base: Release::default(), x, y },
            optimise::MapPitchRate::Optimised,
            p,
        );
        *seen.lock().unwrap() = Some(r.is_err());
    });
    drop(job);
    let started = std::time::Instant::now();
    while done.lock().unwrap().is_none() && started.elapsed().as_secs() < 30 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert_eq!(*done.lock().unwrap(), Some(true), "the dropped job's map stopped with Cancelled");
}

/// The optima of many throwers searched together through the batch are the optima searched one by one: the
/// same release to a micrometre in range and a thousandth of a degree (the same points are flown; the batch
/// and the single flight agree to rounding), with held variables, valid-only searches and a start that
/// cannot be thrown among them.
#[test]
fn optima_searched_together_are_the_optima_searched_one_by_one() {
    let env = Environment::default();
    for (name, opts) in [
        ("apollo-men-800", OptimiseOptions::default()),
        ("aerodyne-ladies-600", OptimiseOptions::default()),
        ("old-rules-men-800", OptimiseOptions { valid_only: true, ..OptimiseOptions::default() }),
        (
            "apollo-men-800",
            OptimiseOptions { hold: vec![Var::PitchRate], max_flights: 40, ..OptimiseOptions::default() },
        ),
    ] {
        let m = catalog::bundled(name).unwrap();
        let mut starts: Vec<Release> =
            [20.0, 24.0, 26.0, 28.0, 30.0, 32.0].map(|vn| Release { speed_mps: vn, ..Release::default() }).to_vec();
        starts.insert(2, Release { height_m: 0.3, angle_deg: 45.0, ..Release::default() });
        starts.push(Release { attack_deg: 25.0, pitch_rate_dps: -20.0, ..Release::default() });
        let together = optimise::optimise_many(&*m, &starts, &env, &opts);
        assert_eq!(together.len(), starts.len());
        for (start, t) in starts.iter().zip(&together) {
            let alone = optimise::optimise(&*m, start, &env, &opts);
            match (alone, t) {
                (Ok(a), Ok(t)) => {
                    assert!((a.optimum.range_m - t.optimum.range_m).abs() < 1e-6, "{name} {start:?}");
                    for (x, y) in [
                        (a.optimum.angle_deg, t.optimum.angle_deg),
                        (a.optimum.attack_deg, t.optimum.attack_deg),
                        (a.optimum.pitch_rate_dps, t.optimum.pitch_rate_dps),
                    ] {
                        assert!((x - y).abs() < 1e-3, "{name} {start:?}: {x} against {y}");
                    }
                    assert_eq!(a.evaluations, t.evaluations, "{name} {start:?}: the same points asked for");
                    assert!(t.evaluations <= opts.max_flights);
                }
                (Err(a), Err(t)) => assert_eq!(&a, t),
                (a, t) => panic!("{name} {start:?}: alone {a:?}, together {t:?}"),
            }
        }
    }
}

/// A search stepped with others through the batch asks for what it asks for alone: the searches' own
/// counts and paths, and, where every flight lands (no refusals near the start), the same bits as
/// [`optimise::search`] when the batch gives the single flight's bits (`tests/suite/batch.rs`).
#[test]
fn searches_stepped_together_keep_their_own_counts_and_paths() {
    let env = Environment::default();
    let m = catalog::bundled("apollo-men-800").unwrap();
    let free = optimise::FREE;
    let starts: Vec<(Release, usize)> =
        [22.0, 27.0, 31.0].map(|vn| (Release { speed_mps: vn, ..Release::default() }, 300)).to_vec();
    let together = optimise::search_many(&*m, &starts, &env, &free, optimise::Accept::Any);
    for ((start, budget), (best, used, path)) in starts.iter().zip(&together) {
        let (b, u, p) = optimise::search(&*m, start, &env, &free, optimise::Accept::Any, *budget);
        assert_eq!(*used, u);
        assert_eq!(path.len(), p.len());
        for (x, y) in path.iter().zip(&p) {
            assert!(x.iter().zip(y).all(|(a, b)| (a - b).abs() < 1e-6), "{x:?} against {y:?}");
        }
        assert!((best.angle_deg - b.angle_deg).abs() < 1e-3 && (best.attack_deg - b.attack_deg).abs() < 1e-3);
    }
}

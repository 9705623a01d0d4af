//! Each athlete's throws summed up: the mean release and its scatter, the best release at the athlete's
//! mean speed, and the single change that gains most.

use super::analyse::{BadRows, Flown, flown_throws};
use super::javelins::Javelins;
use super::nominal_speed;
use super::read::Throw;
use super::report::{AthleteOptimum, AthleteReport, ReleaseStats, SingleChange};
use super::rows::ThrowsError;
use crate::flight::{Environment, Release};
use crate::optimise::{self, OptimiseOptions};

/// One athlete's release scatter, as `spread --from-throws` takes it: the release it is centred on, the
/// standard deviations, and the javelin.
#[derive(Debug, Clone)]
pub struct Scatter {
    /// The throws that flew and were counted.
    pub throws: usize,
    /// The athlete's mean release (the mean VN with the speed/angle relation on, the mean angles, pitch
    /// rate and height; no wind): the release the athlete's optimum is searched from, too.
    pub centre: Release,
    /// The standard deviations of the throws that fly; the speed's is that of their VN (the centre's speed).
    pub sd: ReleaseStats,
    /// The athlete's javelin (the one used most), an index into [`Javelins::models`].
    pub javelin: usize,
}

/// One athlete's release scatter, as [`analyse`](super::analyse) reports it (the standard deviations of the throws that
/// fly), without the optimum and the fit: what `spread --from-throws` needs. `None` when the athlete has no
/// throw that flies.
pub fn athlete_scatter(
    throws: &[Throw],
    javelins: &Javelins,
    default: &str,
    file: &str,
    athlete: &str,
    bad: BadRows,
) -> Result<Option<Scatter>, ThrowsError> {
    let own: Vec<Throw> = throws.iter().filter(|t| t.athlete == athlete).cloned().collect();
    if own.is_empty() {
        return Ok(None);
    }
    let (flown, _) = match flown_throws(&own, javelins, default, file, bad, &Environment::default()) {
        Ok(f) => f,
        Err(e) if bad == BadRows::Refuse => return Err(e),
        // Skipping bad rows, an error means that none flew.
        Err(_) => return Ok(None),
    };
    let flown: Vec<&Throw> = flown.iter().map(|(t, _)| *t).collect();
    let (mean, mut sd) = release_stats(&flown);
    let vns: Vec<f64> = flown.iter().map(|t| nominal_speed(t.release.speed_mps, t.release.angle_deg)).collect();
    let (vn_mean, vn_sd) = mean_sd(&vns);
    sd.speed_mps = vn_sd;
    Ok(Some(Scatter {
        throws: flown.len(),
        centre: mean_release(vn_mean, &mean),
        sd,
        javelin: athletes_javelin(&flown, javelins, default),
    }))
}

/// The release an athlete's numbers are centred on: the mean VN (speed/angle relation on), the mean
/// angles, pitch rate and height, no wind.
fn mean_release(vn_mean: f64, mean: &ReleaseStats) -> Release {
    Release {
        speed_mps: vn_mean,
        speed_kind: crate::flight::SpeedKind::Nominal,
        angle_deg: mean.angle_deg,
        attack_deg: mean.attack_deg,
        pitch_rate_dps: mean.pitch_rate_dps,
        height_m: mean.height_m,
        wind_mps: 0.0,
    }
}

/// The athlete's javelin: the one used most (the first of equals), an index into `javelins.models`.
fn athletes_javelin(own: &[&Throw], javelins: &Javelins, default: &str) -> usize {
    let mut counts = vec![0usize; javelins.models.len()];
    for t in own {
        if let Some(k) = javelins.of(t, default) {
            counts[k] += 1;
        }
    }
    (0..counts.len()).max_by_key(|&i| (counts[i], usize::MAX - i)).unwrap_or(0)
}

/// Each athlete's report, in order of first appearance, and the flights they took: grouped in one pass; the
/// optima of one javelin's athletes searched together through the batch ([`optimise::optimise_many`]), a
/// share of them a core; each athlete's single changes one batch with the others' of the group. The same
/// reports and flights as each athlete's optimum searched alone ([`optimise::optimise`]), where the batch
/// and the single flight agree (to the bit: `tests/suite/batch.rs`).
pub(super) fn athlete_reports(
    flown: &Flown<'_>,
    javelins: &Javelins,
    default: &str,
    env: &Environment,
    progress: &(dyn Fn(&str) + Sync),
) -> (Vec<AthleteReport>, usize) {
    let mut place: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    let mut athletes: Vec<(&str, Vec<&Throw>)> = Vec::new();
    for (t, _) in flown {
        let k = *place.entry(t.athlete.as_str()).or_insert_with(|| {
            athletes.push((t.athlete.as_str(), Vec::new()));
            athletes.len() - 1
        });
        athletes[k].1.push(*t);
    }
    let started: Vec<Started> = athletes.iter().map(|(name, own)| started(name, own, javelins, default)).collect();
    // The groups: each javelin's athletes (in order), cut into about one share a core (at least
    // `GROUP_LEAST` athletes a share, so that each round of the stepped searches fills the lanes).
    let threads = rayon::current_num_threads().max(1);
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for j in 0..javelins.models.len() {
        let own: Vec<usize> = (0..started.len()).filter(|&i| started[i].javelin == j).collect();
        let per = own.len().div_ceil(threads).max(GROUP_LEAST);
        groups.extend(own.chunks(per).map(<[usize]>::to_vec));
    }
    use rayon::prelude::*;
    let ticked = std::sync::atomic::AtomicUsize::new(0);
    let total = athletes.len();
    let done: Vec<Vec<(usize, AthleteReport, usize)>> = groups
        .par_iter()
        .map(|group| {
            let of: Vec<&Started> = group.iter().map(|&i| &started[i]).collect();
            let finished = group_reports(&of, javelins, env);
            for &i in group {
                let k = ticked.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(&format!("athlete {k} of {total}: {}'s optimum", athletes[i].0));
            }
            group.iter().copied().zip(finished).map(|(i, (report, flights))| (i, report, flights)).collect()
        })
        .collect();
    let mut reports: Vec<Option<(AthleteReport, usize)>> = vec![None; total];
    for (i, report, flights) in done.into_iter().flatten() {
        reports[i] = Some((report, flights));
    }
    let reports: Vec<(AthleteReport, usize)> = reports.into_iter().flatten().collect();
    let flights = reports.iter().map(|r| r.1).sum();
    (reports.into_iter().map(|r| r.0).collect(), flights)
}

/// The fewest athletes a group of [`athlete_reports`] has (unless the javelin has fewer): a round of the
/// stepped searches flies as one batch only when three or more ask (`optimise::search_many`).
const GROUP_LEAST: usize = 8;

fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let sd = if values.len() > 1 {
        (values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (mean, sd)
}

/// The mean release of throws and the standard deviations.
fn release_stats(own: &[&Throw]) -> (ReleaseStats, ReleaseStats) {
    let stat = |f: fn(&Release) -> f64| mean_sd(&own.iter().map(|t| f(&t.release)).collect::<Vec<_>>());
    let (speed, angle, attack, pitch, height) = (
        stat(|r| r.speed_mps),
        stat(|r| r.angle_deg),
        stat(|r| r.attack_deg),
        stat(|r| r.pitch_rate_dps),
        stat(|r| r.height_m),
    );
    let mean = ReleaseStats {
        speed_mps: speed.0,
        angle_deg: angle.0,
        attack_deg: attack.0,
        pitch_rate_dps: pitch.0,
        height_m: height.0,
    };
    let sd = ReleaseStats {
        speed_mps: speed.1,
        angle_deg: angle.1,
        attack_deg: attack.1,
        pitch_rate_dps: pitch.1,
        height_m: height.1,
    };
    (mean, sd)
}

/// One athlete's statistics and the release its optimum is searched from, before the search.
struct Started {
    report: AthleteReport,
    /// The mean release.
    base: Release,
    /// The javelin, an index into [`Javelins::models`].
    javelin: usize,
}

/// The statistics of one athlete's throws, without the optimum.
fn started(name: &str, own: &[&Throw], javelins: &Javelins, default: &str) -> Started {
    let vns: Vec<f64> = own.iter().map(|t| nominal_speed(t.release.speed_mps, t.release.angle_deg)).collect();
    let (mean, sd) = release_stats(own);
    let vn_mean = mean_sd(&vns).0;
    let j = athletes_javelin(own, javelins, default);
    let report = AthleteReport {
        athlete: name.to_string(),
        throws: own.len(),
        vn_mean_mps: vn_mean,
        vn_max_mps: vns.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        mean,
        sd,
        optimum: None,
        gain_over_mean_m: None,
        best_single_change: None,
        javelin: javelins.models[j].1.javelin().name.clone(),
        note: None,
    };
    Started { report, base: mean_release(vn_mean, &mean), javelin: j }
}

/// The reports of athletes of one javelin, with the flights each used for its optimum and its single changes:
/// the optima searched together ([`optimise::optimise_many`], on this thread), then every athlete's single
/// changes (one standard deviation of each technique variable, up and down) as one batch.
fn group_reports(group: &[&Started], javelins: &Javelins, env: &Environment) -> Vec<(AthleteReport, usize)> {
    let Some(first) = group.first() else { return Vec::new() };
    let model = &*javelins.models[first.javelin].1;
    let bases: Vec<Release> = group.iter().map(|a| a.base).collect();
    // (The reports show no sensitivities: the optima are found without them.)
    let optima =
        optimise::optimise_many_with(model, &bases, env, &OptimiseOptions::default(), optimise::Sensitivities::Skipped);
    // (athlete in the group, variable, by, release)
    let mut tried = Vec::new();
    for (k, (a, o)) in group.iter().zip(&optima).enumerate() {
        if o.is_err() {
            continue;
        }
        for var in optimise::FREE {
            let s = a.report.sd.get(var);
            if s > 0.0 {
                for by in [s, -s] {
                    let mut r = a.base;
                    var.set(&mut r, var.get(&a.base) + by);
                    tried.push((k, var, by, r));
                }
            }
        }
    }
    let releases: Vec<Release> = tried.iter().map(|t| t.3).collect();
    let mut ranges = optimise::ranges_of(model, &releases, env).into_iter();
    let mut tried = tried.into_iter().peekable();
    group
        .iter()
        .zip(optima)
        .enumerate()
        .map(|(k, (a, o))| {
            let mut report = a.report.clone();
            let o = match o {
                Ok(o) => o,
                Err(e) => {
                    report.note = Some(format!("no optimum: the mean release {e}"));
                    return (report, 0);
                }
            };
            let mut flights = o.evaluations;
            let t = o.optimum.technique();
            report.optimum = Some(AthleteOptimum {
                angle_deg: t.angle_deg,
                attack_deg: t.attack_deg,
                pitch_rate_dps: t.pitch_rate_dps,
                range_m: o.optimum.range_m,
            });
            report.gain_over_mean_m = Some(o.gain_m);
            let mut best: Option<SingleChange> = None;
            while let Some((_, var, by, _)) = tried.next_if(|t| t.0 == k) {
                flights += 1;
                if let Some(r) = ranges.next().flatten() {
                    let change = SingleChange { var, by, gain_m: r - o.input.range_m };
                    if best.as_ref().is_none_or(|b| change.gain_m.total_cmp(&b.gain_m).is_ge()) {
                        best = Some(change);
                    }
                }
            }
            report.best_single_change = best;
            (report, flights)
        })
        .collect()
}

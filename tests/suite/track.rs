//! The release from a tracked flight (docs/track.md), tested as a coach and a lab would use it: the
//! program's own javelins flown, their tip, tail and hand filmed like a 240 Hz camera and captured like a
//! 250 Hz motion-capture system with 3 mm of Gaussian noise, written as CSV and as C3D, and the release
//! recovered; then every bad track refused with its line or marker.

use crate::common::{fails, fails_usage, run_javelin};
use javelin::aero::AeroModel;
use javelin::catalog;
use javelin::flight::{Environment, Release, Settings, SpeedKind, simulate};
use javelin::track::{self, Fitted, Geometry, Note, Pixels, ReadOptions, ReleaseFrom};
use std::path::PathBuf;

/// A folder for this test's files.
fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("track-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn release(vk: f64, psi: f64, attack: f64, q: f64, z: f64) -> Release {
    Release {
        speed_mps: vk,
        speed_kind: SpeedKind::AtRelease,
        angle_deg: psi,
        attack_deg: attack,
        pitch_rate_dps: q,
        height_m: z,
        wind_mps: 0.0,
    }
}

/// How the flight is filmed.
#[derive(Clone, Copy)]
struct Camera {
    rate_hz: f64,
    noise_m: f64,
    seed: u64,
    /// The release, in frames from the first frame (tenths: the flight is flown at a tenth of a frame).
    release_frame: f64,
    /// Frames filmed after the release.
    after: usize,
    /// The throw's direction in the lab, deg from the lab's x axis (0 for a video's plane).
    azimuth_deg: f64,
}

/// One filmed instant: time, and tip, tail, hand in the lab (x, y horizontal, z up), m.
type Frame = (f64, [f64; 3], [f64; 3], [f64; 3]);

/// Films `r` thrown with `model`: before the release the javelin is in the hand (the hand accelerating it
/// along its path at 200 m/s^2 over the last 0.1 s, the hand marker 8 cm aside and 5 cm below the CG); at the
/// release the javelin flies on as the program flies it and the hand falls behind (decelerating at 150 m/s^2).
fn film(model: &dyn AeroModel, r: &Release, cam: Camera) -> Vec<Frame> {
    let frame = 1.0 / cam.rate_hz;
    let dt = frame / 10.0;
    let settings = Settings { dt_s: dt, ..Settings::default() };
    let flight = simulate(model, r, &Environment::default(), &settings).expect("flies");
    let j = model.javelin();
    let (to_tip, to_tail) = (j.cg_to_tip_m(), j.cg_to_tail_m());
    let (psi, theta0) = (r.angle_deg.to_radians(), (r.angle_deg + r.attack_deg).to_radians());
    let (v0, q0) = (r.speed_mps, r.pitch_rate_dps.to_radians());
    let ev = [psi.cos(), psi.sin()];
    let rf10 = (cam.release_frame * 10.0).round() as i64;
    let az = cam.azimuth_deg.to_radians();
    let lab = |x: f64, y: f64, z: f64| [3.0 + x * az.cos() - y * az.sin(), -2.0 + x * az.sin() + y * az.cos(), z];
    let offset = [0.0, 0.08, -0.05];
    let mut out = Vec::new();
    let n_end = (rf10 / 10) as usize + cam.after + 1;
    for n in 0..n_end {
        let k = n as i64 * 10 - rf10;
        let s = k as f64 * dt;
        let (x, z, th) = if k >= 0 {
            let p = &flight.samples[k as usize];
            (p.x_m, p.z_m, p.theta_deg.to_radians())
        } else {
            // Accelerated by the hand over its last 0.1 s, before that carried at an even speed.
            let along = if s >= -0.1 { v0 * s + 100.0 * s * s } else { -0.1 * v0 + 1.0 + (v0 - 20.0) * (s + 0.1) };
            (along * ev[0], r.height_m + along * ev[1], theta0 + q0 * s)
        };
        let (hx, hz) = if k >= 0 {
            let b = -0.5 * 150.0 * s * s;
            (v0 * s * ev[0] + b * ev[0], r.height_m + v0 * s * ev[1] + b * ev[1])
        } else {
            (x, z)
        };
        let noise = |i: u64| cam.noise_m * javelin::spread::normal(cam.seed, n as u64, i);
        let tip = lab(x + to_tip * th.cos() + noise(0), noise(1), z + to_tip * th.sin() + noise(2));
        let tail = lab(x - to_tail * th.cos() + noise(3), noise(4), z - to_tail * th.sin() + noise(5));
        let hand = lab(hx + offset[0] + noise(6), offset[1] + noise(7), hz + offset[2] + noise(8));
        out.push((n as f64 * frame, tip, tail, hand));
    }
    out
}

/// The frames as the long-form CSV of a video (the throwing plane is the lab's x-z plane).
fn csv_text(frames: &[Frame], hand: bool) -> String {
    let mut t = String::from("time_s,point,x_m,y_m\n");
    for (time, tip, tail, h) in frames {
        t += &format!("{time},tip,{},{}\n{time},tail,{},{}\n", tip[0], tip[2], tail[0], tail[2]);
        if hand {
            t += &format!("{time},hand,{},{}\n", h[0], h[2]);
        }
    }
    t
}

/// The frames as a C3D file written by c3dio: markers TIP, TAIL and HAND (padded as capture software pads
/// them), millimetres, Z up unless `y_up`.
fn write_c3d(path: &std::path::Path, frames: &[Frame], rate_hz: f64, y_up: bool) {
    use c3dio::{C3d, MarkerPoint};
    let mut c = C3d::new();
    // c3dio writes the groups its parts name: they must be there.
    for g in ["POINT", "ANALOG", "EVENT", "EVENT_CONTEXT", "FORCE_PLATFORM", "MANUFACTURER", "SEG"] {
        c.parameters.insert_group(g, String::new());
    }
    c.points.labels = vec!["TIP ".into(), "TAIL".into(), "HAND".into()];
    c.points.descriptions = vec![String::new(), String::new(), String::new()];
    c.points.units = ['m', 'm', ' ', ' '];
    c.points.frame_rate = rate_hz as f32;
    c.points.scale_factor = 1.0;
    c.points.first_frame = 1;
    c.points.last_frame = frames.len() as u16;
    if y_up {
        c.points.y_screen = Some(['+', 'Y']);
    }
    let mm = |p: &[f64; 3]| {
        let q = if y_up { [p[1], p[2], p[0]] } else { *p };
        MarkerPoint::new((q[0] * 1e3) as f32, (q[1] * 1e3) as f32, (q[2] * 1e3) as f32)
    };
    for (_, tip, tail, hand) in frames {
        c.points.push_row(vec![mm(tip), mm(tail), mm(hand)]);
    }
    c.write_path(path.to_path_buf()).expect("c3dio writes");
}

/// The release recovered from `fitted` held to the tolerances of docs/track.md: 0.1 m/s, 0.3 deg, 0.5 deg
/// of attack, 8 deg/s, 1.5 cm; the instant within a frame.
fn hold(fitted: &Fitted, r: &Release, release_s: f64, frame_s: f64, what: &str) {
    let f = &fitted.release;
    let checks = [
        ("VK(0)", f.vk_mps, r.speed_mps, 0.1),
        ("psi(0)", f.psi_deg, r.angle_deg, 0.3),
        ("alpha_K(0)", f.alpha_k_deg, r.attack_deg, 0.5),
        ("q(0)", f.q_dps, r.pitch_rate_dps, 8.0),
        ("z(0)", f.z_m, r.height_m, 0.015),
        ("release instant", fitted.release_s, release_s, frame_s),
    ];
    for (name, got, want, tol) in checks {
        assert!((got - want).abs() <= tol, "{what}: {name} {got} against {want} (within {tol}); {fitted:#?}");
    }
}

fn releases() -> Vec<(&'static str, Release)> {
    vec![
        ("apollo-men-800", release(30.0, 35.0, 0.0, 0.0, 1.80)),
        ("apollo-men-800", release(28.0, 31.0, 6.0, -15.0, 1.90)),
        ("women-600", release(24.0, 38.0, -4.0, 20.0, 1.65)),
        ("old-rules-men-800", release(29.0, 42.0, 10.0, 30.0, 1.85)),
    ]
}

fn geometry(name: &str) -> (catalog::Model, Geometry) {
    let m = catalog::find(name).unwrap();
    let g = Geometry::of(m.javelin());
    (m, g)
}

#[test]
fn a_240_hz_video_with_3_mm_of_noise_gives_the_release_from_its_first_frame() {
    for (i, (name, r)) in releases().into_iter().enumerate() {
        let (m, g) = geometry(name);
        let cam = Camera {
            rate_hz: 240.0,
            noise_m: 0.003,
            seed: 11 + i as u64,
            release_frame: 0.0,
            after: 72,
            azimuth_deg: 0.0,
        };
        let frames = film(&*m, &r, cam);
        let t = track::read::csv(&csv_text(&frames, false), "video.csv", &ReadOptions::default()).unwrap();
        let fitted = track::fit(&t, g, None).unwrap();
        assert_eq!(fitted.release_from, ReleaseFrom::FirstSample);
        assert_eq!(fitted.samples, 49, "0.2 s at 240 Hz, both ends");
        hold(&fitted, &r, 0.0, 1.0 / 240.0, &format!("{name} {r:?}"));
        assert!(fitted.notes.is_empty(), "a clean flight has nothing to say: {:?}", fitted.notes);
        assert!(fitted.residual_m < 0.006, "3 mm of noise a coordinate: {}", fitted.residual_m);
    }
}

#[test]
fn a_250_hz_capture_in_mm_thrown_across_the_lab_gives_the_release_where_the_hand_parts() {
    let d = dir("c3d");
    for (i, (name, r)) in releases().into_iter().enumerate() {
        let (m, g) = geometry(name);
        let cam = Camera {
            rate_hz: 250.0,
            noise_m: 0.003,
            seed: 40 + i as u64,
            release_frame: 24.3 + 0.2 * i as f64,
            after: 80,
            azimuth_deg: 37.0 + 50.0 * i as f64,
        };
        let frames = film(&*m, &r, cam);
        let path = d.join(format!("throw{i}.c3d"));
        write_c3d(&path, &frames, 250.0, i == 3);
        let bytes = std::fs::read(&path).unwrap();
        assert!(track::read::is_c3d(&bytes));
        let t = track::read::c3d(&bytes, "throw.c3d", &ReadOptions::default()).unwrap();
        assert!(t.kind.contains("mm") && t.kind.contains(if i == 3 { "+Y up" } else { "+Z up" }), "{}", t.kind);
        let fitted = track::fit(&t, g, None).unwrap();
        assert_eq!(fitted.release_from, ReleaseFrom::Hand);
        let release_s = cam.release_frame / 250.0;
        hold(&fitted, &r, release_s, 1.0 / 250.0, &format!("{name} {r:?} at {} deg", cam.azimuth_deg));
        assert!(fitted.notes.is_empty(), "{:?}", fitted.notes);
    }
}

#[test]
fn a_video_in_pixels_with_its_scale_and_origin_and_the_release_stated_in_the_file() {
    let (m, g) = geometry("apollo-men-800");
    let r = release(27.0, 33.0, 3.0, -8.0, 1.75);
    let cam = Camera { rate_hz: 240.0, noise_m: 0.003, seed: 5, release_frame: 10.0, after: 60, azimuth_deg: 0.0 };
    let frames = film(&*m, &r, cam);
    // 120 pixels a metre, the ground under the release at pixel (200, 900), y down; filmed from the other
    // side, so the throw goes towards -x in the image.
    let (scale, ox, oy) = (120.0, 200.0, 900.0);
    let mut text = format!("# a coach's video, tracked\n# release_s = {}\ntime_s,point,x_px,y_px\n", 10.0 / 240.0);
    for (t, tip, tail, _) in &frames {
        let px = |p: &[f64; 3]| (ox - (p[0] - 3.0) * scale, oy - p[2] * scale);
        let (a, b) = (px(tip), px(tail));
        text += &format!("{t},Tip ,{},{}\r\n{t}, TAIL,{},{}\r\n", a.0, a.1, b.0, b.1);
    }
    let opts =
        ReadOptions { pixels: Some(Pixels { scale_px_per_m: scale, origin_px: [ox, oy] }), ..Default::default() };
    let t = track::read::csv(&text, "video.csv", &opts).unwrap();
    let fitted = track::fit(&t, g, None).unwrap();
    assert_eq!(fitted.release_from, ReleaseFrom::File);
    hold(&fitted, &r, 10.0 / 240.0, 1.0 / 240.0, "pixels");
    assert_eq!(fitted.notes, vec![Note::Reversed]);
    // Without the scale, the pixels are refused with the header's line.
    let e = track::read::csv(&text, "video.csv", &ReadOptions::default()).unwrap_err();
    assert_eq!(e.to_string().split(": ").next(), Some("video.csv:3"), "{e}");
}

#[test]
fn the_standard_errors_are_honest_over_many_noisy_videos() {
    // Over 40 noise draws the errors of each value scatter as its standard error says (within a factor).
    let (m, g) = geometry("apollo-men-800");
    let r = release(29.0, 34.0, 4.0, -10.0, 1.8);
    let mut sq = [0.0; 4];
    for seed in 0..40 {
        let cam = Camera { rate_hz: 240.0, noise_m: 0.003, seed, release_frame: 0.0, after: 60, azimuth_deg: 0.0 };
        let t = track::read::csv(&csv_text(&film(&*m, &r, cam), false), "v.csv", &ReadOptions::default()).unwrap();
        let f = track::fit(&t, g, None).unwrap();
        let z = [
            (f.release.vk_mps - r.speed_mps) / f.sd.vk_mps,
            (f.release.psi_deg - r.angle_deg) / f.sd.psi_deg,
            (f.release.q_dps - r.pitch_rate_dps) / f.sd.q_dps,
            (f.release.z_m - r.height_m) / f.sd.z_m,
        ];
        for (q, zk) in sq.iter_mut().zip(z) {
            *q += zk * zk / 40.0;
        }
    }
    for (k, name) in ["VK(0)", "psi(0)", "q(0)", "z(0)"].iter().enumerate() {
        let ratio = sq[k].sqrt();
        assert!((0.6..1.6).contains(&ratio), "{name}: RMS error / standard error = {ratio}");
    }
}

#[test]
fn a_track_that_is_not_a_javelin_in_free_flight_gets_a_word() {
    let (m, g) = geometry("apollo-men-800");
    let r = release(28.0, 34.0, 2.0, 0.0, 1.8);
    let cam = Camera { rate_hz: 240.0, noise_m: 0.003, seed: 9, release_frame: 24.0, after: 60, azimuth_deg: 0.0 };
    let frames = film(&*m, &r, cam);
    let text = csv_text(&frames, false);
    // Still in the hand: the release given 0.1 s before the true one.
    let t = track::read::csv(&text, "v.csv", &ReadOptions::default()).unwrap();
    let f = track::fit(&t, g, Some(0.0)).unwrap();
    assert!(f.notes.iter().any(|n| matches!(n, Note::NotFreeFlight { .. })), "{:?}", f.notes);
    // A marker swapped by the tracker halfway through the window.
    let mut swapped = frames.clone();
    for fr in swapped.iter_mut().skip(50) {
        std::mem::swap(&mut fr.1, &mut fr.2);
    }
    let t = track::read::csv(&csv_text(&swapped, false), "v.csv", &ReadOptions::default()).unwrap();
    let f = track::fit(&t, g, Some(0.1)).unwrap();
    assert!(f.notes.iter().any(|n| matches!(n, Note::Swapped { at: track::Place::Line(_) })), "{:?}", f.notes);
    // Tip and tail swapped all along: the javelin flies tail first.
    let mut reversed = frames.clone();
    for fr in reversed.iter_mut() {
        std::mem::swap(&mut fr.1, &mut fr.2);
    }
    let t = track::read::csv(&csv_text(&reversed, false), "v.csv", &ReadOptions::default()).unwrap();
    let f = track::fit(&t, g, Some(0.1)).unwrap();
    assert!(f.notes.contains(&Note::TailFirst), "{:?}", f.notes);
    // A bounce: the javelin's vertical velocity turned round in the middle of the window.
    let mut bounced = frames.clone();
    let at = 24 + 24;
    let z0 = (bounced[at].1[2], bounced[at].2[2]);
    for fr in bounced.iter_mut().skip(at) {
        fr.1[2] = 2.0 * z0.0 - fr.1[2];
        fr.2[2] = 2.0 * z0.1 - fr.2[2];
    }
    let t = track::read::csv(&csv_text(&bounced, false), "v.csv", &ReadOptions::default()).unwrap();
    let f = track::fit(&t, g, Some(0.1)).unwrap();
    assert!(f.notes.iter().any(|n| matches!(n, Note::Residuals { .. } | Note::NotFreeFlight { .. })), "{:?}", f.notes);
    // The hand never leaves the grip: the release is the first sample, and it says so.
    let held: Vec<Frame> =
        frames.iter().map(|&(t, a, b, _)| (t, a, b, [0.5 * (a[0] + b[0]), 0.0, a[2] - 0.05])).collect();
    let t = track::read::csv(&csv_text(&held, true), "v.csv", &ReadOptions::default()).unwrap();
    let f = track::fit(&t, g, None).unwrap();
    assert!(f.notes.contains(&Note::HandStays), "{:?}", f.notes);
}

/// A clean video's CSV, written to `d`.
fn clean_csv(d: &std::path::Path) -> (PathBuf, Release) {
    let (m, _) = geometry("apollo-men-800");
    let r = release(28.5, 34.0, 3.0, -6.0, 1.8);
    let cam = Camera { rate_hz: 240.0, noise_m: 0.003, seed: 2, release_frame: 0.0, after: 60, azimuth_deg: 0.0 };
    let path = d.join("video.csv");
    std::fs::write(&path, csv_text(&film(&*m, &r, cam), false)).unwrap();
    (path, r)
}

#[test]
fn track_json_has_the_release_its_errors_and_the_input_file() {
    let d = dir("json");
    let (path, r) = clean_csv(&d);
    let o = run_javelin(&["track", path.to_str().unwrap(), "--format", "json"], 60);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["vk_mps", "psi_deg", "alpha_k_deg", "q_dps", "z_m"] {
        assert!(v["release"][key].is_f64() && v["sd"][key].as_f64().unwrap() > 0.0, "{key}: {v}");
    }
    assert!((v["release"]["vk_mps"].as_f64().unwrap() - r.speed_mps).abs() < 0.1);
    assert_eq!(v["samples"], 49);
    assert!(v["residual_m"].as_f64().unwrap() > 0.0 && v["release_s"] == 0.0);
    assert_eq!(v["meta"]["input"]["path"], path.to_str().unwrap());
    assert_eq!(v["meta"]["input"]["sha256"].as_str().unwrap(), crate::common::sha256sum(&path));
    assert_eq!(v["meta"]["model"]["name"], "Apollo 800 g new rules (men)");
}

#[test]
fn a_throws_row_from_a_track_is_read_back_by_javelin_throws() {
    let d = dir("throws-row");
    let (path, r) = clean_csv(&d);
    let args =
        ["track", path.to_str().unwrap(), "--throws-row", "--athlete", "Ann, the coach's", "--date", "2026-12-20"];
    let o = run_javelin(&[&args[..], &["--distance", "71.5"]].concat(), 60);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.starts_with("athlete,date,javelin,release_speed_mps,"), "{text}");
    let throws = d.join("throws.csv");
    std::fs::write(&throws, &text).unwrap();
    let o = run_javelin(&["throws", throws.to_str().unwrap(), "--format", "json"], 60);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["throws"][0]["athlete"], "Ann, the coach's");
    assert_eq!(v["throws"][0]["measured_m"], 71.5);
    let speed = v["athletes"][0]["mean"]["speed_mps"].as_f64().unwrap();
    assert!((speed - r.speed_mps).abs() < 0.1, "the speed is the measured VK(0): {speed}");
    // The row with --format json is refused, and --athlete needs --throws-row.
    fails(&[&args[..], &["--distance", "71.5", "--format", "json"]].concat(), "does not go with --format json");
    fails_usage(&["track", path.to_str().unwrap(), "--athlete", "Ann"], "--throws-row");
}

/// A bad track file: refused with `says`, nothing on stdout.
fn refused(d: &std::path::Path, name: &str, text: &str, extra: &[&str], says: &str) {
    let path = d.join(name);
    std::fs::write(&path, text).unwrap();
    let p = path.to_str().unwrap().to_string();
    let args: Vec<&str> = [&["track", p.as_str()][..], extra].concat();
    fails(&args, says);
    let o = run_javelin(&args, 30);
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty(), "nothing written for {name}");
}

#[test]
fn every_bad_track_is_refused_with_its_line_or_marker() {
    let d = dir("bad");
    let (path, _) = clean_csv(&d);
    let good = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let with = |k: usize, row: &str| {
        let mut l = lines.clone();
        l[k] = row;
        l.join("\n")
    };
    // Too few samples after the release: the first six frames only.
    refused(&d, "short.csv", &lines[..13].join("\n"), &[], "too few samples after the release at 0 s: 6 within 0.2 s");
    // A point missing: line 6 (tail at the third frame) removed.
    let mut l = lines.clone();
    l.remove(5);
    refused(&d, "missing.csv", &l.join("\n"), &[], ":6: point missing: no tip at 0.008333 s");
    // NaN.
    refused(&d, "nan.csv", &with(3, "0.004166666666666667,tip,NaN,2.3"), &[], ":4: column x_m is not a finite");
    // Times out of order, and repeated.
    refused(&d, "order.csv", &with(5, "0.001,tip,1.0,2.0"), &[], ":6: times out of order: tip at 0.001 s");
    refused(&d, "repeat.csv", &with(5, "0.004166666666666667,tip,1.0,2.0"), &[], ":6: time repeated: tip");
    // Not a number, too few fields, an unknown column.
    refused(&d, "text.csv", &with(3, "0.004166666666666667,tip,one,2.3"), &[], ":4: column x_m: 'one' is not a number");
    refused(&d, "fields.csv", &with(3, "0.004166666666666667,tip,1.0"), &[], ":4: 3 fields where the header has 4");
    refused(&d, "column.csv", &with(0, "time_s,point,x_m,y_m,speed"), &[], ":1: unknown column 'speed'");
    // Pixels without a scale, a scale for metres, a missing point.
    let pixels = good.replacen("x_m,y_m", "x_px,y_px", 1);
    refused(&d, "pixels.csv", &pixels, &[], ":1: the points are in pixels");
    refused(&d, "pixels2.csv", &pixels, &[], "[--scale PX_PER_M --origin X_PX,Y_PX]");
    refused(&d, "metres.csv", &good, &["--scale", "100", "--origin", "0,0"], "apply only to pixels");
    refused(&d, "scale.csv", &pixels, &["--scale", "100"], "--scale needs --origin");
    refused(
        &d,
        "names.csv",
        &good,
        &["--tip", "nose"],
        "no tip point named 'nose' (the file has: tip, tail) [--tip NAME]",
    );
    refused(&d, "release.csv", &format!("# release_s = soon\n{good}"), &[], ":1: '# release_s = soon'");
    refused(&d, "outside.csv", &good, &["--release-at", "9"], "the release at 9 s is outside the track");
    refused(&d, "empty.csv", "# nothing\n", &[], "no header row");
}

#[test]
fn a_c3d_file_without_the_markers_or_with_a_gap_is_refused_with_the_marker() {
    let d = dir("bad-c3d");
    let (m, _) = geometry("apollo-men-800");
    let r = release(28.0, 34.0, 2.0, 0.0, 1.8);
    let cam = Camera { rate_hz: 250.0, noise_m: 0.003, seed: 3, release_frame: 20.0, after: 60, azimuth_deg: 20.0 };
    let mut frames = film(&*m, &r, cam);
    let path = d.join("throw.c3d");
    write_c3d(&path, &frames, 250.0, false);
    let p = path.to_str().unwrap();
    fails(&["track", p, "--tip", "nose"], "no tip point named 'nose' (the file has: TIP, TAIL, HAND) [--tip NAME]");
    // Markers named otherwise are found by the flags, case and padding aside.
    let o = run_javelin(&["track", p, "--tip", " tip", "--tail", "Tail", "--hand", "HAND"], 30);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("where the hand parts from the grip"));
    // A gap in the tail marker at frame 31.
    frames[30].2 = [0.0; 3];
    let gap = d.join("gap.c3d");
    write_c3d(&gap, &frames, 250.0, false);
    fails(&["track", gap.to_str().unwrap()], "gap.c3d: frame 31: marker TAIL has no position");
    // Not a C3D file at all, and a damaged one: words, no panic.
    std::fs::write(d.join("junk.c3d"), b"not a capture").unwrap();
    fails(&["track", d.join("junk.c3d").to_str().unwrap()], "not a C3D file this program reads");
    let bytes = std::fs::read(&path).unwrap();
    for cut in [700, 1100, 1600] {
        let name = d.join(format!("cut{cut}.c3d"));
        std::fs::write(&name, &bytes[..cut]).unwrap();
        let o = run_javelin(&["track", name.to_str().unwrap()], 30);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!e.contains("panicked"), "{cut} bytes: {e}");
        assert!(o.status.success() || e.contains(&format!("cut{cut}.c3d")), "{cut} bytes: {e}");
    }
}

#[test]
fn ten_thousand_samples_are_fitted_and_their_hand_found() {
    // The speed is the benchmark's (benches/track.rs); here, that a long capture is read and fitted at all.
    let (m, g) = geometry("apollo-men-800");
    let r = release(30.0, 35.0, 0.0, 0.0, 1.8);
    let cam = Camera { rate_hz: 500.0, noise_m: 0.003, seed: 1, release_frame: 8300.0, after: 1800, azimuth_deg: 0.0 };
    let frames = film(&*m, &r, cam);
    assert!(frames.len() >= 10_000);
    let t = track::read::csv(&csv_text(&frames, true), "long.csv", &ReadOptions::default()).unwrap();
    let f = track::fit(&t, g, None).unwrap();
    assert_eq!(f.release_from, ReleaseFrom::Hand);
    hold(&f, &r, 8300.0 / 500.0, 1.0 / 500.0, "500 Hz");
}

fn check_golden(name: &str, frame: &javelin::testing::fb::Frame) {
    // The shared golden check: the pixels and the texts, updated by name (tests/suite/golden.rs).
    crate::golden::check(name, frame, javelin::testing::fb::Ink::Colour { phase: 0 });
}

/// A coach's 240 Hz video of a throw with the hand tracked, written for the screen.
fn coach_video(d: &std::path::Path) -> (PathBuf, Release) {
    let (m, _) = geometry("apollo-men-800");
    let r = release(27.5, 33.0, 4.0, -10.0, 1.85);
    let cam = Camera { rate_hz: 240.0, noise_m: 0.003, seed: 21, release_frame: 12.4, after: 60, azimuth_deg: 0.0 };
    let path = d.join("coach-video.csv");
    std::fs::write(&path, csv_text(&film(&*m, &r, cam), true)).unwrap();
    (path, r)
}

#[test]
fn golden_track_screen_draws_the_tracked_points_over_the_flight_from_their_release() {
    let d = dir("golden");
    let (path, r) = coach_video(&d);
    let mut session = javelin::testing::screens::Session::bundled();
    javelin::testing::headless::open_track(&mut session, path.to_str().unwrap());
    let shown = session.track().cloned().expect("read");
    assert!((shown.fitted.release.vk_mps - r.speed_mps).abs() < 0.1);
    session.take_message();
    let screen = javelin::testing::screens::TrackScreen::new(&session);
    let mut app = javelin::testing::screens::App::with_screen(session, Box::new(screen));
    app.advance(0.0);
    assert_eq!(app.screen_name(), "track");
    check_golden("track", &app.render());
}

#[test]
fn a_script_opens_a_track_from_the_title_and_flies_its_release() {
    let d = dir("walk");
    let (path, r) = coach_video(&d);
    let mut app = javelin::testing::screens::App::new(javelin::testing::screens::Session::bundled());
    let run = |app: &mut javelin::testing::screens::App, text: &str| {
        javelin::testing::headless::run(app, &javelin::testing::script::parse(text).unwrap(), &d.join("out")).unwrap()
    };
    run(&mut app, "type K");
    assert_eq!(app.screen_name(), "track");
    // A file that is not there: a message, and the prompt stays.
    run(&mut app, "type nowhere.csv\nkey Enter\nwait 0.05");
    assert!(app.session.message().unwrap().text.contains("nowhere.csv"), "{:?}", app.session.message());
    assert!(app.session.track().is_none());
    let backspaces = "key Backspace\n".repeat("nowhere.csv".len());
    run(&mut app, &format!("{backspaces}type {}\nkey Enter\nwait 0.05", path.display()));
    let shown = app.session.track().cloned().expect("read");
    assert_eq!(shown.fitted.release_from, ReleaseFrom::Hand);
    assert!((shown.fitted.release_s - 12.4 / 240.0).abs() <= 1.0 / 240.0);
    let texts: Vec<String> = app.render().texts().map(|(s, _)| s.to_string()).collect();
    assert!(texts.iter().any(|t| t.starts_with("yellow: tracked  white: flown")), "{texts:?}");
    run(&mut app, "key Enter\nwait 0.2");
    assert_eq!(app.screen_name(), "flight");
    let flown = app.session.release();
    assert_eq!(flown.speed_kind, SpeedKind::AtRelease);
    assert!((flown.speed_mps - r.speed_mps).abs() < 0.1 && (flown.angle_deg - r.angle_deg).abs() < 0.3);
}

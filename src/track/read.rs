//! Tracks from files: the long-form CSV of tracked points (metres, or pixels with a scale and origin) and
//! C3D motion capture (through `c3dio`). Text or bytes in, a [`Track`] out: every sample checked (finite,
//! times going forward, every point at every time), every problem with its line or frame.

use super::{MAX_SAMPLES, P3, Place, Problem, Track, TrackError, TrackSample};

/// The names of the three points in a file (case and padding are ignored).
#[derive(Debug, Clone, PartialEq)]
pub struct Names {
    /// The javelin's tip.
    pub tip: String,
    /// The javelin's tail.
    pub tail: String,
    /// The throwing hand.
    pub hand: String,
}

impl Default for Names {
    fn default() -> Self {
        Names { tip: "tip".into(), tail: "tail".into(), hand: "hand".into() }
    }
}

impl Names {
    /// Which role a point's name plays: 0 tip, 1 tail, 2 hand.
    fn role(&self, name: &str) -> Option<usize> {
        let n = name.trim();
        [&self.tip, &self.tail, &self.hand].iter().position(|w| w.trim().eq_ignore_ascii_case(n))
    }

    fn name(&self, role: usize) -> &str {
        [&self.tip, &self.tail, &self.hand][role].trim()
    }
}

/// Turns pixels of a video into metres: y down in the image, the origin the pixel of the ground under the
/// release.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pixels {
    /// Pixels per metre.
    pub scale_px_per_m: f64,
    /// The origin, (x, y) in pixels.
    pub origin_px: [f64; 2],
}

/// How to read a track.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReadOptions {
    /// The points' names.
    pub names: Names,
    /// For a CSV in pixels.
    pub pixels: Option<Pixels>,
}

const ROLES: [&str; 3] = ["tip", "tail", "hand"];

/// Whether `bytes` look like a C3D file (its first word: the parameter block's number, then 0x50).
pub fn is_c3d(bytes: &[u8]) -> bool {
    bytes.len() >= 512 && bytes[1] == 0x50
}

/// Reads a track from a file's bytes: C3D when the name ends in `.c3d` or the bytes are a C3D file's (and
/// not text), else the CSV.
pub(crate) fn from_bytes(bytes: &[u8], file: &str, opts: &ReadOptions) -> Result<Track, TrackError> {
    let named_c3d = std::path::Path::new(file).extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d"));
    let text = std::str::from_utf8(bytes);
    if named_c3d || (is_c3d(bytes) && text.is_err()) {
        return c3d(bytes, file, opts);
    }
    match text {
        Ok(t) => csv(t, file, opts),
        Err(e) => {
            let line = bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() + 1;
            Err(TrackError { file: file.to_string(), at: Some(Place::Line(line)), problem: Problem::NotText })
        }
    }
}

/// The columns of the CSV header: where time, point, x and y are, and whether x and y are pixels.
struct Header {
    fields: usize,
    time: usize,
    point: usize,
    x: usize,
    y: usize,
    pixels: bool,
}

fn unquote(s: &str) -> &str {
    let t = s.trim();
    t.strip_prefix('"').and_then(|u| u.strip_suffix('"')).unwrap_or(t).trim()
}

fn header(line: &str) -> Result<Header, Problem> {
    let names: Vec<String> = line.split(',').map(|c| unquote(c).to_ascii_lowercase()).collect();
    let known = ["time_s", "point", "x_m", "y_m", "x_px", "y_px"];
    let mut at = [None; 6];
    for (i, n) in names.iter().enumerate() {
        let Some(k) = known.iter().position(|c| c == n) else { return Err(Problem::UnknownColumn(n.clone())) };
        if at[k].replace(i).is_some() {
            return Err(Problem::RepeatedColumn(n.clone()));
        }
    }
    let need = |k: usize| at[k].ok_or(Problem::MissingColumn(known[k]));
    let (time, point) = (need(0)?, need(1)?);
    let (x, y, pixels) = match at {
        [_, _, Some(x), Some(y), None, None] => (x, y, false),
        [_, _, None, None, Some(x), Some(y)] => (x, y, true),
        [_, _, None, None, None, None] => return Err(Problem::MissingColumn("x_m")),
        [_, _, None, Some(_), None, None] => return Err(Problem::MissingColumn("x_m")),
        [_, _, Some(_), None, None, None] => return Err(Problem::MissingColumn("y_m")),
        [_, _, None, None, Some(_), None] => return Err(Problem::MissingColumn("y_px")),
        [_, _, None, None, None, Some(_)] => return Err(Problem::MissingColumn("x_px")),
        _ => return Err(Problem::MixedUnits),
    };
    Ok(Header { fields: names.len(), time, point, x, y, pixels })
}

/// A point's rows in file order: time, (x, y) in metres, y up, and the line.
type Rows = Vec<(f64, [f64; 2], usize)>;

/// Reads a long-form CSV track (docs/track.md): `time_s,point,x_m,y_m` (or `x_px,y_px`), one row a point
/// at a time; blank lines and `#` comments skipped, `# release_s = T` the release instant; a BOM and CRLF
/// accepted.
pub fn csv(text: &str, file: &str, opts: &ReadOptions) -> Result<Track, TrackError> {
    let fail = |line: usize, problem| TrackError { file: file.to_string(), at: Some(Place::Line(line)), problem };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut head: Option<Header> = None;
    let mut release_s = None;
    let mut rows: [Rows; 3] = Default::default();
    let mut others: Vec<String> = Vec::new();
    let mut count = 0usize;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        if let Some(c) = l.strip_prefix('#') {
            if let Some(t) = release_line(c).map_err(|()| fail(line, Problem::BadReleaseLine(l.to_string())))? {
                release_s = Some(t);
            }
            continue;
        }
        let Some(h) = &head else {
            let h = header(l).map_err(|p| fail(line, p))?;
            match (h.pixels, opts.pixels.is_some()) {
                (true, false) => return Err(fail(line, Problem::PixelsNeedScale)),
                (false, true) => return Err(fail(line, Problem::ScaleForMetres)),
                _ => {}
            }
            head = Some(h);
            continue;
        };
        count += 1;
        if count > 3 * MAX_SAMPLES {
            return Err(fail(line, Problem::TooManySamples(count)));
        }
        let fields: Vec<&str> = l.split(',').collect();
        if fields.len() != h.fields {
            return Err(fail(line, Problem::Fields { expected: h.fields, found: fields.len() }));
        }
        let name = unquote(fields[h.point]);
        let Some(role) = opts.names.role(name) else {
            if !others.iter().any(|o| o.eq_ignore_ascii_case(name)) && others.len() < 20 {
                others.push(crate::text::printable(name).into_owned());
            }
            continue;
        };
        let (t, p) = numbers(&fields, h, opts.pixels).map_err(|p| fail(line, p))?;
        let point = opts.names.name(role).to_string();
        if let Some(&(before, _, _)) = rows[role].last() {
            if t == before {
                return Err(fail(line, Problem::TimeRepeated { point, t_s: t }));
            }
            if t < before {
                return Err(fail(line, Problem::TimeBackwards { point, t_s: t, before_s: before }));
            }
        }
        rows[role].push((t, p, line));
    }
    if head.is_none() {
        return Err(TrackError { file: file.to_string(), at: None, problem: Problem::NoHeader });
    }
    for role in [0, 1] {
        if rows[role].is_empty() {
            let mut found = others.clone();
            found.extend((0..3).filter(|&r| !rows[r].is_empty()).map(|r| opts.names.name(r).to_string()));
            let p = Problem::NoSuchPoint { role: ROLES[role], name: opts.names.name(role).to_string(), found };
            return Err(TrackError { file: file.to_string(), at: None, problem: p });
        }
    }
    let samples = align(&rows, &opts.names).map_err(|(line, p)| fail(line, p))?;
    let kind = if opts.pixels.is_some() { "CSV in pixels" } else { "CSV in metres" };
    Ok(Track { file: file.to_string(), samples, release_s, kind: kind.into() })
}

/// A comment line's release instant (`release_s = T`), if it states one; `Err` when it is not a number.
fn release_line(comment: &str) -> Result<Option<f64>, ()> {
    let Some(v) = comment.trim().strip_prefix("release_s") else { return Ok(None) };
    match v.trim().trim_start_matches(['=', ':']).trim().parse::<f64>() {
        Ok(t) if t.is_finite() => Ok(Some(t)),
        _ => Err(()),
    }
}

/// A data row's time and point (x, y up) in metres.
fn numbers(fields: &[&str], h: &Header, pixels: Option<Pixels>) -> Result<(f64, [f64; 2]), Problem> {
    let unit = if h.pixels { "px" } else { "m" };
    let number = |k: usize, column: String| {
        let t = unquote(fields[k]);
        match t.parse::<f64>() {
            Ok(v) if v.is_finite() && v.abs() < 1e9 => Ok(v),
            Ok(_) => Err(Problem::NotFinite { what: format!("column {column}") }),
            Err(_) => Err(Problem::NotANumber { column, text: crate::text::printable(t).into() }),
        }
    };
    let t = number(h.time, "time_s".into())?;
    let (x, y) = (number(h.x, format!("x_{unit}"))?, number(h.y, format!("y_{unit}"))?);
    let p = match pixels {
        Some(px) => [(x - px.origin_px[0]) / px.scale_px_per_m, (px.origin_px[1] - y) / px.scale_px_per_m],
        None => [x, y],
    };
    Ok((t, p))
}

/// Puts tip, tail and hand rows together by time: every point that is tracked at all is tracked at every
/// time of the others.
fn align(rows: &[Rows; 3], names: &Names) -> Result<Vec<TrackSample>, (usize, Problem)> {
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(1.0);
    let has_hand = !rows[2].is_empty();
    let roles: &[usize] = if has_hand { &[0, 1, 2] } else { &[0, 1] };
    let mut next = [0usize; 3];
    let mut out = Vec::with_capacity(rows[0].len());
    loop {
        // The earliest time any point has next; every point must have it.
        let heads: Vec<(usize, f64, usize)> =
            roles.iter().filter_map(|&r| rows[r].get(next[r]).map(|&(t, _, l)| (r, t, l))).collect();
        if heads.is_empty() {
            break;
        }
        let &(_, t, line) = heads.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap_or(&heads[0]);
        for &r in roles {
            match rows[r].get(next[r]) {
                Some(&(tr, _, _)) if same(tr, t) => {}
                _ => return Err((line, Problem::PointMissing { point: names.name(r).to_string(), t_s: t })),
            }
        }
        let p = |r: usize| {
            let (_, [x, y], _) = rows[r][next[r]];
            [x, 0.0, y]
        };
        let tip_line = rows[0][next[0]].2;
        out.push(TrackSample {
            t_s: t,
            tip: p(0),
            tail: p(1),
            hand: has_hand.then(|| p(2)),
            at: Place::Line(tip_line),
        });
        for &r in roles {
            next[r] += 1;
        }
    }
    Ok(out)
}

/// Reads a C3D motion-capture file (through `c3dio`): the tip, tail and (when there) hand markers by their
/// labels, in the file's units, the vertical axis from its POINT:Y_SCREEN (Z up when it has none).
pub fn c3d(bytes: &[u8], file: &str, opts: &ReadOptions) -> Result<Track, TrackError> {
    let fail = |at: Option<Place>, problem| TrackError { file: file.to_string(), at, problem };
    // The reader indexes the file's blocks by the numbers the file gives: a damaged file must not end the
    // program, so a panic inside it is caught and worded like its errors.
    let parsed = std::panic::catch_unwind(|| c3dio::C3d::from_bytes(bytes).map_err(|e| format!("{e:?}")));
    let c3d = match parsed {
        Ok(Ok(c)) => c,
        Ok(Err(e)) => return Err(fail(None, Problem::C3d(e))),
        Err(_) => return Err(fail(None, Problem::C3d("the file is damaged (its blocks do not add up)".into()))),
    };
    let pts = &c3d.points;
    let labels: Vec<String> = pts.labels.iter().map(|l| crate::text::printable(l.trim()).into_owned()).collect();
    let find = |role: usize| labels.iter().position(|l| l.eq_ignore_ascii_case(opts.names.name(role)));
    let cols: [Option<usize>; 3] = [0, 1, 2].map(find);
    if let Some(role) = (0..2).find(|&r| cols[r].is_none()) {
        let p = Problem::NoSuchPoint { role: ROLES[role], name: opts.names.name(role).to_string(), found: labels };
        return Err(fail(None, p));
    }
    let units: String = pts.units.iter().collect::<String>().trim().trim_matches('\0').to_ascii_lowercase();
    let metres = match units.as_str() {
        "mm" => 1e-3,
        "cm" => 1e-2,
        "m" => 1.0,
        _ => return Err(fail(None, Problem::Units(crate::text::printable(&units).into_owned()))),
    };
    let rate = f64::from(pts.frame_rate);
    if !(rate.is_finite() && rate > 0.0) {
        return Err(fail(None, Problem::FrameRate(rate)));
    }
    let (up, sign) = match pts.y_screen {
        None => (2, 1.0),
        Some(a) => {
            let s: String = a.iter().collect::<String>().trim().to_ascii_uppercase();
            let sign = if s.starts_with('-') { -1.0 } else { 1.0 };
            match s.trim_start_matches(['+', '-']) {
                "X" => (0, sign),
                "Y" => (1, sign),
                "Z" => (2, sign),
                _ => return Err(fail(None, Problem::UpAxis(crate::text::printable(&s).into_owned()))),
            }
        }
    };
    let (h1, h2) = match up {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let frames = pts.rows();
    if frames > MAX_SAMPLES {
        return Err(fail(None, Problem::TooManySamples(frames)));
    }
    let first = usize::from(pts.first_frame.max(1));
    let mut samples = Vec::with_capacity(frames);
    for i in 0..frames {
        let at = Place::Frame(first + i);
        let marker = |role: usize| -> Result<Option<P3>, TrackError> {
            let Some(col) = cols[role] else { return Ok(None) };
            let m = pts.get(i, col).copied().unwrap_or_default();
            let p = m.point.map(f64::from);
            if m.residual < 0.0 || p.iter().all(|&v| v == 0.0) {
                return Err(fail(Some(at), Problem::MarkerGap { marker: labels[col].clone() }));
            }
            if p.iter().any(|v| !v.is_finite()) {
                return Err(fail(Some(at), Problem::NotFinite { what: format!("marker {}", labels[col]) }));
            }
            Ok(Some([p[h1] * metres, p[h2] * metres, sign * p[up] * metres]))
        };
        let (Some(tip), Some(tail)) = (marker(0)?, marker(1)?) else { continue };
        samples.push(TrackSample { t_s: (first + i - 1) as f64 / rate, tip, tail, hand: marker(2)?, at });
    }
    let axis = ["X", "Y", "Z"][up];
    let kind = format!("C3D, {units}, {}{axis} up, {} Hz", if sign < 0.0 { "-" } else { "+" }, crate::text::num(rate));
    Ok(Track { file: file.to_string(), samples, release_s: None, kind })
}

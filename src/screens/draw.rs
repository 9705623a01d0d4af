//! Drawing shared by the screens: title bars, key lines, wrapped text, the release diagram, the field and
//! the 5-point plots.

use crate::fb::{Colour, Frame, H, W, colour as c};
use crate::flight::{Flight, Release, Sample};
use crate::inputs::Var;

/// The bar at the top of every screen.
pub fn header(f: &mut Frame, title: &str, right: &str) {
    f.fill_rect(0, 0, W as i32 - 1, 15, c::BLUE);
    f.text(8, 4, title, c::YELLOW, 1);
    f.text_right(W as i32 - 8, 4, right, c::WHITE);
}

/// Where z(0)'s two lines go: left of the drop from the CG `c` half way down, else left just above the
/// ground, else right of the drop, the first clear of `lines` and of the wind's words at the right of the box.
fn z_label_at(lines: &[(f64, f64, f64, f64)], (cx, cy): (f64, f64), ground: f64, scale: f64, x1: i32) -> (i32, i32) {
    let (mid, low) = (((cy + ground) / 2.0) as i32 - 4, ground as i32 - 22);
    let wind_box = [x1 - 130, (ground - scale) as i32 - 8, x1, (ground - scale) as i32 + 28];
    let clear = |bx: [i32; 4]| {
        let apart = bx[2] < wind_box[0] || bx[0] > wind_box[2] || bx[3] < wind_box[1] || bx[1] > wind_box[3];
        apart && !on_lines(lines, bx)
    };
    [(cx as i32 - 52, mid), (cx as i32 - 52, low), (cx as i32 + 6, mid), (cx as i32 + 6, low)]
        .into_iter()
        .find(|&(x, y)| clear([x - 2, y - 3, x + 50, y + 18]))
        .unwrap_or((cx as i32 - 52, mid))
}

/// Where the VK(0) label (two lines, `w` wide) goes: right of the arrow's head `v` where the box has room,
/// else lower until clear of `lines` and of the `others` labels `(x, y, width)`, else above the head.
/// `[y0, x1, ground]` bound it.
fn vk_label_at(
    lines: &[(f64, f64, f64, f64)],
    others: &[(i32, i32, i32)],
    (vx, vy): (f64, f64),
    w: i32,
    [y0, x1, ground]: [i32; 3],
) -> (i32, i32) {
    let lx = (vx as i32 + 8).min(x1 - 4 - w);
    let on_label = |ly: i32| {
        others.iter().any(|&(bx, by, bw)| lx - 3 <= bx + bw && bx <= lx + w + 3 && ly - 4 <= by + 8 && by <= ly + 19)
    };
    let blocked = |ly: i32| on_lines(lines, [lx - 3, ly - 4, lx + w + 3, ly + 19]) || on_label(ly);
    let mut ly = vy as i32 + 10;
    while blocked(ly) && !on_label(ly) && ly < ground - 40 {
        ly += 4;
    }
    if blocked(ly) {
        ly = vy as i32 - 24;
        while blocked(ly) && ly > y0 + 4 {
            ly -= 4;
        }
    }
    (lx, ly)
}

/// Whether any of the line segments `(x0, y0, x1, y1)` passes through the box `[x0, y0, x1, y1]` (sampled
/// every pixel along each segment): where a label would sit on a drawn line.
fn on_lines(lines: &[(f64, f64, f64, f64)], [bx0, by0, bx1, by1]: [i32; 4]) -> bool {
    lines.iter().any(|&(ax, ay, ex, ey)| {
        let n = (ex - ax).abs().max((ey - ay).abs()).ceil().max(1.0) as i32;
        (0..=n).any(|i| {
            let t = f64::from(i) / f64::from(n);
            let (x, y) = ((ax + t * (ex - ax)) as i32, (ay + t * (ey - ay)) as i32);
            (bx0..=bx1).contains(&x) && (by0..=by1).contains(&y)
        })
    })
}

/// The key hints at the bottom of every screen.
pub fn footer(f: &mut Frame, keys: &str) {
    f.fill_rect(0, H as i32 - 14, W as i32 - 1, H as i32 - 1, c::BLUE);
    f.text(8, H as i32 - 11, keys, c::CYAN, 1);
}

/// A message over everything, just above the footer.
pub fn message_line(f: &mut Frame, m: &str, (paper, ink): (Colour, Colour)) {
    // At most 12 lines over the screen; the rest is cut with a mark (the window prints start-up notes
    // whole on stderr too).
    let mut lines = wrap(m, 76);
    if lines.len() > 12 {
        lines.truncate(12);
        lines[11] = format!("{} ...", lines[11].chars().take(72).collect::<String>());
    }
    // Two rows of black between the message and the footer: a note's blue never runs into the footer's.
    let top = H as i32 - 18 - 10 * lines.len() as i32 - 4;
    f.fill_rect(0, top, W as i32 - 1, H as i32 - 17, paper);
    f.fill_rect(0, H as i32 - 16, W as i32 - 1, H as i32 - 15, c::BLACK);
    for (i, l) in lines.iter().enumerate() {
        f.text(12, top + 4 + 10 * i as i32, l, ink, 1);
    }
}

/// Breaks text into lines of at most `width` characters at spaces.
pub fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    // Widths count characters, not bytes: a name with non-ASCII letters (`prototype-légère.toml`) wraps
    // like any other, and a cut never lands inside a character.
    let mut count = 0usize;
    for word in text.split_whitespace() {
        let n = word.chars().count();
        if !line.is_empty() && count + 1 + n > width {
            lines.push(std::mem::take(&mut line));
            count = 0;
        }
        if !line.is_empty() {
            line.push(' ');
            count += 1;
        }
        // A word longer than the line is cut.
        line.extend(word.chars().take(width));
        count += n.min(width);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Writes wrapped text from (x, y), 10 px a line; returns the y below it.
pub fn paragraph(f: &mut Frame, x: i32, y: i32, width_chars: usize, text: &str, col: Colour) -> i32 {
    let mut y = y;
    for l in wrap(text, width_chars) {
        f.text(x, y, &l, col, 1);
        y += 10;
    }
    y
}

/// An arrow from (x0, y0) to (x1, y1) with a head at the end.
pub fn arrow(f: &mut Frame, x0: f64, y0: f64, x1: f64, y1: f64, col: Colour) {
    f.thick_line(x0 as i32, y0 as i32, x1 as i32, y1 as i32, 2, col);
    let a = (y1 - y0).atan2(x1 - x0);
    let head = 9.0;
    let pts = [
        (x1 + 2.0 * a.cos(), y1 + 2.0 * a.sin()),
        (x1 - head * (a - 0.4).cos(), y1 - head * (a - 0.4).sin()),
        (x1 - head * (a + 0.4).cos(), y1 - head * (a + 0.4).sin()),
    ];
    f.fill_polygon(&pts, col);
}

/// The javelin as a spindle from tail to tip, centred on the CG at (cx, cy) in screen pixels, inclined
/// `theta` (rad, nose-up positive), `scale` px per m, with a grip cord at the CG.
pub fn javelin(
    f: &mut Frame,
    (cx, cy): (f64, f64),
    theta: f64,
    (to_tip_m, to_tail_m): (f64, f64),
    scale: f64,
    col: Colour,
) {
    let (ct, st) = (theta.cos(), -theta.sin());
    let tip = (cx + to_tip_m * scale * ct, cy + to_tip_m * scale * st);
    let tail = (cx - to_tail_m * scale * ct, cy - to_tail_m * scale * st);
    let half = (0.015 * scale).clamp(1.0, 6.0);
    let (nx, ny) = (-st * half, ct * half);
    let pts = [tip, (cx + nx, cy + ny), tail, (cx - nx, cy - ny)];
    if half >= 1.5 {
        f.fill_polygon(&pts, col);
        f.line(tail.0 as i32, tail.1 as i32, tip.0 as i32, tip.1 as i32, col);
    } else {
        // Too thin for a spindle at this scale: a line two pixels wide, so it reads on a projector.
        f.thick_line(tail.0 as i32, tail.1 as i32, tip.0 as i32, tip.1 as i32, 2, col);
    }
    let g = (0.12 * scale).max(1.0);
    f.thick_line(
        (cx - g * ct) as i32,
        (cy - g * st) as i32,
        (cx + g * 0.4 * ct) as i32,
        (cy + g * 0.4 * st) as i32,
        if half >= 1.5 { 3 } else { 2 },
        c::RED,
    );
}

/// Colour of an element of the release diagram: flashing when its variable is being entered.
fn el(var: Var, current: Option<Var>, steady: Colour) -> Colour {
    if current == Some(var) { c::FLASH } else { steady }
}

/// The release diagram (the paper's Figure 1) in the box (x0, y0)-(x1, y1), with `current` flashing.
pub fn release_diagram(f: &mut Frame, r: &Release, to_tip_m: f64, to_tail_m: f64, current: Option<Var>, bx: [i32; 4]) {
    let [x0, y0, x1, y1] = bx;
    f.rect(x0, y0, x1, y1, c::DARK_GREY);
    let ground = (y1 - 18) as f64;
    let scale = ((ground - y0 as f64 - 20.0) / 4.2).min((x1 - x0) as f64 / 6.5);
    let cx = x0 as f64 + (x1 - x0) as f64 * 0.36;
    let cy = ground - r.height_m.clamp(0.0, 4.0) * scale;
    // Ground with hatching.
    f.thick_line(x0 + 2, ground as i32, x1 - 2, ground as i32, 2, c::GREEN);
    for x in ((x0 + 6)..(x1 - 6)).step_by(12) {
        f.line(x, ground as i32 + 2, x - 6, ground as i32 + 8, c::GREEN);
    }
    let psi = r.angle_deg.to_radians();
    let theta = psi + r.attack_deg.to_radians();
    // The lines a label must not sit on: the javelin (tail and tip) and the velocity arrow.
    let vlen = 2.4 * scale;
    let lines = [
        (cx, cy, cx - to_tail_m * scale * theta.cos(), cy + to_tail_m * scale * theta.sin()),
        (cx, cy, cx + to_tip_m * scale * theta.cos(), cy - to_tip_m * scale * theta.sin()),
        (cx, cy, cx + vlen * psi.cos(), cy - vlen * psi.sin()),
    ];
    // z(0): dashed drop from the CG to the ground, labelled left of it unless the javelin's tail is there.
    let zc = el(Var::Height, current, c::WHITE);
    f.dashed(cx as i32, cy as i32, cx as i32, ground as i32, zc, (3, 3));
    let (zx, zy) = z_label_at(&lines, (cx, cy), ground, scale, x1);
    f.text(zx + 8 * i32::from(zx < cx as i32), zy, "z(0)", zc, 1);
    f.text(zx, zy + 10, &format!("{:.2} m", r.height_m), zc, 1);
    // Horizontal reference.
    f.dashed(cx as i32, cy as i32, (cx + 2.2 * scale) as i32, cy as i32, c::GREY, (2, 3));
    // The javelin.
    javelin(f, (cx, cy), theta, (to_tip_m, to_tail_m), scale, c::WHITE);
    // Velocity vector VK at psi(0).
    let vcol = el(Var::Speed, current, c::YELLOW);
    let (vx, vy) = (cx + vlen * psi.cos(), cy - vlen * psi.sin());
    arrow(f, cx, cy, vx, vy, vcol);
    let vn = format!("VN {:.1} m/s", r.speed_mps);
    // psi(0)'s label sits on its arc; alpha_K(0)'s above the higher of the two lines.
    let (rp, mid) = (1.1 * scale, psi / 2.0);
    let (px, py) = ((cx + (rp + 6.0) * mid.cos()) as i32, (cy - (rp + 6.0) * mid.sin()) as i32 - 4);
    let (ra, up) = (1.7 * scale, psi.max(theta) + 0.3);
    let (kx, ky) =
        (((cx + ra * up.cos()) as i32 - 40).clamp(x0 + 4, x1 - 84), ((cy - ra * up.sin()) as i32 - 10).max(y0 + 4));
    let others = [(px, py, 48), (kx, ky, 80)];
    let (lx, ly) = vk_label_at(&lines, &others, (vx, vy), 8 * vn.len() as i32, [y0, x1, ground as i32]);
    f.text(lx, ly, "VK(0)", vcol, 1);
    f.text(lx, ly + 10, &vn, vcol, 1);
    // psi(0): arc from the horizontal to the velocity.
    let pc = el(Var::Angle, current, c::CYAN);
    let rp = 1.1 * scale;
    f.arc(cx as i32, cy as i32, rp, 0.0, psi, pc);
    let mid = psi / 2.0;
    f.text((cx + (rp + 6.0) * mid.cos()) as i32, (cy - (rp + 6.0) * mid.sin()) as i32 - 4, "psi(0)", pc, 1);
    // alpha_K(0): arc from the velocity to the javelin axis.
    let ac = el(Var::Attack, current, c::MAGENTA);
    f.arc(cx as i32, cy as i32, ra, psi, theta, ac);
    // The label sits above whichever of the two lines is higher, clear of the VK label below the arrow.
    f.text(kx, ky, "alpha_K(0)", ac, 1);
    // q(0): a curved arrow round the CG, nose-up anticlockwise.
    let qc = el(Var::PitchRate, current, c::GREEN);
    let rq = 0.45 * scale;
    let (a0, a1) = (theta + 0.5, theta + 2.2);
    f.arc(cx as i32, cy as i32, rq, a0, a1, qc);
    let (end, dir) = if r.pitch_rate_dps >= 0.0 { (a1, 1.0) } else { (a0, -1.0) };
    let (ex, ey) = (cx + rq * end.cos(), cy - rq * end.sin());
    let tangent = end + dir * std::f64::consts::FRAC_PI_2;
    arrow(f, ex - 6.0 * tangent.cos(), ey + 6.0 * tangent.sin(), ex, ey, qc);
    f.text((cx + (rq + 10.0) * a1.cos()) as i32 - 28, (cy - (rq + 10.0) * a1.sin()) as i32 - 8, "q(0)", qc, 1);
    // Wind at 1 m: an arrow along +x for a tailwind.
    let wc = el(Var::Wind, current, c::CYAN);
    let wy = (ground - scale) as i32;
    let wx = x1 - 90;
    let len = (r.wind_mps.abs() * 6.0).clamp(12.0, 60.0) * r.wind_mps.signum();
    if r.wind_mps == 0.0 {
        f.text(wx - 20, wy - 4, "no wind", wc, 1);
    } else {
        arrow(f, wx as f64 - len / 2.0, wy as f64, wx as f64 + len / 2.0, wy as f64, wc);
    }
    f.text(wx - 36, wy + 8, &format!("Vw {:+.1} m/s", r.wind_mps), wc, 1);
    f.text(wx - 36, wy + 18, if r.wind_mps >= 0.0 { "(tailwind +)" } else { "(headwind)" }, wc, 1);
}

/// A view of the field: metres to pixels with equal scales, ground at `ground_y`.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// Left edge (x = 0 m), px.
    pub x0: f64,
    /// Ground line, px.
    pub ground_y: f64,
    /// px per m.
    pub scale: f64,
    /// Metres shown.
    pub x_max_m: f64,
}

impl Field {
    /// A field wide enough for `x_max_m` and high enough for `z_max_m` inside the box.
    pub fn fit(x_max_m: f64, z_max_m: f64, bx: [i32; 4]) -> Field {
        let [x0, y0, x1, y1] = bx;
        let x_max = ((x_max_m.max(20.0) * 1.08) / 10.0).ceil() * 10.0;
        let scale = ((x1 - x0 - 16) as f64 / x_max).min((y1 - y0 - 30) as f64 / z_max_m.max(5.0));
        Field { x0: x0 as f64 + 8.0, ground_y: (y1 - 18) as f64, scale, x_max_m: x_max }
    }

    /// Screen position of (x, z) in m.
    pub fn at(&self, x: f64, z: f64) -> (f64, f64) {
        (self.x0 + x * self.scale, self.ground_y - z * self.scale)
    }

    /// Ground and distance marks every 10 m, labelled every 20 m (every 10 m on a short field).
    pub fn draw(&self, f: &mut Frame) {
        let gy = self.ground_y as i32;
        f.fill_rect(self.x0 as i32 - 8, gy + 1, W as i32 - 1, gy + 3, c::GREEN);
        let label_every = if self.x_max_m > 80.0 { 20 } else { 10 };
        let mut m = 0;
        while m as f64 <= self.x_max_m {
            let (x, _) = self.at(m as f64, 0.0);
            f.line(x as i32, gy + 1, x as i32, gy + 6, c::WHITE);
            let text = format!("{m}");
            if m % label_every == 0 && x as i32 + 4 * text.len() as i32 <= W as i32 {
                f.text_centred(x as i32, gy + 8, &text, c::WHITE, 1);
            }
            m += 10;
        }
    }

    /// Height marks on the left edge every 5 m up to `z_max_m`.
    pub fn heights(&self, f: &mut Frame, z_max_m: f64) {
        let mut z = 5.0;
        while z <= z_max_m {
            // Labels only: a tick before the number would read as a minus sign.
            let (x, y) = self.at(0.0, z);
            f.text(x as i32, y as i32 - 3, &format!("{z:.0} m"), c::GREY, 1);
            z += 5.0;
        }
    }

    /// The CG trace of a flight up to time `t_s`, in `col`.
    pub fn trace(&self, f: &mut Frame, flight: &Flight, t_s: f64, col: Colour, stroke: Stroke) {
        let mut last: Option<(f64, f64)> = None;
        for s in flight.samples.iter().take_while(|s| s.t_s <= t_s) {
            let p = self.at(s.x_m, s.z_m);
            if let Some(l) = last {
                if stroke == Stroke::Dashed {
                    f.dashed(l.0 as i32, l.1 as i32, p.0 as i32, p.1 as i32, col, (2, 2));
                } else {
                    f.line(l.0 as i32, l.1 as i32, p.0 as i32, p.1 as i32, col);
                }
            }
            last = Some(p);
        }
        if let (Some(l), Some(s)) = (last, sample_at(flight, t_s)) {
            let p = self.at(s.x_m, s.z_m);
            f.line(l.0 as i32, l.1 as i32, p.0 as i32, p.1 as i32, col);
        }
    }
}

/// The state at time `t_s`, linear between samples (the last sample after landing).
pub fn sample_at(flight: &Flight, t_s: f64) -> Option<Sample> {
    let s = &flight.samples;
    let first = s.first()?;
    if t_s <= first.t_s {
        return Some(*first);
    }
    let i = s.partition_point(|x| x.t_s <= t_s);
    if i >= s.len() {
        return s.last().copied();
    }
    let (a, b) = (&s[i - 1], &s[i]);
    let k = (t_s - a.t_s) / (b.t_s - a.t_s);
    let mut out = *a;
    let lerp = |p: f64, q: f64| p + k * (q - p);
    out.t_s = t_s;
    out.x_m = lerp(a.x_m, b.x_m);
    out.z_m = lerp(a.z_m, b.z_m);
    out.theta_deg = lerp(a.theta_deg, b.theta_deg);
    out.u_mps = lerp(a.u_mps, b.u_mps);
    out.w_mps = lerp(a.w_mps, b.w_mps);
    out.q_dps = lerp(a.q_dps, b.q_dps);
    out.v_mps = lerp(a.v_mps, b.v_mps);
    out.vk_mps = lerp(a.vk_mps, b.vk_mps);
    out.psi_a_deg = lerp(a.psi_a_deg, b.psi_a_deg);
    out.gamma_deg = lerp(a.gamma_deg, b.gamma_deg);
    out.alpha_deg = lerp(a.alpha_deg, b.alpha_deg);
    out.alpha_k_deg = lerp(a.alpha_k_deg, b.alpha_k_deg);
    out.lift_n = lerp(a.lift_n, b.lift_n);
    out.drag_n = lerp(a.drag_n, b.drag_n);
    out.moment_nm = lerp(a.moment_nm, b.moment_nm);
    out.cl = lerp(a.cl, b.cl);
    out.cd = lerp(a.cd, b.cd);
    out.cm = lerp(a.cm, b.cm);
    Some(out)
}

/// Five labelled points on an axis: a nice step and the first point, covering [lo, hi].
pub fn five_points(lo: f64, hi: f64) -> [f64; 5] {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() { (lo.min(hi), lo.max(hi)) } else { (0.0, 1.0) };
    if hi - lo < 1e-9 {
        lo -= 0.5_f64.max(lo.abs() * 0.1);
        hi += 0.5_f64.max(hi.abs() * 0.1);
    }
    let raw = (hi - lo) / 4.0;
    let mag = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 2.5, 5.0, 10.0, 20.0] {
        let step = m * mag;
        let start = (lo / step).floor() * step;
        if start + 4.0 * step >= hi - 1e-12 {
            return [start, start + step, start + 2.0 * step, start + 3.0 * step, start + 4.0 * step];
        }
    }
    [lo, lo + raw, lo + 2.0 * raw, lo + 3.0 * raw, hi]
}

/// A number for an axis label: no more decimals than the step needs.
pub fn label(v: f64, step: f64) -> String {
    let decimals = (0..4).find(|&d| {
        let k = step.abs() * 10f64.powi(d as i32);
        (k - k.round()).abs() < 1e-6 * k.max(1.0)
    });
    let decimals = decimals.unwrap_or(4);
    let s = format!("{v:.decimals$}");
    if s == "-0" { "0".into() } else { s }
}

/// How a curve or a trace is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A full line (the flight of now).
    Solid,
    /// Dashes (the previous flight).
    Dashed,
}

/// One curve of a plot.
pub struct Curve<'a> {
    /// Name in the key.
    pub name: String,
    /// Colour.
    pub colour: Colour,
    /// Points.
    pub points: &'a [(f64, f64)],
    /// Solid, or dashed for the previous flight.
    pub stroke: Stroke,
}

/// A 5-point, colour-coded plot: each axis divided at five labelled points, curves in their colours,
/// and a key. `bx` is the plot area's box.
pub fn plot(f: &mut Frame, bx: [i32; 4], x_label: &str, y_label: &str, curves: &[Curve<'_>]) {
    let [x0, y0, x1, y1] = bx;
    let all = curves.iter().flat_map(|c| c.points.iter());
    let (mut xl, mut xh, mut yl, mut yh) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in all {
        if x.is_finite() && y.is_finite() {
            xl = xl.min(x);
            xh = xh.max(x);
            yl = yl.min(y);
            yh = yh.max(y);
        }
    }
    let xs = five_points(xl, xh);
    let ys = five_points(yl, yh);
    let px = |x: f64| x0 as f64 + (x - xs[0]) / (xs[4] - xs[0]) * (x1 - x0) as f64;
    let py = |y: f64| y1 as f64 - (y - ys[0]) / (ys[4] - ys[0]) * (y1 - y0) as f64;
    for (i, &x) in xs.iter().enumerate() {
        let sx = px(x) as i32;
        if i > 0 {
            f.dashed(sx, y0, sx, y1, c::DARK_GREY, (1, 3));
        }
        f.line(sx, y1, sx, y1 + 4, c::WHITE);
        f.text_centred(sx, y1 + 7, &label(x, xs[1] - xs[0]), c::WHITE, 1);
    }
    for (i, &y) in ys.iter().enumerate() {
        let sy = py(y) as i32;
        if i > 0 {
            f.dashed(x0, sy, x1, sy, c::DARK_GREY, (1, 3));
        }
        f.line(x0 - 4, sy, x0, sy, c::WHITE);
        f.text_right(x0 - 6, sy - 3, &label(y, ys[1] - ys[0]), c::WHITE);
    }
    if ys[0] < 0.0 && ys[4] > 0.0 {
        let z = py(0.0) as i32;
        f.line(x0, z, x1, z, c::GREY);
    }
    f.line(x0, y0, x0, y1, c::WHITE);
    f.line(x0, y1, x1, y1, c::WHITE);
    f.text_centred((x0 + x1) / 2, y1 + 20, x_label, c::WHITE, 1);
    f.text(x0 - 40, y0 - 14, y_label, c::WHITE, 1);
    // Solid curves get thinner in key order (3, 2, 1 px), so a curve lying exactly on an earlier one (V and VK
    // in still air) still shows that one as a rim.
    for (k, cv) in curves.iter().enumerate() {
        let width = 3 - (k as i32).min(2);
        let mut last: Option<(i32, i32)> = None;
        for &(x, y) in cv.points {
            if !(x.is_finite() && y.is_finite()) {
                last = None;
                continue;
            }
            let p = (px(x) as i32, py(y) as i32);
            if let Some(l) = last {
                if cv.stroke == Stroke::Dashed {
                    f.dashed(l.0, l.1, p.0, p.1, cv.colour, (3, 3));
                } else {
                    f.thick_line(l.0, l.1, p.0, p.1, width, cv.colour);
                }
            }
            last = Some(p);
        }
    }
    // The key, in the corner inside the plot that hides fewest points of the curves (top right first: a
    // curve that ends high, like the optimiser's, is not covered by it).
    let kw = curves.iter().map(|c| c.name.len()).max().unwrap_or(0) as i32 * 8 + 35;
    let kh = 5 + 11 * curves.len() as i32;
    let corners = [(x1 - 1 - kw, y0 + 1), (x1 - 1 - kw, y1 - 1 - kh), (x0 + 2, y0 + 1), (x0 + 2, y1 - 1 - kh)];
    let hidden = |&(bx, by): &(i32, i32)| {
        let inside = |&&(x, y): &&(f64, f64)| {
            let (sx, sy) = (px(x), py(y));
            sx >= f64::from(bx) && sx <= f64::from(bx + kw) && sy >= f64::from(by) && sy <= f64::from(by + kh)
        };
        curves.iter().map(|c| c.points.iter().filter(inside).count()).sum::<usize>()
    };
    let (bx, by) = corners.iter().copied().min_by_key(hidden).unwrap_or(corners[0]);
    let (kx, mut ky) = (bx + 4, by + 3);
    f.fill_rect(bx, by, bx + kw, by + kh, c::BLACK);
    for cv in curves {
        if cv.stroke == Stroke::Dashed {
            f.dashed(kx, ky + 3, kx + 16, ky + 3, cv.colour, (3, 3));
        } else {
            f.thick_line(kx, ky + 3, kx + 16, ky + 3, 2, cv.colour);
        }
        f.text(kx + 22, ky, &cv.name, cv.colour, 1);
        ky += 11;
    }
}

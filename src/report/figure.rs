//! The report's figures, drawn by plotters: white paper, axes with units, each javelin named in a legend,
//! lines that differ in black and white too (solid with circles, dashed with squares). One description, two
//! outputs: SVG for the HTML page (inline) and PNG at [`PNG_WIDTH`] px for the Markdown report, its text
//! drawn with the DejaVu Sans kept beside this file (no system font is looked up).

use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt;

/// The width of a PNG figure in pixels; its height keeps the figure's proportions.
pub const PNG_WIDTH: u32 = 1600;

/// The width of an SVG figure in its own units (the page scales it to the column).
pub(crate) const SVG_WIDTH: u32 = 640;

/// The width of an SVG figure printed at half the column's width beside another: its text in the same units
/// prints a little smaller than a full figure's, and as clear.
pub(crate) const SVG_HALF: u32 = 400;

/// The font every figure's text is drawn in (DejaVu Sans, Bitstream Vera licence: fonts/DejaVu-LICENSE).
static FONT: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

/// The family name the figures ask for; registered once with [`FONT`].
const FAMILY: &str = "sans-serif";

/// A figure that could not be drawn (the plotting library's own words).
#[derive(Debug, Clone, PartialEq)]
pub struct FigureError(pub String);

impl fmt::Display for FigureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a figure could not be drawn: {}", self.0)
    }
}

impl std::error::Error for FigureError {}

fn failed<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> FigureError {
    FigureError(e.to_string())
}

/// How a series is drawn: the first javelin solid with filled circles, the second dashed with open squares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// Solid dark blue, filled circles.
    First,
    /// Dashed dark orange, open squares.
    Second,
    /// Filled dark blue circles, not joined (a scatter of measurements).
    Points,
    /// A thin grey line without markers (a reference such as measured = simulated).
    Reference,
}

impl Look {
    fn colour(self) -> RGBColor {
        match self {
            Look::First | Look::Points => RGBColor(0, 70, 160),
            Look::Second => RGBColor(200, 80, 0),
            Look::Reference => RGBColor(110, 110, 110),
        }
    }
}

/// One named line of points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend's name (a javelin's).
    pub name: String,
    /// The points, in the axes' units.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub look: Look,
}

/// A chart of lines against one x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    /// The x axis' label with its unit.
    pub x_label: String,
    /// The y axis' label with its unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
    /// A horizontal reference line (y = 0 for a gain), drawn thin grey.
    pub reference_y: Option<f64>,
}

/// Contours of a value over a grid, with one level drawn heavy (the tip-first boundary) and a mark.
#[derive(Debug, Clone, PartialEq)]
pub struct ContourPanel {
    /// The panel's title (the javelin).
    pub title: String,
    /// The x axis' label and its grid values.
    pub x_label: String,
    /// x grid values, increasing.
    pub xs: Vec<f64>,
    /// The y axis' label.
    pub y_label: String,
    /// y grid values, increasing.
    pub ys: Vec<f64>,
    /// The value at `(xs[i], ys[j])` is `values[j * xs.len() + i]`; `None` where nothing was computed.
    pub values: Vec<Option<f64>>,
    /// The levels drawn thin and labelled.
    pub levels: Vec<f64>,
    /// The level drawn heavy (its meaning is the figure's caption's to say).
    pub boundary: f64,
    /// Cells on this side of the boundary are shaded light grey (true: above it).
    pub shade_above: bool,
    /// A point marked with a cross (the optimum).
    pub mark: Option<(f64, f64)>,
}

/// A javelin's outline to scale along its length, its diameters magnified, with the grip, the CG and the
/// centres of pressure marked.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// `(from tip m, diameter m)`, from the tip to the tail.
    pub stations: Vec<(f64, f64)>,
    /// The grip: its front and back edges from the tip and how far it stands over the shaft, m.
    pub grip: (f64, f64, f64),
    /// The CG from the tip, m.
    pub cg_m: f64,
    /// The centres of pressure: a label (`5 deg`) and the place from the tip, m.
    pub pressure: Vec<(String, f64)>,
}

impl Outline {
    /// The diameter at `x` m from the tip (linear between stations, 0 outside).
    fn diameter_at(&self, x: f64) -> f64 {
        self.stations
            .windows(2)
            .find(|w| (w[0].0..=w[1].0).contains(&x))
            .map_or(0.0, |w| w[0].1 + (w[1].1 - w[0].1) * (x - w[0].0) / (w[1].0 - w[0].0).max(1e-12))
    }
}

/// What a figure shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Plot {
    /// Lines against x.
    Lines(LineChart),
    /// Contour panels side by side.
    Contours(Vec<ContourPanel>),
    /// A javelin's outline.
    Outline(Outline),
}

/// A figure: a plot with its proportions.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// What it shows.
    pub plot: Plot,
    /// Height over width.
    pub aspect: f64,
}

impl Figure {
    /// The figure as an SVG document (its text in the page's sans-serif).
    pub fn svg(&self) -> Result<String, FigureError> {
        self.svg_width(SVG_WIDTH)
    }

    /// The figure as an SVG document `width` units wide (its text the same size in units whatever the width).
    pub(crate) fn svg_width(&self, width: u32) -> Result<String, FigureError> {
        register_font();
        let mut out = String::new();
        {
            let size = (width, self.height(width, 1.0)?);
            let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
            self.draw(&root, 1.0)?;
            root.present().map_err(failed)?;
        }
        Ok(out)
    }

    /// The figure as PNG bytes, [`PNG_WIDTH`] px wide.
    pub fn png(&self) -> Result<Vec<u8>, FigureError> {
        register_font();
        let scale = f64::from(PNG_WIDTH) / f64::from(SVG_WIDTH);
        let (w, h) = (PNG_WIDTH, self.height(PNG_WIDTH, scale)?);
        let mut rgb = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw(&root, scale)?;
            root.present().map_err(failed)?;
        }
        let mut png = Vec::new();
        image::ImageEncoder::write_image(
            image::codecs::png::PngEncoder::new(&mut png),
            &rgb,
            w,
            h,
            image::ColorType::Rgb8,
        )
        .map_err(|e| FigureError(e.to_string()))?;
        Ok(png)
    }

    /// The height at `width` px drawn at `scale`: the aspect's, and the room long names wrapped take beyond
    /// one line each (a legend's names, a contour panel's title), so that the data keep their room.
    fn height(&self, width: u32, scale: f64) -> Result<u32, FigureError> {
        let base = (f64::from(width) * self.aspect).round() as u32;
        // Each name's lines beyond its first.
        let more = |names: Vec<&String>, style: &TextStyle, most: u32| -> Result<Vec<u32>, FigureError> {
            names.into_iter().map(|n| wrap(n, style, most).map(|l| l.len().saturating_sub(1) as u32)).collect()
        };
        let extra = match &self.plot {
            Plot::Lines(c) => {
                let names = c.series.iter().map(|l| &l.name).collect();
                let lines = more(names, &Legend::style(scale), Legend::most(width, scale))?;
                lines.iter().sum::<u32>() * Legend::line_height(scale)
            }
            Plot::Contours(panels) => {
                let most = (width / panels.len().max(1) as u32).saturating_sub(px(20.0, scale));
                let lines = more(panels.iter().map(|p| &p.title).collect(), &title_style(scale), most)?;
                lines.iter().max().copied().unwrap_or(0) * px(19.0, scale)
            }
            Plot::Outline(_) => 0,
        };
        Ok(base + extra)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, scale: f64) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(failed)?;
        match &self.plot {
            Plot::Lines(c) => draw_lines(root, c, scale),
            Plot::Contours(panels) => {
                let areas = root.split_evenly((1, panels.len().max(1)));
                panels.iter().zip(&areas).try_for_each(|(p, a)| draw_contours(a, p, scale))
            }
            Plot::Outline(o) => draw_outline(root, o, scale),
        }
    }
}

/// Registers [`FONT`] as the figures' family, once.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is compiled in and known to parse (a test draws a PNG); a failure would leave plotters
        // without text, which its own error reports at the first label.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// A tick label: as few decimals as the value needs (120, 2.5, -0.25), a true minus sign.
fn tick(v: &f64) -> String {
    let t = format!("{v:.3}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" { "0".into() } else { t.replace('-', "\u{2212}") }
}

/// A pixel size at this scale.
fn px(size: f64, scale: f64) -> u32 {
    (size * scale).round() as u32
}

/// The range of values with a tenth of it added either side (a flat range gets one unit).
fn padded(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo { (hi - lo) * 0.1 } else { 1.0 };
    (lo - pad)..(hi + pad)
}

/// The chart type of every figure: two axes of numbers.
type Chart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// A figure's frame: its margin, the room for its axes' labels, the axes' descriptions with their units, the
/// text sizes (tick labels, descriptions), the grid's colour (none: no grid) and how many y labels.
struct Axes<'t> {
    margin: f64,
    areas: (f64, f64),
    descs: (&'t str, &'t str),
    sizes: (f64, f64),
    grid: Option<RGBColor>,
    y_labels: Option<usize>,
}

impl Axes<'_> {
    /// The chart over `xs` and `ys` on `root`, its axes drawn.
    fn build<'a, DB: DrawingBackend>(
        &self,
        root: &'a DrawingArea<DB, Shift>,
        xs: std::ops::Range<f64>,
        ys: std::ops::Range<f64>,
        s: f64,
    ) -> Result<Chart<'a, DB>, FigureError>
    where
        DB::ErrorType: 'static,
    {
        let mut chart = ChartBuilder::on(root)
            .margin(px(self.margin, s))
            .x_label_area_size(px(self.areas.0, s))
            .y_label_area_size(px(self.areas.1, s))
            .build_cartesian_2d(xs, ys)
            .map_err(failed)?;
        let mut mesh = chart.configure_mesh();
        mesh.x_desc(self.descs.0)
            .y_desc(self.descs.1)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style((FAMILY, px(self.sizes.0, s)))
            .axis_desc_style((FAMILY, px(self.sizes.1, s)))
            .axis_style(BLACK.stroke_width(px(1.0, s)));
        match self.grid {
            Some(grid) => mesh.bold_line_style(grid.stroke_width(px(1.0, s))).light_line_style(WHITE),
            None => mesh.disable_mesh(),
        };
        if let Some(n) = self.y_labels {
            mesh.y_labels(n);
        }
        mesh.draw().map_err(failed)?;
        Ok(chart)
    }
}

fn draw_lines<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &LineChart, s: f64) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let xs = padded(c.series.iter().flat_map(|l| l.points.iter().map(|p| p.0)));
    let ys = padded(c.series.iter().flat_map(|l| l.points.iter().map(|p| p.1)).chain(c.reference_y));
    // The legend (upper left) gets room of its own above the data, however many lines its names wrap to,
    // so that it hides nothing: the y range grows by the legend's share of the plot's height.
    let legend = Legend::new(root, c, s)?;
    let (_, h) = root.dim_in_pixel();
    let plot_h = (f64::from(h) - f64::from(px(44.0 + 24.0, s))).max(1.0);
    let share = ((f64::from(legend.height) + f64::from(px(10.0, s))) / plot_h).min(0.7);
    let ys = ys.start..ys.start + (ys.end - ys.start) / (1.0 - share);
    let frame = Axes {
        margin: 12.0,
        areas: (44.0, 64.0),
        descs: (&c.x_label, &c.y_label),
        sizes: (14.0, 15.0),
        grid: Some(RGBColor(225, 225, 225)),
        y_labels: None,
    };
    let mut chart = frame.build(root, xs, ys, s)?;
    if let Some(y) = c.reference_y {
        let (x0, x1) = (chart.x_range().start, chart.x_range().end);
        let grey = RGBColor(120, 120, 120).stroke_width(px(1.0, s));
        chart.draw_series(LineSeries::new([(x0, y), (x1, y)], grey)).map_err(failed)?;
    }
    for l in &c.series {
        draw_series(&mut chart, l, s)?;
    }
    legend.draw(&chart.plotting_area().strip_coord_spec(), c, s)
}

/// A text's lines no wider than `width` px in `style`: broken between words, and a word wider than the
/// line broken between its characters (a 200-character name of one word still fits).
fn wrap(text: &str, style: &TextStyle, width: u32) -> Result<Vec<String>, FigureError> {
    let fits = |t: &str| style.font.box_size(t).map(|(w, _)| w <= width).map_err(|e| FigureError(e.to_string()));
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let tried = if line.is_empty() { word.to_string() } else { format!("{line} {word}") };
        if fits(&tried)? {
            line = tried;
            continue;
        }
        if !line.is_empty() {
            lines.push(std::mem::take(&mut line));
        }
        // The word alone, broken by characters where it is wider than the line.
        for ch in word.chars() {
            let mut t = line.clone();
            t.push(ch);
            if line.is_empty() || fits(&t)? {
                line = t;
            } else {
                lines.push(std::mem::replace(&mut line, ch.to_string()));
            }
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    Ok(lines)
}

/// A chart's legend, its names wrapped to at most half the figure's width.
struct Legend {
    /// Each series' name as lines.
    names: Vec<Vec<String>>,
    /// The box's size, px.
    width: u32,
    height: u32,
}

impl Legend {
    const SAMPLE: f64 = 24.0;

    fn style(s: f64) -> TextStyle<'static> {
        TextStyle::from((FAMILY, px(14.0, s)).into_font()).color(&BLACK)
    }

    fn line_height(s: f64) -> u32 {
        px(18.0, s)
    }

    /// How wide a name's lines may be in a figure `w` px wide: half of it; in a figure drawn half as wide
    /// (beside another), five eighths of it (the box then ends inside the plot).
    fn most(w: u32, s: f64) -> u32 {
        if f64::from(w) / s < 500.0 { w * 5 / 8 } else { w / 2 }
    }

    fn new<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &LineChart, s: f64) -> Result<Legend, FigureError>
    where
        DB::ErrorType: 'static,
    {
        let style = Legend::style(s);
        let (w, _) = root.dim_in_pixel();
        let most = Legend::most(w, s);
        let names = c.series.iter().map(|l| wrap(&l.name, &style, most)).collect::<Result<Vec<_>, _>>()?;
        let widest = names
            .iter()
            .flatten()
            .map(|t| root.estimate_text_size(t, &style).map(|(w, _)| w).map_err(failed))
            .try_fold(0u32, |m, w| w.map(|w| m.max(w)))?;
        let lines = names.iter().map(Vec::len).sum::<usize>() as u32;
        let pad = px(8.0, s);
        Ok(Legend {
            names,
            width: widest + px(Legend::SAMPLE + 8.0, s) + 2 * pad,
            height: lines * Legend::line_height(s) + 2 * pad,
        })
    }

    /// Draws the box in the upper left of the plotting area `area` (pixel coordinates).
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>, c: &LineChart, s: f64) -> Result<(), FigureError>
    where
        DB::ErrorType: 'static,
    {
        if c.series.is_empty() {
            return Ok(());
        }
        let (x0, y0) = (px(10.0, s) as i32, px(8.0, s) as i32);
        let (w, h) = (self.width as i32, self.height as i32);
        area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], WHITE.mix(0.9).filled())).map_err(failed)?;
        area.draw(&Rectangle::new([(x0, y0), (x0 + w, y0 + h)], BLACK.stroke_width(px(1.0, s)))).map_err(failed)?;
        let pad = px(8.0, s) as i32;
        let lh = Legend::line_height(s) as i32;
        let style = Legend::style(s).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Center,
        ));
        let mut y = y0 + pad + lh / 2;
        for (l, lines) in c.series.iter().zip(&self.names) {
            sample(area, l.look, (x0 + pad, y), s)?;
            for t in lines {
                let at = (x0 + pad + px(Legend::SAMPLE + 8.0, s) as i32, y);
                area.draw(&Text::new(t.clone(), at, style.clone())).map_err(failed)?;
                y += lh;
            }
        }
        Ok(())
    }
}

/// A legend's sample of a look at `(x, y)` (its left end): a short line with the marker in its middle.
fn sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    look: Look,
    at: (i32, i32),
    s: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let (x, y) = at;
    let colour = look.colour();
    let line = colour.stroke_width(px(2.0, s));
    let r = px(4.0, s) as i32;
    let w = px(Legend::SAMPLE, s) as i32;
    match look {
        Look::First => {
            area.draw(&PathElement::new(vec![(x, y), (x + w, y)], line)).map_err(failed)?;
            area.draw(&Circle::new((x + w / 2, y), r, colour.filled())).map_err(failed)
        }
        Look::Points => area.draw(&Circle::new((x + w / 2, y), r, colour.filled())).map_err(failed),
        Look::Reference => {
            area.draw(&PathElement::new(vec![(x, y), (x + w, y)], colour.stroke_width(px(1.5, s)))).map_err(failed)
        }
        Look::Second => {
            area.draw(&PathElement::new(vec![(x, y), (x + w / 3, y)], line)).map_err(failed)?;
            area.draw(&PathElement::new(vec![(x + 2 * w / 3, y), (x + w, y)], line)).map_err(failed)?;
            let c = (x + w / 2, y);
            area.draw(&Rectangle::new([(c.0 - r, c.1 - r), (c.0 + r, c.1 + r)], line)).map_err(failed)
        }
    }
}

/// One series: its line and its markers (its legend entry is [`Legend`]'s).
fn draw_series<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>, l: &Series, s: f64) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let colour = l.look.colour();
    let line = colour.stroke_width(px(2.0, s));
    let r = px(4.0, s) as i32;
    let pts = l.points.clone();
    match l.look {
        Look::First => {
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, r, colour.filled()))).map_err(failed)?;
            chart.draw_series(LineSeries::new(pts, line)).map_err(failed)?;
        }
        Look::Points => {
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, r, colour.filled()))).map_err(failed)?;
        }
        Look::Reference => {
            chart.draw_series(LineSeries::new(pts, colour.stroke_width(px(1.5, s)))).map_err(failed)?;
        }
        Look::Second => {
            let square = move |p: (f64, f64)| EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], line);
            chart.draw_series(pts.iter().map(|p| square(*p))).map_err(failed)?;
            let (dash, gap) = (px(9.0, s), px(5.0, s));
            chart.draw_series(DashedLineSeries::new(pts, dash, gap, line)).map_err(failed)?;
        }
    }
    Ok(())
}

/// A contour panel's title.
fn title_style(s: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, px(15.0, s)).into_font()).color(&BLACK)
}

fn draw_contours<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, p: &ContourPanel, s: f64) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let (nx, ny) = (p.xs.len(), p.ys.len());
    if nx < 2 || ny < 2 || p.values.len() != nx * ny {
        return Err(FigureError(format!("a contour grid of {nx} x {ny} with {} values", p.values.len())));
    }
    // The title (the javelin's name) wrapped to the panel's width, centred above it.
    let title_style = title_style(s);
    let (w, _) = root.dim_in_pixel();
    let lines = wrap(&p.title, &title_style, w.saturating_sub(px(20.0, s)))?;
    let lh = px(19.0, s);
    let (top, root) = root.split_vertically(lh * lines.len() as u32 + px(8.0, s));
    let centred = title_style.pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Top,
    ));
    for (k, t) in lines.iter().enumerate() {
        let at = ((w / 2) as i32, (px(6.0, s) + lh * k as u32) as i32);
        top.draw(&Text::new(t.clone(), at, centred.clone())).map_err(failed)?;
    }
    let frame = Axes {
        margin: 10.0,
        areas: (42.0, 52.0),
        descs: (&p.x_label, &p.y_label),
        sizes: (13.0, 14.0),
        grid: None,
        y_labels: None,
    };
    let mut chart = frame.build(&root, p.xs[0]..p.xs[nx - 1], p.ys[0]..p.ys[ny - 1], s)?;
    let at = |i: usize, j: usize| p.values[j * nx + i];
    // The shaded side of the boundary, cell by cell (a light grey that prints).
    let shade = RGBColor(215, 215, 215).filled();
    let shaded = (0..ny - 1).flat_map(|j| (0..nx - 1).map(move |i| (i, j))).filter(|&(i, j)| {
        let v = [at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)];
        let mean = v.iter().flatten().sum::<f64>() / v.iter().flatten().count().max(1) as f64;
        v.iter().any(Option::is_some) && ((mean > p.boundary) == p.shade_above)
    });
    // Each cell overlaps its neighbours by a tenth, so that no hairline of paper shows between them.
    let grown = |v: &[f64], k: usize| v[k + 1] + 0.1 * (v[k + 1] - v[k]);
    let cells: Vec<_> =
        shaded.map(|(i, j)| Rectangle::new([(p.xs[i], p.ys[j]), (grown(&p.xs, i), grown(&p.ys, j))], shade)).collect();
    chart.draw_series(cells).map_err(failed)?;
    let thin = RGBColor(90, 90, 90).stroke_width(px(1.0, s));
    for &level in &p.levels {
        let segments = super::contour::segments(&p.xs, &p.ys, &p.values, level);
        chart.draw_series(segments.iter().map(|&(a, b)| PathElement::new(vec![a, b], thin))).map_err(failed)?;
        if let Some(at) = super::contour::label_point(&segments, &p.xs, &p.ys) {
            let style = TextStyle::from((FAMILY, px(12.0, s)).into_font()).color(&BLACK);
            // Beside the line, not on it: a few pixels right of the point and centred on it.
            let label =
                EmptyElement::at(at) + Text::new(tick(&level), (px(4.0, s) as i32, -(px(7.0, s) as i32)), style);
            chart.draw_series([label]).map_err(failed)?;
        }
    }
    // The heavy line and the cross are explained in the caption: a legend would hide part of the plane.
    let heavy = BLACK.stroke_width(px(3.0, s));
    let boundary = super::contour::segments(&p.xs, &p.ys, &p.values, p.boundary);
    chart.draw_series(boundary.iter().map(|&(a, b)| PathElement::new(vec![a, b], heavy))).map_err(failed)?;
    if let Some(m) = p.mark {
        let r = px(7.0, s) as i32;
        let red = RGBColor(190, 0, 0).stroke_width(px(3.0, s));
        let cross = EmptyElement::at(m)
            + PathElement::new(vec![(-r, -r), (r, r)], red)
            + PathElement::new(vec![(-r, r), (r, -r)], red);
        chart.draw_series([cross]).map_err(failed)?;
    }
    Ok(())
}

fn draw_outline<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, o: &Outline, s: f64) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let length = o.stations.last().map_or(1.0, |t| t.0).max(0.1);
    let d_max = o.stations.iter().map(|t| t.1).fold(0.0, f64::max).max(1e-3);
    // Millimetres across, metres along: room for the CG's label above and the centres' below.
    let r_mm = 1000.0 * d_max / 2.0;
    let rows = o.pressure.len().max(1) as f64;
    let (y0, y1) = (-r_mm * (1.6 + 1.1 * rows), r_mm * 2.7);
    let frame = Axes {
        margin: 10.0,
        areas: (40.0, 52.0),
        descs: ("from the tip (m)", "across (mm)"),
        sizes: (13.0, 14.0),
        grid: Some(RGBColor(235, 235, 235)),
        y_labels: Some(5),
    };
    let mut chart = frame.build(root, -0.02 * length..1.02 * length, y0..y1, s)?;
    let mm = |d: f64| 1000.0 * d / 2.0;
    // The body: the outline above and below the axis, filled.
    let mut body: Vec<(f64, f64)> = o.stations.iter().map(|&(x, d)| (x, mm(d))).collect();
    body.extend(o.stations.iter().rev().map(|&(x, d)| (x, -mm(d))));
    let fill = RGBColor(200, 215, 235).filled();
    chart.draw_series([Polygon::new(body.clone(), fill)]).map_err(failed)?;
    body.push(body[0]);
    chart.draw_series([PathElement::new(body, BLACK.stroke_width(px(1.0, s)))]).map_err(failed)?;
    // The grip: the cord standing over the shaft between its edges, a dark band above and below the outline.
    let (g0, g1, over) = o.grip;
    let mut xs = vec![g0];
    xs.extend(o.stations.iter().map(|t| t.0).filter(|x| *x > g0 && *x < g1));
    xs.push(g1);
    for side in [1.0, -1.0] {
        let mut band: Vec<(f64, f64)> = xs.iter().map(|&x| (x, side * mm(o.diameter_at(x)))).collect();
        band.extend(xs.iter().rev().map(|&x| (x, side * (mm(o.diameter_at(x)) + 1000.0 * over.max(0.0005)))));
        chart.draw_series([Polygon::new(band, RGBColor(70, 70, 70).filled())]).map_err(failed)?;
    }
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let label = |text: String, at: (f64, f64), h: HPos, v: VPos| {
        let style = TextStyle::from((FAMILY, px(12.5, s)).into_font()).color(&BLACK).pos(Pos::new(h, v));
        Text::new(text, at, style)
    };
    // The CG: a filled circle on the axis, named above the javelin.
    let red = RGBColor(190, 0, 0);
    let r = px(5.0, s) as i32;
    chart.draw_series([Circle::new((o.cg_m, 0.0), r, red.filled())]).map_err(failed)?;
    let top = r_mm * 1.5;
    let tick_line = |x: f64, a: f64, b: f64| PathElement::new(vec![(x, a), (x, b)], BLACK.stroke_width(px(1.0, s)));
    chart.draw_series([tick_line(o.cg_m, 0.0, top)]).map_err(failed)?;
    let cg = label(format!("CG {:.3} m", o.cg_m), (o.cg_m, top), HPos::Center, VPos::Bottom);
    chart.draw_series([cg]).map_err(failed)?;
    // Each centre of pressure: an open triangle on the axis, named below, a row each, front to back: the
    // first name ends at its mark, the others start at theirs, so that no mark's line crosses a name.
    let blue = RGBColor(0, 70, 160);
    let mut pressure = o.pressure.clone();
    pressure.sort_by(|a, b| a.1.total_cmp(&b.1));
    for (k, (what, x)) in pressure.iter().enumerate() {
        let tri = EmptyElement::at((*x, 0.0))
            + Polygon::new(vec![(0, -r), (-r, r), (r, r)], WHITE.filled())
            + PathElement::new(vec![(0, -r), (-r, r), (r, r), (0, -r)], blue.stroke_width(px(2.0, s)));
        chart.draw_series([tri]).map_err(failed)?;
        let below = -r_mm * (1.4 + 1.1 * k as f64);
        chart.draw_series([tick_line(*x, 0.0, below)]).map_err(failed)?;
        let h = if k == 0 { HPos::Right } else { HPos::Left };
        let text = label(format!(" CP {what} {x:.3} m "), (*x, below), h, VPos::Top);
        chart.draw_series([text]).map_err(failed)?;
    }
    // How much the diameters are magnified, from the plot's own scales (px a metre across over along).
    let (w_px, h_px) = chart.plotting_area().dim_in_pixel();
    let along = f64::from(w_px) / (1.04 * length);
    let across = f64::from(h_px) / ((y1 - y0) / 1000.0);
    let words = format!("diameters magnified {:.0} times", across / along);
    // At the top right, over the thin tail, clear of the CG's name.
    let style = TextStyle::from((FAMILY, px(12.5, s)).into_font())
        .color(&RGBColor(60, 60, 60))
        .pos(Pos::new(HPos::Right, VPos::Top));
    chart.draw_series([Text::new(words, (1.01 * length, y1 * 0.95), style)]).map_err(failed)?;
    Ok(())
}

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
const SVG_WIDTH: u32 = 640;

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

/// What a figure shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Plot {
    /// Lines against x.
    Lines(LineChart),
    /// Contour panels side by side.
    Contours(Vec<ContourPanel>),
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
        register_font();
        let mut out = String::new();
        {
            let size = (SVG_WIDTH, self.height(SVG_WIDTH));
            let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
            self.draw(&root, 1.0)?;
            root.present().map_err(failed)?;
        }
        Ok(out)
    }

    /// The figure as PNG bytes, [`PNG_WIDTH`] px wide.
    pub fn png(&self) -> Result<Vec<u8>, FigureError> {
        register_font();
        let (w, h) = (PNG_WIDTH, self.height(PNG_WIDTH));
        let mut rgb = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw(&root, f64::from(PNG_WIDTH) / f64::from(SVG_WIDTH))?;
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

    fn height(&self, width: u32) -> u32 {
        (f64::from(width) * self.aspect).round() as u32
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

fn draw_lines<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, c: &LineChart, s: f64) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let xs = padded(c.series.iter().flat_map(|l| l.points.iter().map(|p| p.0)));
    let ys = padded(c.series.iter().flat_map(|l| l.points.iter().map(|p| p.1)).chain(c.reference_y));
    // Room above the data for the legend (upper left), a line of it per series, so that it hides nothing.
    let ys = ys.start..ys.end + (ys.end - ys.start) * 0.14 * c.series.len() as f64;
    let mut chart = ChartBuilder::on(root)
        .margin(px(12.0, s))
        .x_label_area_size(px(44.0, s))
        .y_label_area_size(px(64.0, s))
        .build_cartesian_2d(xs, ys)
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_desc(c.x_label.as_str())
        .y_desc(c.y_label.as_str())
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FAMILY, px(14.0, s)))
        .axis_desc_style((FAMILY, px(15.0, s)))
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(px(1.0, s)))
        .light_line_style(WHITE)
        .axis_style(BLACK.stroke_width(px(1.0, s)))
        .draw()
        .map_err(failed)?;
    if let Some(y) = c.reference_y {
        let (x0, x1) = (chart.x_range().start, chart.x_range().end);
        let grey = RGBColor(120, 120, 120).stroke_width(px(1.0, s));
        chart.draw_series(LineSeries::new([(x0, y), (x1, y)], grey)).map_err(failed)?;
    }
    for l in &c.series {
        draw_series(&mut chart, l, s)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font((FAMILY, px(14.0, s)))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.stroke_width(px(1.0, s)))
        .margin(px(8.0, s))
        .legend_area_size(px(34.0, s))
        .draw()
        .map_err(failed)
}

/// One series: its line, its markers and its legend entry.
fn draw_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    l: &Series,
    s: f64,
) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let colour = l.look.colour();
    let line = colour.stroke_width(px(2.0, s));
    let r = px(4.0, s) as i32;
    // The legend's sample is a short line with the marker in its middle.
    let w = 2 * px(12.0, s) as i32;
    let pts = l.points.clone();
    match l.look {
        Look::First => {
            chart.draw_series(pts.iter().map(|p| Circle::new(*p, r, colour.filled()))).map_err(failed)?;
            chart.draw_series(LineSeries::new(pts, line)).map_err(failed)?.label(l.name.as_str()).legend(
                move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (w, 0)], line)
                        + Circle::new((w / 2, 0), r, colour.filled())
                },
            );
        }
        Look::Points => {
            chart
                .draw_series(pts.iter().map(|p| Circle::new(*p, r, colour.filled())))
                .map_err(failed)?
                .label(l.name.as_str())
                .legend(move |(x, y)| Circle::new((x + w / 2, y), r, colour.filled()));
        }
        Look::Reference => {
            let thin = colour.stroke_width(px(1.5, s));
            chart
                .draw_series(LineSeries::new(pts, thin))
                .map_err(failed)?
                .label(l.name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + w, y)], thin));
        }
        Look::Second => {
            let box_style = colour.stroke_width(px(2.0, s));
            let square = move |p: (f64, f64)| EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], box_style);
            chart.draw_series(pts.iter().map(|p| square(*p))).map_err(failed)?;
            let (dash, gap) = (px(9.0, s), px(5.0, s));
            chart
                .draw_series(DashedLineSeries::new(pts, dash, gap, line))
                .map_err(failed)?
                .label(l.name.as_str())
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (w / 3, 0)], line)
                        + PathElement::new(vec![(2 * w / 3, 0), (w, 0)], line)
                        + Rectangle::new([(w / 2 - r, -r), (w / 2 + r, r)], box_style)
                });
        }
    }
    Ok(())
}

fn draw_contours<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, p: &ContourPanel, s: f64) -> Result<(), FigureError>
where
    DB::ErrorType: 'static,
{
    let (nx, ny) = (p.xs.len(), p.ys.len());
    if nx < 2 || ny < 2 || p.values.len() != nx * ny {
        return Err(FigureError(format!("a contour grid of {nx} x {ny} with {} values", p.values.len())));
    }
    let mut chart = ChartBuilder::on(root)
        .caption(p.title.as_str(), (FAMILY, px(15.0, s)))
        .margin(px(10.0, s))
        .x_label_area_size(px(42.0, s))
        .y_label_area_size(px(52.0, s))
        .build_cartesian_2d(p.xs[0]..p.xs[nx - 1], p.ys[0]..p.ys[ny - 1])
        .map_err(failed)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FAMILY, px(13.0, s)))
        .axis_desc_style((FAMILY, px(14.0, s)))
        .disable_mesh()
        .axis_style(BLACK.stroke_width(px(1.0, s)))
        .draw()
        .map_err(failed)?;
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

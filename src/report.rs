//! Reports: documents made to be sent, read on a screen and printed (docs/reports.md). A report is one
//! [`Document`] (headings, paragraphs, tables, figures) written two ways: a self-contained `report.html` with
//! its figures inline as SVG, printable on A4, and a `report.md` with its figures as PNG files beside it. The
//! content is built once, so the two can never say different things. Nothing here touches a file: the caller
//! writes what [`Document::html`] and [`Document::markdown`] return.

pub mod contour;
pub mod evaluate;
pub mod figure;
pub mod throws;

pub use figure::{Figure, FigureError};

/// One part of a document.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A section heading (level 2; the document's title is level 1).
    Heading(String),
    /// A paragraph of plain text.
    Para(String),
    /// A list of plain-text items.
    List(Vec<String>),
    /// A table: its head, its rows, and which columns are text (left-aligned; the others are numbers).
    Table {
        /// Column heads.
        head: Vec<String>,
        /// Rows of cells.
        rows: Vec<Vec<String>>,
        /// Left-aligned columns.
        text_columns: Vec<usize>,
    },
    /// The start of a new printed page (HTML); a rule in Markdown.
    PageBreak,
    /// A figure, its file name (without extension) and its caption.
    Figure {
        /// The file stem: `range` becomes `range.png` beside report.md.
        name: String,
        /// The caption under it.
        caption: String,
        /// What to draw.
        figure: Figure,
    },
    /// Figures side by side on the printed page, each half as wide (and drawn for that width, so that their
    /// text prints at the size of a full-width figure's); one after another in Markdown.
    Row(Vec<Block>),
}

impl Block {
    /// A figure block.
    pub fn figure(name: &str, caption: &str, figure: Figure) -> Block {
        Block::Figure { name: name.into(), caption: caption.into(), figure }
    }
}

/// A report: a title, when and by what it was made, and its blocks.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    /// The title.
    pub title: String,
    /// The line under the title: the date, the program and its version, the command.
    pub made: String,
    /// The body.
    pub blocks: Vec<Block>,
}

/// A file of a Markdown report: its name in the report's folder and its bytes.
pub type ReportFile = (String, Vec<u8>);

/// The page's style: A4 with 15 mm margins, figures and tables kept whole across page breaks.
const CSS: &str = "@page { size: A4; margin: 14mm 15mm; }
body { font-family: 'DejaVu Sans', Verdana, sans-serif; font-size: 9.5pt; line-height: 1.3; color: #111;
  max-width: 180mm; margin: 1em auto; padding: 0 4mm; }
h1 { font-size: 15pt; margin: 0 0 2mm 0; } h2 { font-size: 12pt; margin: 4mm 0 1.5mm 0; break-after: avoid; }
p { margin: 1.5mm 0; } ul { margin: 1.5mm 0; } p.made { color: #444; margin-top: 0; }
table { border-collapse: collapse; margin: 2mm 0 3mm 0; font-size: 8pt; break-inside: avoid; }
table.breaks { break-inside: auto; font-size: 7.5pt; } tr { break-inside: avoid; }
th, td { border: 1px solid #999; padding: 1px 4px; } th { background: #eee; }
td.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; } td.t { text-align: left; }
.long { overflow-wrap: anywhere; }
h1, h2, p, li, figcaption { overflow-wrap: anywhere; }
figure { margin: 2mm 0 3mm 0; max-width: 150mm; break-inside: avoid; }
figure svg { width: 100%; height: auto; display: block; }
figcaption { font-size: 8.5pt; color: #333; } code { font-size: 9pt; }
div.row { display: flex; gap: 5mm; break-inside: avoid; } div.row figure { flex: 1 1 0; min-width: 0; }
h1, h2 { break-inside: avoid; } h1.long { font-size: 12pt; }
div.page { break-before: page; }
";

impl Document {
    /// The page: self-contained HTML (no script, no external resource), figures inline as SVG.
    pub fn html(&self) -> Result<String, FigureError> {
        let mut t = format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta \
                charset=\"utf-8\">\n<title>{}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n<h1{}>{}</h1>\n<p \
                class=\"made\">{}</p>\n",
            escape(&self.title),
            // A title of long names (two of 200 characters) in a smaller size, to keep the pages' count.
            if self.title.chars().count() > 160 { " class=\"long\"" } else { "" },
            escape(&self.title),
            escape(&self.made)
        );
        for b in &self.blocks {
            t += &match b {
                Block::Heading(h) => format!("<h2>{}</h2>\n", escape(h)),
                Block::PageBreak => "<div class=\"page\"></div>\n".to_string(),
                Block::Para(p) => format!("<p>{}</p>\n", escape(p)),
                Block::List(items) => {
                    let li: String = items.iter().map(|i| format!("<li>{}</li>", escape(i))).collect();
                    format!("<ul>{li}</ul>\n")
                }
                Block::Table { head, rows, text_columns } => html_table(head, rows, text_columns),
                Block::Figure { caption, figure, .. } => html_figure(caption, figure, figure::SVG_WIDTH)?,
                Block::Row(items) => {
                    let figures: Result<String, FigureError> = items
                        .iter()
                        .map(|b| match b {
                            Block::Figure { caption, figure, .. } => html_figure(caption, figure, figure::SVG_HALF),
                            _ => Ok(String::new()),
                        })
                        .collect();
                    format!("<div class=\"row\">\n{}</div>\n", figures?)
                }
            };
        }
        Ok(t + "</body>\n</html>\n")
    }

    /// `report.md` and its figures as PNG files, in the order they appear.
    /// Every text is escaped ([`md_escape`]): a name or a note is text, never a link, an image or HTML.
    pub fn markdown(&self) -> Result<Vec<ReportFile>, FigureError> {
        let mut t = format!("# {}\n\n{}\n\n", md_escape(&self.title), md_escape(&self.made));
        let mut files = Vec::new();
        for b in self.flat() {
            t += &match b {
                Block::Heading(h) => format!("## {}\n\n", md_escape(h)),
                Block::PageBreak => "---\n\n".to_string(),
                Block::Para(p) => format!("{}\n\n", md_escape(p)),
                Block::List(items) => items.iter().map(|i| format!("- {}\n", md_escape(i))).collect::<String>() + "\n",
                Block::Table { head, rows, text_columns } => md_table(head, rows, text_columns),
                Block::Figure { name, caption, figure } => {
                    let file = format!("{name}.png");
                    files.push((file.clone(), figure.png()?));
                    let caption = md_escape(caption);
                    format!("![{caption}]({file})\n\n*{caption}*\n\n")
                }
                Block::Row(_) => String::new(),
            };
        }
        files.insert(0, ("report.md".to_string(), t.into_bytes()));
        Ok(files)
    }

    /// The names of the files [`Document::markdown`] writes, known before any is drawn (to check the folder).
    pub(crate) fn markdown_names(&self) -> Vec<String> {
        let figures = self.flat().filter_map(|b| match b {
            Block::Figure { name, .. } => Some(format!("{name}.png")),
            _ => None,
        });
        std::iter::once("report.md".to_string()).chain(figures).collect()
    }

    /// The blocks in order with each row's figures in its place (Markdown has no rows).
    fn flat(&self) -> impl Iterator<Item = &Block> {
        self.blocks.iter().flat_map(|b| match b {
            Block::Row(items) => items.iter().collect::<Vec<_>>(),
            b => vec![b],
        })
    }
}

/// A figure as HTML: its SVG drawn `width` units wide, inline, and its caption.
fn html_figure(caption: &str, figure: &Figure, width: u32) -> Result<String, FigureError> {
    let svg = figure.svg_width(width)?;
    let svg = svg.trim_start_matches(|c| c != '<');
    Ok(format!("<figure>\n{svg}\n<figcaption>{}</figcaption>\n</figure>\n", escape(caption)))
}

fn html_table(head: &[String], rows: &[Vec<String>], text_columns: &[usize]) -> String {
    let th: String = head.iter().map(|h| format!("<th{}>{}</th>", long(h), escape(h))).collect();
    // A long table may run on to the next page (its head repeated there), a row never split; a short one
    // is kept whole.
    let class = if rows.len() > 8 { " class=\"breaks\"" } else { "" };
    let mut t = format!("<table{class}>\n<thead><tr>{th}</tr></thead>\n<tbody>\n");
    for r in rows {
        let cells: String = r
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let align = if text_columns.contains(&k) { "t" } else { "n" };
                let class = if long(c).is_empty() { align.to_string() } else { format!("{align} long") };
                format!("<td class=\"{class}\">{}</td>", escape(c))
            })
            .collect();
        t += &format!("<tr>{cells}</tr>\n");
    }
    t + "</tbody>\n</table>\n"
}

/// The class of a cell with a word too long for a column (a SHA-256, a name of 200 characters without a
/// space): it may break anywhere. Other cells keep their words whole, so that a column of short words is
/// never squeezed into broken ones.
fn long(cell: &str) -> &'static str {
    if cell.split_whitespace().any(|w| w.chars().count() > 24) { " class=\"long\"" } else { "" }
}

fn md_table(head: &[String], rows: &[Vec<String>], text_columns: &[usize]) -> String {
    let cell = |c: &String| md_escape(c);
    let line = |cells: &[String]| format!("| {} |\n", cells.iter().map(cell).collect::<Vec<_>>().join(" | "));
    let rule: String = (0..head.len()).map(|k| if text_columns.contains(&k) { "---|" } else { "---:|" }).collect();
    let mut t = line(head) + "|" + &rule + "\n";
    for r in rows {
        t += &line(r);
    }
    t + "\n"
}

/// Text made plain inside Markdown: every character Markdown (CommonMark with GitHub's extensions) would
/// read as markup is escaped with a backslash (emphasis, code, links and images, HTML and entities, table
/// cells, strikethrough, headings and block quotes), an underscore inside a word excepted (it is never
/// emphasis there); bare web addresses and e-mail addresses, which GitHub would make links, are broken
/// with an escape (`https\://`, `www\.`, `\@`), and a line that would start a list is escaped too. The
/// text reads the same once rendered.
pub fn md_escape(s: &str) -> String {
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len() + 8);
    for (k, &c) in chars.iter().enumerate() {
        let word = |i: Option<usize>| i.and_then(|i| chars.get(i)).is_some_and(|c| c.is_alphanumeric());
        let escape = match c {
            '\\' | '`' | '*' | '[' | ']' | '<' | '>' | '!' | '&' | '|' | '~' | '#' | '@' => true,
            '_' => !(word(k.checked_sub(1)) && word(Some(k + 1))),
            ':' => chars.get(k + 1..k + 3) == Some(&['/', '/']),
            // A list or a heading underline at the start: `- x`, `+ x`, `= x`, `1. x`, `1) x`.
            '-' | '+' | '=' => k == 0,
            '.' | ')' => {
                let www = c == '.' && k >= 3 && chars[k - 3..k].iter().collect::<String>().eq_ignore_ascii_case("www");
                www || (k > 0 && chars[..k].iter().all(char::is_ascii_digit))
            }
            _ => false,
        };
        if escape {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// A CSV cell a spreadsheet will not run as a formula (OWASP's advice on CSV injection): a cell starting
/// with `=`, `+`, `-` or `@` (or a tab or carriage return, which some strip first) gets a `'` in front,
/// unless it is a number (`-3.25`, `+1e3`: numbers stay numbers).
pub fn csv_inert(cell: &str) -> std::borrow::Cow<'_, str> {
    let number = cell.parse::<f64>().is_ok() && cell.chars().nth(1).is_some_and(|c| c.is_ascii_digit() || c == '.');
    match cell.chars().next() {
        Some('=' | '+' | '-' | '@' | '\t' | '\r') if !number => format!("'{cell}").into(),
        _ => cell.into(),
    }
}

/// Text made safe inside HTML.
pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A moment as `YYYY-MM-DD HH:MM UTC`, from seconds since 1970 (the civil calendar of the proleptic
/// Gregorian kind, by Howard Hinnant's days-to-civil algorithm).
pub fn utc(seconds: i64) -> String {
    let ((year, month, day), secs) = civil(seconds);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02} UTC", secs / 3600, secs % 3600 / 60)
}

/// A moment as RFC 3339 in UTC, to the second (`2026-12-23T18:22:05Z`), from seconds since 1970.
pub(crate) fn rfc3339(seconds: i64) -> String {
    let ((year, month, day), secs) = civil(seconds);
    format!("{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z", secs / 3600, secs % 3600 / 60, secs % 60)
}

/// The date (year, month, day) and the seconds into that day of a moment in seconds since 1970.
fn civil(seconds: i64) -> ((i64, i64, i64), i64) {
    let (days, secs) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    ((year, month, day), secs)
}

/// Days since 1970-01-01 of a `YYYY-MM-DD` date (the inverse of [`utc`]'s calendar), `None` if it is not one.
pub fn days(date: &str) -> Option<i64> {
    let mut parts = date.trim().splitn(3, '-').map(|p| p.parse::<i64>().ok());
    let (y, m, d) = (parts.next()??, parts.next()??, parts.next()??);
    if !(1..=12).contains(&m) || !(1..=31).contains(&d) {
        return None;
    }
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y.rem_euclid(400);
    let mp = if m > 2 { m - 3 } else { m + 9 };
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    Some(era * 146_097 + doe - 719_468)
}

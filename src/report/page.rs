//! Report pages rendered to Markdown and to self-contained HTML.

use std::fmt::Write as _;
use std::path::{Component, Path, PathBuf};

use super::{write_atomic, ReportError};

/// One element of a [`Page`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Block {
    /// Section heading; level 1–6 (clamped).
    Heading(u8, String),
    /// Paragraph of plain text.
    Paragraph(String),
    /// Table with a header row; short rows are padded with empty cells.
    Table {
        /// Column headers.
        headers: Vec<String>,
        /// Body rows.
        rows: Vec<Vec<String>>,
    },
    /// A figure saved with [`super::save_figure`] in the page's folder:
    /// `stem.png` / `stem.svg`.
    Figure {
        /// File stem relative to the page folder.
        stem: String,
        /// Caption under the figure.
        caption: String,
    },
    /// Preformatted text (configs, command lines, logs).
    Code(String),
}

/// A report page: a title and a sequence of [`Block`]s.
///
/// Built with chained calls:
/// `Page::new("Optimizer report").heading(2, "Result").table(h, rows).figure("map", "Objective map")`.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Page {
    /// Page title (`<h1>` / `# title`).
    pub title: String,
    /// Content in order.
    pub blocks: Vec<Block>,
}

impl Page {
    /// An empty page.
    pub fn new(title: impl Into<String>) -> Page {
        Page { title: title.into(), blocks: Vec::new() }
    }

    /// Append any block.
    pub fn push(&mut self, b: Block) -> &mut Page {
        self.blocks.push(b);
        self
    }

    /// Append a heading (level 1–6).
    pub fn heading(mut self, level: u8, text: impl Into<String>) -> Page {
        self.blocks.push(Block::Heading(level.clamp(1, 6), text.into()));
        self
    }

    /// Append a paragraph.
    pub fn paragraph(mut self, text: impl Into<String>) -> Page {
        self.blocks.push(Block::Paragraph(text.into()));
        self
    }

    /// Append a table.
    pub fn table(mut self, headers: Vec<String>, rows: Vec<Vec<String>>) -> Page {
        self.blocks.push(Block::Table { headers, rows });
        self
    }

    /// Append a figure referring to `stem_name.png` / `stem_name.svg` in the page folder.
    pub fn figure(mut self, stem_name: &str, caption: &str) -> Page {
        self.blocks.push(Block::Figure { stem: stem_name.to_string(), caption: caption.to_string() });
        self
    }

    /// Append the "Assumed values" section when `items` is not empty (issue 26 item 1):
    /// the physical quantities the config leaves out, each `key = value (how it was
    /// derived)` as [`crate::config::Config::assumed`] gives them.
    pub fn assumed(self, items: &[String]) -> Page {
        if items.is_empty() {
            return self;
        }
        let rows = items
            .iter()
            .map(|a| match a.split_once(" = ") {
                Some((k, v)) => vec![k.to_string(), v.to_string()],
                None => vec![String::new(), a.clone()],
            })
            .collect();
        self.heading(2, "Assumed values")
            .paragraph("The config does not give these physical quantities; gearopt derived them from this pair's own geometry. Give them in the config to replace the assumption.")
            .table(vec!["config key".into(), "value used (how it was derived)".into()], rows)
    }

    /// Append a preformatted code block.
    pub fn code(mut self, text: impl Into<String>) -> Page {
        self.blocks.push(Block::Code(text.into()));
        self
    }

    /// Render as GitHub-flavoured Markdown (figures as `![caption](stem.png)`).
    pub fn to_markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# {}\n", md_inline(&self.title));
        for b in &self.blocks {
            match b {
                Block::Heading(l, t) => {
                    let _ = writeln!(s, "{} {}\n", "#".repeat((*l).clamp(1, 6) as usize), md_inline(t));
                }
                Block::Paragraph(t) => {
                    let _ = writeln!(s, "{}\n", t.trim_end());
                }
                Block::Table { headers, rows } => {
                    let n = table_cols(headers, rows);
                    if n == 0 {
                        continue;
                    }
                    let row = |cells: &[String]| {
                        let mut r = String::from("|");
                        for i in 0..n {
                            let c = cells.get(i).map(|c| md_cell(c)).unwrap_or_default();
                            let _ = write!(r, " {c} |");
                        }
                        r
                    };
                    let _ = writeln!(s, "{}", row(headers));
                    let _ = writeln!(s, "|{}", " --- |".repeat(n));
                    for r in rows {
                        let _ = writeln!(s, "{}", row(r));
                    }
                    s.push('\n');
                }
                Block::Figure { stem, caption } => {
                    let _ = writeln!(s, "![{}]({}.png)\n", md_inline(caption), stem);
                    let _ = writeln!(s, "*{}* ([SVG]({}.svg))\n", md_inline(caption), stem);
                }
                Block::Code(t) => {
                    let mut fence = String::from("```");
                    while t.contains(&fence) {
                        fence.push('`');
                    }
                    let _ = writeln!(s, "{fence}\n{}\n{fence}\n", t.trim_end_matches('\n'));
                }
            }
        }
        s
    }

    /// Render as one self-contained HTML document.
    ///
    /// Figures are inlined from `dir/stem.svg` (XML declaration stripped);
    /// if only `stem.png` exists it is embedded as a base64 data URI. The page
    /// therefore needs no other file. Errors if a figure file is missing or
    /// the stem escapes `dir`.
    pub fn to_html(&self, dir: &Path) -> Result<String, ReportError> {
        let mut s = String::new();
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n<main>\n<h1>{}</h1>\n",
            esc(&self.title),
            esc(&self.title)
        );
        for b in &self.blocks {
            match b {
                Block::Heading(l, t) => {
                    let l = (*l).clamp(1, 6);
                    let _ = writeln!(s, "<h{l}>{}</h{l}>", esc(t));
                }
                Block::Paragraph(t) => {
                    for para in t.split("\n\n").filter(|p| !p.trim().is_empty()) {
                        let _ = writeln!(s, "<p>{}</p>", esc(para.trim()));
                    }
                }
                Block::Table { headers, rows } => {
                    let n = table_cols(headers, rows);
                    if n == 0 {
                        continue;
                    }
                    s.push_str("<div class=\"table\"><table>\n<thead><tr>");
                    for i in 0..n {
                        let _ = write!(s, "<th>{}</th>", esc(headers.get(i).map(String::as_str).unwrap_or("")));
                    }
                    s.push_str("</tr></thead>\n<tbody>\n");
                    for r in rows {
                        s.push_str("<tr>");
                        for i in 0..n {
                            let _ = write!(s, "<td>{}</td>", esc(r.get(i).map(String::as_str).unwrap_or("")));
                        }
                        s.push_str("</tr>\n");
                    }
                    s.push_str("</tbody>\n</table></div>\n");
                }
                Block::Figure { stem, caption } => {
                    let body = inline_figure(dir, stem, caption)?;
                    let _ = writeln!(s, "<figure>\n{body}\n<figcaption>{}</figcaption>\n</figure>", esc(caption));
                }
                Block::Code(t) => {
                    let _ = writeln!(s, "<pre><code>{}</code></pre>", esc(t.trim_end_matches('\n')));
                }
            }
        }
        s.push_str("</main>\n</body>\n</html>\n");
        Ok(s)
    }

    /// Write `dir/index.md` and `dir/index.html` atomically; returns both paths.
    pub fn save(&self, dir: &Path) -> Result<(PathBuf, PathBuf), ReportError> {
        let md = dir.join("index.md");
        let html = dir.join("index.html");
        let h = self.to_html(dir)?;
        write_atomic(&md, self.to_markdown().as_bytes())?;
        write_atomic(&html, h.as_bytes())?;
        Ok((md, html))
    }
}

const CSS: &str = "body{margin:0;background:#f6f7f9;color:#222;font:15px/1.5 'DejaVu Sans',system-ui,sans-serif}\n\
main{max-width:1000px;margin:0 auto;padding:24px 32px;background:#fff;min-height:100vh}\n\
h1{font-size:1.8em;border-bottom:2px solid #1f77b4;padding-bottom:.2em}\n\
h2{font-size:1.4em;margin-top:1.6em}h3{font-size:1.15em}\n\
.table{overflow-x:auto}table{border-collapse:collapse;margin:1em 0;font-size:.92em}\n\
th,td{border:1px solid #ccc;padding:4px 10px;text-align:left}th{background:#eef2f7}\n\
tbody tr:nth-child(even){background:#fafafa}\n\
figure{margin:1.5em 0;text-align:center}figure svg,figure img{max-width:100%;height:auto}\n\
figcaption{color:#555;font-size:.92em;margin-top:.4em}\n\
pre{background:#f3f3f3;border:1px solid #ddd;padding:10px;overflow-x:auto;font-size:.88em}\n";

fn table_cols(headers: &[String], rows: &[Vec<String>]) -> usize {
    rows.iter().map(Vec::len).chain(std::iter::once(headers.len())).max().unwrap_or(0)
}

/// Escape text for HTML element content and attribute values.
fn esc(t: &str) -> String {
    let mut o = String::with_capacity(t.len());
    for c in t.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

/// Single-line Markdown text (newlines folded).
fn md_inline(t: &str) -> String {
    t.replace(['\r', '\n'], " ")
}

/// Markdown table cell: pipes escaped, newlines as `<br>`.
fn md_cell(t: &str) -> String {
    t.replace('|', "\\|").replace("\r\n", "<br>").replace('\n', "<br>")
}

/// The SVG (or PNG data URI) for a figure stem in `dir`.
fn inline_figure(dir: &Path, stem: &str, caption: &str) -> Result<String, ReportError> {
    let rel = Path::new(stem);
    let bad = stem.is_empty() || rel.components().any(|c| !matches!(c, Component::Normal(_)));
    if bad {
        return Err(ReportError::InvalidInput {
            path: dir.join(stem),
            message: "figure stem must be a relative path inside the report folder".into(),
        });
    }
    let svg = dir.join(format!("{stem}.svg"));
    match std::fs::read_to_string(&svg) {
        Ok(text) => return Ok(strip_xml_prolog(&text).to_string()),
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(ReportError::Io { path: svg, source: e });
        }
        Err(_) => {}
    }
    let png = dir.join(format!("{stem}.png"));
    let bytes = std::fs::read(&png).map_err(|source| ReportError::Io { path: png.clone(), source })?;
    Ok(format!("<img alt=\"{}\" src=\"data:image/png;base64,{}\">", esc(caption), base64(&bytes)))
}

/// Drop a leading BOM, `<?xml …?>` declaration and `<!DOCTYPE …>`.
fn strip_xml_prolog(t: &str) -> &str {
    let mut t = t.trim_start_matches('\u{feff}').trim_start();
    loop {
        if t.starts_with("<?xml") || t.starts_with("<!DOCTYPE") {
            match t.find('>') {
                Some(i) => t = t[i + 1..].trim_start(),
                None => return t,
            }
        } else {
            return t.trim_end();
        }
    }
}

fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut o = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for ch in bytes.chunks(3) {
        let b = [ch[0], *ch.get(1).unwrap_or(&0), *ch.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        o.push(A[(n >> 18) as usize & 63] as char);
        o.push(A[(n >> 12) as usize & 63] as char);
        o.push(if ch.len() > 1 { A[(n >> 6) as usize & 63] as char } else { '=' });
        o.push(if ch.len() > 2 { A[n as usize & 63] as char } else { '=' });
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers() {
        assert_eq!(base64(b"Man"), "TWFu");
        assert_eq!(base64(b"Ma"), "TWE=");
        assert_eq!(base64(b"M"), "TQ==");
        assert_eq!(esc("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
        assert_eq!(strip_xml_prolog("<?xml version=\"1.0\"?>\n<svg/>"), "<svg/>");
        assert_eq!(md_cell("a|b\nc"), "a\\|b<br>c");
    }
}

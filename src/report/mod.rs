//! Figure and page primitives every gearopt report is composed from.
//!
//! * Figures: [`LinePlot`] (series, labelled vertical markers, note, log axis),
//!   [`Grid`] (small multiples) and [`HeatMap`] (colour bar, labelled markers),
//!   wrapped in [`Figure`] and written by [`save_figure`] as `stem.svg` +
//!   `stem.png` (same drawing, white background).
//! * Pages: [`Page`] renders headings, paragraphs, tables, figures and code to
//!   Markdown and to a self-contained HTML file (SVGs inlined).
//! * Output safety: [`write_atomic`] and [`StagedDir`] make sure no
//!   half-written file or report folder is ever visible.
//!
//! Output is deterministic: the same input gives byte-identical SVG and PNG
//! files (no timestamps, fixed palette, embedded font). Non-finite values are
//! skipped, degenerate ranges widened, and empty inputs drawn as "no data",
//! so user data never causes a panic.

mod atomic;
mod draw;
mod figure;
mod guard;
mod heatmap;
mod page;
mod progress;
mod style;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

pub use atomic::{write_atomic, StagedDir};
pub use figure::{Grid, LinePlot, Series};
pub use guard::{
    before_first_staging, check_not_input, check_output_dir, protect_inputs, register_input, release_input, remove_staged, MARKER,
};
pub use heatmap::HeatMap;
pub use page::{Block, Page};
pub use progress::Progress;
pub use style::{palette_color, LineStyle, PALETTE};

/// Errors of the report module; every variant names the path involved.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Reading or writing a file or directory failed.
    #[error("I/O error on {}: {source}", path.display())]
    Io {
        /// File or directory concerned.
        path: PathBuf,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The output exists and replacing it was not requested.
    #[error("{} already exists (set force to replace it)", path.display())]
    AlreadyExists {
        /// The existing path.
        path: PathBuf,
    },
    /// The output would overwrite an input or something gearopt did not write.
    #[error("refusing to write {}: {message}", path.display())]
    OutputRefused {
        /// The output path asked for.
        path: PathBuf,
        /// Why it is refused.
        message: String,
    },
    /// Drawing a figure failed.
    #[error("failed to render {}: {message}", path.display())]
    Render {
        /// Output file being rendered.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The input cannot be drawn (e.g. a malformed heat map or bad size).
    #[error("invalid input for {}: {message}", path.display())]
    InvalidInput {
        /// Output (or referenced) file concerned.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// Any figure gearopt can save.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Figure {
    /// A single line chart.
    Line(LinePlot),
    /// Small multiples.
    Grid(Grid),
    /// A heat map.
    Heat(HeatMap),
}

impl From<LinePlot> for Figure {
    fn from(p: LinePlot) -> Figure {
        Figure::Line(p)
    }
}

impl From<Grid> for Figure {
    fn from(g: Grid) -> Figure {
        Figure::Grid(g)
    }
}

impl From<HeatMap> for Figure {
    fn from(h: HeatMap) -> Figure {
        Figure::Heat(h)
    }
}

/// Default figure size in pixels.
pub const DEFAULT_SIZE: (u32, u32) = (900, 600);

/// Smallest and largest accepted figure edge in pixels.
const SIZE_LIMITS: (u32, u32) = (120, 12_000);

static FONT_DATA: &[u8] = include_bytes!("DejaVuSans.ttf");
static FONT_INIT: OnceLock<Result<(), String>> = OnceLock::new();

/// Register the embedded DejaVu Sans font with plotters (once per process).
fn ensure_font() -> Result<(), String> {
    FONT_INIT
        .get_or_init(|| {
            plotters::style::register_font(draw::FONT, FontStyle::Normal, FONT_DATA)
                .map_err(|_| "embedded DejaVuSans.ttf could not be loaded".to_string())
        })
        .clone()
}

/// `stem` + `.ext` (keeps dots inside the stem, unlike `with_extension`).
fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_os_string();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

fn check(fig: &Figure, size: (u32, u32), path: &Path) -> Result<(), ReportError> {
    let (lo, hi) = SIZE_LIMITS;
    if size.0 < lo || size.1 < lo || size.0 > hi || size.1 > hi {
        return Err(ReportError::InvalidInput {
            path: path.to_path_buf(),
            message: format!("figure size {}x{} outside {lo}..={hi} px", size.0, size.1),
        });
    }
    if let Figure::Heat(h) = fig {
        h.validate(path)?;
    }
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String> {
    root.fill(&WHITE).map_err(draw::de)?;
    let (w, h) = root.dim_in_pixel();
    let outer = draw::PxRect::new(0, 0, w as i32, h as i32);
    match fig {
        Figure::Line(p) => figure::draw_line_plot(root, outer, p)?,
        Figure::Grid(g) => figure::draw_grid(root, outer, g)?,
        Figure::Heat(m) => heatmap::draw_heatmap(root, outer, m)?,
    }
    root.present().map_err(draw::de)
}

/// Render `fig` to an SVG document string.
pub fn render_svg(fig: &Figure, size: (u32, u32)) -> Result<String, ReportError> {
    let ctx = Path::new("<svg>");
    check(fig, size, ctx)?;
    ensure_font().map_err(|message| ReportError::Render { path: ctx.into(), message })?;
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        draw_figure(&root, fig).map_err(|message| ReportError::Render { path: ctx.into(), message })?;
    }
    Ok(buf)
}

/// Write `fig` as `stem.svg` and `stem.png` (both atomically) and return the
/// two paths, SVG first. The parent directory must exist.
pub fn save_figure(fig: &Figure, stem: &Path, size: (u32, u32)) -> Result<Vec<PathBuf>, ReportError> {
    let svg_path = with_ext(stem, "svg");
    let png_path = with_ext(stem, "png");
    check(fig, size, &svg_path)?;
    ensure_font().map_err(|message| ReportError::Render { path: svg_path.clone(), message })?;

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_figure(&root, fig).map_err(|message| ReportError::Render { path: svg_path.clone(), message })?;
    }
    write_atomic(&svg_path, svg.as_bytes())?;

    // The bitmap encoder writes the file itself; point it at a temporary
    // sibling (extension .png so the encoder picks PNG) and rename.
    let tmp = atomic::temp_sibling(&png_path, ".png")?;
    let drawn = {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        draw_figure(&root, fig)
    };
    if let Err(message) = drawn {
        let _ = std::fs::remove_file(&tmp);
        return Err(ReportError::Render { path: png_path, message });
    }
    if !tmp.exists() {
        return Err(ReportError::Render { path: png_path, message: "PNG encoder produced no file".into() });
    }
    atomic::finish_atomic(&tmp, &png_path)?;
    Ok(vec![svg_path, png_path])
}

/// [`save_figure`] at [`DEFAULT_SIZE`] (900 × 600), or at the size a [`Grid`] is laid out for.
pub fn save_figure_default(fig: &Figure, stem: &Path) -> Result<Vec<PathBuf>, ReportError> {
    let size = match fig {
        Figure::Grid(g) => g.size.unwrap_or(DEFAULT_SIZE),
        _ => DEFAULT_SIZE,
    };
    save_figure(fig, stem, size)
}

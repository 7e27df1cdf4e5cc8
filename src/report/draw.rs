//! Low-level drawing on a plotters root area in absolute pixel coordinates:
//! text, clipped/dashed polylines, markers, axes frames and legends.
//!
//! gearopt draws its own axes (rather than plotters' mesh) so linear, log and
//! colour-bar axes share one tick/label implementation and the label areas can
//! be sized from the real tick-label widths.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::style::{ticks, Axis, LineStyle};

pub(crate) type DResult<T> = Result<T, String>;

pub(crate) fn de<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Font family name the embedded DejaVu Sans is registered under.
pub(crate) const FONT: &str = "sans-serif";

pub(crate) const BLACK_TEXT: RGBColor = RGBColor(0x22, 0x22, 0x22);
pub(crate) const GREY_TEXT: RGBColor = RGBColor(0x55, 0x55, 0x55);
pub(crate) const GRID: RGBColor = RGBColor(0xe3, 0xe3, 0xe3);
pub(crate) const FRAME: RGBColor = RGBColor(0x44, 0x44, 0x44);

/// Axis-aligned pixel rectangle, `x0 <= x1`, `y0 <= y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PxRect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl PxRect {
    pub fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> PxRect {
        PxRect { x0: x0.min(x1), y0: y0.min(y1), x1: x0.max(x1), y1: y0.max(y1) }
    }
    pub fn w(&self) -> i32 {
        self.x1 - self.x0
    }
    pub fn h(&self) -> i32 {
        self.y1 - self.y0
    }
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= self.x0 as f64 && x <= self.x1 as f64 && y >= self.y0 as f64 && y <= self.y1 as f64
    }
}

/// Font sizes for one panel, scaled to its pixel size.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fonts {
    pub title: f64,
    pub label: f64,
    pub tick: f64,
    pub legend: f64,
    pub note: f64,
}

impl Fonts {
    pub fn for_size(w: i32, h: i32) -> Fonts {
        let s = (w.min(h * 3 / 2) as f64 / 900.0 * 16.0).clamp(13.0, 16.0);
        Fonts { title: s + 4.0, label: s + 1.0, tick: s - 1.0, legend: s - 1.5, note: s - 2.5 }
    }
}

fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT), size.max(1.0), FontStyle::Normal)
}

/// Width and height of `text` in pixels.
pub(crate) fn text_size<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, text: &str, size: f64) -> DResult<(i32, i32)> {
    if text.is_empty() {
        return Ok((0, 0));
    }
    let style = TextStyle::from(font(size));
    let (w, h) = root.estimate_text_size(text, &style).map_err(de)?;
    Ok((w as i32, h.max(size as u32 * 3 / 4) as i32))
}

/// Draw `text` anchored at `pos`.
// A drawing primitive: position, size, colour, anchor and rotation read best spelled out at each call.
#[allow(clippy::too_many_arguments)]
pub(crate) fn text<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &str,
    pos: (i32, i32),
    size: f64,
    color: &RGBColor,
    h: HPos,
    v: VPos,
    rotate: bool,
) -> DResult<()> {
    if s.is_empty() {
        return Ok(());
    }
    let mut f = font(size);
    if rotate {
        f = f.transform(FontTransform::Rotate270);
    }
    let style = f.color(color).pos(Pos::new(h, v));
    root.draw_text(s, &style, pos).map_err(de)
}

/// Fill a rectangle.
pub(crate) fn fill_rect<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, r: PxRect, c: RGBAColor) -> DResult<()> {
    root.draw(&Rectangle::new([(r.x0, r.y0), (r.x1, r.y1)], c.filled())).map_err(de)
}

/// Outline a rectangle.
pub(crate) fn stroke_rect<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, r: PxRect, c: RGBColor, width: u32) -> DResult<()> {
    root.draw(&Rectangle::new([(r.x0, r.y0), (r.x1, r.y1)], c.stroke_width(width))).map_err(de)
}

/// Straight line segment.
pub(crate) fn line<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    c: RGBColor,
    width: u32,
) -> DResult<()> {
    root.draw(&PathElement::new(vec![a, b], c.stroke_width(width))).map_err(de)
}

/// Clip segment p–q to `r` (Liang–Barsky). Returns the visible part.
fn clip(p: (f64, f64), q: (f64, f64), r: &PxRect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let checks = [(-dx, p.0 - r.x0 as f64), (dx, r.x1 as f64 - p.0), (-dy, p.1 - r.y0 as f64), (dy, r.y1 as f64 - p.1)];
    for (pp, qq) in checks {
        if pp == 0.0 {
            if qq < 0.0 {
                return None;
            }
        } else {
            let t = qq / pp;
            if pp < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some(((p.0 + t0 * dx, p.1 + t0 * dy), (p.0 + t1 * dx, p.1 + t1 * dy)))
}

/// Split pixel-space points (NaN = gap) into visible polylines clipped to `r`.
pub(crate) fn clip_polyline(pts: &[(f64, f64)], r: &PxRect) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let ok = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    for w in pts.windows(2) {
        let (p, q) = (w[0], w[1]);
        if !ok(&p) || !ok(&q) {
            if cur.len() > 1 {
                out.push(std::mem::take(&mut cur));
            }
            cur.clear();
            continue;
        }
        match clip(p, q, r) {
            Some((a, b)) => {
                let continues = cur.last().is_some_and(|l| (l.0 - a.0).abs() < 1e-6 && (l.1 - a.1).abs() < 1e-6);
                if !continues {
                    if cur.len() > 1 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(a);
                }
                cur.push(b);
            }
            None => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// Reduce a dense polyline to at most four points per pixel column
/// (first, min, max, last) and round to integer pixels. Shape-preserving.
pub(crate) fn decimate(pl: &[(f64, f64)]) -> Vec<(i32, i32)> {
    let mut out: Vec<(i32, i32)> = Vec::with_capacity(pl.len().min(4096));
    let mut i = 0;
    while i < pl.len() {
        let col = pl[i].0.round();
        let mut j = i;
        while j + 1 < pl.len() && pl[j + 1].0.round() == col {
            j += 1;
        }
        let group = &pl[i..=j];
        let (mut imin, mut imax) = (0, 0);
        for (k, p) in group.iter().enumerate() {
            if p.1 < group[imin].1 {
                imin = k;
            }
            if p.1 > group[imax].1 {
                imax = k;
            }
        }
        let mut idx = vec![0, imin, imax, group.len() - 1];
        idx.sort_unstable();
        idx.dedup();
        for k in idx {
            let p = (group[k].0.round() as i32, group[k].1.round() as i32);
            if out.last() != Some(&p) {
                out.push(p);
            }
        }
        i = j + 1;
    }
    out
}

/// Cut a polyline into the "on" pieces of a dash `pattern` (lengths in px).
pub(crate) fn dash(pl: &[(i32, i32)], pattern: &[f64]) -> Vec<Vec<(i32, i32)>> {
    if pattern.is_empty() || pattern.iter().sum::<f64>() <= 0.0 {
        return vec![pl.to_vec()];
    }
    let mut out = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let (mut k, mut left) = (0usize, pattern[0]);
    let mut on = true;
    let to_i = |v: &Vec<(f64, f64)>| v.iter().map(|p| (p.0.round() as i32, p.1.round() as i32)).collect::<Vec<_>>();
    for w in pl.windows(2) {
        let (mut a, b) = ((w[0].0 as f64, w[0].1 as f64), (w[1].0 as f64, w[1].1 as f64));
        if on && cur.is_empty() {
            cur.push(a);
        }
        let mut seg = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        while seg > 0.0 {
            if seg <= left {
                left -= seg;
                if on {
                    cur.push(b);
                }
                seg = 0.0;
            } else {
                let t = left / seg;
                let m = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
                if on {
                    cur.push(m);
                    out.push(to_i(&cur));
                    cur.clear();
                } else {
                    cur.push(m);
                }
                on = !on;
                seg -= left;
                a = m;
                k = (k + 1) % pattern.len();
                left = pattern[k];
            }
        }
    }
    if on && cur.len() > 1 {
        out.push(to_i(&cur));
    }
    out.retain(|p| p.len() > 1);
    out
}

/// Stroke a pixel polyline with a line style.
pub(crate) fn stroke<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pl: &[(i32, i32)],
    style: LineStyle,
    color: RGBColor,
    width: u32,
) -> DResult<()> {
    if style == LineStyle::NoLine || pl.len() < 2 {
        return Ok(());
    }
    let scale: Vec<f64> = style.pattern().iter().map(|p| p * width.max(1) as f64 * 1.5).collect();
    for run in split_sharp(pl) {
        for piece in dash(run, &scale) {
            root.draw(&PathElement::new(piece, color.stroke_width(width))).map_err(de)?;
        }
    }
    Ok(())
}

/// The runs of a polyline between its sharp vertices (a turn of more than 120°), each
/// vertex in both runs: plotters' bitmap backend joins thick segments with unlimited
/// miters, so a near-reversal (a p-p spike, a decimated pixel column) would draw a spike
/// far outside the plot area.
fn split_sharp(pl: &[(i32, i32)]) -> Vec<&[(i32, i32)]> {
    let mut runs = Vec::new();
    let mut start = 0;
    for i in 1..pl.len().saturating_sub(1) {
        let (a, b, c) = (pl[i - 1], pl[i], pl[i + 1]);
        let (u, v) = (((b.0 - a.0) as f64, (b.1 - a.1) as f64), ((c.0 - b.0) as f64, (c.1 - b.1) as f64));
        let dot = u.0 * v.0 + u.1 * v.1;
        let norm = (u.0.hypot(u.1) * v.0.hypot(v.1)).max(f64::MIN_POSITIVE);
        if dot / norm < -0.5 {
            runs.push(&pl[start..=i]);
            start = i;
        }
    }
    runs.push(&pl[start..]);
    runs
}

/// Draw marker shape `shape % 4` (circle, square, triangle, diamond) at `p`.
pub(crate) fn marker<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: (i32, i32),
    shape: usize,
    r: i32,
    color: RGBColor,
) -> DResult<()> {
    let (x, y) = p;
    let st = color.filled();
    match shape % 4 {
        0 => root.draw(&Circle::new(p, r, st)),
        1 => root.draw(&Rectangle::new([(x - r + 1, y - r + 1), (x + r - 1, y + r - 1)], st)),
        2 => root.draw(&Polygon::new(vec![(x, y - r - 1), (x + r + 1, y + r), (x - r - 1, y + r)], st)),
        _ => root.draw(&Polygon::new(vec![(x, y - r - 1), (x + r + 1, y), (x, y + r + 1), (x - r - 1, y)], st)),
    }
    .map_err(de)
}

/// Pixel position of a data value on the horizontal axis of `plot`.
pub(crate) fn px(axis: &Axis, plot: &PxRect, v: f64) -> f64 {
    plot.x0 as f64 + axis.frac(v) * plot.w() as f64
}

/// Pixel position of a data value on the vertical axis of `plot`.
pub(crate) fn py(axis: &Axis, plot: &PxRect, v: f64) -> f64 {
    plot.y1 as f64 - axis.frac(v) * plot.h() as f64
}

/// Space the axes of a panel need around the plot rectangle.
pub(crate) struct AxesLayout {
    pub plot: PxRect,
    pub xticks: Vec<(f64, String)>,
    pub yticks: Vec<(f64, String)>,
}

/// What the axes of a panel show: the title, the two axis labels and the two axes.
pub(crate) struct AxesSpec<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub xa: &'a Axis,
    pub ya: &'a Axis,
}

/// Lay out a panel: title on top, x label + ticks below, y label + ticks left.
/// `outer` is the whole panel; `bottom_extra` reserves room below (notes);
/// `right_extra` reserves room on the right (colour bar).
pub(crate) fn layout_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    outer: PxRect,
    fonts: &Fonts,
    axes: &AxesSpec<'_>,
    bottom_extra: i32,
    right_extra: i32,
) -> DResult<AxesLayout> {
    let AxesSpec { title, x_label, y_label, xa, ya } = *axes;
    let pad = 8;
    let (_, th) = text_size(root, if title.is_empty() { "" } else { "Ag" }, fonts.title)?;
    let (_, tickh) = text_size(root, "0", fonts.tick)?;
    let (_, labh) = text_size(root, "Ag", fonts.label)?;
    let top = outer.y0 + pad + if title.is_empty() { 4 } else { th + pad };
    let bottom = outer.y1 - pad - bottom_extra - tickh - 8 - if x_label.is_empty() { 0 } else { labh + 6 };
    let yticks_max = (((bottom - top) / (tickh * 3).max(1)) as usize).clamp(2, 8);
    let yticks = ticks(ya, yticks_max);
    let mut tw = 0;
    for (_, l) in &yticks {
        tw = tw.max(text_size(root, l, fonts.tick)?.0);
    }
    let left = outer.x0 + pad + if y_label.is_empty() { 0 } else { labh + 8 } + tw + 8;
    // Leave room for the last x tick label to overhang.
    let right = outer.x1 - pad - right_extra - 12;
    let plot = PxRect::new(left, top, right.max(left + 10), bottom.max(top + 10));
    // Choose x tick count so labels do not collide.
    let mut n = ((plot.w() / 70).max(2) as usize).min(10);
    let xticks = loop {
        let t = ticks(xa, n);
        let mut widest = 0;
        for (_, l) in &t {
            widest = widest.max(text_size(root, l, fonts.tick)?.0);
        }
        if n <= 2 || (t.len() as i32) * (widest + 14) <= plot.w() {
            break t;
        }
        n -= 1;
    };
    Ok(AxesLayout { plot, xticks, yticks })
}

/// Draw grid lines, frame, ticks, tick labels, axis labels and the title.
pub(crate) fn draw_axes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    outer: PxRect,
    lay: &AxesLayout,
    fonts: &Fonts,
    axes: &AxesSpec<'_>,
    grid: bool,
) -> DResult<()> {
    let AxesSpec { title, x_label, y_label, xa, ya } = *axes;
    let p = lay.plot;
    if grid {
        for (v, _) in &lay.xticks {
            let x = px(xa, &p, *v).round() as i32;
            if x > p.x0 && x < p.x1 {
                line(root, (x, p.y0), (x, p.y1), GRID, 1)?;
            }
        }
        for (v, _) in &lay.yticks {
            let y = py(ya, &p, *v).round() as i32;
            if y > p.y0 && y < p.y1 {
                line(root, (p.x0, y), (p.x1, y), GRID, 1)?;
            }
        }
    }
    stroke_rect(root, p, FRAME, 1)?;
    for (v, l) in &lay.xticks {
        let x = px(xa, &p, *v).round() as i32;
        line(root, (x, p.y1), (x, p.y1 + 5), FRAME, 1)?;
        text(root, l, (x, p.y1 + 8), fonts.tick, &BLACK_TEXT, HPos::Center, VPos::Top, false)?;
    }
    for (v, l) in &lay.yticks {
        let y = py(ya, &p, *v).round() as i32;
        line(root, (p.x0 - 5, y), (p.x0, y), FRAME, 1)?;
        text(root, l, (p.x0 - 8, y), fonts.tick, &BLACK_TEXT, HPos::Right, VPos::Center, false)?;
    }
    let (_, tickh) = text_size(root, "0", fonts.tick)?;
    if !x_label.is_empty() {
        let y = p.y1 + 8 + tickh + 6;
        text(root, x_label, ((p.x0 + p.x1) / 2, y), fonts.label, &BLACK_TEXT, HPos::Center, VPos::Top, false)?;
    }
    if !y_label.is_empty() {
        let (_, labh) = text_size(root, "Ag", fonts.label)?;
        let x = outer.x0 + 8 + labh / 2;
        text(root, y_label, (x, (p.y0 + p.y1) / 2), fonts.label, &BLACK_TEXT, HPos::Center, VPos::Center, true)?;
    }
    if !title.is_empty() {
        text(root, title, ((p.x0 + p.x1) / 2, outer.y0 + 8), fonts.title, &BLACK_TEXT, HPos::Center, VPos::Top, false)?;
    }
    Ok(())
}

/// Multi-line small grey note at the bottom-left of `outer`; returns nothing.
pub(crate) fn draw_note<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, outer: PxRect, x: i32, note: &str, size: f64) -> DResult<()> {
    let lines: Vec<&str> = note.lines().collect();
    let (_, h) = text_size(root, "Ag", size)?;
    let mut y = outer.y1 - 6 - (lines.len() as i32) * (h + 2);
    for l in lines {
        text(root, l, (x, y), size, &GREY_TEXT, HPos::Left, VPos::Top, false)?;
        y += h + 2;
    }
    Ok(())
}

/// Height a note needs.
pub(crate) fn note_height<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, note: Option<&str>, size: f64) -> DResult<i32> {
    match note {
        Some(n) if !n.trim().is_empty() => {
            let (_, h) = text_size(root, "Ag", size)?;
            Ok(n.lines().count() as i32 * (h + 2) + 8)
        }
        _ => Ok(0),
    }
}

/// One legend row.
pub(crate) struct LegendEntry {
    pub label: String,
    pub color: RGBColor,
    pub style: LineStyle,
    pub marker: Option<usize>,
}

/// Width and height (px) of the legend box of `entries` at font `size`.
pub(crate) fn legend_size<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, entries: &[LegendEntry], size: f64) -> DResult<(i32, i32)> {
    if entries.is_empty() {
        return Ok((0, 0));
    }
    let (_, th) = text_size(root, "Ag", size)?;
    let mut tw = 0;
    for e in entries {
        tw = tw.max(text_size(root, &e.label, size)?.0);
    }
    Ok((LEGEND_SAMPLE + 8 + tw + 20, (th + 6) * entries.len() as i32 + 10))
}

/// Length of the line sample in a legend row (px).
const LEGEND_SAMPLE: i32 = 30;

/// Draw the legend box of `entries` with its top-left corner at `at`, outside the plot
/// area (the caller reserves the room with [`legend_size`]), so it never hides data.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    entries: &[LegendEntry],
    size: f64,
) -> DResult<()> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = legend_size(root, entries, size)?;
    let row = text_size(root, "Ag", size)?.1 + 6;
    let b = PxRect::new(at.0, at.1, at.0 + w, at.1 + h);
    fill_rect(root, b, RGBColor(255, 255, 255).mix(1.0))?;
    stroke_rect(root, b, RGBColor(0xbb, 0xbb, 0xbb), 1)?;
    for (i, e) in entries.iter().enumerate() {
        let cy = b.y0 + 5 + row * i as i32 + row / 2;
        let (sx0, sx1) = (b.x0 + 8, b.x0 + 8 + LEGEND_SAMPLE);
        if e.style != LineStyle::NoLine {
            stroke(root, &[(sx0, cy), (sx1, cy)], e.style, e.color, 2)?;
        }
        if let Some(shape) = e.marker {
            marker(root, ((sx0 + sx1) / 2, cy), shape, 3, e.color)?;
        }
        text(root, &e.label, (sx1 + 8, cy), size, &BLACK_TEXT, HPos::Left, VPos::Center, false)?;
    }
    Ok(())
}

/// "no data" placeholder in the middle of `plot`.
pub(crate) fn no_data<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, plot: PxRect, size: f64, msg: &str) -> DResult<()> {
    text(root, msg, ((plot.x0 + plot.x1) / 2, (plot.y0 + plot.y1) / 2), size, &GREY_TEXT, HPos::Center, VPos::Center, false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_and_gaps() {
        let r = PxRect::new(0, 0, 10, 10);
        let pts = [(-5.0, 5.0), (5.0, 5.0), (f64::NAN, 1.0), (5.0, 5.0), (15.0, 5.0)];
        let out = clip_polyline(&pts, &r);
        assert_eq!(out.len(), 2);
        assert_eq!(out[0], vec![(0.0, 5.0), (5.0, 5.0)]);
        assert_eq!(out[1], vec![(5.0, 5.0), (10.0, 5.0)]);
        assert!(clip_polyline(&[(20.0, 20.0), (30.0, 30.0)], &r).is_empty());
    }

    #[test]
    fn sharp_turns_split_the_stroke() {
        // a spike up and back down: the reversal at (1, -100) splits the run there
        let pl = [(0, 0), (1, -100), (2, 0), (3, 0)];
        let runs = split_sharp(&pl);
        assert_eq!(runs, vec![&pl[0..2], &pl[1..4]]);
        // a gentle bend (90°) stays one run
        let bend = [(0, 0), (10, 0), (10, 10)];
        assert_eq!(split_sharp(&bend), vec![&bend[..]]);
    }

    #[test]
    fn dashing_splits() {
        let d = dash(&[(0, 0), (100, 0)], &[10.0, 10.0]);
        assert_eq!(d.len(), 5);
        assert_eq!(d[0], vec![(0, 0), (10, 0)]);
        let d = dash(&[(0, 0), (100, 0)], &[]);
        assert_eq!(d.len(), 1);
    }

    #[test]
    fn decimation_keeps_extremes() {
        let pl: Vec<(f64, f64)> = (0..1000).map(|i| (i as f64 / 100.0, (i % 7) as f64)).collect();
        let d = decimate(&pl);
        assert!(d.len() <= 4 * 11);
        assert!(d.iter().any(|p| p.1 == 6) && d.iter().any(|p| p.1 == 0));
    }
}

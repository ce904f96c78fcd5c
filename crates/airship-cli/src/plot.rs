//! Minimal line plots: stacked panels rendered to SVG, rasterised to PNG with resvg (cargo
//! feature `png`, on by default).

use std::fmt::Write;

pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Draw markers instead of a line (e.g. for an eigenvalue scatter).
    pub markers: bool,
}

pub struct Panel {
    pub ylabel: String,
    pub series: Vec<Series>,
    pub log_x: bool,
}

pub struct Figure {
    pub title: String,
    pub xlabel: String,
    pub panels: Vec<Panel>,
}

const COLORS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];
const W: f64 = 960.0;
const PANEL_H: f64 = 190.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 230.0;
const TOP: f64 = 40.0;
const GAP: f64 = 30.0;

fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|k| k * mag)
        .find(|s| span / s <= 6.0)
        .unwrap_or(10.0 * mag);
    let start = (lo / step).ceil() * step;
    (0..)
        .map(|i| start + i as f64 * step)
        .take_while(|v| *v <= hi + 1e-9 * span)
        .map(|v| if v.abs() < 1e-12 * step { 0.0 } else { v })
        .collect()
}

fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-2 {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Figure {
    pub fn height(&self) -> f64 {
        TOP + self.panels.len() as f64 * (PANEL_H + GAP) + 30.0
    }

    pub fn to_svg(&self) -> String {
        let h = self.height();
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{h}" viewBox="0 0 {W} {h}" font-family="DejaVu Sans, Arial, sans-serif" font-size="12">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="24" font-size="16" text-anchor="middle">{}</text>"#,
            W / 2.0,
            escape(&self.title)
        );
        let pw = W - LEFT - RIGHT;
        for (k, p) in self.panels.iter().enumerate() {
            let y0 = TOP + k as f64 * (PANEL_H + GAP);
            let tx = |x: f64| if p.log_x { x.max(1e-300).log10() } else { x };
            let pts = p
                .series
                .iter()
                .flat_map(|se| se.x.iter().zip(&se.y))
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            let (mut xmin, mut xmax, mut ymin, mut ymax) = (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            );
            for (x, y) in pts {
                xmin = xmin.min(tx(*x));
                xmax = xmax.max(tx(*x));
                ymin = ymin.min(*y);
                ymax = ymax.max(*y);
            }
            if !xmin.is_finite() {
                (xmin, xmax, ymin, ymax) = (0.0, 1.0, 0.0, 1.0);
            }
            if xmax - xmin < 1e-12 {
                xmax = xmin + 1.0;
            }
            if ymax - ymin < 1e-12 * ymax.abs().max(1e-9) {
                let c = ymin;
                ymin = c - 0.5 * c.abs().max(1e-3);
                ymax = c + 0.5 * c.abs().max(1e-3);
            }
            let pad = 0.05 * (ymax - ymin);
            ymin -= pad;
            ymax += pad;
            let sx = |x: f64| LEFT + (tx(x) - xmin) / (xmax - xmin) * pw;
            let sy = |y: f64| y0 + PANEL_H - (y - ymin) / (ymax - ymin) * PANEL_H;
            let _ = writeln!(
                s,
                r##"<rect x="{LEFT}" y="{y0}" width="{pw}" height="{PANEL_H}" fill="none" stroke="#444"/>"##
            );
            for t in nice_ticks(ymin, ymax) {
                let y = sy(t);
                let _ = writeln!(
                    s,
                    r##"<line x1="{LEFT}" y1="{y:.2}" x2="{}" y2="{y:.2}" stroke="#ddd"/><text x="{}" y="{:.2}" text-anchor="end">{}</text>"##,
                    LEFT + pw,
                    LEFT - 6.0,
                    y + 4.0,
                    fmt_tick(t)
                );
            }
            let xt: Vec<(f64, String)> = if p.log_x {
                (xmin.ceil() as i32..=xmax.floor() as i32)
                    .map(|e| (10f64.powi(e), format!("1e{e}")))
                    .collect()
            } else {
                nice_ticks(xmin, xmax)
                    .into_iter()
                    .map(|t| (t, fmt_tick(t)))
                    .collect()
            };
            for (t, label) in xt {
                let x = sx(t);
                let _ = writeln!(
                    s,
                    r##"<line x1="{x:.2}" y1="{y0}" x2="{x:.2}" y2="{}" stroke="#eee"/><text x="{x:.2}" y="{}" text-anchor="middle">{}</text>"##,
                    y0 + PANEL_H,
                    y0 + PANEL_H + 15.0,
                    label
                );
            }
            let _ = writeln!(
                s,
                r#"<text transform="translate(18,{}) rotate(-90)" text-anchor="middle">{}</text>"#,
                y0 + PANEL_H / 2.0,
                escape(&p.ylabel)
            );
            for (i, se) in p.series.iter().enumerate() {
                let c = COLORS[i % COLORS.len()];
                if se.markers {
                    for (x, y) in
                        se.x.iter()
                            .zip(&se.y)
                            .filter(|(x, y)| x.is_finite() && y.is_finite())
                    {
                        let _ = writeln!(
                            s,
                            r#"<circle cx="{:.2}" cy="{:.2}" r="3" fill="{c}"/>"#,
                            sx(*x),
                            sy(*y)
                        );
                    }
                } else {
                    let mut d = String::new();
                    let mut pen_up = true;
                    for (x, y) in se.x.iter().zip(&se.y) {
                        if !(x.is_finite() && y.is_finite()) {
                            pen_up = true;
                            continue;
                        }
                        let _ = write!(
                            d,
                            "{}{:.2},{:.2} ",
                            if pen_up { "M" } else { "L" },
                            sx(*x),
                            sy(*y)
                        );
                        pen_up = false;
                    }
                    let _ = writeln!(
                        s,
                        r#"<path d="{d}" fill="none" stroke="{c}" stroke-width="1.6"/>"#
                    );
                }
                let ly = y0 + 14.0 + 16.0 * i as f64;
                let _ = writeln!(
                    s,
                    r#"<line x1="{}" y1="{ly}" x2="{}" y2="{ly}" stroke="{c}" stroke-width="3"/><text x="{}" y="{}">{}</text>"#,
                    LEFT + pw + 10.0,
                    LEFT + pw + 30.0,
                    LEFT + pw + 36.0,
                    ly + 4.0,
                    escape(&se.label)
                );
            }
        }
        let last = TOP + self.panels.len() as f64 * (PANEL_H + GAP);
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            LEFT + pw / 2.0,
            last + 8.0,
            escape(&self.xlabel)
        );
        s.push_str("</svg>\n");
        s
    }
}

/// The one font that text is rasterised with: DejaVu Sans, embedded so that a PNG is the same
/// on every machine (its licence: assets/fonts/LICENSE-DejaVu.txt).
#[cfg(feature = "png")]
const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The font database with only [`FONT`], built once per process.
#[cfg(feature = "png")]
fn fontdb() -> std::sync::Arc<resvg::usvg::fontdb::Database> {
    static DB: std::sync::OnceLock<std::sync::Arc<resvg::usvg::fontdb::Database>> =
        std::sync::OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_font_data(FONT.to_vec());
        // Every generic family (and any family the SVG names but the database lacks) falls back
        // to it.
        db.set_sans_serif_family("DejaVu Sans");
        db.set_serif_family("DejaVu Sans");
        db.set_monospace_family("DejaVu Sans");
        std::sync::Arc::new(db)
    })
    .clone()
}

/// Rasterise an SVG string to PNG bytes (text in the embedded DejaVu Sans).
#[cfg(feature = "png")]
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>, String> {
    let opt = resvg::usvg::Options {
        font_family: "DejaVu Sans".into(),
        fontdb: fontdb(),
        ..Default::default()
    };
    let tree = resvg::usvg::Tree::from_str(svg, &opt).map_err(|e| format!("SVG: {e}"))?;
    let size = tree.size().to_int_size();
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("empty image")?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| format!("PNG: {e}"))
}

/// Write SVG and PNG of a figure as STEM.svg and STEM.png of an output set. Built without the
/// `png` feature, only STEM.svg, and a note on stderr (once per process) says so.
pub fn write_figure(
    set: &mut crate::files::OutputSet,
    stem: &str,
    fig: &Figure,
) -> Result<(), crate::error::Failure> {
    let svg = fig.to_svg();
    #[cfg(feature = "png")]
    {
        let png =
            svg_to_png(&svg).map_err(|e| crate::error::Failure::Io(format!("{stem}.png: {e}")))?;
        set.write(&format!("{stem}.svg"), svg.as_bytes())?;
        set.write(&format!("{stem}.png"), &png)
    }
    #[cfg(not(feature = "png"))]
    {
        static NOTE: std::sync::Once = std::sync::Once::new();
        NOTE.call_once(|| {
            eprintln!(
                "note: this airship was built without the `png` feature: plots are written as SVG only"
            )
        });
        set.write(&format!("{stem}.svg"), svg.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A figure like a flight's: three panels of two 2,000-point series each.
    fn sample() -> Figure {
        let x: Vec<f64> = (0..2000).map(|i| i as f64 * 0.05).collect();
        let panel = |k: f64| Panel {
            ylabel: format!("panel {k} [m/s]"),
            series: vec![
                Series {
                    label: "sin".into(),
                    x: x.clone(),
                    y: x.iter().map(|t| (k * t).sin()).collect(),
                    markers: false,
                },
                Series {
                    label: "cos".into(),
                    x: x.clone(),
                    y: x.iter().map(|t| (k * t).cos()).collect(),
                    markers: false,
                },
            ],
            log_x: false,
        };
        Figure {
            title: "Sample figure".into(),
            xlabel: "t [s]".into(),
            panels: vec![panel(1.0), panel(2.0), panel(3.0)],
        }
    }

    /// The same figure rasterises to the same bytes twice (one embedded font, no system fonts).
    #[cfg(feature = "png")]
    #[test]
    fn png_is_reproducible() {
        let mut fig = sample();
        fig.panels.truncate(1);
        let svg = fig.to_svg();
        let a = svg_to_png(&svg).unwrap();
        let b = svg_to_png(&svg).unwrap();
        assert!(a.starts_with(b"\x89PNG"));
        assert!(a == b, "two renderings differ");
    }

    /// Text is drawn: the title's pixels are not all white.
    #[cfg(feature = "png")]
    #[test]
    fn png_has_text() {
        let fig = Figure {
            title: "Title".into(),
            xlabel: String::new(),
            panels: vec![],
        };
        let with = svg_to_png(&fig.to_svg()).unwrap();
        let without = svg_to_png(
            &Figure {
                title: String::new(),
                ..fig
            }
            .to_svg(),
        )
        .unwrap();
        assert!(with != without, "the title left no mark");
    }

    /// Time of one `write_figure` (run with `--ignored --nocapture`, in release).
    #[test]
    #[ignore]
    fn time_write_figure() {
        let dir = tempfile::tempdir().unwrap();
        let fig = sample();
        for i in 0..5 {
            let mut set =
                crate::files::OutputSet::begin(&dir.path().join(format!("o{i}"))).unwrap();
            let t = std::time::Instant::now();
            write_figure(&mut set, "fig", &fig).unwrap();
            println!(
                "write_figure {i}: {:.1} ms",
                t.elapsed().as_secs_f64() * 1e3
            );
            set.commit().unwrap();
        }
    }
}

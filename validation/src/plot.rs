//! Line charts drawn with plotters into SVG strings.

use plotters::element::{Circle, EmptyElement, PathElement};
use plotters::prelude::*;

use crate::error::ValidationError;

/// Colour of a curve.
pub(crate) const BLUE: RGBColor = RGBColor(31, 91, 168);
/// Colour of a second curve.
pub(crate) const RED: RGBColor = RGBColor(196, 52, 38);
/// Colour of a third curve.
pub(crate) const GREEN: RGBColor = RGBColor(42, 140, 64);
/// Colour of a fourth curve.
pub(crate) const ORANGE: RGBColor = RGBColor(214, 128, 20);

/// A lighter tint of a colour (a fraction `f` of the way to white), for a wide
/// reference line drawn under a dashed one.
pub(crate) fn light(c: RGBColor, f: f64) -> RGBColor {
    let mix = |v: u8| (f64::from(v) + f * (255.0 - f64::from(v))).round() as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stroke {
    /// Solid line.
    Solid,
    /// Wide solid line, for a reference curve under a dashed one.
    Wide,
    /// Dashed line.
    Dashed,
    /// Markers only, no line.
    Markers,
}

/// One curve of a chart; an empty label gives no legend entry.
#[derive(Debug, Clone)]
pub(crate) struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    pub stroke: Stroke,
}

impl Series {
    pub(crate) fn new(
        label: impl Into<String>,
        points: Vec<(f64, f64)>,
        color: RGBColor,
        stroke: Stroke,
    ) -> Self {
        Self {
            label: label.into(),
            points,
            color,
            stroke,
        }
    }
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Legend {
    UpperRight,
    UpperLeft,
    /// Upper right, with the y range extended so that the legend sits above the curves.
    AboveRight,
    /// Right, half-way up.
    MiddleRight,
}

/// A line chart with labelled axes.
#[derive(Debug, Clone)]
pub(crate) struct Chart {
    pub file: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub legend: Legend,
}

fn bounds<'a>(values: impl Iterator<Item = &'a f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
        (lo.min(v), hi.max(v))
    })
}

impl Chart {
    /// Renders the chart as an SVG document of `width × height` pixels. The y range
    /// starts at 0 when every value is non-negative.
    pub(crate) fn render(&self, width: u32, height: u32) -> Result<String, ValidationError> {
        let err = |e: &dyn std::fmt::Display| ValidationError::Plot {
            figure: self.file.clone(),
            message: e.to_string(),
        };
        let (x0, x1) = bounds(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| &p.0)),
        );
        let (y0, y1) = bounds(
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| &p.1)),
        );
        if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
            return Err(ValidationError::Plot {
                figure: self.file.clone(),
                message: "no finite data to plot".into(),
            });
        }
        let y0 = if y0 >= 0.0 { 0.0 } else { y0 };
        let span = (y1 - y0).max(f64::MIN_POSITIVE);
        let headroom = match self.legend {
            Legend::AboveRight => 0.4,
            _ => 0.08,
        };
        let (y0, y1) = (
            if y0 == 0.0 { 0.0 } else { y0 - 0.05 * span },
            y1 + headroom * span,
        );
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| err(&e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&self.title, ("sans-serif", 17))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| err(&e))?;
            chart
                .configure_mesh()
                .x_desc(&self.x_label)
                .y_desc(&self.y_label)
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 14))
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(|e| err(&e))?;
            for s in &self.series {
                let style = ShapeStyle {
                    color: s.color.to_rgba(),
                    filled: false,
                    stroke_width: 2,
                };
                let fill = style.filled();
                let labelled = !s.label.is_empty();
                match s.stroke {
                    Stroke::Solid | Stroke::Wide => {
                        let style = if s.stroke == Stroke::Wide {
                            style.stroke_width(4)
                        } else {
                            style
                        };
                        let a = chart
                            .draw_series(LineSeries::new(s.points.iter().copied(), style))
                            .map_err(|e| err(&e))?;
                        if labelled {
                            a.label(&s.label).legend(move |(x, y)| {
                                PathElement::new(vec![(x, y), (x + 22, y)], style)
                            });
                        }
                    }
                    Stroke::Dashed => {
                        let a = chart
                            .draw_series(DashedLineSeries::new(
                                s.points.iter().copied(),
                                7,
                                5,
                                style,
                            ))
                            .map_err(|e| err(&e))?;
                        if labelled {
                            a.label(&s.label).legend(move |(x, y)| {
                                EmptyElement::at((x, y))
                                    + PathElement::new(vec![(0, 0), (8, 0)], style)
                                    + PathElement::new(vec![(14, 0), (22, 0)], style)
                            });
                        }
                    }
                    Stroke::Markers => {
                        let a = chart
                            .draw_series(s.points.iter().map(|&p| Circle::new(p, 4, fill)))
                            .map_err(|e| err(&e))?;
                        if labelled {
                            a.label(&s.label)
                                .legend(move |(x, y)| Circle::new((x + 11, y), 4, fill));
                        }
                    }
                }
            }
            let position = match self.legend {
                Legend::UpperRight | Legend::AboveRight => SeriesLabelPosition::UpperRight,
                Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
                Legend::MiddleRight => SeriesLabelPosition::MiddleRight,
            };
            chart
                .configure_series_labels()
                .position(position)
                .label_font(("sans-serif", 13))
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()
                .map_err(|e| err(&e))?;
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }
}

/// Renders `chart` at `width × height`, writes `<stem>.svg` and the curves as
/// `<stem>.csv` beside it (stem: the chart's file name without `.svg`), and returns the
/// report block.
pub(crate) fn write_figure(
    out: &mut crate::output::OutDir,
    chart: &Chart,
    (width, height): (u32, u32),
    csv: &crate::output::Csv,
    caption: String,
) -> Result<crate::doc::Block, ValidationError> {
    let stem = chart.file.trim_end_matches(".svg");
    let (svg_file, csv_file) = (format!("{stem}.svg"), format!("{stem}.csv"));
    let svg = chart.render(width, height)?;
    out.write(&svg_file, svg.as_bytes())?;
    out.write(&csv_file, csv.render().as_bytes())?;
    Ok(crate::doc::Block::Figure {
        svg_file,
        csv_file,
        svg,
        caption,
    })
}

/// The analytical (dashed) and FV (wide, light, drawn first so the dashed curve stays
/// visible) curves of one quantity against time in ms, and their CSV columns
/// `<label>_analytic_<unit>` and `<label>_fv_<unit>`.
#[allow(clippy::too_many_arguments)] // one argument per part of the pair's description
pub(crate) fn push_analytic_fv_pair(
    series: &mut Vec<Series>,
    csv: crate::output::Csv,
    label: &str,
    time_s: &[f64],
    (analytic, fv): (&[f64], &[f64]),
    scale: f64,
    unit: &str,
    color: RGBColor,
) -> crate::output::Csv {
    let pts = |v: &[f64]| -> Vec<(f64, f64)> {
        time_s
            .iter()
            .zip(v)
            .map(|(t, y)| (t * 1e3, y * scale))
            .collect()
    };
    series.push(Series::new(
        format!("{label}, FV (CVODE)"),
        pts(fv),
        light(color, 0.55),
        Stroke::Wide,
    ));
    series.push(Series::new(
        format!("{label}, analytical"),
        pts(analytic),
        color,
        Stroke::Dashed,
    ));
    csv.column(&format!("{label}_analytic_{unit}"), analytic.to_vec())
        .column(&format!("{label}_fv_{unit}"), fv.to_vec())
}

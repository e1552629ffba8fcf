//! SVG chart of a sweep: stability against angle, the chosen mode vector as coloured bands, the
//! required stability as a dashed red line. A mode vector has the same colour in every chart (and
//! in `show`'s pictures): `graspless::show::colour`.

use std::path::Path;

use anyhow::Result;
use plotters::prelude::*;

use graspless::modes::{Mode, mode_string};
use graspless::plan::SweepRow;
use graspless::show::colour::vector_colour;

fn colour(modes: Option<&[Mode]>) -> RGBColor {
    let c = vector_colour(modes);
    RGBColor(c.0, c.1, c.2)
}

/// Write the chart of `rows` to `path`; `required`: the script's required stability (the
/// stability must exceed it).
pub(crate) fn write_sweep_svg(
    path: &Path,
    title: &str,
    rows: &[SweepRow],
    required: f64,
) -> Result<()> {
    let label = |m: Option<&[Mode]>| m.map_or("none".to_string(), mode_string);
    // Distinct mode vectors in order of first appearance (for the legend).
    let mut kinds: Vec<Option<&[Mode]>> = Vec::new();
    for r in rows {
        if !kinds.contains(&r.modes.as_deref()) {
            kinds.push(r.modes.as_deref());
        }
    }
    let x0 = rows.first().map_or(0.0, |r| r.angle_deg);
    let x1 = rows.last().map_or(1.0, |r| r.angle_deg).max(x0 + 1e-9);
    let zmax = rows
        .iter()
        .filter_map(|r| r.stability)
        .fold(required, f64::max)
        .max(1e-6)
        * 1.15;
    // Drawn into a string, then written atomically.
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 450)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(graspless::show::title(title), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(52)
            .build_cartesian_2d(x0..x1, 0.0..zmax)?;
        chart
            .configure_mesh()
            .x_desc("angle (deg)")
            .y_desc("stability")
            .draw()?;
        // Bands: each row's mode vector over half a step either side.
        for (i, r) in rows.iter().enumerate() {
            let lo = if i == 0 {
                x0
            } else {
                0.5 * (rows[i - 1].angle_deg + r.angle_deg)
            };
            let hi = if i + 1 == rows.len() {
                x1
            } else {
                0.5 * (r.angle_deg + rows[i + 1].angle_deg)
            };
            let colour = colour(r.modes.as_deref()).mix(0.45);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(lo, 0.0), (hi, zmax)],
                colour.filled(),
            )))?;
        }
        for &m in &kinds {
            let c = colour(m);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, 0.0), (x0, 0.0)],
                    c.filled(),
                )))?
                .label(label(m))
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 14, y + 5)], c.filled()));
        }
        chart.draw_series(LineSeries::new(
            rows.iter()
                .map(|r| (r.angle_deg, r.stability.unwrap_or(0.0))),
            BLACK.stroke_width(2),
        ))?;
        let fail = graspless::show::colour::FAIL;
        let red = RGBColor(fail.0, fail.1, fail.2);
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, required), (x1, required)],
                6,
                4,
                red.stroke_width(2),
            ))?
            .label(format!(
                "required > {}",
                graspless::numeric::readable(required)
            ))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 14, y)], red.stroke_width(2)));
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.9))
            .draw()?;
        root.present()?;
    }
    graspless::io::write_atomic(path, svg.as_bytes())?;
    Ok(())
}

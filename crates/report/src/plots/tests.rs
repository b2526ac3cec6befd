use super::*;

#[test]
fn tick_labels_are_short() {
    let coarse = 1.0;
    assert_eq!(tick_label(0.9999999999, true, coarse), "1e0");
    assert_eq!(tick_label(1e-6, true, coarse), "1e-6");
    assert_eq!(tick_label(0.5, false, 0.1), "0.5");
    assert_eq!(tick_label(20.0, false, 12.5), "20");
    assert_eq!(tick_label(-1500.0, false, 500.0), "-1500");
    assert_eq!(tick_label(1.25, false, 0.25), "1.25");
    assert_eq!(tick_label(0.0, false, coarse), "0");
    assert_eq!(tick_label(2.0e-8, false, 1e-8), "2.00e-8");
    assert_eq!(tick_label(1.5e6, false, 5e5), "1.50e6");
}

/// Ticks closer than four significant digits resolve get the digits they need, so that
/// neighbours never read the same; coarser ticks keep the short form.
#[test]
fn close_ticks_get_more_digits() {
    assert_eq!(tick_label(1.7715, false, 0.0005), "1.7715");
    assert_eq!(tick_label(1.7720, false, 0.0005), "1.772");
    assert_eq!(tick_label(20.005, false, 0.005), "20.005");
    assert_eq!(
        tick_label(20.126, false, 0.1),
        "20.13",
        "four significant digits"
    );
    assert_eq!(tick_label(2.0001e-8, false, 1e-12), "2.0001e-8");
    assert_eq!(tick_label(2.0001e-8, false, 1e-9), "2.00e-8");
    let step = 0.0005;
    let ticks: Vec<String> = (0..9)
        .map(|k| tick_label(1.77 + step * k as f64, false, step))
        .collect();
    let mut distinct = ticks.clone();
    distinct.dedup();
    assert_eq!(distinct, ticks, "{ticks:?}");
    // Round-off around zero is zero; a log tick that is not `m × 10^k` keeps its digits.
    assert_eq!(tick_label(-1.11e-16, false, 0.2), "0");
    assert_eq!(
        tick_label(1e-9, false, 1e-8),
        "1.00e-9",
        "a tenth of a step is not zero"
    );
    assert_eq!(tick_label(2e-5, true, 0.0), "2e-5");
    assert_eq!(tick_label(1.3e-5, true, 0.0), "1.30e-5");
}

/// The numbers an SVG writes as text (tick labels among them).
fn numbers(svg: &str) -> Vec<String> {
    svg.split("</text>")
        .filter_map(|t| t.rsplit('>').next())
        .map(str::trim)
        .filter(|t| t.parse::<f64>().is_ok())
        .map(str::to_string)
        .collect()
}

/// A constant series gets a range around it (5 % each side) whose tick labels all differ.
#[test]
fn a_constant_series_has_readable_ticks() {
    let x: Vec<f64> = (0..=100).map(|i| i as f64 * 0.01).collect();
    let y = vec![5.0; x.len()];
    let svg = render_svg(&figure_of(vec![line("N", &x, &y)])).unwrap();
    let labels = numbers(&svg);
    let mut distinct = labels.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), labels.len(), "{labels:?}");
    assert!(labels.contains(&"5".to_string()) && labels.contains(&"5.2".to_string()));
}

/// Over three decades or more a log axis keeps plotters' own ticks (the time series' error
/// plots); over fewer it labels 1, 2 and 5 times each power of ten, or 1 to 9 times over less
/// than one decade.
#[test]
fn log_axes_label_what_their_range_needs() {
    use plotters::coord::combinators::{IntoLogRange, LogCoord};
    use plotters::coord::ranged1d::{BoldPoints, LightPoints, Ranged};
    for range in [(1e-12, 1.0), (3e-7, 2e-3), (1e-3, 1.0)] {
        let native: LogCoord<f64> = (range.0..range.1).log_scale().into();
        let ours = draw::log_axis(range, 11);
        assert_eq!(ours.bold_points(), native.key_points(BoldPoints(11)));
        assert_eq!(
            ours.light_points(),
            native.key_points(LightPoints::new(11, 110))
        );
    }
    let labels = |range| -> Vec<String> {
        draw::log_axis(range, 11)
            .bold_points()
            .iter()
            .map(|&v| tick_label(v, true, 0.0))
            .collect()
    };
    assert_eq!(
        labels((4e-6, 1.6e-4)),
        ["5e-6", "1e-5", "2e-5", "5e-5", "1e-4"]
    );
    assert_eq!(
        labels((4.5e-6, 1.8e-5)),
        ["5e-6", "6e-6", "7e-6", "8e-6", "9e-6", "1e-5"]
    );
    assert_eq!(draw::log_axis((1.2e-5, 1.6e-5), 11).bold_points().len(), 3);
}

#[test]
fn decimation_keeps_extremes_and_ends() {
    let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-3).collect();
    let mut y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
    y[4321] = 50.0;
    y[777] = -50.0;
    let d = decimate(&t, &y, 200);
    assert!(d.len() <= 202, "{} points", d.len());
    assert!(d.iter().any(|p| p.1 == 50.0));
    assert!(d.iter().any(|p| p.1 == -50.0));
    assert_eq!(d.first().unwrap().0, 0.0);
    assert_eq!(d.last().unwrap().0, t[9999]);
    assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "time order kept");
}

#[test]
fn margins_and_wrapping() {
    assert_eq!(padded(std::iter::empty()), (0.0, 1.0));
    assert_eq!(padded([1.0, 1.0, f64::NAN]), (0.95, 1.05));
    let (lo, hi) = padded([0.0, 10.0]);
    assert!((lo + 0.6).abs() < 1e-12 && (hi - 10.6).abs() < 1e-12);
    assert_eq!(wrap("aaa bbb ccc", 7), ["aaa bbb", "ccc"]);
    assert_eq!(wrap("", 7), [""]);
}

/// One panel of `lines` (x, y) in a figure without a caption.
fn figure_of<'a>(lines: Vec<Line<'a>>) -> Figure<'a> {
    Figure {
        title: "test figure".into(),
        panels: vec![Panel {
            y: Axis::labelled("e0 (rad)"),
            x: Axis::labelled("t (s)"),
            lines,
            ..Panel::default()
        }],
        ..Figure::default()
    }
}

fn line<'a>(label: &str, x: &'a [f64], y: &'a [f64]) -> Line<'a> {
    Line {
        label: label.into(),
        x: x.into(),
        y: y.into(),
        ..Line::default()
    }
}

#[test]
fn renders_svg_and_png_with_text() {
    let dir = tempfile::tempdir().unwrap();
    let t: Vec<f64> = (0..5000).map(|i| i as f64 * 4e-3).collect();
    let y: Vec<f64> = t.iter().map(|t| (-t).exp()).collect();
    let mut fig = figure_of(vec![line("NFTSMC", &t, &y)]);
    fig.panels[0].y.log = true;
    let svg = dir.path().join("f.svg");
    render(&fig, &svg, ImageFormat::Svg).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("test figure") && text.contains("NFTSMC"));
    assert!(text.contains("width=\"900\" height=\"290\""), "60 + 230 px");
    assert_eq!(render_svg(&fig).unwrap(), text, "in memory = on disk");
    let png = dir.path().join("f.png");
    render(&fig, &png, ImageFormat::Png).unwrap();
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    assert!(
        bytes.len() > 5000,
        "PNG has content ({} bytes)",
        bytes.len()
    );
    let empty = Figure {
        panels: Vec::new(),
        ..fig
    };
    assert!(render_svg(&empty).is_err(), "a figure without panels");
}

/// The data polylines of an SVG: those with more than the two points of a legend sample or an
/// axis, as their number of points.
fn data_lines(svg: &str) -> Vec<usize> {
    svg.match_indices("<polyline")
        .map(|(i, _)| {
            let rest = &svg[i..];
            let points = rest
                .split("points=\"")
                .nth(1)
                .and_then(|p| p.split('"').next())
                .unwrap_or_default();
            points.split_whitespace().count()
        })
        .filter(|&n| n > 2)
        .collect()
}

/// A non-finite value breaks a line into two runs; a line of only such values draws nothing
/// but keeps its legend entry.
#[test]
fn a_non_finite_value_is_a_gap() {
    let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
    let y = [1.0, 2.0, 3.0, f64::NAN, 2.0, 1.0, 0.5];
    let none = [f64::NAN; 7];
    let svg = render_svg(&figure_of(vec![line("A", &x, &y), line("B", &x, &none)])).unwrap();
    assert_eq!(data_lines(&svg), [3, 3]);
    assert!(svg.contains("\nB\n"), "B is in the legend");
    assert!(!svg.contains("NaN"));
}

/// Box plots draw a filled and an outlined box, whiskers and a circle per outlier; category
/// names sit under the axis, one line each.
#[test]
fn box_plots_and_categories() {
    let figure = Figure {
        title: "boxes".into(),
        caption: "a caption".into(),
        arrangement: Arrangement::Row,
        panels: vec![Panel {
            x: Axis {
                categories: vec!["first\nn = 5".into(), "second\nn = 3".into()],
                ..Axis::default()
            },
            y: Axis::labelled("RMSE (rad)"),
            boxes: vec![
                BoxPlot {
                    at: 0.0,
                    colour: 0,
                    q1: 1.0,
                    median: 2.0,
                    q3: 3.0,
                    low: 0.5,
                    high: 4.0,
                    outliers: vec![9.0, 10.0],
                },
                BoxPlot {
                    at: 1.0,
                    colour: 1,
                    q1: 2.0,
                    median: 2.5,
                    q3: 3.0,
                    low: 2.0,
                    high: 3.5,
                    outliers: Vec::new(),
                },
            ],
            ..Panel::default()
        }],
        ..Figure::default()
    };
    let svg = render_svg(&figure).unwrap();
    assert_eq!(svg.matches("<circle").count(), 2, "the outliers");
    for text in ["first", "n = 5", "second", "n = 3", "a caption", "boxes"] {
        assert!(svg.contains(&format!("\n{text}\n")), "{text}");
    }
    assert!(
        svg.contains("width=\"900\" height=\"288\""),
        "42 + 16 + 230 px"
    );
}

/// Heatmap cells are coloured from the colour bar's scale; a cell without a value is grey with
/// a ×; the colour bar has its tick labels.
#[test]
fn heatmap_cells_and_colour_bar() {
    let figure = Figure {
        title: "heat".into(),
        arrangement: Arrangement::Grid { columns: 1 },
        colour_bar: Some(ColourBar {
            ticks: vec!["low".into(), "high".into()],
        }),
        panels: vec![Panel {
            x: Axis {
                categories: vec!["a".into(), "b".into()],
                ..Axis::default()
            },
            y: Axis {
                categories: vec!["c".into()],
                ..Axis::default()
            },
            cells: Some(Cells {
                rows: 1,
                values: vec![Some(0.0), None],
            }),
            ..Panel::default()
        }],
        ..Figure::default()
    };
    let svg = render_svg(&figure).unwrap();
    assert!(svg.contains("fill=\"#440154\""), "viridis(0)");
    assert!(svg.contains("fill=\"#E1E1E1\""), "the empty cell");
    for text in ["×", "low", "high", "a", "b", "c"] {
        assert!(svg.contains(&format!("\n{text}\n")), "{text}");
    }
    assert_eq!(draw::viridis(0.0), plotters::style::RGBColor(68, 1, 84));
    assert_eq!(draw::viridis(1.0), plotters::style::RGBColor(253, 231, 37));
}

/// To scale, one unit is as many pixels along x as along y, the data centred with 5 % to spare.
#[test]
fn equal_aspect_ranges_share_one_scale() {
    let ((x0, x1), (y0, y1)) = draw::to_scale((0.0, 1.0), (0.0, 4.0), 100.0, 200.0);
    assert!(((x1 - x0) / 100.0 - (y1 - y0) / 200.0).abs() < 1e-12);
    assert!(
        ((y1 - y0) - 4.4).abs() < 1e-12,
        "the longer span sets the scale"
    );
    assert!(((x0 + x1) / 2.0 - 0.5).abs() < 1e-12 && ((y0 + y1) / 2.0 - 2.0).abs() < 1e-12);
}

/// A legend below its panel lists the labelled lines without the box of a legend inside.
#[test]
fn a_legend_below_has_no_box() {
    let x = [0.0, 1.0, 2.0];
    let y = [1.0, 3.0, 2.0];
    let mut figure = figure_of(vec![line("first", &x, &y), line("", &x, &y)]);
    let inside = render_svg(&figure).unwrap();
    figure.panels[0].legend = LegendAt::Below;
    let below = render_svg(&figure).unwrap();
    assert!(inside.contains("opacity=\"0.85\""), "the legend's box");
    assert!(!below.contains("opacity=\"0.85\""));
    assert!(below.contains("\nfirst\n"));
}

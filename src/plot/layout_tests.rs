//! Layout checks on the SVG the charts write: every text inside the picture, no two texts on
//! each other, for the cases that went wrong on screen (the last MD tick, oscillator labels
//! under the legend or on each other, long sweep titles, "best" over the pressure budget,
//! tool counts at 1.5, a phone at 2× pixel density).

use super::*;

/// A text element of the SVG with the box it covers (pixels), measured with the same
/// conservative glyph width as the layout.
#[derive(Debug, Clone)]
struct TextBox {
    text: String,
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')? + i;
    Some(tag[i..j].to_string())
}

fn texts(svg: &str) -> Vec<TextBox> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let close = rest.find('>').unwrap();
        let tag = &rest[..close];
        let end = rest.find("</text>").unwrap();
        let text = rest[close + 1..end]
            .replace("&amp;", "&")
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&apos;", "'")
            .trim()
            .to_string();
        rest = &rest[end..];
        if text.trim().is_empty() {
            continue;
        }
        let num = |n: &str| attr(tag, n).unwrap().parse::<f64>().unwrap();
        let (x, y) = (num("x"), num("y"));
        let size = num("font-size") * 1.24;
        let w = text_width(&text, size);
        let l = match attr(tag, "text-anchor").as_deref() {
            Some("middle") => x - 0.5 * w,
            Some("end") => x - w,
            _ => x,
        };
        let t = match attr(tag, "dy").as_deref() {
            Some("0.76em") => y,
            Some("0.5ex") => y - 0.5 * size,
            _ => y - size,
        };
        let (x0, y0, x1, y1) =
            if attr(tag, "transform").is_some_and(|t| t.starts_with("rotate(270")) {
                // (x + dx, y + dy) → (x + dy, y − dx)
                (
                    x + (t - y),
                    y - (l + w - x),
                    x + (t + size - y),
                    y - (l - x),
                )
            } else {
                (l, t, l + w, t + size)
            };
        out.push(TextBox {
            text,
            x0,
            y0,
            x1,
            y1,
        });
    }
    out
}

/// Every text inside the w × h picture and clear of every other text.
fn assert_clean(svg: &str, w: f64, h: f64) -> Vec<TextBox> {
    let boxes = texts(svg);
    for b in &boxes {
        assert!(
            b.x0 >= -0.5 && b.y0 >= -0.5 && b.x1 <= w + 0.5 && b.y1 <= h + 0.5,
            "{:?} leaves the {w}×{h} picture",
            b
        );
    }
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            let overlap =
                a.x0 < b.x1 - 0.5 && b.x0 < a.x1 - 0.5 && a.y0 < b.y1 - 0.5 && b.y0 < a.y1 - 0.5;
            assert!(!overlap, "{a:?} overlaps {b:?}");
        }
    }
    boxes
}

/// The axial-force chart of the paper case: MD to 3000 m, four oscillators, two series that
/// start high on the left.
fn axial(scale: f64) -> LineChart {
    let mut c = LineChart::new(
        "Axial force along the string at t = 8 s",
        "MD (m)",
        "axial force (tension +) (kN)",
    );
    c.scale = scale;
    let x: Vec<f64> = (0..=600).map(|k| k as f64 * 5.0).collect();
    let with: Vec<f64> = x
        .iter()
        .map(|m| 210.0 * (-m / 500.0).exp() - 45.0 + 5.0 * (m / 37.0).sin())
        .collect();
    let without: Vec<f64> = x
        .iter()
        .map(|m| 90.0 - 0.17 * m + 0.00006 * m * m)
        .collect();
    c.add_series("without oscillators", x.clone(), without, PALETTE[1], true);
    c.add_series("with oscillators", x, with, PALETTE[0], false);
    for (k, md) in [800.0, 1430.0, 2070.0, 2700.0].iter().enumerate() {
        c.markers.push(Marker {
            x: *md,
            label: format!("Oscillator {}", k + 1),
        });
    }
    c
}

#[test]
fn the_last_md_tick_and_the_oscillator_labels_fit_at_desktop_size() {
    let svg = axial(1.0).to_svg(850, 340).unwrap();
    let boxes = assert_clean(&svg, 850.0, 340.0);
    assert!(boxes.iter().any(|b| b.text == "3000"), "no 3000 tick");
    for k in 1..=4 {
        assert!(
            boxes.iter().any(|b| b.text == format!("Oscillator {k}")),
            "Oscillator {k} missing"
        );
    }
}

#[test]
fn a_phone_at_twice_the_pixel_density_shows_fewer_labels_but_none_overlap() {
    // 360 CSS px wide, 340 tall, at 2×.
    let c = axial(2.0);
    let svg = c.to_svg(720, 680).unwrap();
    let boxes = assert_clean(&svg, 720.0, 680.0);
    // Fonts grow with the density: the title is drawn at 2 × its size (shrunk to fit at most).
    let lay = c.layout(720.0, 680.0, &text_width);
    assert!(lay.title_size >= 2.0 * 11.0 && lay.title_size <= 2.0 * 17.0);
    assert!(boxes.iter().any(|b| b.text.starts_with("Oscillator")));
    // Every tool is named, in full or by its number when the full name finds no room.
    assert_eq!(lay.labels.len(), 4, "{:?}", lay.labels);
    // A label's line down to the plot crosses no label in a row nearer the plot.
    for a in &lay.labels {
        for b in &lay.labels {
            if b.top > a.top {
                assert!(
                    a.line_px < b.left - 1.0 || a.line_px > b.left + b.width + 1.0,
                    "the line of {a:?} crosses {b:?}"
                );
            }
        }
    }
}

#[test]
fn the_legend_crosses_no_curve() {
    for (w, h, s) in [
        (850.0, 340.0, 1.0),
        (720.0, 680.0, 2.0),
        (1000.0, 330.0, 1.0),
    ] {
        let c = axial(s);
        let lay = c.layout(w, h, &text_width);
        let (left, top, right, bottom) = lay.plot;
        match lay.legend.expect("a legend") {
            LegendPlace::Inside(x, y) => {
                let (bw, bh) = lay.legend_size;
                let ((x0, x1), (y0, y1)) = (lay.x_range, lay.y_range);
                for sr in &c.series {
                    for p in sr.x.windows(2).zip(sr.y.windows(2)) {
                        let to = |a: f64, b: f64| {
                            (
                                left + (a - x0) / (x1 - x0) * (right - left),
                                bottom - (b - y0) / (y1 - y0) * (bottom - top),
                            )
                        };
                        let (p0, p1) = (to(p.0[0], p.1[0]), to(p.0[1], p.1[1]));
                        assert!(
                            !segment_hits_rect(p0, p1, (x, y, x + bw, y + bh)),
                            "{} crosses the legend",
                            sr.name
                        );
                    }
                }
            }
            LegendPlace::Below(y) => assert!(y > bottom + lay.x_area - 1.0),
        }
        // The marker labels sit above the plot, so never under an inside legend.
        for l in &lay.labels {
            assert!(l.top + lay.label_size <= top + 0.5, "{l:?}");
        }
    }
}

#[test]
fn long_sweep_titles_shrink_or_wrap_but_are_never_cut() {
    let mut c = LineChart::new(
        "String avg. friction coefficient against oscillator amplitude (all tools)",
        "Oscillator amplitude (all tools) (kN)",
        "String avg. friction coefficient",
    );
    c.scale = 2.0;
    c.add_series(
        "with oscillators",
        vec![10.0, 30.0, 50.0],
        vec![0.16, 0.012, 0.011],
        PALETTE[0],
        false,
    );
    let svg = c.to_svg(660, 600).unwrap();
    let boxes = assert_clean(&svg, 660.0, 600.0);
    let words: String = boxes
        .iter()
        .filter(|b| b.y0 < 80.0)
        .map(|b| b.text.clone())
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        words.contains("String avg. friction coefficient") && words.contains("(all tools)"),
        "{words}"
    );
}

#[test]
fn the_design_chart_counts_tools_in_whole_numbers_and_keeps_best_clear_of_the_budget() {
    let mut c = LineChart::new(
        "Trade-off: friction reduction and fatigue against the number of tools",
        "number of tools (best spacing of each)",
        "percent",
    );
    c.x_integer = true;
    let n: Vec<f64> = (1..=6).map(f64::from).collect();
    c.add_series(
        "friction reduction (%)",
        n.clone(),
        vec![29.0, 45.0, 61.0, 83.0, 95.0, 94.0],
        PALETTE[0],
        false,
    );
    c.add_series(
        "fatigue utilisation (%, 100 = limit)",
        n.clone(),
        vec![4.0, 4.5, 5.0, 6.0, 7.0, 9.0],
        PALETTE[1],
        false,
    );
    c.add_series(
        "fatigue limit",
        vec![1.0, 6.0],
        vec![100.0, 100.0],
        RGBColor(150, 150, 150),
        true,
    );
    c.markers.push(Marker {
        x: 4.0,
        label: "pressure budget: 4 tools".into(),
    });
    c.markers.push(Marker {
        x: 4.0,
        label: "best".into(),
    });
    for (w, h) in [(1380.0, 300.0), (700.0, 600.0)] {
        let svg = c.to_svg(w as u32, h as u32).unwrap();
        let boxes = assert_clean(&svg, w, h);
        assert!(boxes.iter().any(|b| b.text == "best"));
        assert!(boxes.iter().any(|b| b.text == "pressure budget: 4 tools"));
        let lay = c.layout(w, h, &text_width);
        let bottom = lay.plot.3;
        let ticks: Vec<&TextBox> = boxes
            .iter()
            .filter(|b| b.y0 > bottom && b.y0 < bottom + 20.0)
            .collect();
        assert!(ticks.len() >= 3, "{ticks:?}");
        for t in ticks {
            assert!(
                t.text.parse::<i64>().is_ok(),
                "tool-count tick {:?}",
                t.text
            );
        }
    }
}

#[test]
fn a_time_window_shows_a_few_cycles_with_the_y_range_of_the_window() {
    let x: Vec<f64> = (0..75_000).map(|i| i as f64 * 4e-4).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|t| {
            0.1 * (2.0 * std::f64::consts::PI * 5.0 * t).sin() + if *t < 1.0 { 0.1 } else { 0.0 }
        })
        .collect();
    let mut c = LineChart::new("Velocity at 600 m MD", "time (s)", "velocity (down) (m/s)");
    c.add_series("with oscillators", x, y, PALETTE[0], false);
    c.x_window = Some((29.4, 30.0));
    let lay = c.layout(640.0, 340.0, &text_width);
    assert_eq!(lay.x_range, (29.4, 30.0));
    // The start-up peak (0.2 at t < 1 s) is outside the window: y spans ±0.1 and a margin.
    assert!(lay.y_range.1 < 0.12, "{:?}", lay.y_range);
    let svg = c.to_svg(640, 340).unwrap();
    assert_clean(&svg, 640.0, 340.0);
    assert_eq!(
        window(&[0.0, 1.0, 2.0], &[0.0, 10.0, 20.0], (0.5, 1.5)),
        (vec![0.5, 1.0, 1.5], vec![5.0, 10.0, 15.0])
    );
}

#[test]
fn heat_maps_fit_their_title_and_count_tools_in_whole_numbers() {
    let h = HeatMap {
        title:
            "Friction reduction against oscillator amplitude (all tools) and number of oscillators"
                .into(),
        x_label: "Oscillator amplitude (all tools) (kN)".into(),
        y_label: "Number of oscillators".into(),
        z_label: "Friction reduction (%)".into(),
        xs: vec![10.0, 40.0],
        ys: vec![1.0, 3.0],
        z: vec![20.0, 60.0, 40.0, 95.0],
        scale: 2.0,
        y_integer: true,
        ..Default::default()
    };
    let svg = h.to_svg(720, 840).unwrap();
    let boxes = assert_clean(&svg, 720.0, 840.0);
    // The tool-count axis is labelled at the counts swept (1 and 3), not at 0, 1.5 or 4.
    let mut ticks: Vec<String> = boxes
        .iter()
        .filter(|b| b.x1 < 140.0 && b.text.len() < 4)
        .map(|b| b.text.clone())
        .collect();
    ticks.sort();
    assert_eq!(ticks, ["1", "3"]);
    // And the amplitude axis at the amplitudes swept.
    assert!(boxes.iter().any(|b| b.text == "10") && boxes.iter().any(|b| b.text == "40"));
}

#[test]
fn integer_ticks_step_by_whole_numbers() {
    assert_eq!(
        integer_ticks((0.5, 6.5), 10),
        vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    );
    assert_eq!(integer_ticks((0.5, 20.5), 6), vec![5.0, 10.0, 15.0, 20.0]);
    assert!(integer_ticks((0.2, 0.8), 5).is_empty());
}

#[test]
fn a_section_to_scale_starts_at_the_surface() {
    // A build to horizontal: 1080 m TVD, 2200 m departure, drawn with equal scales on a tall
    // phone canvas, where the depth span has to grow.
    let mut c = LineChart::new("Well: vertical section", "departure (m)", "TVD (m)");
    c.scale = 2.0;
    c.y_reversed = true;
    c.equal_aspect = true;
    let md: Vec<f64> = (0..=300).map(|k| k as f64 * 10.0).collect();
    let dep: Vec<f64> = md.iter().map(|m| (m - 1080.0).max(0.0)).collect();
    let tvd: Vec<f64> = md.iter().map(|m| m.min(1080.0)).collect();
    c.add_series("well", dep, tvd, PALETTE[0], false);
    let lay = c.layout(720.0, 680.0, &text_width);
    let span = 1080.0;
    assert!(
        lay.y_range.0 >= -0.06 * span,
        "the section starts {} m above the surface",
        -lay.y_range.0
    );
    let (l, t, r, b) = lay.plot;
    let per_x = (lay.x_range.1 - lay.x_range.0) / (r - l);
    let per_y = (lay.y_range.1 - lay.y_range.0) / (b - t);
    assert!(
        (per_x - per_y).abs() < 1e-6 * per_x,
        "{per_x} m/px across, {per_y} m/px down"
    );
    assert_clean(&c.to_svg(720, 680).unwrap(), 720.0, 680.0);
}

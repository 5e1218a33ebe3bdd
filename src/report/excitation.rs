//! Charts of the excitation outputs: grouped 1/3-octave bar charts
//! (`wheelrail spectrum --out`) as self-contained SVG text.

/// One series of a bar chart.
#[derive(Debug, Clone)]
pub struct BarSeries {
    /// Legend text.
    pub label: String,
    /// One value per band (non-finite values are not drawn).
    pub values: Vec<f64>,
}

const COLOURS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e"];

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A grouped bar chart: one group per band (centres `centres`, Hz, written
/// as labels under the groups), one bar per series, the y axis in dB
/// (`y_label`), from a round value below the smallest bar to one above the
/// largest.
pub fn bar_chart_svg(title: &str, y_label: &str, centres: &[f64], series: &[BarSeries]) -> String {
    let (w, h) = (900.0, 460.0);
    let (left, right, top, bottom) = (70.0, 20.0, 40.0, 80.0);
    let finite: Vec<f64> = series
        .iter()
        .flat_map(|s| s.values.iter().copied())
        .filter(|v| v.is_finite())
        .collect();
    let (mut lo, mut hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if !lo.is_finite() {
        lo = 0.0;
        hi = 1.0;
    }
    lo = (lo / 10.0).floor() * 10.0 - 10.0;
    hi = (hi / 10.0).ceil() * 10.0;
    if hi <= lo {
        hi = lo + 10.0;
    }
    let pw = w - left - right;
    let ph = h - top - bottom;
    let y = |v: f64| top + ph * (1.0 - (v - lo) / (hi - lo));
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"{}\" y=\"24\" font-size=\"16\" text-anchor=\"middle\">{}</text>\n",
        w / 2.0,
        esc(title)
    );
    // grid and y ticks every 10 dB
    let mut t = lo;
    while t <= hi + 1e-9 {
        s += &format!(
            "<line x1=\"{left}\" x2=\"{}\" y1=\"{:.1}\" y2=\"{:.1}\" stroke=\"#ddd\"/>\n<text x=\"{}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"end\">{t:.0}</text>\n",
            left + pw,
            y(t),
            y(t),
            left - 6.0,
            y(t) + 4.0
        );
        t += 10.0;
    }
    s += &format!(
        "<text x=\"16\" y=\"{:.1}\" font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 16 {:.1})\">{}</text>\n",
        top + ph / 2.0,
        top + ph / 2.0,
        esc(y_label)
    );
    let n = centres.len().max(1) as f64;
    let gw = pw / n;
    let bw = 0.8 * gw / series.len().max(1) as f64;
    for (i, fc) in centres.iter().enumerate() {
        let x0 = left + i as f64 * gw + 0.1 * gw;
        for (j, ser) in series.iter().enumerate() {
            let v = ser.values.get(i).copied().unwrap_or(f64::NAN);
            if !v.is_finite() {
                continue;
            }
            let (yt, yb) = (y(v), y(lo));
            s += &format!(
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\"/>\n",
                x0 + j as f64 * bw,
                yt,
                bw,
                (yb - yt).max(0.0),
                COLOURS[j % COLOURS.len()]
            );
        }
        let label = if *fc >= 1000.0 {
            format!("{:.2}k", fc / 1000.0)
        } else {
            format!("{fc:.0}")
        };
        let lx = left + (i as f64 + 0.5) * gw;
        let ly = top + ph + 14.0;
        s += &format!(
            "<text x=\"{lx:.1}\" y=\"{ly:.1}\" font-size=\"10\" text-anchor=\"end\" transform=\"rotate(-45 {lx:.1} {ly:.1})\">{label}</text>\n"
        );
    }
    s += &format!(
        "<rect x=\"{left}\" y=\"{top}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"black\"/>\n<text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\">1/3-octave band centre frequency [Hz]</text>\n",
        left + pw / 2.0,
        h - 12.0
    );
    for (j, ser) in series.iter().enumerate() {
        let lx = left + 10.0 + j as f64 * 220.0;
        s += &format!(
            "<rect x=\"{lx}\" y=\"{}\" width=\"12\" height=\"12\" fill=\"{}\"/>\n<text x=\"{}\" y=\"{}\" font-size=\"12\">{}</text>\n",
            top + 6.0,
            COLOURS[j % COLOURS.len()],
            lx + 16.0,
            top + 16.0,
            esc(&ser.label)
        );
    }
    s += "</svg>\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bar_chart_has_one_bar_per_finite_value() {
        let svg = bar_chart_svg(
            "t",
            "dB",
            &[100.0, 125.0],
            &[BarSeries {
                label: "a".into(),
                values: vec![10.0, f64::NAN],
            }],
        );
        // background, plot frame, legend box, one bar
        assert_eq!(svg.matches("<rect").count(), 4);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    }
}

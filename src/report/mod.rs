//! The validation report: `report.md`, a self-contained `report.html` (SVG
//! plots inline), `summary.json`, and the plots as SVG files.

pub mod excitation;
pub mod periodic;
pub mod plot;
pub mod track;

use std::path::Path;

use serde_json::json;

use crate::error::Error;
use crate::output::{ensure_dir, write_atomic};
use crate::study::SweepPoint;
use crate::time_domain::RunResult;
use crate::validation::{CaseResult, Category, Comparison, Context, Validation, SMALL_AMPLITUDE_M};
use plot::{render_svg, Chart, Series, Style};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Seven significant digits, scientific outside `[1e-3, 1e5)`.
fn fmt(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e5 || x.abs() < 1e-3 {
        format!("{x:.6e}")
    } else {
        let prec = (6 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.prec$}")
    }
}

fn tolerance_text(c: &CaseResult) -> String {
    let mut parts = Vec::new();
    if let Some(r) = c.rel_tol {
        parts.push(format!("rel {r:e}"));
    }
    if let Some(a) = c.abs_tol {
        parts.push(format!("abs {a:e}"));
    }
    let cmp = match c.comparison {
        Comparison::Equal => "±",
        Comparison::AtLeast => "≥ expected −",
        Comparison::AtMost => "≤ expected +",
    };
    format!("{cmp} {}", parts.join(", "))
}

/// A labelled complex curve over frequency (Hz): legend, style, points.
type Curve = (String, Style, Vec<(f64, num_complex::Complex64)>);

/// A named figure: file stem, caption, SVG text.
pub struct Figure {
    /// File stem (`<stem>.svg`).
    pub stem: String,
    /// Caption.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// The figures of the report from a prepared context.
///
/// # Errors
/// [`Error`] from a receptance evaluation or the plotting backend.
pub fn figures(ctx: &Context) -> Result<Vec<Figure>, Error> {
    let sys = &ctx.system;
    let cfg = &ctx.config;
    let lambda = cfg.excitation.wavelength_m;
    let a = cfg.excitation.amplitude_m;
    let q0 = sys.contact().static_load();
    let mut figs = Vec::new();

    // 1. |dQ/r| along the sweep, TD points at 0.1 um (on a discrete track
    // with its sidebands)
    if sys.track().periodic().is_some() {
        figs.push(periodic::fd_force_transfer(ctx)?);
    } else {
        let (v1, v2) = (
            cfg.study.velocity_min_m_per_s,
            cfg.study.velocity_max_m_per_s,
        );
        let mut fd = Vec::new();
        for i in 0..=300 {
            let f = v1 / lambda + (v2 - v1) / lambda * i as f64 / 300.0;
            let p = crate::frequency::receptance_point(sys, f, f * lambda)?;
            fd.push((f, p.force_per_roughness.norm()));
        }
        let td: Vec<(f64, f64)> = ctx
            .small
            .iter()
            .filter(|((an, _), _)| *an == (SMALL_AMPLITUDE_M * 1e9).round() as u64)
            .map(|(_, p)| {
                (
                    p.summary.excitation_frequency_hz,
                    p.summary.dynamic_force_amplitude_n / SMALL_AMPLITUDE_M,
                )
            })
            .collect();
        let c = Chart::new(
            "Contact force per roughness along the corrugation sweep (V = f lambda)",
            "corrugation frequency f [Hz]",
            "|dQ/r| [N/m]",
        )
        .legend_left()
        .with(Series::new(
            "frequency domain 1/(alpha_w + alpha_r + 1/k_H)",
            fd,
            Style::Line,
            0,
        ))
        .with(Series::new(
            "time domain, 0.1 um: half peak-to-peak / a",
            td,
            Style::Points,
            1,
        ));
        figs.push(Figure {
            stem: "fd_force_transfer".into(),
            caption: format!("|dQ/r| vs corrugation frequency for {} mm corrugation, the velocity moving with it (V = f lambda, {v1}..{v2} m/s); dots: the non-linear solver at 0.1 um.", lambda * 1e3),
            svg: render_svg(&c)?,
        });
    }

    // 2. receptances: the same three curves as magnitude and as phase
    let vref = cfg.excitation.velocity_m_per_s;
    let mut curves: [Curve; 3] = [
        ("wheel alpha_w".into(), Style::Line, Vec::new()),
        ("rail alpha_r, V = 0".into(), Style::Dashed, Vec::new()),
        (
            format!("rail alpha_r, V = {vref} m/s"),
            Style::Line,
            Vec::new(),
        ),
    ];
    for i in 0..=800 {
        let f = 10.0 * 500f64.powf(i as f64 / 800.0);
        let w = TWO_PI * f;
        curves[0].2.push((f, sys.wheel_receptance(w)));
        curves[1].2.push((f, sys.rail_receptance(w, 0.0)?));
        curves[2].2.push((f, sys.rail_receptance(w, vref)?));
    }
    let chart_of =
        |title: &str, y_label: &str, y_log: bool, part: fn(num_complex::Complex64) -> f64| {
            curves.iter().enumerate().fold(
                Chart::new(title, "frequency [Hz]", y_label).log(true, y_log),
                |c, (k, (label, style, pts))| {
                    c.with(Series::new(
                        label,
                        pts.iter().map(|(f, a)| (*f, part(*a))).collect(),
                        *style,
                        k.min(1),
                    ))
                },
            )
        };
    let kh = sys.contact().linear_stiffness();
    let c = chart_of(
        "Receptances at the contact: magnitude",
        "|receptance| [m/N]",
        true,
        |a| a.norm(),
    )
    .with(Series::new(
        "contact 1/k_H",
        vec![(10.0, 1.0 / kh), (5000.0, 1.0 / kh)],
        Style::Dashed,
        5,
    ));
    figs.push(Figure {
        stem: "receptance_magnitude".into(),
        caption: "Magnitude of the wheel receptance, the moving-load rail receptance (stationary and at the reference velocity) and the contact flexibility.".into(),
        svg: render_svg(&c)?,
    });
    let mut c = chart_of(
        "Receptances at the contact: phase",
        "phase [deg]",
        false,
        |a| a.arg().to_degrees(),
    );
    c.y_range = Some((-185.0, 185.0));
    figs.push(Figure {
        stem: "receptance_phase".into(),
        caption: "Phase of the receptances (e^{i omega t}; passive: between 0 and -180 degrees)."
            .into(),
        svg: render_svg(&c)?,
    });

    // the track's own properties (`wheelrail track --out` draws the same)
    let equivalent = ctx.config.track.continuous_equivalent();
    let props =
        crate::track::properties::TrackProperties::compute(sys.track(), equivalent.as_deref())?;
    for (stem, svg) in track::track_charts(&props)? {
        let caption = if stem == "track_receptance" {
            "Stationary rail point receptance of the track (on a discrete track: at mid-span and above a support, beside the continuous track with the same values per length)."
        } else {
            "Track decay rate at the 1/3-octave centre frequencies (the wave carrying most of the rail vibration; on a discrete track the Floquet wave)."
        };
        figs.push(Figure {
            stem,
            caption: caption.into(),
            svg,
        });
    }

    if let Some(r) = &ctx.critical_run {
        figs.extend(fig2_figures(ctx, r)?);
        if let Some(pt) = sys.track().periodic() {
            figs.extend(periodic::support_passing(r, pt.spacing_m())?);
        }
    }
    let pts: Vec<&SweepPoint> = ctx.sweep.iter().collect();
    figs.extend(fig3_figures(&pts, q0, a, lambda)?);
    Ok(figs)
}

/// The paper's Fig. 2 from a run with its history: displacements and
/// contact force over the last four cycles.
///
/// # Errors
/// A plotting error.
pub fn fig2_figures(ctx: &Context, r: &RunResult) -> Result<Vec<Figure>, Error> {
    let sys = &ctx.system;
    let lambda = ctx.config.excitation.wavelength_m;
    let a = ctx.config.excitation.amplitude_m;
    let q0 = sys.contact().static_load();
    let mut figs = Vec::new();
    {
        let h = &r.history;
        let period = lambda / h.velocity;
        let cycles = 4.0;
        let t_end = (h.len() - 1) as f64 * h.dt;
        let t_start = t_end - cycles * period;
        let i0 = (t_start / h.dt).ceil().max(0.0) as usize;
        let d0 = sys.contact().static_compression();
        let zw: Vec<(f64, f64)> = (i0..h.len())
            .map(|i| ((h.t(i) - t_start) * 1e3, h.z_wheel[i] * 1e6))
            .collect();
        let zr: Vec<(f64, f64)> = (i0..h.len())
            .map(|i| ((h.t(i) - t_start) * 1e3, h.z_rail[i] * 1e6))
            .collect();
        let c = Chart::new(
            &format!(
                "Displacements at the moving contact, V = {} m/s ({} um / {} mm)",
                h.velocity,
                a * 1e6,
                lambda * 1e3
            ),
            "time [ms] (last cycles of the steady state)",
            "displacement from the static equilibrium, downwards [um]",
        )
        .with(Series::new("wheel z_w", zw, Style::Line, 0))
        .with(Series::new("rail z_r", zr, Style::Line, 1));
        figs.push(Figure {
            stem: "fig2_displacements".into(),
            caption: format!(
                "Paper's Fig. 2 (top): wheel and rail displacement at the contact at the critical velocity, measured from the static equilibrium (this project's convention; the paper measures from the unloaded position, where the wheel curve sits higher by the static compression delta_0 = {:.1} um).",
                d0 * 1e6
            ),
            svg: render_svg(&c)?,
        });
        let q: Vec<(f64, f64)> = (i0..h.len())
            .map(|i| ((h.t(i) - t_start) * 1e3, h.q[i] / 1e3))
            .collect();
        let t1 = (h.len() - 1 - i0) as f64 * h.dt * 1e3;
        let c = Chart::new(
            &format!("Contact force, V = {} m/s", h.velocity),
            "time [ms] (last cycles of the steady state)",
            "contact force Q [kN]",
        )
        .with(Series::new("Q", q, Style::Line, 1))
        .with(Series::new(
            "static load Q0",
            vec![(0.0, q0 / 1e3), (t1, q0 / 1e3)],
            Style::Dashed,
            5,
        ));
        figs.push(Figure {
            stem: "fig2_contact_force".into(),
            caption: "Paper's Fig. 2 (bottom): contact force over the last cycles at the critical velocity, with the static load.".into(),
            svg: render_svg(&c)?,
        });
    }

    Ok(figs)
}

/// The paper's Fig. 3 from sweep points: force extrema (with the linear
/// prediction and the static load) and the asymmetry ratio vs velocity.
///
/// # Errors
/// A plotting error.
pub fn fig3_figures(
    pts: &[&SweepPoint],
    q0: f64,
    a: f64,
    lambda: f64,
) -> Result<Vec<Figure>, Error> {
    let mut figs = Vec::new();
    if !pts.is_empty() {
        let qmax: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.summary.velocity_m_per_s, p.summary.q_max_n / 1e3))
            .collect();
        let qmin: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.summary.velocity_m_per_s, p.summary.q_min_n / 1e3))
            .collect();
        // on a discrete track the linear prediction is the fundamental of
        // the model with sidebands (the summary's), beside the parametric
        // force of the smooth rail
        let discrete = pts.iter().any(|p| p.summary.q_parametric_max_n.is_some());
        let linear = |p: &SweepPoint, sign: f64| {
            let q = if discrete {
                q0 + sign * p.summary.fd_force_amplitude_n
            } else if sign > 0.0 {
                p.linear.q_max_n
            } else {
                p.linear.q_min_n
            };
            (p.summary.velocity_m_per_s, q / 1e3)
        };
        let lmax: Vec<(f64, f64)> = pts.iter().map(|p| linear(p, 1.0)).collect();
        let lmin: Vec<(f64, f64)> = pts.iter().map(|p| linear(p, -1.0)).collect();
        let parametric = |x: fn(&SweepPoint) -> Option<f64>| -> Vec<(f64, f64)> {
            pts.iter()
                .filter_map(|p| x(p).map(|q| (p.summary.velocity_m_per_s, q / 1e3)))
                .collect()
        };
        let pmax = parametric(|p| p.summary.q_parametric_max_n);
        let pmin = parametric(|p| p.summary.q_parametric_min_n);
        let vmin = pts
            .first()
            .map(|p| p.summary.velocity_m_per_s)
            .unwrap_or(0.0);
        let vmax = pts
            .last()
            .map(|p| p.summary.velocity_m_per_s)
            .unwrap_or(1.0);
        let c = Chart::new(
            &format!(
                "Contact force extrema vs velocity ({} um / {} mm)",
                a * 1e6,
                lambda * 1e3
            ),
            "velocity V [m/s]",
            "contact force [kN]",
        )
        .legend_left()
        .with(Series::new("Q_max (non-linear)", qmax, Style::Line, 1))
        .with(Series::new("Q_min (non-linear)", qmin, Style::Line, 0))
        .with(Series::new(
            if discrete {
                "Q0 +- a|D_0| (frequency domain with sidebands)"
            } else {
                "Q0 +- a|dQ/r| (frequency domain)"
            },
            lmax,
            Style::Dashed,
            3,
        ))
        .with(Series::new("", lmin, Style::Dashed, 3));
        let c = if discrete {
            c.with(Series::new(
                "parametric force, smooth rail (max, min)",
                pmax,
                Style::Line,
                2,
            ))
            .with(Series::new("", pmin, Style::Line, 2))
        } else {
            c
        };
        let c = c.with(Series::new(
            "static load Q0",
            vec![(vmin, q0 / 1e3), (vmax, q0 / 1e3)],
            Style::Dashed,
            5,
        ));
        figs.push(Figure {
            stem: "fig3_force_extrema".into(),
            caption: if discrete {
                "Paper's Fig. 3 (top) on the discrete track: maximum and minimum contact force of the non-linear solution, the band of the parametric force the same case gives on a smooth rail (the support passing alone), the static load, and the fundamental of the linear model with sidebands Q0 +- a|D_0| (dashed)."
            } else {
                "Paper's Fig. 3 (top): maximum and minimum contact force of the non-linear solution, the static load, and the linear frequency-domain prediction Q0 +- a|dQ/r| (dashed)."
            }
            .into(),
            svg: render_svg(&c)?,
        });
        let asym: Vec<(f64, f64)> = pts
            .iter()
            .map(|p| (p.summary.velocity_m_per_s, p.summary.asymmetry))
            .collect();
        let c = Chart::new(
            "Asymmetry ratio (Q_max - Q0) / (Q0 - Q_min) vs velocity",
            "velocity V [m/s]",
            "asymmetry ratio [-]",
        )
        .with(Series::new("non-linear", asym, Style::Line, 2))
        .with(Series::new(
            "linear (= 1)",
            vec![(vmin, 1.0), (vmax, 1.0)],
            Style::Dashed,
            5,
        ));
        figs.push(Figure {
            stem: "fig3_asymmetry".into(),
            caption: "Paper's Fig. 3 (bottom): asymmetry ratio of the contact force.".into(),
            svg: render_svg(&c)?,
        });
    }
    Ok(figs)
}

fn category_title(c: Category) -> &'static str {
    match c {
        Category::Verification => "Verification (closed forms and identities)",
        Category::Validation => "Validation (published results of Mazilu 2014)",
        Category::CrossValidation => "Cross-validation (frequency domain vs time domain)",
        Category::Regression => "Regression (our own earlier output)",
    }
}

/// The report in Markdown; `sections` (Markdown, each starting with a
/// `## ` title) go after the tables of cases.
pub fn markdown(v: &Validation, ctx: &Context, figs: &[Figure], sections: &[String]) -> String {
    let mut s = String::new();
    s.push_str("# wheelrail validation report\n\n");
    s.push_str(&format!(
        "wheelrail {} — {} cases{}, **{} passed, {} failed**, wall time {:.1} s.\n\n",
        env!("CARGO_PKG_VERSION"),
        v.cases.len(),
        if v.quick { " (quick subset)" } else { "" },
        v.passed,
        v.failed,
        v.wall_time_s
    ));
    s.push_str(if ctx.is_default {
        "Configuration: the built-in defaults (MODEL.md §9).\n\n"
    } else {
        "Configuration: a user configuration (regression cases skipped; paper cases compare it with the published reference case).\n\n"
    });
    if let Some(h) = ctx.headline() {
        s.push_str(&format!(
            "Non-linear sweep ({} velocities): critical velocity {} m/s (refined {:.2} m/s), Q_max {:.3} kN, Q_min {:.3} kN, asymmetry {:.4}.\n\n",
            ctx.sweep.len(),
            h.critical_velocity_m_per_s,
            h.critical_velocity_refined_m_per_s,
            h.q_max_n / 1e3,
            h.q_min_n / 1e3,
            h.asymmetry
        ));
    }
    for (v, e) in &ctx.sweep_failures {
        s.push_str(&format!("- sweep point {v} m/s failed: {e}\n"));
    }
    for cat in [
        Category::Verification,
        Category::CrossValidation,
        Category::Validation,
        Category::Regression,
    ] {
        let rows: Vec<&CaseResult> = v.cases.iter().filter(|c| c.category == cat).collect();
        if rows.is_empty() {
            continue;
        }
        s.push_str(&format!("## {}\n\n", category_title(cat)));
        s.push_str("| case | quantity | unit | expected | got | distance | tolerance | pass |\n|---|---|---|---|---|---|---|---|\n");
        for c in rows {
            let mark = if c.skipped {
                "skipped"
            } else if c.pass {
                "pass"
            } else {
                "**FAIL**"
            };
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {:.2e} | {} | {} |\n",
                c.name,
                // a bar inside a cell (|dQ/r|) would end it
                c.quantity.replace('|', "\\|"),
                c.unit,
                fmt(c.expected),
                fmt(c.got),
                c.distance,
                tolerance_text(c),
                mark
            ));
        }
        s.push('\n');
    }
    for sec in sections {
        s.push_str(sec);
    }
    s.push_str("## Tolerances and sources\n\n");
    let mut seen = std::collections::BTreeSet::new();
    for c in &v.cases {
        let base = c.name.split("_v").next().unwrap_or(&c.name).to_string();
        if !seen.insert(base.clone()) {
            continue;
        }
        let loose = c.rel_tol.unwrap_or(0.0) > 1e-3
            || (c.expected != 0.0 && c.abs_tol.unwrap_or(0.0) / c.expected.abs() > 1e-3);
        s.push_str(&format!(
            "- **{base}**{}: {}; source: {}{}\n",
            if loose { " (tolerance above 1e-3)" } else { "" },
            c.reason,
            c.source,
            if c.detail.is_empty() {
                String::new()
            } else {
                format!(" ({})", c.detail)
            }
        ));
    }
    s.push_str("\n## Figures\n\n");
    for f in figs {
        s.push_str(&format!(
            "![{}]({}.svg)\n\n{}\n\n",
            f.stem, f.stem, f.caption
        ));
    }
    s
}

fn html_escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A Markdown section of [`markdown`] as HTML: its title, its table and its
/// paragraphs (the subset of Markdown the sections use).
fn section_html(md: &str) -> String {
    let mut s = String::new();
    let mut in_table = false;
    for line in md.lines() {
        if let Some(t) = line.strip_prefix("## ") {
            s.push_str(&format!("<h2>{}</h2>\n", html_escape(t)));
        } else if line.starts_with("|---") {
            continue;
        } else if let Some(row) = line.strip_prefix('|') {
            if !in_table {
                s.push_str("<table>\n");
                in_table = true;
            }
            let cells: Vec<String> = row
                .trim_end_matches('|')
                .split('|')
                .map(|c| format!("<td>{}</td>", html_escape(c.trim()).replace('`', "")))
                .collect();
            s.push_str(&format!("<tr>{}</tr>\n", cells.join("")));
        } else {
            if in_table {
                s.push_str("</table>\n");
                in_table = false;
            }
            if !line.trim().is_empty() {
                s.push_str(&format!("<p>{}</p>\n", html_escape(line)));
            }
        }
    }
    if in_table {
        s.push_str("</table>\n");
    }
    s
}

/// The report as one self-contained HTML page (the SVG plots inline);
/// `sections` as for [`markdown`].
pub fn html(md_body: &str, v: &Validation, figs: &[Figure], sections: &[String]) -> String {
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>wheelrail validation report</title>\n<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}table{border-collapse:collapse;font-size:13px;margin-bottom:1.5em}td,th{border:1px solid #ccc;padding:3px 6px;text-align:left}th{background:#f0f0f0}.fail{background:#fdd;font-weight:bold}.pass{color:#070}.skip{color:#777}figure{margin:1.5em 0}figcaption{font-size:13px;color:#444;max-width:760px}</style></head><body>\n");
    s.push_str("<h1>wheelrail validation report</h1>\n");
    let first = md_body.lines().nth(2).unwrap_or("");
    s.push_str(&format!(
        "<p>{}</p>\n",
        html_escape(&first.replace("**", ""))
    ));
    for cat in [
        Category::Verification,
        Category::CrossValidation,
        Category::Validation,
        Category::Regression,
    ] {
        let rows: Vec<&CaseResult> = v.cases.iter().filter(|c| c.category == cat).collect();
        if rows.is_empty() {
            continue;
        }
        s.push_str(&format!("<h2>{}</h2>\n<table><tr><th>case</th><th>quantity</th><th>unit</th><th>expected</th><th>got</th><th>distance</th><th>tolerance</th><th>pass</th></tr>\n", category_title(cat)));
        for c in rows {
            let (cls, mark) = if c.skipped {
                ("skip", "skipped")
            } else if c.pass {
                ("pass", "pass")
            } else {
                ("fail", "FAIL")
            };
            s.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2e}</td><td>{}</td><td class=\"{cls}\">{mark}</td></tr>\n",
                html_escape(&c.name),
                html_escape(&c.quantity),
                html_escape(&c.unit),
                fmt(c.expected),
                fmt(c.got),
                c.distance,
                html_escape(&tolerance_text(c)),
            ));
        }
        s.push_str("</table>\n");
    }
    for sec in sections {
        s.push_str(&section_html(sec));
    }
    s.push_str("<h2>Figures</h2>\n");
    for f in figs {
        s.push_str(&format!(
            "<figure id=\"{}\">{}<figcaption>{}</figcaption></figure>\n",
            f.stem,
            f.svg,
            html_escape(&f.caption)
        ));
    }
    s.push_str("<h2>Tolerances and sources</h2>\n<ul>\n");
    if let Some(sec) = md_body.split("## Tolerances and sources\n\n").nth(1) {
        for line in sec.lines().take_while(|l| !l.starts_with("## ")) {
            if let Some(item) = line.strip_prefix("- ") {
                s.push_str(&format!(
                    "<li>{}</li>\n",
                    html_escape(&item.replace("**", ""))
                ));
            }
        }
    }
    s.push_str("</ul>\n</body></html>\n");
    s
}

/// The machine-readable summary (`summary.json` of `validate`).
pub fn summary_json(v: &Validation, ctx: &Context) -> serde_json::Value {
    json!({
        "version": env!("CARGO_PKG_VERSION"),
        "quick": v.quick,
        "default_configuration": ctx.is_default,
        "passed": v.passed,
        "failed": v.failed,
        "wall_time_s": v.wall_time_s,
        "sweep_headline": ctx.headline(),
        "sweep_failures": ctx.sweep_failures.iter().map(|(v, e)| json!({"velocity_m_per_s": v, "error": e})).collect::<Vec<_>>(),
        "cases": v.cases,
    })
}

/// Writes the report files into `dir` (each atomically) and returns its
/// figures (the study writes them next to its CSV files too).
///
/// # Errors
/// [`Error::Io`] or a plotting error.
pub fn write_report(dir: &Path, v: &Validation, ctx: &Context) -> Result<Vec<Figure>, Error> {
    ensure_dir(dir)?;
    let figs = figures(ctx)?;
    let f_pp = ctx
        .system
        .track()
        .periodic()
        .map(|p| p.pinned_pinned_frequency_hz());
    let sections: Vec<String> = periodic::paper_question(ctx, f_pp)?.into_iter().collect();
    let md = markdown(v, ctx, &figs, &sections);
    let page = html(&md, v, &figs, &sections);
    for f in &figs {
        write_atomic(&dir.join(format!("{}.svg", f.stem)), f.svg.as_bytes())?;
    }
    write_atomic(&dir.join("report.md"), md.as_bytes())?;
    write_atomic(&dir.join("report.html"), page.as_bytes())?;
    let js = serde_json::to_string_pretty(&summary_json(v, ctx)).map_err(|e| Error::Io {
        path: "summary.json".into(),
        source: std::io::Error::other(e.to_string()),
    })?;
    write_atomic(&dir.join("summary.json"), js.as_bytes())?;
    Ok(figs)
}

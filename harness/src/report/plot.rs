//! Pictures for the report as inline SVG (no scripts, no files to fetch): heat maps of relative
//! error on a logarithmic colour scale.

use super::text::escape;
use crate::study::lights::HeatMap;

/// The colour of t ∈ [0, 1]: dark blue (small error) through green and yellow to red (large).
fn colour(t: f64) -> String {
    let stops = [
        (0.0, (33.0, 40.0, 110.0)),
        (0.35, (40.0, 150.0, 140.0)),
        (0.65, (240.0, 220.0, 60.0)),
        (1.0, (200.0, 30.0, 30.0)),
    ];
    let t = t.clamp(0.0, 1.0);
    let k = stops.windows(2).position(|w| t <= w[1].0).unwrap_or(2);
    let ((t0, c0), (t1, c1)) = (stops[k], stops[k + 1]);
    let f = (t - t0) / (t1 - t0);
    let mix = |a: f64, b: f64| (a + f * (b - a)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(c0.0, c1.0),
        mix(c0.1, c1.1),
        mix(c0.2, c1.2)
    )
}

/// Decades the colour scale spans: relative errors from 10⁻⁴ (and below) to 10⁰ (and above).
const DECADES: (f64, f64) = (-4.0, 0.0);

/// A heat map: cells coloured by log₁₀ of the relative error, with axes and a colour key.
pub fn heat_map_svg(m: &HeatMap) -> String {
    let (nx, ny) = (m.x.len(), m.y.len());
    let (cw, ch) = (22.0, 16.0);
    let (left, top) = (70.0, 30.0);
    let (w, h) = (left + cw * nx as f64 + 120.0, top + ch * ny as f64 + 50.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"11\">\
<text x=\"{left}\" y=\"16\" font-size=\"12\">{}</text>",
        escape(&m.title)
    );
    for j in 0..ny {
        for i in 0..nx {
            let v = m.values[j * nx + i];
            let (x, y) = (left + cw * i as f64, top + ch * (ny - 1 - j) as f64);
            let (fill, tip) = if v.is_nan() {
                ("#ddd".to_string(), "dark".to_string())
            } else {
                let t = (v.max(1e-300).log10() - DECADES.0) / (DECADES.1 - DECADES.0);
                (colour(t), format!("{v:.2e}"))
            };
            s.push_str(&format!(
                "<rect x=\"{x}\" y=\"{y}\" width=\"{cw}\" height=\"{ch}\" fill=\"{fill}\"><title>x {:.3}, y {:.3}: {tip}</title></rect>",
                m.x[i], m.y[j]
            ));
        }
    }
    // axes: first, middle and last cell centres
    for &i in &[0, nx / 2, nx - 1] {
        let x = left + cw * (i as f64 + 0.5);
        s.push_str(&format!(
            "<text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">{:.2}</text>",
            top + ch * ny as f64 + 14.0,
            m.x[i]
        ));
    }
    for &j in &[0, ny / 2, ny - 1] {
        let y = top + ch * (ny - 1 - j) as f64 + ch * 0.7;
        s.push_str(&format!(
            "<text x=\"{}\" y=\"{y}\" text-anchor=\"end\">{:.3}</text>",
            left - 4.0,
            m.y[j]
        ));
    }
    s.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
        left + cw * nx as f64 / 2.0,
        top + ch * ny as f64 + 32.0,
        escape(&m.x_label)
    ));
    s.push_str(&format!(
        "<text x=\"12\" y=\"{}\" transform=\"rotate(-90 12 {})\" text-anchor=\"middle\">{}</text>",
        top + ch * ny as f64 / 2.0,
        top + ch * ny as f64 / 2.0,
        escape(&m.y_label)
    ));
    // colour key
    let kx = left + cw * nx as f64 + 20.0;
    let steps = 20;
    for k in 0..steps {
        let t = k as f64 / (steps - 1) as f64;
        let y = top + ch * ny as f64 * (1.0 - (k + 1) as f64 / steps as f64);
        s.push_str(&format!(
            "<rect x=\"{kx}\" y=\"{y}\" width=\"14\" height=\"{}\" fill=\"{}\"/>",
            ch * ny as f64 / steps as f64 + 0.5,
            colour(t)
        ));
    }
    for (t, label) in [(0.0, "≤1e-4"), (0.5, "1e-2"), (1.0, "≥1")] {
        let y = top + ch * ny as f64 * (1.0 - t) + 4.0;
        s.push_str(&format!(
            "<text x=\"{}\" y=\"{y}\">{label}</text>",
            kx + 18.0
        ));
    }
    s.push_str("</svg>");
    s
}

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

/// One approximation on an error-against-cost plot: its label, what it costs (in the plot's
/// unit), its error, and whether the cost is the CPU's (drawn hollow: not comparable with the
/// GPU's).
pub struct CostPoint {
    pub label: String,
    pub cost: f64,
    pub error: f64,
    pub cpu: bool,
}

/// Which points are on the Pareto front of error against cost: no other point is at most as
/// costly and at most as wrong, and better in one of the two. Points of the CPU and the GPU are
/// compared only among themselves.
pub fn pareto_front(points: &[&CostPoint]) -> Vec<bool> {
    points
        .iter()
        .map(|p| {
            !points.iter().any(|q| {
                q.cpu == p.cpu
                    && q.cost <= p.cost
                    && q.error <= p.error
                    && (q.cost < p.cost || q.error < p.error)
            })
        })
        .collect()
}

/// Error against cost on log-log axes, the cost axis labelled `cost_label`, the Pareto front
/// joined and its points labelled in bold.
pub fn pareto_svg(title: &str, cost_label: &str, points: &[CostPoint]) -> String {
    let points: Vec<&CostPoint> = points
        .iter()
        .filter(|p| p.cost > 0.0 && p.error > 0.0 && p.cost.is_finite() && p.error.is_finite())
        .collect();
    let (w, h, left, top, pw, ph) = (720.0, 300.0, 60.0, 28.0, 330.0, 220.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"sans-serif\" font-size=\"11\">\
<text x=\"{left}\" y=\"16\" font-size=\"12\">{}</text>",
        escape(title)
    );
    if points.is_empty() {
        return s + "</svg>";
    }
    let decades = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x.log10()), hi.max(x.log10()))
        });
        (lo.floor(), hi.ceil().max(lo.floor() + 1.0))
    };
    let (x0, x1) = decades(&mut points.iter().map(|p| p.cost));
    let (y0, y1) = decades(&mut points.iter().map(|p| p.error));
    let px = |ns: f64| left + pw * (ns.log10() - x0) / (x1 - x0);
    let py = |e: f64| top + ph * (1.0 - (e.log10() - y0) / (y1 - y0));
    s.push_str(&format!(
        "<rect x=\"{left}\" y=\"{top}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#999\"/>"
    ));
    for d in x0 as i32..=x1 as i32 {
        let x = px(10f64.powi(d));
        s.push_str(&format!(
            "<line x1=\"{x}\" y1=\"{top}\" x2=\"{x}\" y2=\"{}\" stroke=\"#eee\"/><text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">10<tspan dy=\"-5\" font-size=\"8\">{d}</tspan></text>",
            top + ph,
            top + ph + 14.0
        ));
    }
    for d in y0 as i32..=y1 as i32 {
        let y = py(10f64.powi(d));
        s.push_str(&format!(
            "<line x1=\"{left}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#eee\"/><text x=\"{}\" y=\"{}\" text-anchor=\"end\">10<tspan dy=\"-5\" font-size=\"8\">{d}</tspan></text>",
            left + pw,
            left - 4.0,
            y + 4.0
        ));
    }
    s.push_str(&format!(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\
<text x=\"14\" y=\"{}\" transform=\"rotate(-90 14 {})\" text-anchor=\"middle\">mean relative error</text>",
        left + pw / 2.0,
        top + ph + 30.0,
        escape(cost_label),
        top + ph / 2.0,
        top + ph / 2.0
    ));
    let front = pareto_front(&points);
    for cpu in [false, true] {
        let mut on: Vec<&CostPoint> = points
            .iter()
            .copied()
            .zip(&front)
            .filter(|(p, &f)| f && p.cpu == cpu)
            .map(|(p, _)| p)
            .collect();
        on.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        let path: Vec<String> = on
            .iter()
            .map(|p| format!("{:.1},{:.1}", px(p.cost), py(p.error)))
            .collect();
        if path.len() > 1 {
            s.push_str(&format!(
                "<polyline points=\"{}\" fill=\"none\" stroke=\"#c33\" stroke-width=\"1.5\"{}/>",
                path.join(" "),
                if cpu { " stroke-dasharray=\"4 3\"" } else { "" }
            ));
        }
    }
    for (k, (p, &f)) in points.iter().zip(&front).enumerate() {
        let (x, y) = (px(p.cost), py(p.error));
        let fill = if p.cpu {
            "none"
        } else if f {
            "#c33"
        } else {
            "#36c"
        };
        let stroke = if f { "#c33" } else { "#36c" };
        s.push_str(&format!(
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{fill}\" stroke=\"{stroke}\"><title>{}: {:.1} ns, {:.2e}</title></circle>",
            escape(&p.label),
            p.cost,
            p.error
        ));
        // labels in a column on the right, each joined to its point
        let ly = top + 10.0 + k as f64 * (ph / points.len().max(1) as f64);
        s.push_str(&format!(
            "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{}\" y2=\"{}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{}\"{}>{}</text>",
            left + pw + 8.0,
            ly - 3.0,
            left + pw + 10.0,
            ly,
            if f { " font-weight=\"bold\"" } else { "" },
            escape(&p.label)
        ));
    }
    s.push_str("</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(label: &str, cost: f64, error: f64, cpu: bool) -> CostPoint {
        CostPoint {
            label: label.into(),
            cost,
            error,
            cpu,
        }
    }

    #[test]
    fn the_front_keeps_what_nothing_beats_at_its_cost() {
        let points = [
            p("cheap, rough", 1.0, 1e-1, false),
            p("dominated", 2.0, 2e-1, false),
            p("dear, exact", 10.0, 1e-3, false),
            p("same cost, worse", 10.0, 1e-2, false),
            // the CPU's point is better than every GPU point but is its own front
            p("monte carlo", 0.5, 1e-4, true),
        ];
        let refs: Vec<&CostPoint> = points.iter().collect();
        assert_eq!(pareto_front(&refs), [true, false, true, false, true]);
        let svg = pareto_svg("t", "ns per evaluation", &points);
        assert_eq!(svg.matches("<circle").count(), 5);
        assert_eq!(svg.matches("font-weight=\"bold\"").count(), 3);
    }
}

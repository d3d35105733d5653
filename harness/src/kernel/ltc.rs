//! The kernels of shaders/ltc.wgsl, with pbrcheck's LTC table.

#![allow(non_snake_case)]

use super::domains::*;
use super::entry::{cat, twin, v3, Domain, Kernel, F, V};
use crate::cases::{Light, Surface};
use crate::shader::Ty;

const LTC: &[&str] = &["common.wgsl", "brdf.wgsl", "area.wgsl", "ltc.wgsl"];

/// pbrcheck's LTC table, fitted once per process on first use (16 × 16 over r ∈ [0.2, 1] and
/// ⟨n·v⟩, about 2 s on two cores).
pub fn ltc_table() -> &'static cpu_ref::ltc::LtcTable {
    static TABLE: std::sync::OnceLock<cpu_ref::ltc::LtcTable> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| cpu_ref::ltc::LtcTable::fit(16, 0.2, 1024, 300))
}

/// The case's LTC (M's free entries) from the table, as a filtered lookup gives it.
pub(super) fn ltc_of(s: &Surface) -> cpu_ref::ltc::Ltc {
    ltc_table()
        .lookup(s.r() as f64, s.v()[2].clamp(0.0, 1.0) as f64)
        .0
}

/// M⁻¹'s columns for the case, in f32.
pub(super) fn ltc_inverse(s: &Surface) -> [[f32; 3]; 3] {
    ltc_of(s)
        .inverse_columns()
        .map(|c| [c.x as f32, c.y as f32, c.z as f32])
}

const LTC_PARAMS: &[(&str, Ty)] = &[
    ("n", V),
    ("v", V),
    ("to_light", V),
    ("right", V),
    ("up", V),
    ("half_width", F),
    ("half_height", F),
    ("m_inv_x", V),
    ("m_inv_y", V),
    ("m_inv_z", V),
];

/// LTC from behind: M⁻¹ keeps the orientation (det M > 0), so the transformed rectangle is behind
/// too and the form factor's facing test gives an exact 0, where that test is determinate. M⁻¹
/// may turn a rectangle well clear of edge-on into one nearly edge-on (it squashes the lobe's
/// frame), so the transformed rectangle must itself be 2⁻⁷ clear of edge-on, as not_edge_on asks
/// of the original: its corners carry about 60u (the frame's dot products and the transform's
/// sums) times M⁻¹'s condition number, far inside that band.
fn ltc_transformed_not_edge_on(s: &Surface, light: &Light) -> bool {
    let m = ltc_inverse(s).map(f64s);
    let (dot, cross) = (dot3, cross3);
    let v = f64s(s.v());
    let len = (v[0] * v[0] + v[1] * v[1]).sqrt();
    // the view's frame as ltc.wgsl builds it, n = +z
    let t1 = if len * len > 1e-12 {
        [v[0] / len, v[1] / len, 0.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let t2 = [-t1[1], t1[0], 0.0];
    let transform = |p: [f64; 3]| {
        let (x, y, z) = (dot(p, t1), dot(p, t2), p[2]);
        [0, 1, 2].map(|i| m[0][i] * x + m[1][i] * y + m[2][i] * z)
    };
    let scaled = |a: [f32; 3], s: f32| f64s(a).map(|x| x * s as f64);
    let c = transform(f64s(light.to_light()));
    let w = transform(scaled(light.orientation().right, light.half_width()));
    let h = transform(scaled(light.orientation().up, light.half_height()));
    let face = cross(w, h);
    let cos = dot(c, face) / (dot(c, c).sqrt() * dot(face, face).sqrt());
    // The frame's t1 = normalize(v − n ⟨n·v⟩) carries 12u / sin θv (v − n ⟨n·v⟩ cancels to
    // sin θv, each component known to 12u): near normal view it tilts, and M⁻¹ magnifies the tilt
    // of the transformed points by up to its condition number |M⁻¹| |M| (Frobenius norms). Held
    // to 2⁻⁹, far inside the 2⁻⁷ margin. At sin θv ≈ 1e-6 the frame switches to a fixed
    // perpendicular (exact), and the switch's test may go either way.
    let frobenius = |c: &[[f64; 3]; 3]| c.iter().flatten().map(|x| x * x).sum::<f64>().sqrt();
    // M = [[a, 0, b], [0, c, 0], [d, 0, 1]]
    let l = ltc_of(s);
    let m_norm = (l.a * l.a + l.b * l.b + l.c * l.c + l.d * l.d + 1.0).sqrt();
    let condition = frobenius(&m) * m_norm;
    let tilt = if len * len > 1e-12 {
        12.0 * U / len
    } else {
        0.0
    };
    let clear_of_switch = (len - 1e-6).abs() > 0.5e-6;
    cos.abs() >= 1.0 / 128.0 && clear_of_switch && tilt * condition <= 1.0 / 512.0
}

const LTC_BEHIND: Domain = Domain {
    contains: |s, light| (RECTANGLE_BEHIND.contains)(s, light) && ltc_transformed_not_edge_on(s, light),
    describe: "only seen from behind (E = 0, exact), the rectangle after M⁻¹ not within 2⁻⁷ of edge-on either, and the view not so near the normal that the view's frame tilts by more than 2⁻⁹ / cond(M): in front, the form factor's acos is bounded by WGSL only to 4096 ULP",
};

/// Every kernel of ltc.wgsl.
pub fn ltc_kernels() -> Vec<Kernel> {
    vec![Kernel {
        name: "ltc_rectangle",
        files: LTC,
        params: LTC_PARAMS,
        result: F,
        args: |s, light| {
            let m = ltc_inverse(s);
            cat(&[
                &s.n(),
                &s.v(),
                &light.to_light(),
                &light.orientation().right,
                &light.orientation().up,
                &[light.half_width(), light.half_height()],
                &m[0],
                &m[1],
                &m[2],
            ])
        },
        twin: twin!(|a| cpu_ref::ltc::ltc_rectangle(
            v3(a, 0),
            v3(a, 3),
            v3(a, 6),
            v3(a, 9),
            v3(a, 12),
            a[15],
            a[16],
            v3(a, 17),
            v3(a, 20),
            v3(a, 23)
        )),
        defined: RECTANGLE,
        domain: LTC_BEHIND,
        ..Kernel::DEFAULTS
    }]
}

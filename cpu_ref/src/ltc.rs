//! Linearly transformed cosines (Heitz, Dupuy, Hill & Neubelt 2016): the specular lobe
//! D V ⟨n·l⟩ / E of the standard model (F = 1, normalized by its albedo E) approximated by a
//! clamped cosine under a 3 × 3 linear transform M, so that its integral over a polygon is the
//! polygon's form factor after M⁻¹. This file fits pbrcheck's own table of M over (r, ⟨n·v⟩)
//! and evaluates the rectangle integral; the twin of shaders/ltc.wgsl.
//!
//! Frame: n = +z, v in the xz-plane. For an isotropic lobe M = [[a, 0, b], [0, c, 0], [d, 0, 1]]
//! (Heitz et al., section 4.2); its overall scale does not change the distribution.
#![allow(clippy::too_many_arguments)]

use crate::area::rectangle_light_illuminance_exact;
use crate::brdf::{V_SmithGGXCorrelated, D_GGX};
use crate::truth::albedo::specular_albedo;
use crate::truth::sampling::{
    ggx_visible_pdf, sample_cosine, sample_ggx_visible, sample_sphere, Rng,
};
use std::f64::consts::PI;
use wgsl_cpu::vec3::{cross, dot, normalize, Vec3};
use wgsl_cpu::Real;

type V = Vec3<f64>;

/// M's free entries (a, b, c, d).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ltc {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
}

impl Ltc {
    pub const COSINE: Ltc = Ltc {
        a: 1.0,
        b: 0.0,
        c: 1.0,
        d: 0.0,
    };
    /// M⁻¹ as three columns.
    pub fn inverse_columns(&self) -> [V; 3] {
        // M = [[a, 0, b], [0, c, 0], [d, 0, 1]]: the xz block inverts as a 2 × 2
        let det = self.a - self.b * self.d;
        [
            Vec3::new(1.0 / det, 0.0, -self.d / det),
            Vec3::new(0.0, 1.0 / self.c, 0.0),
            Vec3::new(-self.b / det, 0.0, self.a / det),
        ]
    }
    fn apply_inverse(&self, w: V) -> V {
        let m = self.inverse_columns();
        m[0].scale(w.x) + m[1].scale(w.y) + m[2].scale(w.z)
    }
    /// The distribution's density at the unit direction w: D_o(M⁻¹w/|M⁻¹w|) |det M⁻¹| / |M⁻¹w|³,
    /// D_o = ⟨z⟩⁺ / π.
    pub fn density(&self, w: V) -> f64 {
        let o = self.apply_inverse(w);
        let len = dot(o, o).sqrt();
        let det_inv = 1.0 / ((self.a - self.b * self.d) * self.c);
        (o.z / len).max(0.0) / PI * det_inv.abs() / (len * len * len)
    }
}

/// The normalized target lobe D V ⟨n·l⟩ / E at l (F = 1).
fn target(v: V, l: V, a: f64, albedo: f64) -> f64 {
    if l.z <= 0.0 {
        return 0.0;
    }
    let h = normalize(v + l);
    D_GGX(h.z, a) * V_SmithGGXCorrelated(v.z, l.z, a) * l.z / albedo
}

/// Directions to measure a fit on, fixed per (r, ⟨n·v⟩): 45% from the lobe's visible normals, 45%
/// cosine-distributed (to see where the fit is wide), 10% over the whole sphere (to see what the
/// fit puts below the horizon, where the lobe has nothing); each with the mixture's density.
fn fit_samples(v: V, a: f64, n: usize, seed: u64) -> Vec<(V, f64)> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let (u0, u1, u2) = (rng.uniform(), rng.uniform(), rng.uniform());
        let l = if u0 < 0.45 {
            match sample_ggx_visible(v, a, u1, u2) {
                Some((l, _)) => l,
                None => continue,
            }
        } else if u0 < 0.9 {
            sample_cosine(u1, u2).0
        } else {
            sample_sphere(u1, u2).0
        };
        let pdf = 0.45 * ggx_visible_pdf(v, l, a) + 0.45 * l.z.max(0.0) / PI + 0.1 / (4.0 * PI);
        if pdf > 0.0 {
            out.push((l, pdf));
        }
    }
    out
}

/// ∫ |D_ltc − f| estimated over the samples' directions (the L1 distance of the two densities,
/// ∈ [0, 2]), and ∫ (D_ltc − f)².
fn errors(m: &Ltc, samples: &[(V, f64)], targets: &[f64]) -> (f64, f64) {
    let (mut l1, mut l2) = (0.0, 0.0);
    for ((l, pdf), f) in samples.iter().zip(targets) {
        let e = m.density(*l) - f;
        l1 += e.abs() / pdf;
        l2 += e * e / pdf;
    }
    let n = samples.len() as f64;
    (l1 / n, l2 / n)
}

/// Nelder–Mead (1965) over (ln a, b, ln c, d) from `start`.
fn minimize(start: Ltc, f: &dyn Fn(&Ltc) -> f64, iterations: usize) -> Ltc {
    let to = |x: &[f64; 4]| Ltc {
        a: x[0].exp(),
        b: x[1],
        c: x[2].exp(),
        d: x[3],
    };
    let x0 = [start.a.ln(), start.b, start.c.ln(), start.d];
    let mut simplex: Vec<([f64; 4], f64)> = (0..5)
        .map(|i| {
            let mut x = x0;
            if i > 0 {
                x[i - 1] += 0.1;
            }
            (x, f(&to(&x)))
        })
        .collect();
    for _ in 0..iterations {
        simplex.sort_by(|p, q| p.1.total_cmp(&q.1));
        let mut centroid = [0.0; 4];
        for (x, _) in &simplex[..4] {
            for k in 0..4 {
                centroid[k] += x[k] / 4.0;
            }
        }
        let worst = simplex[4];
        let along = |t: f64| {
            let mut x = [0.0; 4];
            for k in 0..4 {
                x[k] = centroid[k] + t * (worst.0[k] - centroid[k]);
            }
            (x, f(&to(&x)))
        };
        let reflected = along(-1.0);
        if reflected.1 < simplex[0].1 {
            let expanded = along(-2.0);
            simplex[4] = if expanded.1 < reflected.1 {
                expanded
            } else {
                reflected
            };
        } else if reflected.1 < simplex[3].1 {
            simplex[4] = reflected;
        } else {
            let contracted = along(0.5);
            if contracted.1 < worst.1 {
                simplex[4] = contracted;
            } else {
                let best = simplex[0].0;
                for p in simplex.iter_mut().skip(1) {
                    for (x, b) in p.0.iter_mut().zip(best) {
                        *x = b + 0.5 * (*x - b);
                    }
                    p.1 = f(&to(&p.0));
                }
            }
        }
    }
    simplex.sort_by(|p, q| p.1.total_cmp(&q.1));
    to(&simplex[0].0)
}

/// A fitted table over perceptual roughness r (rows, from `r_min` to 1) and ⟨n·v⟩ (columns,
/// from 1/(2n) to 1 − 1/(2n): cell centres, the ends excluded where the lobe degenerates).
#[derive(Clone, Debug)]
pub struct LtcTable {
    pub size: usize,
    pub r_min: f64,
    pub entries: Vec<Ltc>,
    /// The lobe's albedo E(r, ⟨n·v⟩) by quadrature, the norm the integral is scaled by.
    pub albedo: Vec<f64>,
    /// Each fit's L1 distance ∫ |D_ltc − D V ⟨n·l⟩ / E| (0 is perfect, 2 is disjoint).
    pub fit_error: Vec<f64>,
}

impl LtcTable {
    pub fn roughness(&self, i: usize) -> f64 {
        self.r_min + (1.0 - self.r_min) * i as f64 / (self.size - 1) as f64
    }
    pub fn cos_view(&self, j: usize) -> f64 {
        (j as f64 + 0.5) / self.size as f64
    }

    /// Fit every entry: each row of ⟨n·v⟩ from r = 1 (a cosine-like lobe) down, each fit starting
    /// from the one before it.
    pub fn fit(size: usize, r_min: f64, samples: usize, iterations: usize) -> LtcTable {
        use std::sync::Mutex;
        let table = Mutex::new(LtcTable {
            size,
            r_min,
            entries: vec![Ltc::COSINE; size * size],
            albedo: vec![0.0; size * size],
            fit_error: vec![0.0; size * size],
        });
        let probe = LtcTable {
            size,
            r_min,
            entries: vec![],
            albedo: vec![],
            fit_error: vec![],
        };
        std::thread::scope(|s| {
            for j in 0..size {
                let (table, probe) = (&table, &probe);
                s.spawn(move || {
                    let mu = probe.cos_view(j);
                    let v = Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu);
                    let mut m = Ltc::COSINE;
                    for i in (0..size).rev() {
                        let r = probe.roughness(i);
                        let a = r * r;
                        let albedo = specular_albedo(r, mu, 128).value;
                        let smp = fit_samples(v, a, samples, (i * size + j) as u64);
                        let tgt: Vec<f64> =
                            smp.iter().map(|(l, _)| target(v, *l, a, albedo)).collect();
                        // the L1 distance itself is the objective (Nelder–Mead needs no gradient);
                        // a restart from the result escapes a collapsed simplex
                        m = minimize(m, &|c| errors(c, &smp, &tgt).0, iterations);
                        m = minimize(m, &|c| errors(c, &smp, &tgt).0, iterations);
                        // the error reported is measured on other directions than the fit's
                        let check = fit_samples(v, a, samples, 1_000_000 + (i * size + j) as u64);
                        let ct: Vec<f64> = check
                            .iter()
                            .map(|(l, _)| target(v, *l, a, albedo))
                            .collect();
                        let err = errors(&m, &check, &ct).0;
                        let mut t = table.lock().unwrap();
                        t.entries[i * size + j] = m;
                        t.albedo[i * size + j] = albedo;
                        t.fit_error[i * size + j] = err;
                    }
                });
            }
        });
        table.into_inner().unwrap()
    }

    /// Bilinear interpolation of the entries and the albedo at (r, ⟨n·v⟩), clamped to the table,
    /// as a GPU's filtered texture lookup would give it.
    pub fn lookup(&self, r: f64, cos_view: f64) -> (Ltc, f64) {
        let n = self.size;
        let x = ((r - self.r_min) / (1.0 - self.r_min) * (n - 1) as f64).clamp(0.0, (n - 1) as f64);
        let y = (cos_view * n as f64 - 0.5).clamp(0.0, (n - 1) as f64);
        let (i0, j0) = (x.floor() as usize, y.floor() as usize);
        let (i1, j1) = ((i0 + 1).min(n - 1), (j0 + 1).min(n - 1));
        let (fx, fy) = (x - i0 as f64, y - j0 as f64);
        let w = [
            (1.0 - fx) * (1.0 - fy),
            fx * (1.0 - fy),
            (1.0 - fx) * fy,
            fx * fy,
        ];
        let ids = [i0 * n + j0, i1 * n + j0, i0 * n + j1, i1 * n + j1];
        let mut m = Ltc {
            a: 0.0,
            b: 0.0,
            c: 0.0,
            d: 0.0,
        };
        let mut e = 0.0;
        for (k, &id) in ids.iter().enumerate() {
            let t = self.entries[id];
            m.a += w[k] * t.a;
            m.b += w[k] * t.b;
            m.c += w[k] * t.c;
            m.d += w[k] * t.d;
            e += w[k] * self.albedo[id];
        }
        (m, e)
    }
}

/// ∫ D_ltc over a one-sided rectangle (centre to_light, axes right and up, half extents), with
/// M⁻¹ given by its columns in the frame (t1, t2, n) of the view: the form factor of the
/// transformed rectangle, clipped to the horizon, over π.
pub fn ltc_rectangle<R: Real>(
    n: Vec3<R>,
    v: Vec3<R>,
    to_light: Vec3<R>,
    right: Vec3<R>,
    up: Vec3<R>,
    half_width: R,
    half_height: R,
    m_inv_x: Vec3<R>,
    m_inv_y: Vec3<R>,
    m_inv_z: Vec3<R>,
) -> R {
    let (t1, t2) = view_frame(n, v);
    let to_frame = |p: Vec3<R>| {
        m_inv_x.scale(dot(p, t1)) + m_inv_y.scale(dot(p, t2)) + m_inv_z.scale(dot(p, n))
    };
    let z = Vec3::new(R::zero(), R::zero(), R::one());
    let e = rectangle_light_illuminance_exact(
        z,
        to_frame(to_light),
        to_frame(right.scale(half_width)),
        to_frame(up.scale(half_height)),
        R::one(),
        R::one(),
        R::one(),
    );
    e / R::c(PI)
}

/// The tangent frame of the view: t1 the direction of v's part along the surface, t2 = n × t1;
/// at normal view (no such part) a fixed perpendicular of n, the lobe being symmetric there.
pub fn view_frame<R: Real>(n: Vec3<R>, v: Vec3<R>) -> (Vec3<R>, Vec3<R>) {
    let along = v - n.scale(dot(n, v));
    let seed = Vec3::select(
        n.x.abs().gt(R::c(0.9)),
        Vec3::new(R::zero(), R::one(), R::zero()),
        Vec3::new(R::one(), R::zero(), R::zero()),
    );
    let perp = normalize(seed - n.scale(dot(n, seed)));
    let len2 = dot(along, along);
    let unit = along.scale(R::one() / len2.max(R::c(1e-12)).sqrt());
    let t1 = Vec3::select(len2.gt(R::c(1e-12)), unit, perp);
    (t1, cross(n, t1))
}

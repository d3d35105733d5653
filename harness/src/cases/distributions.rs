//! The distributions of a [`Phys`]'s values: each written once, read as proptest's strategy (with
//! its shrinking) and drawn directly (the CLI's millions of cases).

use super::phys::{LightPhys, Phys};
use cpu_ref::truth::sampling::Rng;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// One arm of a parameter's distribution.
#[derive(Clone, Copy)]
pub enum Part {
    /// Uniform over [lo, hi] (`closed`) or [lo, hi).
    Uniform { lo: f64, hi: f64, closed: bool },
    /// f(x) for x uniform over [lo, hi).
    Mapped { lo: f64, hi: f64, f: fn(f64) -> f64 },
    /// The one value.
    Just(f64),
}

/// A parameter's distribution: arms weighed as `prop_oneof!` weighs them. Each is written once
/// and read two ways: [`Mix::strategy`] is proptest's strategy (with its shrinking, for the
/// tests), and [`Mix::draw`] draws from it directly with SplitMix64 (the CLI's millions of cases, where building
/// proptest's value trees would cost several times more than checking the case).
#[derive(Clone)]
pub struct Mix(Vec<(u32, Part)>);

impl Mix {
    fn one(p: Part) -> Mix {
        Mix(vec![(1, p)])
    }
    pub fn strategy(&self) -> BoxedStrategy<f64> {
        let arms: Vec<(u32, BoxedStrategy<f64>)> = self
            .0
            .iter()
            .map(|&(w, p)| {
                let s = match p {
                    Part::Uniform {
                        lo,
                        hi,
                        closed: true,
                    } => (lo..=hi).boxed(),
                    Part::Uniform {
                        lo,
                        hi,
                        closed: false,
                    } => (lo..hi).boxed(),
                    Part::Mapped { lo, hi, f } => (lo..hi).prop_map(f).boxed(),
                    Part::Just(x) => Just(x).boxed(),
                };
                (w, s)
            })
            .collect();
        proptest::strategy::Union::new_weighted(arms).boxed()
    }
    pub fn draw(&self, rng: &mut Rng) -> f64 {
        let total: u32 = self.0.iter().map(|a| a.0).sum();
        let mut k = rng.below(total);
        let mut part = self.0[0].1;
        for &(w, p) in &self.0 {
            if k < w {
                part = p;
                break;
            }
            k -= w;
        }
        match part {
            Part::Uniform { lo, hi, closed } => {
                let u = if closed {
                    rng.closed_uniform()
                } else {
                    rng.uniform()
                };
                // rounding could carry lo + (hi − lo)·u past hi
                (lo + (hi - lo) * u).clamp(lo, hi)
            }
            Part::Mapped { lo, hi, f } => f((lo + (hi - lo) * rng.uniform()).min(hi.next_down())),
            Part::Just(x) => x,
        }
    }
}

fn uniform(lo: f64, hi: f64) -> Part {
    Part::Uniform {
        lo,
        hi,
        closed: true,
    }
}
fn half_open(lo: f64, hi: f64) -> Part {
    Part::Uniform {
        lo,
        hi,
        closed: false,
    }
}
fn pow10(e: f64) -> f64 {
    10f64.powf(e)
}

/// Perceptual roughness over [0, 1], with a quarter of the cases spread log-uniformly over
/// [1e-6, 1] so that the small values where precision is lost are reached, and the exact ends.
pub fn roughness() -> Mix {
    Mix(vec![
        (6, uniform(0.0, 1.0)),
        (
            2,
            Part::Mapped {
                lo: -6.0,
                hi: 0.0,
                f: pow10,
            },
        ),
        (1, Part::Just(0.0)),
        (1, Part::Just(1.0)),
    ])
}

/// A polar angle over [0, π/2], with a quarter of the cases within 1e-6..1e-1 of the horizon.
pub fn polar() -> Mix {
    Mix(vec![
        (6, uniform(0.0, FRAC_PI_2)),
        (
            2,
            Part::Mapped {
                lo: -6.0,
                hi: -1.0,
                f: |e| FRAC_PI_2 - 10f64.powf(e),
            },
        ),
        (1, Part::Just(0.0)),
        (1, Part::Just(FRAC_PI_2)),
    ])
}

pub fn unit() -> Mix {
    Mix(vec![
        (8, uniform(0.0, 1.0)),
        (1, Part::Just(0.0)),
        (1, Part::Just(1.0)),
    ])
}

/// A coin with `heads` in `of` chances of 1 (true).
fn coin(heads: u32, of: u32) -> Mix {
    Mix(vec![
        (of - heads, Part::Just(0.0)),
        (heads, Part::Just(1.0)),
    ])
}

/// A positive quantity log-uniform over [10^lo, 10^hi], with both ends.
fn log_uniform(lo: f64, hi: f64) -> Mix {
    Mix(vec![
        (8, Part::Mapped { lo, hi, f: pow10 }),
        (1, Part::Just(10f64.powf(lo))),
        (1, Part::Just(10f64.powf(hi))),
    ])
}

/// The distributions of a [`Phys`]'s values, in the order [`phys_from`] reads them.
///
/// Light geometry: sizes from 1 mm to 10 m (and 0, the punctual limit), distances from a tenth
/// of the size (inside a sphere) to 10⁴ sizes (from 0.1 mm to 100 km), centres over the whole
/// sphere of directions (a light partly or wholly below the horizon), tilts up to edge-on and
/// behind, windows from far inside to outside.
pub fn phys_parts() -> Vec<Mix> {
    let mut ratio = log_uniform(-1.0, 4.0);
    ratio.0.iter_mut().for_each(|a| a.0 *= 9);
    ratio.0.push((10, Part::Just(1.0)));
    vec![
        roughness(),
        Mix::one(uniform(1.0, 3.0)),
        coin(1, 2),
        unit(),
        unit(),
        unit(),
        unit(),
        unit(),
        unit(),
        unit(),
        unit(),
        polar(),
        polar(),
        Mix::one(half_open(0.0, 2.0 * PI)),
        // the light
        log_uniform(-3.0, 1.0),
        ratio,
        coin(1, 10),
        Mix(vec![
            (8, uniform(0.0, 4.0)),
            (1, Part::Just(0.0)),
            (1, Part::Just(1.0)),
        ]),
        Mix(vec![
            (6, uniform(0.0, PI)),
            (2, uniform(FRAC_PI_2 - 0.2, FRAC_PI_2 + 0.2)),
            (1, Part::Just(0.0)),
        ]),
        Mix::one(half_open(0.0, 2.0 * PI)),
        Mix(vec![
            (6, uniform(0.0, PI)),
            (1, Part::Just(0.0)),
            (1, Part::Just(FRAC_PI_2)),
        ]),
        Mix::one(half_open(0.0, 2.0 * PI)),
        Mix::one(uniform(0.0, FRAC_PI_2)),
        unit(),
        Mix::one(uniform(0.0, PI)),
        log_uniform(-1.0, 1.0),
        log_uniform(-2.0, 5.0),
    ]
}

/// The distributions of the surface's anisotropy (`Phys::anisotropy`: isotropic, either extreme,
/// and everything between) and of its tangent's azimuth, drawn after [`phys_parts`]' and from a
/// stream of their own, so that the other values of a (count, seed) stay what they were.
pub fn anisotropy_parts() -> Vec<Mix> {
    vec![
        Mix(vec![
            (6, uniform(-1.0, 1.0)),
            (2, Part::Just(0.0)),
            (1, Part::Just(1.0)),
            (1, Part::Just(-1.0)),
        ]),
        Mix::one(half_open(0.0, 2.0 * PI)),
    ]
}

/// A [`Phys`] from one value of each of [`phys_parts`]' distributions, then of
/// [`anisotropy_parts`]'.
pub fn phys_from(x: &[f64]) -> Phys {
    let scale = x[14];
    Phys {
        perceptual_roughness: x[0],
        ior: x[1],
        metal: x[2] != 0.0,
        f0_metal: [x[3], x[4], x[5]],
        base_color: [x[6], x[7], x[8]],
        metallic: x[9],
        reflectance: x[10],
        theta_v: x[11],
        theta_l: x[12],
        phi: x[13],
        light: LightPhys {
            distance: scale * x[15],
            size: if x[16] != 0.0 { 0.0 } else { scale },
            aspect: x[17],
            theta: x[18],
            phi: x[19],
            tilt: x[20],
            spin: x[21],
            spot_outer: x[22],
            spot_inner_fraction: x[23],
            spot_off_axis: x[24],
            reach: x[25],
            intensity: x[26],
        },
        anisotropy: x[27],
        tangent_angle: x[28],
    }
}

/// One physical parameter set, for proptest.
pub fn phys() -> impl Strategy<Value = Phys> {
    let parts: Vec<BoxedStrategy<f64>> = phys_parts()
        .iter()
        .chain(&anisotropy_parts())
        .map(Mix::strategy)
        .collect();
    parts.prop_map(|x| phys_from(&x))
}

/// A batch of parameter sets: one proptest case, run in one dispatch. Shrinking removes
/// elements until one failing set is left, then shrinks its values.
pub fn batch(size: usize) -> impl Strategy<Value = Vec<Phys>> {
    proptest::collection::vec(phys(), 1..=size)
}

/// Draw `n` parameter sets from the same distributions with a fixed seed (the CLI's cases): the
/// same (n, seed) always gives the same sets. Drawn in parallel, in blocks with their own seeds.
pub fn sample(n: usize, seed: u64) -> Vec<Phys> {
    use rayon::prelude::*;
    const BLOCK: usize = 4096;
    let (parts, anisotropy) = (phys_parts(), anisotropy_parts());
    let blocks: Vec<usize> = (0..n.div_ceil(BLOCK)).collect();
    blocks
        .par_iter()
        .flat_map_iter(|&b| {
            // each block's own stream: the seed and the block number mixed through SplitMix64
            let mut rng = Rng::new(Rng::new(seed ^ (b as u64).rotate_left(32)).next_u64());
            // and the anisotropy's, apart (anisotropy_parts says why)
            let salted = seed ^ (b as u64).rotate_left(32) ^ 0xA5A5_5A5A_0F0F_F0F0;
            let mut rng_anisotropy = Rng::new(Rng::new(salted).next_u64());
            let m = BLOCK.min(n - b * BLOCK);
            let mut x = vec![0.0; parts.len() + anisotropy.len()];
            (0..m)
                .map(|_| {
                    let (first, last) = x.split_at_mut(parts.len());
                    for (v, p) in first.iter_mut().zip(&parts) {
                        *v = p.draw(&mut rng);
                    }
                    for (v, p) in last.iter_mut().zip(&anisotropy) {
                        *v = p.draw(&mut rng_anisotropy);
                    }
                    phys_from(&x)
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;

    /// The two readers of a distribution agree: over 20,000 values each, the share of every exact
    /// value (the `Just` arms) and of each quarter of the continuous range match between direct
    /// draws and proptest's values. Each share is a binomial proportion; the bound is 5 of the
    /// difference's standard deviations, √(2p(1 − p)/N), so a correct pair fails about once in
    /// 10⁶ comparisons, while a wrong weight or range moves a share by far more.
    #[test]
    fn direct_draws_and_proptest_values_share_each_distribution() {
        let n = 20_000;
        let mut runner = TestRunner::deterministic();
        let mut rng = Rng::new(5);
        for (k, mix) in phys_parts().iter().chain(&anisotropy_parts()).enumerate() {
            let strategy = mix.strategy();
            let drawn: Vec<f64> = (0..n).map(|_| mix.draw(&mut rng)).collect();
            let proptested: Vec<f64> = (0..n)
                .map(|_| strategy.new_tree(&mut runner).unwrap().current())
                .collect();
            let (lo, hi) = drawn
                .iter()
                .chain(&proptested)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            let justs: Vec<f64> = mix
                .0
                .iter()
                .filter_map(|(_, p)| match p {
                    Part::Just(x) => Some(*x),
                    _ => None,
                })
                .collect();
            let class = |x: f64| -> usize {
                match justs.iter().position(|&j| j == x) {
                    Some(i) => i,
                    None => justs.len() + (((x - lo) / (hi - lo) * 4.0) as usize).min(3),
                }
            };
            let share = |v: &[f64], c: usize| v.iter().filter(|&&x| class(x) == c).count();
            for c in 0..justs.len() + 4 {
                let (a, b) = (
                    share(&drawn, c) as f64 / n as f64,
                    share(&proptested, c) as f64 / n as f64,
                );
                let p = 0.5 * (a + b);
                let sd = (2.0 * p * (1.0 - p) / n as f64).sqrt();
                assert!(
                    (a - b).abs() <= 5.0 * sd + 1e-12,
                    "part {k}, class {c}: drawn {a:.4}, proptest {b:.4}"
                );
            }
        }
    }

    #[test]
    fn the_same_seed_draws_the_same_cases_and_another_seed_others() {
        assert_eq!(sample(5000, 3), sample(5000, 3));
        assert_ne!(sample(10, 3), sample(10, 4));
    }
}

//! The interpreter on textures: `textureSampleLevel` and `textureDimensions` of a
//! `texture_cube<f32>` or `texture_2d<f32>` argument. In f64 the interpretation of `prefiltered_radiance` is its
//! cpu_ref twin to f64 rounding; with `Envelope` it contains what the GPU returned, for the whole
//! bake function and for single fetches at face seams, cube corners and between levels; over boxes
//! of directions and lods, the tight interval and the envelope contain every point lookup.

mod common;

use cpu_ref::ibl_bake::{prefiltered_radiance, prefiltered_radiance_error_bound};
use cpu_ref::truth::sampling::Rng;
use harness::bake::level_roughness;
use harness::check::{interpret, interpret_with};
use harness::gpu::texture::Bound;
use harness::gpu::wrapper::compile_wrapper;
use harness::shader::{Program, Source};
use wgsl_cpu::interp::Resources;
use wgsl_cpu::texture::cubemap::{face_direction, normalize, Cubemap};
use wgsl_cpu::{Envelope, Interval};

/// The bake's sample count and level count (as tests/ibl.rs bakes a small environment).
const SAMPLES: u32 = 16;
const LEVELS: usize = 4;

fn courtyard() -> Cubemap {
    harness::environment::load("courtyard", 16).unwrap().cube
}

/// The device's filtering precision; lavapipe reports (8, 4).
fn precision() -> (u32, u32) {
    common::gpu()
        .filter_precision
        .expect("a Vulkan adapter reports its filtering precision")
}

/// Texel-centre directions of a face width × width level, face by face, row by row, in f32.
fn texel_directions(width: usize) -> Vec<[f32; 3]> {
    (0..6 * width * width)
        .map(|k| {
            let (face, t) = (k / (width * width), k % (width * width));
            let c = |x: usize| (x as f64 + 0.5) / width as f64;
            normalize(face_direction(face, c(t % width), c(t / width))).map(|x| x as f32)
        })
        .collect()
}

fn program(src: &str) -> Program {
    Program::compile(Source::one("fetch.wgsl", src)).unwrap()
}

#[test]
fn f64_interpretation_of_prefiltered_radiance_is_its_twin() {
    // Both evaluate the same quadrature in f64 (the WGSL's lod as log2(a q w sqrt(6/N)), the
    // twin's as ½ log2(Ωs/Ωp): equal in exact arithmetic) and both fetch with
    // Cubemap::sample_level, so they differ by f64 rounding only: a few ULPs per operation over
    // ~50 operations per sample and 16 samples, ~1e-14 relative; 1e-12 leaves room and still
    // catches any lookup that differs (a wrong lod, face or texel moves LD by ≥ 1e-4 here).
    let cube = courtyard();
    let p = common::shipped();
    let r = p.reflect("prefiltered_radiance").unwrap();
    let res = Resources::cube(&cube, (8, 4));
    let dirs: [[f32; 3]; 5] = [
        normalize([0.3, 0.8, -0.5]).map(|x| x as f32),
        normalize([-1.0, 0.02, 0.01]).map(|x| x as f32),
        normalize([0.577, -0.577, 0.578]).map(|x| x as f32),
        [0.0, 0.0, -1.0],
        normalize([0.1, -0.9, 0.3]).map(|x| x as f32),
    ];
    let mut args = Vec::new();
    let mut cases = Vec::new();
    for d in dirs {
        for rough in [0.2f32, 0.45, 0.7, 1.0] {
            args.extend([d[0], d[1], d[2], rough, SAMPLES as f32]);
            cases.push((d, rough));
        }
    }
    let got = interpret_with::<f64>(p, &r, &args, cases.len(), Some(&res)).unwrap();
    let mut worst = 0f64;
    for (i, &(d, rough)) in cases.iter().enumerate() {
        let want = prefiltered_radiance(&cube, d.map(|x| x as f64), rough as f64, SAMPLES as f64);
        for c in 0..3 {
            let e = (got[i * 3 + c] - want[c]).abs() / want[c].abs();
            worst = worst.max(e);
            assert!(
                e <= 1e-12,
                "n {d:?} r {rough} channel {c}: interpreted {} vs twin {}",
                got[i * 3 + c],
                want[c]
            );
        }
    }
    eprintln!("f64 interpretation vs twin: worst relative difference {worst:.2e}");
    // The tight interval is the WGSL's exact mathematics (the filter without a device's
    // precision): it holds the twin up to the twin's own f64 rounding (1e-12 as above) and is
    // narrow, its width only the literals' rounding cells and the arithmetic's outward rounding
    // carried through the lookups (measured 1.9e-7 relative; 1e-4 would already be a wide box).
    let math = interpret_with::<Interval>(p, &r, &args, cases.len(), Some(&res)).unwrap();
    let mut widest = 0f64;
    for (i, m) in math.iter().enumerate() {
        let v = got[i];
        assert!(
            m.lo - 1e-12 * v.abs() <= v && v <= m.hi + 1e-12 * v.abs(),
            "{m:?} vs {v}"
        );
        widest = widest.max((m.hi - m.lo) / v.abs());
    }
    eprintln!("tight interval of prefiltered_radiance: widest relative width {widest:.2e}");
    assert!(widest < 1e-4, "{widest}");
    // Without the resources the texture argument has nothing bound: a clear error with the line.
    let e = interpret::<f64>(p, &r, &args[..5], 1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("nothing bound"), "{e}");
    assert!(e.contains("ibl_bake.wgsl:"), "{e}");
}

#[test]
fn envelope_of_prefiltered_radiance_contains_the_gpu_bake() {
    let gpu = common::gpu();
    let bits = precision();
    let cube = courtyard();
    let p = common::shipped();
    let r = p.reflect("prefiltered_radiance").unwrap();
    let (k, _) = compile_wrapper(p, &r, "prefiltered_radiance", gpu).unwrap();
    let texture = gpu.upload_cube(&cube).unwrap();
    let res = Resources::cube(&cube, bits);
    let mut widths = Vec::new();
    for m in 1..LEVELS {
        let width = cube.levels[m].width;
        let rough = level_roughness(m, LEVELS) as f32;
        let dirs = texel_directions(width);
        let args: Vec<f32> = dirs
            .iter()
            .flat_map(|d| [d[0], d[1], d[2], rough, SAMPLES as f32])
            .collect();
        let out = gpu.run_with(&k, &args, dirs.len(), &Bound::cube(&texture));
        let env = interpret_with::<Envelope>(p, &r, &args, dirs.len(), Some(&res)).unwrap();
        for (i, d) in dirs.iter().enumerate() {
            let d64 = d.map(|x| x as f64);
            let twin = prefiltered_radiance(&cube, d64, rough as f64, SAMPLES as f64);
            let bound = prefiltered_radiance_error_bound(
                &cube,
                d64,
                rough as f64,
                SAMPLES as f64,
                bits.0,
                bits.1,
            );
            for c in 0..3 {
                let (e, g) = (env[i * 3 + c], out[i * 3 + c] as f64);
                assert!(
                    e.lo <= g && g <= e.hi,
                    "level {m} texel {i} channel {c}: GPU {g} outside the envelope [{}, {}]",
                    e.lo,
                    e.hi
                );
                // The envelope must also hold the f64 twin (the f32 arguments are in it).
                assert!(e.lo <= twin[c] && twin[c] <= e.hi, "twin outside");
                widths.push(((e.hi - e.lo) / g.abs(), (e.hi - e.lo) / (2.0 * bound[c])));
            }
        }
    }
    let n = widths.len();
    let mut rel: Vec<f64> = widths.iter().map(|w| w.0).collect();
    let mut vs_bound: Vec<f64> = widths.iter().map(|w| w.1).collect();
    rel.sort_by(f64::total_cmp);
    vs_bound.sort_by(f64::total_cmp);
    eprintln!(
        "prefiltered_radiance envelope over {n} texel channels: relative width median {:.3e}, \
         max {:.3e}; width / twin's bound (both sides) median {:.2}, max {:.2}",
        rel[n / 2],
        rel[n - 1],
        vs_bound[n / 2],
        vs_bound[n - 1]
    );
    // Finite, and not absurd. Each fetch's envelope is dominated by the device's mip blend (the
    // fraction snapped to the 2⁻⁴ grid: a width of up to 2⁻⁴ |A − B|) and its weights (the
    // coordinate snapped to the 2⁻⁸ grid: up to 2⁻⁸ texel of the footprint's slope per axis):
    // the same two terms cpu_ref's error bound sums per fetch as a half-width (2⁻⁴ |A − B| +
    // 2⁻⁸ · 2 · range, no snapping). So the envelope's width should be about that bound's, i.e.
    // half of the bound's full width 2 · bound, plus the f32 errors of the direction and lod,
    // which are small beside a grid step. Asserted: under the bound's full width everywhere
    // (measured at most 0.47 of it), and under 15% of the value (measured 9%; level k's and
    // k+1's values differ by tens of percent in courtyard, and lavapipe's 4 mip bits allow a
    // sixteenth of that).
    assert!(rel.iter().all(|w| w.is_finite()));
    assert!(rel[n - 1] < 0.15, "widest relative envelope {}", rel[n - 1]);
    assert!(
        vs_bound[n - 1] < 1.0,
        "envelope / bound {}",
        vs_bound[n - 1]
    );
}

const FETCH: &str = "fn fetch(environment: texture_cube<f32>, environment_sampler: sampler, \
                     d: vec3<f32>, lod: f32) -> vec3<f32> {
    return textureSampleLevel(environment, environment_sampler, d, lod).rgb;
}
fn dims(environment: texture_cube<f32>, x: f32) -> vec3<f32> {
    let level = u32(x);
    return vec3<f32>(vec2<f32>(textureDimensions(environment, level)), \
                     f32(textureNumLevels(environment)));
}
";

/// Directions at face seams and cube corners, on and just off them (by 1e-6, a tenth of a texel
/// and half a texel of level 0), at lengths 1, 0.3 and 7 (a fetch ignores the length).
fn seam_directions(w: usize) -> Vec<[f32; 3]> {
    let mut out = Vec::new();
    let offsets = [
        0.0,
        1e-6,
        -1e-6,
        0.1 / w as f64,
        -0.1 / w as f64,
        0.5 / w as f64,
    ];
    for face in 0..6 {
        // (s, t) on the face: its four edges' midpoints and a third along, and its four corners
        let mut st: Vec<(f64, f64)> = vec![];
        for e in [0.0, 1.0] {
            for a in [0.5, 0.3] {
                st.push((e, a));
                st.push((a, e));
            }
            for e2 in [0.0, 1.0] {
                st.push((e, e2));
            }
        }
        for (s, t) in st {
            for &ds in &offsets {
                for &dt in &offsets[..3] {
                    let d = normalize(face_direction(face, s + ds, t + dt));
                    for len in [1.0, 0.3, 7.0] {
                        out.push(d.map(|x| (x * len) as f32));
                    }
                }
            }
        }
    }
    out
}

#[test]
fn envelope_of_one_fetch_contains_the_gpu_at_seams_corners_and_between_levels() {
    let gpu = common::gpu();
    let bits = precision();
    let cube = courtyard();
    let p = program(FETCH);
    let r = p.reflect("fetch").unwrap();
    let (k, _) = compile_wrapper(&p, &r, "fetch", gpu).unwrap();
    let texture = gpu.upload_cube(&cube).unwrap();
    let res = Resources::cube(&cube, bits);
    let top = (cube.levels.len() - 1) as f32;
    let lods = [
        0.0,
        0.25,
        0.5,
        0.97,
        1.0,
        1.3,
        2.5,
        2.75,
        top - 0.01,
        top,
        top + 3.0,
        -1.0,
    ];
    let dirs = seam_directions(cube.face_width());
    let mut args = Vec::new();
    let mut cases = Vec::new();
    for d in &dirs {
        for &l in &lods {
            args.extend([d[0], d[1], d[2], l]);
            cases.push((*d, l));
        }
    }
    let n = cases.len();
    let out = gpu.run_with(&k, &args, n, &Bound::cube(&texture));
    let env = interpret_with::<Envelope>(&p, &r, &args, n, Some(&res)).unwrap();
    let point = interpret_with::<f64>(&p, &r, &args, n, Some(&res)).unwrap();
    let (mut width_sum, mut bound_sum, mut worst_off) = (0.0, 0.0, 0f64);
    for (i, &(d, l)) in cases.iter().enumerate() {
        let d64 = d.map(|x| x as f64);
        let exact = cube.sample_level(d64, l as f64);
        let fe = cube.filtering_error(d64, l as f64, bits.0, bits.1, 0.0);
        for c in 0..3 {
            let (e, g) = (env[i * 3 + c], out[i * 3 + c] as f64);
            assert!(
                e.lo <= g && g <= e.hi,
                "d {d:?} lod {l} channel {c}: GPU {g} outside the envelope [{}, {}] \
                 (exact {})",
                e.lo,
                e.hi,
                exact[c]
            );
            assert_eq!(point[i * 3 + c], exact[c], "f64 is sample_level exactly");
            width_sum += e.hi - e.lo;
            bound_sum += 2.0 * fe[c];
            worst_off = worst_off.max((g - exact[c]).abs() / fe[c].max(1e-30));
        }
    }
    eprintln!(
        "{n} fetches: envelope width / (2 filtering_error) summed {:.2}; GPU's worst \
         |gpu − exact| / filtering_error {worst_off:.2}",
        width_sum / bound_sum
    );
    // The envelope's width is the snapping of weights and blend: at most one grid step of each,
    // about filtering_error (which states the same two terms as a half-width at the point, with
    // no snapping), i.e. half of 2 · filtering_error, less at integral lods (read exactly) and
    // more where the footprint meets a neighbouring cell. Summed over all cases, under
    // 2 · filtering_error (measured 0.22 of it: a third of the lods are integral or clamped).
    assert!(width_sum / bound_sum < 1.0, "{}", width_sum / bound_sum);

    // textureDimensions and textureNumLevels.
    let q = p.reflect("dims").unwrap();
    let levels: Vec<f32> = (0..cube.levels.len()).map(|m| m as f32).collect();
    let got = interpret_with::<f64>(&p, &q, &levels, levels.len(), Some(&res)).unwrap();
    for (m, l) in cube.levels.iter().enumerate() {
        let w = l.width as f64;
        assert_eq!(&got[m * 3..m * 3 + 3], &[w, w, cube.levels.len() as f64]);
    }
}

#[test]
fn a_direction_box_holding_the_origin_is_indeterminate() {
    // The zero direction selects no face; a subnormal one may be flushed to zero by the device.
    let cube = courtyard();
    let p = program(FETCH);
    let r = p.reflect("fetch").unwrap();
    let res = Resources::cube(&cube, (8, 4));
    let args = [0.0f32, 0.0, 0.0, 0.0, 1e-39, 0.0, 0.0, 1.0];
    let env = interpret_with::<Envelope>(&p, &r, &args, 2, Some(&res)).unwrap();
    assert!(env
        .iter()
        .all(|e| e.lo == f64::NEG_INFINITY && e.hi == f64::INFINITY));
    let point = interpret_with::<f64>(&p, &r, &args[..4], 1, Some(&res)).unwrap();
    assert!(point.iter().all(|x| x.is_nan()));
}

#[test]
fn box_enclosure_holds_every_lookup_inside_the_box() {
    // The enclosure's own claim, independent of any device: for a box of directions and an
    // interval of lods, the tight-interval fetch (the exact filter) contains sample_level at
    // every point of the box (and so does the envelope). Boxes are centred at face seams, cube corners and at random, of
    // half-widths from 1e-6 (inside one cell) through a texel to 0.3 (many cells, several faces,
    // beyond MAX_CELLS), with lod intervals inside a level, across levels and past the chain.
    use wgsl_cpu::interp::{Filter, Interp, Val};
    let cube = courtyard();
    let p = program(FETCH);
    let h = p.function("fetch").unwrap();
    let res = Resources::cube(&cube, (8, 4));
    let mut rng = Rng::new(7);
    let top = (cube.levels.len() - 1) as f64;
    let mut boxes = Vec::new();
    for k in 0..600 {
        let centre = match k % 3 {
            // a seam or a corner of a random face
            0 => {
                let (s, t) = (
                    [0.0, 1.0][(rng.uniform() * 2.0) as usize],
                    if k % 2 == 0 { rng.uniform() } else { 1.0 },
                );
                normalize(face_direction((rng.uniform() * 6.0) as usize, s, t))
            }
            _ => normalize([0, 1, 2].map(|_| 2.0 * rng.uniform() - 1.0)),
        };
        let half = [1e-6, 1e-3, 0.05, 0.3][k % 4] * rng.uniform();
        let half = [0, 1, 2].map(|_| half * rng.uniform());
        let l0 = -1.0 + (top + 2.0) * rng.uniform();
        let lw = [0.0, 1e-3, 0.4, 3.0][(k / 4) % 4] * rng.uniform();
        boxes.push((centre, half, (l0, l0 + lw)));
    }
    let n = boxes.len();
    let dir = |c: usize| -> Vec<Interval> {
        boxes
            .iter()
            .map(|(d, h, _)| Interval::new(d[c] - h[c], d[c] + h[c]))
            .collect()
    };
    let lod: Vec<Interval> = boxes
        .iter()
        .map(|b| Interval::new(b.2 .0, b.2 .1))
        .collect();
    let args = vec![
        Val::Cube(0),
        Val::Sampler(Filter::Trilinear),
        Val::F(vec![dir(0), dir(1), dir(2)]),
        Val::F(vec![lod]),
    ];
    let out = Interp::new(&p.module)
        .call_with::<Interval>(h, args, n, &res)
        .unwrap()
        .into_floats()
        .unwrap();
    // The envelope of the same boxes adds the device's terms: it must hold them too.
    let widen = |c: Vec<Interval>| -> Vec<Envelope> {
        c.iter().map(|x| Envelope::new(x.lo, x.hi)).collect()
    };
    let lod_env = boxes
        .iter()
        .map(|b| Envelope::new(b.2 .0, b.2 .1))
        .collect();
    let env_args = vec![
        Val::Cube(0),
        Val::Sampler(Filter::Trilinear),
        Val::F(vec![widen(dir(0)), widen(dir(1)), widen(dir(2))]),
        Val::F(vec![lod_env]),
    ];
    let env = Interp::new(&p.module)
        .call_with::<Envelope>(h, env_args, n, &res)
        .unwrap()
        .into_floats()
        .unwrap();
    let mut tight = 0f64;
    for (i, (d, h, l)) in boxes.iter().enumerate() {
        let mut seen = [(f64::INFINITY, f64::NEG_INFINITY); 3];
        for j in 0..64 {
            // the box's corners first, then random points
            let pick = |c: usize, rng: &mut Rng| -> f64 {
                let u = if j < 8 {
                    ((j >> c) & 1) as f64
                } else {
                    rng.uniform()
                };
                d[c] - h[c] + 2.0 * h[c] * u
            };
            let q = [pick(0, &mut rng), pick(1, &mut rng), pick(2, &mut rng)];
            let lq = if j < 8 {
                [l.0, l.1][j % 2]
            } else {
                l.0 + (l.1 - l.0) * rng.uniform()
            };
            let v = cube.sample_level(q, lq);
            for c in 0..3 {
                let (elo, ehi) = (env[c][i].lo, env[c][i].hi);
                assert!(
                    elo <= v[c] && v[c] <= ehi,
                    "envelope [{elo}, {ehi}] vs {}",
                    v[c]
                );
                let (lo, hi) = (out[c][i].lo, out[c][i].hi);
                let slack = 1e-12 * v[c].abs();
                assert!(
                    lo - slack <= v[c] && v[c] <= hi + slack,
                    "box {d:?} ± {h:?}, lod {l:?}: sample_level({q:?}, {lq}) = {} outside \
                     [{lo}, {hi}]",
                    v[c]
                );
                seen[c] = (seen[c].0.min(v[c]), seen[c].1.max(v[c]));
            }
        }
        // How much wider than the values seen (a lower bound of the true range) the enclosure
        // is, for the small boxes within one level: it should be nearly exact there.
        if h.iter().all(|&x| x < 1e-6) && l.1 - l.0 < 1e-3 {
            for c in 0..3 {
                let extra = (out[c][i].hi - out[c][i].lo) - (seen[c].1 - seen[c].0);
                tight = tight.max(extra / seen[c].1.abs());
            }
        }
    }
    eprintln!(
        "small boxes: enclosure wider than the sampled range by at most {tight:.2e} relative"
    );
    assert!(tight < 1e-4, "{tight}");
}

#[test]
fn other_texture_operations_are_unsupported_and_say_where() {
    let p = program(
        "fn graded(environment: texture_cube<f32>, environment_sampler: sampler, d: vec3<f32>) -> f32 {
            let g = vec3<f32>(0.01);
            return textureSampleGrad(environment, environment_sampler, d, g, g).r;
        }",
    );
    let r = p.reflect("graded").unwrap();
    let cube = courtyard();
    let res = Resources::cube(&cube, (8, 4));
    let e = interpret_with::<Envelope>(&p, &r, &[0.0, 0.0, 1.0], 1, Some(&res))
        .unwrap_err()
        .to_string();
    assert!(e.contains("Gradient"), "{e}");
    assert!(e.contains("fetch.wgsl:3:"), "{e}");
}

const FETCH_2D: &str = "
fn fetch2d(table: texture_2d<f32>, s: sampler, u: f32, v: f32) -> vec3<f32> {
    return textureSampleLevel(table, s, vec2<f32>(u, v), 0.0).rgb;
}
fn dims2d(table: texture_2d<f32>, x: f32) -> vec3<f32> {
    let d = textureDimensions(table);
    return vec3<f32>(f32(d.x), f32(d.y), f32(textureNumLevels(table))) + x;
}
";

#[test]
fn envelope_of_a_table_fetch_contains_the_gpu_at_centres_edges_and_beyond() {
    use wgsl_cpu::texture::texture2d::Texture2d;
    let gpu = common::gpu();
    let bits = precision();
    // A non-square table with steps of 1000× between neighbours, and its fetch at texel centres,
    // midpoints, sub-texel points off any grid, the edges and beyond them (clamp to edge).
    let (w, h) = (5usize, 3usize);
    let mut rng = Rng::new(9);
    let texels: Vec<[f32; 3]> = (0..w * h)
        .map(|_| [0, 1, 2].map(|_| (1000f64.powf(rng.uniform()) * 0.01) as f32))
        .collect();
    let table = Texture2d::new(w, h, texels);
    let p = program(FETCH_2D);
    let r = p.reflect("fetch2d").unwrap();
    let (k, _) = compile_wrapper(&p, &r, "fetch2d", gpu).unwrap();
    let plane = gpu.upload_plane(&table).unwrap();
    let sampler = gpu.trilinear_sampler();
    let bound = Bound {
        cubes: vec![],
        planes: vec![&plane.view],
        sampler: Some(&sampler),
    };
    let res = Resources {
        cubes: vec![],
        planes: vec![&table],
        filter_precision: bits,
    };
    let coordinates = |n: usize| -> Vec<f32> {
        let mut c: Vec<f32> = vec![-0.3, 0.0, 1.0, 1.2, 0.999_9];
        for i in 0..=2 * n {
            c.push(i as f32 / (2 * n) as f32);
        }
        c.extend((0..23).map(|i| (i as f32 + 0.37) / 23.0));
        c
    };
    let mut args = Vec::new();
    for &u in &coordinates(w) {
        for &v in &coordinates(h) {
            args.extend([u, v]);
        }
    }
    let n = args.len() / 2;
    let out = gpu.run_with(&k, &args, n, &bound);
    let env = interpret_with::<Envelope>(&p, &r, &args, n, Some(&res)).unwrap();
    let point = interpret_with::<f64>(&p, &r, &args, n, Some(&res)).unwrap();
    // Over the table, per channel: the largest step Δ between any two texels and the largest
    // texel m.
    let range = |c: usize| {
        let v = table.texels.iter().map(|t| t[c] as f64);
        let (lo, hi) = v.fold((f64::INFINITY, 0f64), |(l, h), x| (l.min(x), h.max(x)));
        (hi - lo, hi)
    };
    let mut widest = 0f64;
    for i in 0..n {
        let (u, v) = (args[2 * i] as f64, args[2 * i + 1] as f64);
        let exact = table.sample(u, v);
        for c in 0..3 {
            let (e, g) = (env[i * 3 + c], out[i * 3 + c] as f64);
            assert!(
                e.lo <= g && g <= e.hi,
                "({u}, {v}) channel {c}: GPU {g} outside the envelope [{}, {}] (exact {})",
                e.lo,
                e.hi,
                exact[c]
            );
            assert_eq!(
                point[i * 3 + c],
                exact[c],
                "f64 is Texture2d::sample exactly"
            );
            // Width: the snapped footprint spans at most two sub-texel steps 2⁻ᵇ per axis, over
            // which the bilinear moves by at most 2 · 2⁻ᵇ Δ per axis; plus the blend's
            // arithmetic pad 8ε m on each side and the outward rounding to f32 (an f32 ULP of m
            // each side).
            let (delta, m) = range(c);
            let eps = f32::EPSILON as f64;
            let bound = 4.0 * 2f64.powi(-(bits.0 as i32)) * delta + 16.0 * eps * m + 2.0 * eps * m;
            assert!(
                e.hi - e.lo <= bound,
                "({u}, {v}): width {} > {bound}",
                e.hi - e.lo
            );
            widest = widest.max((e.hi - e.lo) / bound);
        }
    }
    eprintln!("{n} table fetches: the widest envelope is {widest:.2} of its bound");

    // textureDimensions and textureNumLevels of the table.
    let q = p.reflect("dims2d").unwrap();
    let got = interpret_with::<f64>(&p, &q, &[0.0], 1, Some(&res)).unwrap();
    assert_eq!(got, vec![w as f64, h as f64, 1.0]);
}

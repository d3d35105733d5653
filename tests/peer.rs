//! The peer comparison (harness::study::peer, glTF-IBL-Sampler) and its KTX2 reader. The default run
//! needs no peer: absence is reported cleanly and the reader round-trips hand-built files. The
//! one test that runs the peer is `#[ignore]`d (it fails, never skips, without it):
//! `PBRCHECK_PEER=/path/to/cli cargo test --release --test peer -- --ignored`. The measurement
//! itself is `pbrcheck bench ibl`, which runs the peer when it is installed.

mod common;

use harness::study::peer;
use images::ktx2::{
    decode_ktx2, encode_ktx2, read_ktx2, Ktx2Level, Ktx2Texture, VK_FORMAT_R32G32B32A32_SFLOAT,
};
use images::Image;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use wgsl_cpu::texture::cubemap::{equirect_direction, face_coordinates, face_direction, normalize};

/// The tests that read or set PBRCHECK_PEER take turns.
static ENV: Mutex<()> = Mutex::new(());

fn work_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("pbrcheck-peer-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_missing_peer_is_reported_not_a_failure() {
    let _g = ENV.lock().unwrap_or_else(|e| e.into_inner());
    let old = std::env::var_os(peer::ENV_VAR);
    std::env::set_var(peer::ENV_VAR, "/nonexistent/gltf-ibl-sampler/cli");
    let (found, why) = (peer::find(), peer::locate());
    match old {
        Some(v) => std::env::set_var(peer::ENV_VAR, v),
        None => std::env::remove_var(peer::ENV_VAR),
    }
    assert_eq!(found, None);
    let why = why.unwrap_err().to_string();
    assert!(
        why.starts_with("peer not installed") && why.contains("/nonexistent/"),
        "{why}"
    );
}

#[test]
fn the_peers_frame_is_a_signed_permutation_of_ours() {
    let p = peer::peer_from_ours().unwrap();
    for r in 0..3 {
        for c in 0..3 {
            let dot: f64 = (0..3).map(|k| p[r][k] * p[c][k]).sum();
            assert_eq!(dot, if r == c { 1.0 } else { 0.0 }, "{p:?}");
        }
    }
    // y is up in both.
    assert_eq!(p[1], [0.0, 1.0, 0.0]);
}

fn numbered_cube(width: usize, levels: usize) -> Ktx2Texture {
    Ktx2Texture {
        vk_format: VK_FORMAT_R32G32B32A32_SFLOAT,
        levels: (0..levels)
            .map(|m| {
                let w = width >> m;
                Ktx2Level {
                    width: w,
                    height: w,
                    faces: (0..6)
                        .map(|f| {
                            (0..w * w)
                                .map(|k| [f as f32, m as f32, k as f32 * 0.5 + 0.125])
                                .collect()
                        })
                        .collect(),
                }
            })
            .collect(),
    }
}

#[test]
fn ktx2_round_trips_through_a_file_and_into_a_cubemap() {
    let t = numbered_cube(16, 5);
    let dir = work_dir("ktx2");
    let path = dir.join("cube.ktx2");
    std::fs::write(&path, encode_ktx2(&t, VK_FORMAT_R32G32B32A32_SFLOAT)).unwrap();
    let back = read_ktx2(&path).unwrap();
    assert_eq!(back, t);
    // Identity orientation: texels stay where they are.
    let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let c = peer::to_cubemap(&back, &id).unwrap();
    for (l, k) in c.levels.iter().zip(&t.levels) {
        assert_eq!(l.width, k.width);
        for f in 0..6 {
            assert_eq!(l.faces[f], k.faces[f]);
        }
    }
    // The peer's orientation: each texel moves to the one at P times its centre.
    let p = peer::peer_from_ours().unwrap();
    let c = peer::to_cubemap(&back, &p).unwrap();
    let w = 16;
    for f in 0..6 {
        for k in 0..w * w {
            let d = face_direction(
                f,
                (k % w) as f64 / w as f64 + 0.5 / w as f64,
                (k / w) as f64 / w as f64 + 0.5 / w as f64,
            );
            let q = [0, 1, 2].map(|r| (0..3).map(|c| p[r][c] * d[c]).sum::<f64>());
            let (pf, s, tt) = face_coordinates(q);
            let want =
                t.levels[0].faces[pf][(tt * w as f64) as usize * w + (s * w as f64) as usize];
            assert_eq!(c.levels[0].faces[f][k], want);
        }
    }
    // Not a cube: an error.
    let mut flat = t.clone();
    flat.levels.iter_mut().for_each(|l| l.faces.truncate(1));
    let b = encode_ktx2(&flat, VK_FORMAT_R32G32B32A32_SFLOAT);
    let one = decode_ktx2(&b, Path::new("flat.ktx2")).unwrap();
    assert!(peer::to_cubemap(&one, &id).is_err());
    let _ = std::fs::remove_dir_all(dir);
}

fn the_peer() -> PathBuf {
    let _g = ENV.lock().unwrap_or_else(|e| e.into_inner());
    peer::locate().unwrap_or_else(|e| panic!("this test runs the peer: {e}"))
}

/// A panorama whose colour encodes direction (no two faces alike, no symmetry), with one bright
/// spot; the peer's level 0 read back must match pbrcheck's load of the same file texel by
/// texel, which a wrong face order, flip or rotation would not.
#[test]
#[ignore = "needs the peer (gltf-ibl-sampler): run with --ignored"]
fn the_peers_cube_lands_in_our_faces() {
    let cli = the_peer();
    let dir = work_dir("orientation");
    let (w, h) = (256, 128);
    let spot = normalize([0.4, 0.5, -0.77]);
    let rgb = (0..w * h)
        .map(|k| {
            let d = equirect_direction(
                ((k % w) as f64 + 0.5) / w as f64,
                ((k / w) as f64 + 0.5) / h as f64,
            );
            let c = d[0] * spot[0] + d[1] * spot[1] + d[2] * spot[2];
            let b = if c > 0.995 { 50.0 } else { 0.0 };
            [
                (1.2 + d[0]) as f32 + b,
                (1.2 + d[1]) as f32,
                (1.2 + d[2]) as f32,
            ]
        })
        .collect();
    let path = dir.join("coded.hdr");
    images::write_hdr(
        &path,
        &Image {
            width: w,
            height: h,
            rgb,
        },
    )
    .unwrap();
    let (cube, seconds) = peer::prefilter(&cli, &path, 32, 3, 64, &dir).unwrap();
    let ours = harness::environment::load(&path.to_string_lossy(), 32).unwrap();
    let (a, b) = (&cube.levels[0], &ours.cube.levels[0]);
    let mut worst = (0.0f64, 0, 0, 0);
    let mut argmax = [(0, 0, 0.0f32); 2];
    for f in 0..6 {
        for k in 0..32 * 32 {
            // Within 12° of the spot (radius 5.7°) the two resamplings of its edge differ, and
            // RGBE's shared exponent leaves G and B few bits: skipped.
            let w = 32.0;
            let d = normalize(face_direction(
                f,
                ((k % 32) as f64 + 0.5) / w,
                ((k / 32) as f64 + 0.5) / w,
            ));
            let spotted =
                d[0] * spot[0] + d[1] * spot[1] + d[2] * spot[2] > 12f64.to_radians().cos();
            for c in 0..3 {
                let (x, y) = (a.faces[f][k][c] as f64, b.faces[f][k][c] as f64);
                if !spotted && (x - y).abs() / y > worst.0 {
                    worst = ((x - y).abs() / y, f, k, c);
                }
            }
            for (m, l) in [a, b].iter().enumerate() {
                if l.faces[f][k][0] > argmax[m].2 {
                    argmax[m] = (f, k, l.faces[f][k][0]);
                }
            }
        }
    }
    println!("peer {seconds:.2} s; worst difference (value, face, texel, channel) {worst:?}; brightest {argmax:?}");
    // Away from the spot the channels are smooth (1.2 + x, y, z over a texel of 2.8°): the two resamplings agree to a
    // few per cent; a wrong orientation is off by O(1).
    assert!(worst.0 < 0.05, "{worst:?}");
    assert_eq!((argmax[0].0, argmax[0].1), (argmax[1].0, argmax[1].1));
    let _ = std::fs::remove_dir_all(dir);
}

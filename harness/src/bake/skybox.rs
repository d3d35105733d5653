//! The environment drawn as the skybox: what a pinhole camera sees of it where nothing else is in
//! the way, each pixel shaded on the GPU by `skybox_radiance` (shaders/ibl.wgsl).

use crate::gpu::texture::Bound;
use crate::gpu::wrapper::compile_wrapper;
use crate::gpu::Gpu;
use crate::shader::Program;
use crate::Error;
use wgsl_cpu::texture::cubemap::Cubemap;

/// A pinhole camera at the origin: it looks along `forward`, `up` is the image's up, and the
/// vertical field of view is `fov_y` radians.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    pub forward: [f64; 3],
    pub up: [f64; 3],
    pub fov_y: f64,
}

impl Camera {
    /// Toward −z on the horizon with y up (the cube's front face), 60° vertical.
    pub const DEFAULT: Camera = Camera {
        forward: [0.0, 0.0, -1.0],
        up: [0.0, 1.0, 0.0],
        fov_y: std::f64::consts::FRAC_PI_3,
    };

    /// The unit direction through the centre of pixel (i, j) of a w × h image, row 0 at the top.
    pub fn ray(&self, i: usize, j: usize, w: usize, h: usize) -> [f64; 3] {
        let norm = |a: [f64; 3]| {
            let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            a.map(|x| x / l)
        };
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let f = norm(self.forward);
        let right = norm(cross(f, self.up));
        let up = cross(right, f);
        let t = (0.5 * self.fov_y).tan();
        let x = (2.0 * (i as f64 + 0.5) / w as f64 - 1.0) * t * w as f64 / h as f64;
        let y = (1.0 - 2.0 * (j as f64 + 0.5) / h as f64) * t;
        norm([0, 1, 2].map(|k| f[k] + x * right[k] + y * up[k]))
    }
}

/// The skybox of `environment` through `camera`, w × h pixels, row-major from the top.
pub fn draw_skybox(
    gpu: &Gpu,
    program: &Program,
    environment: &Cubemap,
    camera: &Camera,
    (w, h): (usize, usize),
) -> Result<Vec<[f32; 3]>, Error> {
    let reflected = program
        .reflect("skybox_radiance")
        .ok_or_else(|| Error::input("the shader library has no function skybox_radiance"))?;
    let (k, _) = compile_wrapper(program, &reflected, "skybox_radiance", gpu)?;
    let texture = gpu.upload_cube(environment)?;
    let args: Vec<f32> = (0..w * h)
        .flat_map(|p| camera.ray(p % w, p / w, w, h).map(|x| x as f32))
        .collect();
    let out = gpu.run_with(&k, &args, w * h, &Bound::cube(&texture));
    Ok(out.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

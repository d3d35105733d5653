//! The G-buffer on the GPU: a render pipeline (vertex and fragment stages, depth test) over the
//! scene's objects, read back per pixel.

use super::file::{cross, normalize, sub, Scene};
use crate::gpu::Gpu;
use crate::Error;

/// What the G-buffer holds for one pixel that sees an object (f32, as the GPU wrote it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Texel {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    pub view: [f32; 3],
    pub material: usize,
}

/// The G-buffer: `width × height` pixels, top row first; `None` where no object is seen.
pub struct GBuffer {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Option<Texel>>,
}

/// The camera's frame as the G-buffer pass reads it (gbuffer.wgsl's `Camera`).
pub fn camera_uniform(scene: &Scene) -> [f32; 20] {
    let c = &scene.camera;
    let forward = normalize(sub(c.target, c.position));
    let right = normalize(cross(forward, c.up));
    let up = cross(right, forward);
    let tan_half = (c.fov.to_radians() * 0.5).tan();
    let aspect = c.size[0] as f32 / c.size[1] as f32;
    let p = c.position;
    [
        p[0],
        p[1],
        p[2],
        1.0, //
        right[0],
        right[1],
        right[2],
        tan_half * aspect, //
        up[0],
        up[1],
        up[2],
        tan_half, //
        forward[0],
        forward[1],
        forward[2],
        0.0, //
        c.size[0] as f32,
        c.size[1] as f32,
        0.0,
        0.0,
    ]
}

/// The unit direction of the camera ray through pixel (x, y)'s centre, as the fragment stage
/// forms it (gbuffer.wgsl), in f64 and rounded once: the background's input, exact as given.
pub fn ray_direction(scene: &Scene, x: usize, y: usize) -> [f32; 3] {
    let c = camera_uniform(scene).map(|v| v as f64);
    let ndc_x = 2.0 * (x as f64 + 0.5) / c[16] - 1.0;
    let ndc_y = 1.0 - 2.0 * (y as f64 + 0.5) / c[17];
    let d: [f64; 3] =
        std::array::from_fn(|i| c[12 + i] + ndc_x * c[7] * c[4 + i] + ndc_y * c[11] * c[8 + i]);
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    d.map(|v| (v / l) as f32)
}

const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// gbuffer.wgsl's `Object`: five vec4s.
const OBJECT_FLOATS: usize = 20;

/// The scene's objects as gbuffer.wgsl's `Object`s: a = (centre or point, bounding radius),
/// b = (normal, kind), c = (material, half sizes), d = (right, 0), e = (up, 0); kind 0 a sphere,
/// 1 a plane, 2 a disk, 3 a rectangle, 4 a box (its axes right, up and normal).
fn objects(scene: &Scene) -> Vec<f32> {
    let mut out: Vec<f32> = Vec::new();
    let mut push = |a: [f32; 3],
                    r: f32,
                    n: [f32; 3],
                    kind: f32,
                    m: &str,
                    h: [f32; 3],
                    x: [f32; 3],
                    y: [f32; 3]| {
        let m = scene.material_index(m) as f32;
        out.extend([
            a[0], a[1], a[2], r, n[0], n[1], n[2], kind, m, h[0], h[1], h[2],
        ]);
        out.extend([x[0], x[1], x[2], 0.0, y[0], y[1], y[2], 0.0]);
    };
    let zero = [0.0; 3];
    for s in &scene.spheres {
        push(s.center, s.radius, zero, 0.0, &s.material, zero, zero, zero);
    }
    for p in &scene.planes {
        push(p.point, 0.0, p.normal, 1.0, &p.material, zero, zero, zero);
    }
    for d in &scene.disks {
        let h = [d.radius, 0.0, 0.0];
        push(
            d.center,
            d.radius,
            d.normal,
            2.0,
            &d.material,
            h,
            zero,
            zero,
        );
    }
    for r in &scene.rectangles {
        let (hw, hh) = (0.5 * r.size[0], 0.5 * r.size[1]);
        let n = normalize(cross(r.right, r.up));
        let h = [hw, hh, 0.0];
        push(
            r.center,
            hw.hypot(hh),
            n,
            3.0,
            &r.material,
            h,
            r.right,
            r.up,
        );
    }
    for b in &scene.boxes {
        let h = b.size.map(|x| 0.5 * x);
        let bound = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt();
        let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        push(b.center, bound, z, 4.0, &b.material, h, x, y);
    }
    out
}

/// gbuffer.wgsl's `Triangle`: six vec4s.
const TRIANGLE_FLOATS: usize = 24;

/// The scene's glTF triangles as gbuffer.wgsl's `Triangle`s.
fn triangle_floats(scene: &Scene) -> Vec<f32> {
    let mut out = Vec::with_capacity(scene.triangles.len() * TRIANGLE_FLOATS);
    for t in &scene.triangles {
        for (k, c) in t.corners.iter().enumerate() {
            let w = if k == 0 { t.material as f32 } else { 0.0 };
            out.extend([c[0], c[1], c[2], w]);
        }
        for n in &t.normals {
            out.extend([n[0], n[1], n[2], 0.0]);
        }
    }
    out
}

/// Rasterize `scene` into its G-buffer on `gpu`.
pub fn rasterize(gpu: &Gpu, scene: &Scene) -> Result<GBuffer, Error> {
    use wgpu::util::DeviceExt;
    let (w, h) = (scene.camera.size[0], scene.camera.size[1]);
    let max = gpu.limits.max_texture_dimension_2d;
    if w > max || h > max {
        return Err(Error::input(format!(
            "{}: camera size {w} × {h}: this adapter renders at most {max} pixels a side",
            scene.path.display()
        )));
    }
    let mut objects = objects(scene);
    let count = (objects.len() / OBJECT_FLOATS) as u32;
    // a storage binding may not be empty: a scene of glTF triangles alone binds one unused
    // object, and the other way round
    if objects.is_empty() {
        objects = vec![0.0; OBJECT_FLOATS];
    }
    let mut triangles = triangle_floats(scene);
    let triangle_count = (triangles.len() / TRIANGLE_FLOATS) as u32;
    if triangles.is_empty() {
        triangles = vec![0.0; TRIANGLE_FLOATS];
    }
    let device = &gpu.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("pbrcheck G-buffer"),
        source: wgpu::ShaderSource::Wgsl(include_str!("gbuffer.wgsl").into()),
    });
    let camera = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("pbrcheck camera"),
        contents: bytemuck::cast_slice(&camera_uniform(scene)),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let objects = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("pbrcheck objects"),
        contents: bytemuck::cast_slice(&objects),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let triangles = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("pbrcheck triangles"),
        contents: bytemuck::cast_slice(&triangles),
        usage: wgpu::BufferUsages::STORAGE,
    });
    // position, normal and material, view vector
    let target = Some(wgpu::ColorTargetState {
        format: FORMAT,
        blend: None,
        write_mask: wgpu::ColorWrites::ALL,
    });
    let targets = [target.clone(), target.clone(), target];
    let pipeline = |vs: &str, fs: &str| {
        device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("pbrcheck G-buffer"),
            layout: None,
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some(vs),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some(fs),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        })
    };
    // each pipeline's layout has the bindings its stages use: the camera, and the objects or
    // the triangles
    let bind = |pipeline: &wgpu::RenderPipeline, binding: u32, buffer: &wgpu::Buffer| {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: camera.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding,
                    resource: buffer.as_entire_binding(),
                },
            ],
        })
    };
    let analytic = pipeline("vs", "fs");
    let analytic_bind = bind(&analytic, 1, &objects);
    let meshes = pipeline("vs_triangle", "fs_triangle");
    let meshes_bind = bind(&meshes, 2, &triangles);
    let extent = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let texture = |format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
    let planes: Vec<wgpu::Texture> = (0..3).map(|_| texture(FORMAT, usage)).collect();
    let depth = texture(
        wgpu::TextureFormat::Depth32Float,
        wgpu::TextureUsages::RENDER_ATTACHMENT,
    );
    let views: Vec<wgpu::TextureView> = planes
        .iter()
        .map(|t| t.create_view(&Default::default()))
        .collect();
    let depth_view = depth.create_view(&Default::default());
    let row = (w as u64 * 16).div_ceil(256) * 256;
    let readback: Vec<wgpu::Buffer> = (0..3)
        .map(|_| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("pbrcheck G-buffer read-back"),
                size: row * h as u64,
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        })
        .collect();
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let mut enc = device.create_command_encoder(&Default::default());
    {
        let attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = views
            .iter()
            .map(|view| {
                Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })
            })
            .collect();
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("pbrcheck G-buffer"),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&analytic);
        pass.set_bind_group(0, &analytic_bind, &[]);
        pass.draw(0..36, 0..count);
        pass.set_pipeline(&meshes);
        pass.set_bind_group(0, &meshes_bind, &[]);
        pass.draw(0..3, 0..triangle_count);
    }
    for (t, b) in planes.iter().zip(&readback) {
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: t,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: b,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row as u32),
                    rows_per_image: Some(h),
                },
            },
            extent,
        );
    }
    gpu.queue.submit([enc.finish()]);
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(Error::Internal(format!("the G-buffer pass: {e}")));
    }
    let mut data: Vec<Vec<f32>> = Vec::new();
    for b in &readback {
        let slice = b.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        let _ = device.poll(wgpu::PollType::wait_indefinitely());
        let bytes = slice
            .get_mapped_range()
            .map_err(|e| Error::Internal(format!("the G-buffer read-back: {e}")))?;
        let mut plane = Vec::with_capacity(w as usize * h as usize * 4);
        for j in 0..h as usize {
            let start = j * row as usize;
            plane.extend_from_slice(bytemuck::cast_slice::<u8, f32>(
                &bytes[start..start + w as usize * 16],
            ));
        }
        drop(bytes);
        b.unmap();
        data.push(plane);
    }
    let texels = (0..(w * h) as usize)
        .map(|i| {
            let px = |k: usize| [data[k][4 * i], data[k][4 * i + 1], data[k][4 * i + 2]];
            (data[0][4 * i + 3] == 1.0).then(|| Texel {
                position: px(0),
                normal: px(1),
                view: px(2),
                material: data[1][4 * i + 3] as usize,
            })
        })
        .collect();
    Ok(GBuffer {
        width: w as usize,
        height: h as usize,
        texels,
    })
}

//! Batched execution on the GPU, split to the device's limits.

use crate::gpu::texture::Bound;
use crate::gpu::Gpu;
use crate::shader::Ty;
use crate::shader::WRAPPER_WORKGROUP;
use crate::Error;
use rayon::prelude::*;
use wgpu::util::DeviceExt;

/// A compiled kernel wrapper: its pipeline and how many f32 it reads and writes per case.
pub struct GpuKernel {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    pub in_stride: usize,
    pub out_stride: usize,
    /// The function's texture and sampler parameters, in order: the wrapper binds the k-th at
    /// binding 3 + k (`Reflected::wrapper`).
    pub resources: Vec<Ty>,
}

/// Buffers kept on the device between dispatches (for kernel-only throughput).
pub struct Resident {
    // `input` and `count` are only referred to by `bind`; holding them keeps them alive.
    #[allow(dead_code)]
    input: wgpu::Buffer,
    output: wgpu::Buffer,
    #[allow(dead_code)]
    count: wgpu::Buffer,
    bind: wgpu::BindGroup,
    pub cases: usize,
    /// Where input and output go back to when done (Gpu::pooled_buffer), if they came from it.
    pool: Option<Pool>,
}

type Pool = std::sync::Arc<std::sync::Mutex<Vec<wgpu::Buffer>>>;

/// The most buffers the pool keeps: a batch's input and output, and one more pair.
const POOL_BUFFERS: usize = 4;

impl Drop for Resident {
    fn drop(&mut self) {
        if let Some(pool) = &self.pool {
            let mut pool = pool.lock().unwrap_or_else(|e| e.into_inner());
            pool.push(self.input.clone());
            pool.push(self.output.clone());
            // the smallest go first: a batch asks for as much as the last one did, or more
            pool.sort_by_key(|b| std::cmp::Reverse(b.size()));
            pool.truncate(POOL_BUFFERS);
        }
    }
}

impl Gpu {
    /// Compile generated WGSL (library + wrapper). Errors carry wgpu's message.
    pub fn compile_kernel(
        &self,
        wgsl: &str,
        in_stride: usize,
        out_stride: usize,
        resources: &[Ty],
    ) -> Result<GpuKernel, Error> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        // An explicit layout, so a kernel without arguments may leave its input binding unused.
        let entry = |binding: u32, ty: wgpu::BufferBindingType| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let mut entries = vec![
            entry(0, wgpu::BufferBindingType::Storage { read_only: true }),
            entry(1, wgpu::BufferBindingType::Storage { read_only: false }),
            entry(2, wgpu::BufferBindingType::Uniform),
        ];
        for (k, t) in resources.iter().enumerate() {
            let texture = |view_dimension| wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: true },
                view_dimension,
                multisampled: false,
            };
            let ty = match t {
                Ty::TextureCube => texture(wgpu::TextureViewDimension::Cube),
                Ty::Texture2d => texture(wgpu::TextureViewDimension::D2),
                Ty::Sampler => wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                other => return Err(Error::input(format!("a resource of type {}", other.wgsl()))),
            };
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 3 + k as u32,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty,
                count: None,
            });
        }
        let layout = self
            .device
            .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("pbrcheck kernel"),
                entries: &entries,
            });
        let pipeline_layout = self
            .device
            .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("pbrcheck kernel"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
        let module = self
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("pbrcheck kernel"),
                source: wgpu::ShaderSource::Wgsl(wgsl.into()),
            });
        let pipeline = self
            .device
            .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("pbrcheck kernel"),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some("pbrcheck_main"),
                compilation_options: Default::default(),
                cache: None,
            });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(Error::input(e.to_string()));
        }
        Ok(GpuKernel {
            pipeline,
            layout,
            in_stride,
            out_stride,
            resources: resources.to_vec(),
        })
    }

    /// The most cases one dispatch may take: the storage binding size and the 2D workgroup grid.
    pub fn max_cases_per_dispatch(&self, k: &GpuKernel) -> usize {
        let bytes = self.limits.max_storage_buffer_binding_size as usize;
        let per_case = 4 * k.in_stride.max(k.out_stride).max(1);
        let grid = self.limits.max_compute_workgroups_per_dimension as usize;
        (bytes / per_case)
            .min(grid * grid * WRAPPER_WORKGROUP as usize)
            .max(1)
    }

    fn workgroups(&self, cases: usize) -> (u32, u32) {
        let groups = cases.div_ceil(WRAPPER_WORKGROUP as usize).max(1);
        let max = self.limits.max_compute_workgroups_per_dimension as usize;
        if groups <= max {
            (groups as u32, 1)
        } else {
            (max as u32, groups.div_ceil(max) as u32)
        }
    }

    pub fn resident(&self, k: &GpuKernel, input: &[f32], cases: usize) -> Resident {
        self.resident_with(k, input, cases, &Bound::NONE)
    }

    /// Buffers for `cases` cases, and the textures a sampling kernel reads. Panics when `bound`
    /// lacks a texture the kernel takes (a caller's mistake, not an input's).
    pub fn resident_with(
        &self,
        k: &GpuKernel,
        input: &[f32],
        cases: usize,
        bound: &Bound,
    ) -> Resident {
        let contents: &[u8] = bytemuck::cast_slice(if input.is_empty() { &[0f32] } else { input });
        let out_len = ((cases * k.out_stride).max(1) * 4) as u64;
        let (input_buf, output) = if self.shared_memory {
            // written in place and mapped from: no staging buffer, no copy on the queue
            let input_buf = self.pooled_buffer(
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::MAP_WRITE,
                contents.len() as u64,
            );
            let slice = input_buf.slice(..contents.len() as u64);
            slice.map_async(wgpu::MapMode::Write, |_| {});
            let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
            let mut view = slice.get_mapped_range_mut().expect("a mapped input buffer");
            // whole pieces on every core (a piece, unlike a slice of the mapping, may go to
            // another thread), then the rest
            let (pieces, mut rest) = view.slice(..).into_chunks::<COPY_PIECE>();
            let whole = contents.len() - rest.len();
            pieces
                .into_iter()
                .collect::<Vec<_>>()
                .into_par_iter()
                .zip(contents[..whole].par_chunks(COPY_PIECE))
                .for_each(|(d, s)| wgpu::WriteOnly::<[u8]>::from(d).copy_from_slice(s));
            rest.copy_from_slice(&contents[whole..]);
            drop(view);
            input_buf.unmap();
            let output = self.pooled_buffer(
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::MAP_READ,
                out_len,
            );
            (input_buf, output)
        } else {
            let input_buf = self
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("pbrcheck in"),
                    contents,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                });
            let output = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("pbrcheck out"),
                size: out_len,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: false,
            });
            (input_buf, output)
        };
        let count = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("pbrcheck count"),
                contents: bytemuck::cast_slice(&[cases as u32, 0, 0, 0]),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &input_buf,
                    offset: 0,
                    size: std::num::NonZeroU64::new(contents.len() as u64),
                }),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &output,
                    offset: 0,
                    size: std::num::NonZeroU64::new(out_len),
                }),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: count.as_entire_binding(),
            },
        ];
        let (mut cubes, mut planes) = (bound.cubes.iter().copied(), bound.planes.iter().copied());
        for (i, t) in k.resources.iter().enumerate() {
            let missing = format!("the kernel takes a {} that nothing is bound to", t.wgsl());
            let resource = match t {
                Ty::TextureCube => {
                    wgpu::BindingResource::TextureView(cubes.next().expect(&missing))
                }
                Ty::Texture2d => wgpu::BindingResource::TextureView(planes.next().expect(&missing)),
                _ => wgpu::BindingResource::Sampler(bound.sampler.expect(&missing)),
            };
            entries.push(wgpu::BindGroupEntry {
                binding: 3 + i as u32,
                resource,
            });
        }
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &k.layout,
            entries: &entries,
        });
        Resident {
            input: input_buf,
            output,
            count,
            bind,
            cases,
            pool: self.shared_memory.then(|| self.pool.clone()),
        }
    }

    /// A storage buffer of `usage` and at least `size` bytes: the smallest large enough that an
    /// earlier dispatch left in the pool, or a new one. A reused buffer's memory is already the
    /// process's; a new one's is faulted in and zeroed page by page on lavapipe, each batch.
    fn pooled_buffer(&self, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
        let mut pool = self.pool.lock().unwrap_or_else(|e| e.into_inner());
        let fits = |b: &wgpu::Buffer| b.usage() == usage && b.size() >= size;
        let best = (0..pool.len())
            .filter(|&i| fits(&pool[i]))
            .min_by_key(|&i| pool[i].size());
        match best {
            Some(i) => pool.swap_remove(i),
            None => self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("pbrcheck storage"),
                size,
                usage,
                mapped_at_creation: false,
            }),
        }
    }

    /// Run the kernel over resident buffers `times` times and wait (no readback).
    pub fn dispatch_resident(&self, k: &GpuKernel, r: &Resident, times: usize) {
        let (x, y) = self.workgroups(r.cases);
        let mut enc = self.device.create_command_encoder(&Default::default());
        for _ in 0..times {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: None,
                timestamp_writes: None,
            });
            pass.set_pipeline(&k.pipeline);
            pass.set_bind_group(0, &r.bind, &[]);
            pass.dispatch_workgroups(x, y, 1);
        }
        self.queue.submit([enc.finish()]);
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
    }

    fn read_back(&self, r: &Resident, k: &GpuKernel) -> Vec<f32> {
        let size = (r.cases * k.out_stride).max(1) as u64 * 4;
        let staging = if self.shared_memory {
            // the output itself maps (Gpu::shared_memory)
            r.output.clone()
        } else {
            let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("pbrcheck staging"),
                size,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut enc = self.device.create_command_encoder(&Default::default());
            enc.copy_buffer_to_buffer(&r.output, 0, &staging, 0, size);
            self.queue.submit([enc.finish()]);
            staging
        };
        let slice = staging.slice(..size);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        let _ = self.device.poll(wgpu::PollType::wait_indefinitely());
        let data = slice.get_mapped_range().expect("mapped read-back buffer");
        // (rayon collects an indexed iterator in place, on every core)
        let floats: &[f32] = bytemuck::cast_slice(&data);
        let mut out: Vec<f32> = floats.par_iter().copied().collect();
        drop(data);
        staging.unmap();
        out.truncate(r.cases * k.out_stride);
        out
    }

    /// Run `cases` cases whose f32 arguments are packed `in_stride` per case; returns
    /// `out_stride` f32 per case. Splits into as many dispatches as the limits need.
    pub fn run(&self, k: &GpuKernel, input: &[f32], cases: usize) -> Vec<f32> {
        self.run_with(k, input, cases, &Bound::NONE)
    }

    /// `run` for a kernel that samples textures.
    pub fn run_with(&self, k: &GpuKernel, input: &[f32], cases: usize, bound: &Bound) -> Vec<f32> {
        let chunk = self.max_cases_per_dispatch(k);
        let mut out = Vec::with_capacity(cases * k.out_stride);
        let mut start = 0;
        while start < cases {
            let n = chunk.min(cases - start);
            let slice = &input[start * k.in_stride..(start + n) * k.in_stride];
            let r = self.resident_with(k, slice, n, bound);
            self.dispatch_resident(k, &r, 1);
            out.extend(self.read_back(&r, k));
            start += n;
        }
        out
    }
}

/// Bytes the arguments' copy into the mapped input takes a piece at a time, on every core: a
/// batch's arguments are tens of megabytes, and one core's copy left the other idle for a
/// millisecond or two.
const COPY_PIECE: usize = 1 << 20;

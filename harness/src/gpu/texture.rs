//! Textures that kernels sample: a cubemap of radiance uploaded with its whole mip chain, a 2D
//! table of one level, and the trilinear sampler with clamp-to-edge addressing that every
//! sampler parameter is bound to (Vulkan filters cube maps seamlessly across faces).

use crate::gpu::Gpu;
use crate::Error;
use wgsl_cpu::texture::cubemap::Cubemap;
use wgsl_cpu::texture::texture2d::Texture2d;

/// What a kernel's texture and sampler parameters are bound to on the GPU: its k-th
/// `texture_cube<f32>` parameter to `cubes[k]`, its k-th `texture_2d<f32>` to `planes[k]`, and
/// every `sampler` to `sampler` (as `interp::Resources` binds them in the interpreter).
#[derive(Default)]
pub struct Bound<'a> {
    pub cubes: Vec<&'a wgpu::TextureView>,
    pub planes: Vec<&'a wgpu::TextureView>,
    pub sampler: Option<&'a wgpu::Sampler>,
}

impl<'a> Bound<'a> {
    pub const NONE: Bound<'static> = Bound {
        cubes: vec![],
        planes: vec![],
        sampler: None,
    };
    /// One cube texture and its sampler.
    pub fn cube(c: &'a CubeTexture) -> Self {
        Bound {
            cubes: vec![&c.view],
            planes: vec![],
            sampler: Some(&c.sampler),
        }
    }
}

/// A sampling kernel's textures on the GPU (`kernel::Textures`, uploaded).
pub struct Uploaded {
    pub cube: CubeTexture,
    pub table: Option<PlaneTexture>,
}

impl Uploaded {
    pub fn bound(&self) -> Bound<'_> {
        Bound {
            cubes: vec![&self.cube.view],
            planes: self.table.iter().map(|t| &t.view).collect(),
            sampler: Some(&self.cube.sampler),
        }
    }
}

/// A 2D texture of one level on the GPU.
pub struct PlaneTexture {
    #[allow(dead_code)]
    texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

pub struct CubeTexture {
    // Held so the view stays valid.
    #[allow(dead_code)]
    texture: wgpu::Texture,
    pub view: wgpu::TextureView,
    pub sampler: wgpu::Sampler,
}

impl Gpu {
    /// Upload a cubemap as RGBA32F (f16 would overflow at a sun of 1e5; filtering it needs the
    /// adapter's FLOAT32_FILTERABLE feature, which `Gpu::open` asks for).
    pub fn upload_cube(&self, cube: &Cubemap) -> Result<CubeTexture, Error> {
        self.can_filter_f32()?;
        let width = cube.face_width() as u32;
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("pbrcheck environment"),
            size: wgpu::Extent3d {
                width,
                height: width,
                depth_or_array_layers: 6,
            },
            mip_level_count: cube.levels.len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (m, level) in cube.levels.iter().enumerate() {
            let w = level.width as u32;
            for (f, face) in level.faces.iter().enumerate() {
                let rgba: Vec<f32> = face.iter().flat_map(|t| [t[0], t[1], t[2], 1.0]).collect();
                self.queue.write_texture(
                    wgpu::TexelCopyTextureInfo {
                        texture: &texture,
                        mip_level: m as u32,
                        origin: wgpu::Origin3d {
                            x: 0,
                            y: 0,
                            z: f as u32,
                        },
                        aspect: wgpu::TextureAspect::All,
                    },
                    bytemuck::cast_slice(&rgba),
                    wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(16 * w),
                        rows_per_image: Some(w),
                    },
                    wgpu::Extent3d {
                        width: w,
                        height: w,
                        depth_or_array_layers: 1,
                    },
                );
            }
        }
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::Cube),
            ..Default::default()
        });
        let sampler = self.trilinear_sampler();
        Ok(CubeTexture {
            texture,
            view,
            sampler,
        })
    }
}

impl Gpu {
    pub fn upload(&self, t: &crate::kernel::Textures) -> Result<Uploaded, Error> {
        Ok(Uploaded {
            cube: self.upload_cube(&t.cube)?,
            table: match &t.table {
                Some(t) => Some(self.upload_plane(t)?),
                None => None,
            },
        })
    }

    fn can_filter_f32(&self) -> Result<(), Error> {
        if self
            .device
            .features()
            .contains(wgpu::Features::FLOAT32_FILTERABLE)
        {
            Ok(())
        } else {
            Err(Error::input(format!(
                "adapter {} cannot filter 32-bit float textures (FLOAT32_FILTERABLE), which an \
                 HDR environment and the DFG table need",
                self.info.name
            )))
        }
    }

    /// Linear within a level and between levels; wgpu's default addressing, clamp to edge.
    pub fn trilinear_sampler(&self) -> wgpu::Sampler {
        self.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("pbrcheck trilinear"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        })
    }

    /// Upload a 2D table as RGBA32F, one level.
    pub fn upload_plane(&self, t: &Texture2d) -> Result<PlaneTexture, Error> {
        self.can_filter_f32()?;
        let size = wgpu::Extent3d {
            width: t.width as u32,
            height: t.height as u32,
            depth_or_array_layers: 1,
        };
        let texture = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("pbrcheck table"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let rgba: Vec<f32> = t
            .texels
            .iter()
            .flat_map(|x| [x[0], x[1], x[2], 1.0])
            .collect();
        self.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(&rgba),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(16 * t.width as u32),
                rows_per_image: Some(t.height as u32),
            },
            size,
        );
        let view = texture.create_view(&Default::default());
        Ok(PlaneTexture { texture, view })
    }
}

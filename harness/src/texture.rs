//! Textures that kernels sample: a cubemap of radiance uploaded with its whole mip chain, and the
//! trilinear sampler a bake fetches it with (Vulkan filters cube maps seamlessly across faces).

use crate::gpu::Gpu;
use cpu_ref::cubemap::Cubemap;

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
    pub fn upload_cube(&self, cube: &Cubemap) -> Result<CubeTexture, String> {
        if !self
            .device
            .features()
            .contains(wgpu::Features::FLOAT32_FILTERABLE)
        {
            return Err(format!(
                "adapter {} cannot filter 32-bit float textures (FLOAT32_FILTERABLE), which an \
                 HDR environment needs",
                self.info.name
            ));
        }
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
        let sampler = self.device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("pbrcheck trilinear"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        Ok(CubeTexture {
            texture,
            view,
            sampler,
        })
    }
}

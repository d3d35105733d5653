//! One wgpu device: a hardware adapter when there is one, lavapipe otherwise. The adapter's name
//! and driver go into every output.

pub mod dispatch;
pub mod texture;
pub mod wrapper;

use crate::Error;
use serde::Serialize;

/// What ran the GPU side, as every report names it.
#[derive(Clone, Debug, Serialize)]
pub struct AdapterReport {
    pub name: String,
    pub driver: String,
    pub driver_info: String,
    pub backend: String,
    pub device_type: String,
    pub wgpu: String,
    pub naga: String,
    pub max_storage_buffer_binding_size: u64,
    pub max_compute_workgroups_per_dimension: u32,
    pub max_compute_invocations_per_workgroup: u32,
    /// Vulkan's filtering precision: the bits of a bilinear weight (subTexelPrecisionBits) and of
    /// the blend between mip levels (mipmapPrecisionBits), as the driver reports them.
    pub sub_texel_precision_bits: Option<u32>,
    pub mipmap_precision_bits: Option<u32>,
}

pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
    /// (subTexelPrecisionBits, mipmapPrecisionBits) of a Vulkan adapter.
    pub filter_precision: Option<(u32, u32)>,
    /// Whether the kernels' storage buffers are mapped directly (MAPPABLE_PRIMARY_BUFFERS): on
    /// an adapter whose memory is the host's (lavapipe, an integrated GPU), a staging buffer
    /// would only add a copy each way.
    pub shared_memory: bool,
    /// Storage buffers of finished dispatches, for the next (Gpu::pooled_buffer).
    pub(crate) pool: std::sync::Arc<std::sync::Mutex<Vec<wgpu::Buffer>>>,
}

pub const INSTALL_HINT: &str = "pbrcheck needs a Vulkan adapter. Without a GPU, install Mesa's \
software rasterizer lavapipe: `sudo apt-get update && sudo apt-get install -y mesa-vulkan-drivers` \
(Debian, Ubuntu).";

impl Gpu {
    /// Open a device. `choice` picks an adapter whose name contains it (case-insensitive);
    /// otherwise the first hardware adapter, then any other (lavapipe is a `Cpu` adapter).
    pub fn open(choice: Option<&str>) -> Result<Gpu, Error> {
        // Mesa's window-system probing complains on stderr without a runtime dir; give it one.
        if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
            let dir = std::env::temp_dir().join("pbrcheck-xdg");
            if std::fs::create_dir_all(&dir).is_ok() {
                std::env::set_var("XDG_RUNTIME_DIR", &dir);
            }
        }
        // Vulkan only: the envelope of a filtered fetch takes Vulkan's own precision limits
        // (subTexelPrecisionBits, mipmapPrecisionBits), and Vulkan is what CI runs (lavapipe).
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN,
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        });
        let adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
        if adapters.is_empty() {
            return Err(Error::NoAdapter(format!(
                "no GPU adapter found. {INSTALL_HINT}"
            )));
        }
        let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
        let adapter = match choice {
            Some(want) => {
                let w = want.to_lowercase();
                adapters
                    .into_iter()
                    .find(|a| a.get_info().name.to_lowercase().contains(&w))
                    .ok_or_else(|| {
                        Error::NoAdapter(format!(
                            "no adapter matches --adapter {want:?}; found: {}",
                            names.join(", ")
                        ))
                    })?
            }
            None => {
                let rank = |a: &wgpu::Adapter| match a.get_info().device_type {
                    wgpu::DeviceType::DiscreteGpu => 0,
                    wgpu::DeviceType::IntegratedGpu => 1,
                    wgpu::DeviceType::VirtualGpu => 2,
                    wgpu::DeviceType::Cpu => 3,
                    wgpu::DeviceType::Other => 4,
                };
                let mut v = adapters;
                v.sort_by_key(rank);
                v.into_iter().next().unwrap()
            }
        };
        let info = adapter.get_info();
        let limits = adapter.limits();
        // SAFETY: only reads the physical device's properties; nothing is created or destroyed.
        let filter_precision = unsafe { adapter.as_hal::<wgpu::hal::api::Vulkan>() }.map(|a| {
            let l = a.physical_device_capabilities().properties().limits;
            (l.sub_texel_precision_bits, l.mipmap_precision_bits)
        });
        // Filtering f32 textures, for HDR environments, where the adapter offers it; mapping
        // storage buffers where its memory is the host's (wgpu's documentation of the feature
        // warns it can be slow where it is not).
        let shared_memory = matches!(
            info.device_type,
            wgpu::DeviceType::Cpu | wgpu::DeviceType::IntegratedGpu
        ) && adapter
            .features()
            .contains(wgpu::Features::MAPPABLE_PRIMARY_BUFFERS);
        let mut features = adapter.features() & wgpu::Features::FLOAT32_FILTERABLE;
        if shared_memory {
            features |= wgpu::Features::MAPPABLE_PRIMARY_BUFFERS;
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("pbrcheck"),
            required_features: features,
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| {
            Error::NoAdapter(format!(
                "adapter {} refused a device: {e}. {INSTALL_HINT}",
                info.name
            ))
        })?;
        Ok(Gpu {
            device,
            queue,
            info,
            limits,
            filter_precision,
            shared_memory,
            pool: Default::default(),
        })
    }

    pub fn report(&self) -> AdapterReport {
        AdapterReport {
            name: self.info.name.clone(),
            driver: self.info.driver.clone(),
            driver_info: self.info.driver_info.clone(),
            backend: format!("{:?}", self.info.backend),
            device_type: format!("{:?}", self.info.device_type),
            wgpu: "30".into(),
            naga: "30".into(),
            max_storage_buffer_binding_size: self.limits.max_storage_buffer_binding_size,
            max_compute_workgroups_per_dimension: self.limits.max_compute_workgroups_per_dimension,
            max_compute_invocations_per_workgroup: self
                .limits
                .max_compute_invocations_per_workgroup,
            sub_texel_precision_bits: self.filter_precision.map(|p| p.0),
            mipmap_precision_bits: self.filter_precision.map(|p| p.1),
        }
    }
}

//! Finding an adapter and opening a device, with or without a window.

/// Why nothing could be drawn.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter found ({0}). Without a GPU, install Mesa's software \
         rasterisers: `apt-get install libegl1 libgl1-mesa-dri` (llvmpipe through GL) or \
         `apt-get install mesa-vulkan-drivers libvulkan1` (lavapipe through Vulkan)"
    )]
    NoAdapter(String),
    #[error("the graphics device could not be opened: {0}")]
    Device(String),
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
    #[error("image size {width}x{height} is not drawable (1 to {max} pixels a side)")]
    Size { width: u32, height: u32, max: u32 },
    #[error("window surface: {0}")]
    Surface(String),
}

/// An opened device with the instance and adapter it came from.
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
}

impl Gpu {
    /// A device for off-screen work: any adapter, a software one if that is all there
    /// is (`WGPU_BACKEND` narrows the choice, e.g. `vulkan` or `gl`).
    pub fn headless() -> Result<Gpu, RenderError> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = Self::pick_adapter(&instance, None)?;
        Self::open(instance, adapter)
    }

    /// Tries a hardware adapter, then the fallback (software) one.
    pub fn pick_adapter(
        instance: &wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<wgpu::Adapter, RenderError> {
        let mut last_error = String::from("no adapter reported");
        for force_fallback_adapter in [false, true] {
            let options = wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter,
                compatible_surface: surface,
                ..Default::default()
            };
            match pollster::block_on(instance.request_adapter(&options)) {
                Ok(adapter) => return Ok(adapter),
                Err(e) => last_error = e.to_string(),
            }
        }
        Err(RenderError::NoAdapter(last_error))
    }

    pub fn open(instance: wgpu::Instance, adapter: wgpu::Adapter) -> Result<Gpu, RenderError> {
        let descriptor = wgpu::DeviceDescriptor {
            label: Some("rubble viewer"),
            // Whatever the adapter offers: large off-screen images need its texture size.
            required_limits: adapter.limits(),
            ..Default::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&descriptor))
            .map_err(|e| RenderError::Device(e.to_string()))?;
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
        })
    }

    /// e.g. "llvmpipe (LLVM 19.1.7, 256 bits) via Gl".
    pub fn describe(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} via {:?}", info.name, info.backend)
    }

    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}

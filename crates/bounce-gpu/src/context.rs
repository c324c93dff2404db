//! The device: adapter choice, features, and the handler that turns uncaptured GPU errors into
//! reported errors instead of aborts.

use crate::GpuError;
use std::sync::{Arc, Mutex};

/// How to choose an adapter.
#[derive(Debug, Clone, Default)]
pub struct GpuOptions {
    /// `vulkan`, `gl`, ... (else `WGPU_BACKEND`, else all backends).
    pub backend: Option<String>,
    /// Require a software adapter (lavapipe, llvmpipe).
    pub force_fallback: bool,
}

/// The device and its queue. A clone shares them (wgpu's handles are reference-counted), so two
/// sessions can render on one device.
#[derive(Clone)]
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// Errors the device raised outside an error scope, collected for the next check.
    uncaptured: Arc<Mutex<Vec<String>>>,
    pub timestamps: bool,
}

impl Gpu {
    pub fn new(options: &GpuOptions) -> Result<Gpu, GpuError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if let Some(name) = &options.backend {
            desc.backends = wgpu::Backends::from_comma_list(name);
            if desc.backends.is_empty() {
                return Err(GpuError::NoAdapter {
                    reason: format!("unknown backend `{name}` (try vulkan, gl, metal, dx12)"),
                });
            }
        }
        let instance = wgpu::Instance::new(desc);
        Gpu::with_instance(instance, options, None)
    }

    /// Opens a device on `instance`, compatible with `surface` if given (the viewer's window).
    pub fn with_instance(
        instance: wgpu::Instance,
        options: &GpuOptions,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu, GpuError> {
        let adapter = choose_adapter(&instance, options, surface)?;
        // The adapter's own format capabilities, where it has them, so a format it supports beyond
        // WebGPU's guarantees can be used (and `support::check_plan` sees what wgpu validates).
        let wanted = wgpu::Features::TIMESTAMP_QUERY
            | wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES;
        let features = adapter.features() & wanted;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("bounce"),
            required_features: features,
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device {
            adapter: describe(&adapter.get_info()),
            reason: e.to_string(),
        })?;
        let uncaptured: Arc<Mutex<Vec<String>>> = Arc::default();
        let sink = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut list) = sink.lock() {
                list.push(e.to_string());
            }
        }));
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            uncaptured,
            timestamps: features.contains(wgpu::Features::TIMESTAMP_QUERY),
        })
    }

    /// One line naming the adapter, backend and driver: printed beside every measurement.
    pub fn description(&self) -> String {
        describe(&self.adapter.get_info())
    }

    /// Capabilities for naga that match what this device accepts.
    pub fn naga_capabilities(&self) -> naga::valid::Capabilities {
        bounce_shader::capabilities(
            self.device.features(),
            self.adapter.get_downlevel_capabilities().flags,
        )
    }

    /// Runs `f` inside a validation and an out-of-memory error scope and reports any error it
    /// raised. Without the second scope an allocation failure would only surface later, as a
    /// validation error on whatever used the invalid object.
    pub fn scoped<T>(&self, context: &str, f: impl FnOnce() -> T) -> Result<T, GpuError> {
        // The internal scope catches what a backend fails to translate (a shader the OpenGL backend
        // cannot express in GLSL); uncaught, it would surface a frame later as an invalid pipeline.
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        let memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        let invalid = pollster::block_on(validation.pop());
        let out_of_memory = pollster::block_on(memory.pop());
        if let Some(e) = pollster::block_on(internal.pop()) {
            return Err(GpuError::Internal {
                context: context.to_owned(),
                message: e.to_string(),
                device: self.description(),
            });
        }
        if let Some(e) = out_of_memory {
            return Err(GpuError::OutOfMemory {
                context: context.to_owned(),
                message: e.to_string(),
            });
        }
        match invalid {
            None => Ok(value),
            Some(e) => Err(GpuError::Validation {
                context: context.to_owned(),
                message: e.to_string(),
            }),
        }
    }

    /// Fails with the first uncaptured error since the last call, if any.
    pub fn take_uncaptured(&self, context: &str) -> Result<(), GpuError> {
        let mut list = self.uncaptured.lock().map_err(|_| GpuError::Validation {
            context: context.to_owned(),
            message: "the error handler panicked".to_owned(),
        })?;
        match list.drain(..).next() {
            None => Ok(()),
            Some(message) => Err(GpuError::Validation {
                context: context.to_owned(),
                message,
            }),
        }
    }

    pub fn max_texture_side(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}

/// The adapter to render on: among those `instance` offers (and that can present to `surface`),
/// a Vulkan adapter before any other, then the order of wgpu's own preference (hardware before
/// software). Without one, an error naming the packages that provide a software adapter.
fn choose_adapter(
    instance: &wgpu::Instance,
    options: &GpuOptions,
    surface: Option<&wgpu::Surface<'_>>,
) -> Result<wgpu::Adapter, GpuError> {
    let mut adapters: Vec<wgpu::Adapter> =
        pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
            .into_iter()
            .filter(|a| surface.is_none_or(|s| a.is_surface_supported(s)))
            .filter(|a| {
                !options.force_fallback || a.get_info().device_type == wgpu::DeviceType::Cpu
            })
            .collect();
    // Stable: within a rank wgpu's order stands.
    adapters.sort_by_key(|a| {
        let info = a.get_info();
        (
            info.backend != wgpu::Backend::Vulkan,
            device_rank(info.device_type),
        )
    });
    adapters
        .into_iter()
        .next()
        .ok_or_else(|| GpuError::NoAdapter {
            reason: match &options.backend {
                Some(name) => format!("none on the `{name}` backend"),
                None => "none on any backend".to_owned(),
            },
        })
}

/// Hardware first: a discrete GPU, an integrated one, a virtual one, then a CPU rasteriser.
fn device_rank(kind: wgpu::DeviceType) -> u8 {
    match kind {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    }
}

fn describe(info: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {:?}, driver {} {})",
        info.name, info.backend, info.device_type, info.driver, info.driver_info
    )
}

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
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: options.force_fallback,
            compatible_surface: surface,
            apply_limit_buckets: false,
        }))
        .map_err(|e| GpuError::NoAdapter {
            reason: e.to_string(),
        })?;
        let wanted = wgpu::Features::TIMESTAMP_QUERY;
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
        let memory = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        let invalid = pollster::block_on(validation.pop());
        let out_of_memory = pollster::block_on(memory.pop());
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

fn describe(info: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {:?}, driver {} {})",
        info.name, info.backend, info.device_type, info.driver, info.driver_info
    )
}

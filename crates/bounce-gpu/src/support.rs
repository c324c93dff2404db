//! Whether this device can give each texture of a plan the usages the plan asks of it.
//!
//! Checked before any texture is allocated: wgpu would refuse the first unsupported one with a
//! validation error that names neither the pipeline's texture nor a way out, and only after
//! earlier textures were created. Downlevel backends (OpenGL ES on llvmpipe, for one) support
//! fewer formats as render targets or storage images than Vulkan does.

use crate::{GpuError, formats};
use bounce_graph::plan::PhysicalTexture;
use bounce_graph::{Graph, Plan};

/// What a device allows for one format: the usages and, for storage, whether it is writable.
pub trait FormatSupport {
    fn allowed_usages(&self, format: wgpu::TextureFormat) -> wgpu::TextureUsages;
    /// One line naming the device, for the error.
    fn device_name(&self) -> String;
    /// Whether the device runs on the OpenGL backend (the way out differs).
    fn is_gl(&self) -> bool;
}

impl FormatSupport for crate::Gpu {
    fn allowed_usages(&self, format: wgpu::TextureFormat) -> wgpu::TextureUsages {
        // The device's view of the format, as wgpu validates it: the adapter's own capabilities
        // where the device has `TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES` or is downlevel,
        // WebGPU's guarantees otherwise.
        let adapter_specific = self
            .device
            .features()
            .contains(wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES);
        let downlevel = !self
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::WEBGPU_TEXTURE_FORMAT_SUPPORT);
        if adapter_specific || downlevel {
            self.adapter
                .get_texture_format_features(format)
                .allowed_usages
        } else {
            format
                .guaranteed_format_features(self.device.features())
                .allowed_usages
        }
    }

    fn device_name(&self) -> String {
        self.description()
    }

    fn is_gl(&self) -> bool {
        self.adapter.get_info().backend == wgpu::Backend::Gl
    }
}

/// The first texture of `plan` whose format this device cannot use as the plan needs.
pub fn check_plan(device: &dyn FormatSupport, graph: &Graph, plan: &Plan) -> Result<(), GpuError> {
    for physical in &plan.physical {
        check_texture(device, graph, physical)?;
    }
    Ok(())
}

fn check_texture(
    device: &dyn FormatSupport,
    graph: &Graph,
    physical: &PhysicalTexture,
) -> Result<(), GpuError> {
    let format = formats::texture_format(physical.desc.format);
    let wanted = formats::texture_usage(physical.usage);
    let missing = wanted - device.allowed_usages(format);
    if missing.is_empty() {
        return Ok(());
    }
    let names: Vec<&str> = physical
        .residents
        .iter()
        .map(|&r| graph.resources[r].name.as_str())
        .collect();
    Err(GpuError::UnsupportedFormat {
        resource: names.join(", "),
        format: physical.desc.format.wgsl_name().to_owned(),
        usage: usage_words(missing),
        device: device.device_name(),
        way_out: way_out(device.is_gl(), missing),
    })
}

/// The usages as a reader of the pipeline file knows them.
fn usage_words(usage: wgpu::TextureUsages) -> String {
    let mut words = Vec::new();
    if usage.contains(wgpu::TextureUsages::RENDER_ATTACHMENT) {
        words.push("render target (a raster pass writes it, or it is cleared)");
    }
    if usage.contains(wgpu::TextureUsages::STORAGE_BINDING) {
        words.push("storage texture (a compute pass writes it)");
    }
    if usage.contains(wgpu::TextureUsages::TEXTURE_BINDING) {
        words.push("sampled texture (a pass reads it)");
    }
    if usage.contains(wgpu::TextureUsages::COPY_SRC) {
        words.push("copy source (read back)");
    }
    words.join(" and ")
}

fn way_out(gl: bool, missing: wgpu::TextureUsages) -> String {
    let format = if missing.contains(wgpu::TextureUsages::RENDER_ATTACHMENT) {
        "declare a format this device renders to (rgba16float or rgba8unorm) in the pipeline's \
         `resources`"
    } else {
        "declare another format in the pipeline's `resources`"
    };
    if gl {
        format!(
            "{format}, or run on Vulkan: `--backend vulkan` (WGPU_BACKEND=vulkan), with a Vulkan \
             driver installed (Debian: mesa-vulkan-drivers, Mesa's lavapipe on the CPU)"
        )
    } else {
        format.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use bounce_graph::{CompileOptions, LightKind, SceneLight};
    use std::path::Path;

    /// A device that cannot render to 32-bit float colour, as wgpu's OpenGL backend on a Mesa
    /// core-profile context (no `GL_*_color_buffer_float` in its extension list).
    struct NoFloat32Targets;

    impl FormatSupport for NoFloat32Targets {
        fn allowed_usages(&self, format: wgpu::TextureFormat) -> wgpu::TextureUsages {
            let all = wgpu::TextureUsages::all();
            match format {
                wgpu::TextureFormat::Rgba32Float | wgpu::TextureFormat::R32Float => {
                    all - wgpu::TextureUsages::RENDER_ATTACHMENT
                }
                _ => all,
            }
        }
        fn device_name(&self) -> String {
            "test device (Gl)".to_owned()
        }
        fn is_gl(&self) -> bool {
            true
        }
    }

    /// Supports every usage of every format.
    struct Everything;

    impl FormatSupport for Everything {
        fn allowed_usages(&self, _: wgpu::TextureFormat) -> wgpu::TextureUsages {
            wgpu::TextureUsages::all()
        }
        fn device_name(&self) -> String {
            "test device (Vulkan)".to_owned()
        }
        fn is_gl(&self) -> bool {
            false
        }
    }

    fn seed_plan() -> (Graph, Plan) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../pipelines/rsm.ron");
        let lights = [SceneLight::new(
            "sun",
            LightKind::Directional,
            &["indirect"],
        )];
        let graph = bounce_graph::load_graph(&path, &lights).expect("rsm.ron resolves");
        let plan = bounce_graph::compile(&graph, &CompileOptions::new(&graph, (64, 32)))
            .expect("rsm.ron compiles");
        (graph, plan)
    }

    #[test]
    fn an_unsupported_render_target_names_the_texture_format_usage_device_and_way_out() {
        let (graph, plan) = seed_plan();
        let err = check_plan(&NoFloat32Targets, &graph, &plan).expect_err("float render targets");
        let text = err.to_string();
        for part in [
            "rgba32float",
            "render target",
            "test device (Gl)",
            "--backend vulkan",
            "mesa-vulkan-drivers",
        ] {
            assert!(text.contains(part), "`{part}` missing from: {text}");
        }
        // The texture it names is one the plan renders to (or clears) in rgba32float.
        let named = text.split('`').nth(1).expect("a texture name in backticks");
        let id = graph
            .resource_id(named)
            .expect("the name of a resource of the plan");
        let texture = plan.texture(id).expect("a texture of the plan");
        assert_eq!(
            texture.desc.format,
            bounce_graph::Format::Rgba32Float,
            "{text}"
        );
        let physical = plan.physical_of(id).expect("allocated");
        let usage = plan.physical[physical].usage;
        assert!(usage.render_target || usage.cleared, "{text}");
    }

    #[test]
    fn a_device_that_supports_every_usage_passes() {
        let (graph, plan) = seed_plan();
        check_plan(&Everything, &graph, &plan).expect("all supported");
    }
}

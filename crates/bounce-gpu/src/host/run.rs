//! A host step of a frame: read its inputs back, run the kernel, upload the output.

use super::{HostError, HostImage, HostKernel, kernel};
use crate::bindings::{UniformSlot, UniformSource};
use crate::readback::{ImageF32, PendingRead, decode_image, read_texture};
use crate::texture_pool::Leased;
use crate::{Gpu, GpuError};
use bounce_graph::graph::PassKind;
use bounce_graph::plan::{BoundResource, PlannedStep};
use bounce_graph::{Format, Graph, IdVec, ParamValues, Parameter, PhysicalId, Plan};
use bounce_shader::contract::member_name;
use bounce_shader::{FieldType, Member};
use std::sync::Arc;

/// A host pass made ready to run.
pub(crate) struct HostStep {
    pub name: String,
    pub kernel_name: String,
    pub kernel: Arc<dyn HostKernel>,
    /// (the binding's name, its physical texture, its format, the texture's name).
    pub inputs: Vec<(String, PhysicalId, Format, String)>,
    pub output: (PhysicalId, Format),
    /// (the kernel's setting, the pipeline parameter).
    pub settings: Vec<(String, String)>,
    /// The pass's `once_settled` parameter and its `color` input's texture, which frames
    /// before the still view settles copy to the output instead of running the kernel.
    pub once_settled: Option<(String, PhysicalId)>,
}

impl HostStep {
    /// Whether this frame runs the kernel, or only copies `color` through: the latter while
    /// `once_settled` is on and the view has not settled (see [`crate::Renderer::render`]).
    pub fn forwards(&self, params: &ParamValues, settled: bool) -> Option<PhysicalId> {
        let (param, color) = self.once_settled.as_ref()?;
        (!settled && params.bool(param).unwrap_or(false)).then_some(*color)
    }
}

/// The kernel of a host pass and its images; a missing kernel is the load's error.
pub(crate) fn prepare_host(
    graph: &Graph,
    plan: &Plan,
    step: &PlannedStep,
) -> Result<HostStep, GpuError> {
    let PlannedStep::Pass {
        pass,
        targets,
        bindings,
        ..
    } = step
    else {
        return Err(GpuError::Input("a clear is not a host pass".to_owned()));
    };
    let node = &graph.passes[*pass];
    let PassKind::Host {
        kernel: kernel_name,
        params,
        once_settled,
    } = &node.kind
    else {
        return Err(GpuError::Input(format!("`{}` is no host pass", node.name)));
    };
    let bad = |reason: String| {
        GpuError::Host(HostError::Binding {
            pass: node.name.clone(),
            reason,
        })
    };
    let kernel = kernel(&node.name, kernel_name)?;
    let [target] = targets.as_slice() else {
        return Err(bad(format!(
            "a host pass writes one texture, this one {}",
            targets.len()
        )));
    };
    let format_of = |p: PhysicalId| plan.physical[p].desc.format;
    let output_format = format_of(target.physical);
    if !matches!(output_format, Format::Rgba32Float | Format::Rgba16Float) {
        return Err(bad(format!(
            "its output `{}` is {output_format:?}; a host pass writes rgba32float or rgba16float",
            graph.resources[target.resource].name
        )));
    }
    let mut inputs = Vec::new();
    for b in bindings {
        match b.resource {
            BoundResource::Texture { written: true, .. } => {}
            BoundResource::Texture {
                resource, physical, ..
            } => inputs.push((
                b.variable.clone(),
                physical,
                format_of(physical),
                graph.resources[resource].name.clone(),
            )),
            _ => {
                return Err(bad(format!(
                    "binds `{}` to what is not a texture: a host pass binds images only",
                    b.variable
                )));
            }
        }
    }
    let once_settled = match once_settled {
        None => None,
        Some(param) => Some((
            param.clone(),
            forwarded(&inputs, output_format).map_err(bad)?,
        )),
    };
    Ok(HostStep {
        name: node.name.clone(),
        kernel_name: kernel_name.clone(),
        kernel,
        inputs,
        output: (target.physical, output_format),
        settings: params.clone(),
        once_settled,
    })
}

/// The `color` input a `once_settled` pass copies through before the view settles: a copy
/// needs the output's format (the kernel itself checks the size).
fn forwarded(
    inputs: &[(String, PhysicalId, Format, String)],
    output: Format,
) -> Result<PhysicalId, String> {
    let (_, physical, format, name) = inputs
        .iter()
        .find(|(binding, ..)| binding == "color")
        .ok_or("has `once_settled` but binds no `color` image to copy before it settles")?;
    if *format != output {
        return Err(format!(
            "has `once_settled`, so its `color` input `{name}` ({format:?}) is copied to its \
             output before the view settles and must have the output's format ({output:?})"
        ));
    }
    Ok(*physical)
}

/// A uniform slot holding the host pass's parameters, so change tracking sees their change
/// as it sees any pass's uniform bytes (the buffer is written, never bound).
pub(crate) fn host_slots(gpu: &Gpu, graph: &Graph, step: &HostStep) -> Vec<UniformSlot> {
    let params: Vec<&String> = step
        .settings
        .iter()
        .map(|(_, p)| p)
        .chain(step.once_settled.as_ref().map(|(p, _)| p))
        .collect();
    if params.is_empty() {
        return Vec::new();
    }
    let decls = &graph.loaded.pipeline.parameters;
    let members: Vec<Member> = params
        .iter()
        .enumerate()
        .map(|(i, param)| Member {
            name: member_name(param),
            ty: match decls.get(param) {
                Some(Parameter::Int { .. }) => FieldType::I32,
                Some(Parameter::Float { .. }) => FieldType::F32,
                Some(Parameter::Color { .. } | Parameter::Vec3 { .. }) => FieldType::Vec3,
                _ => FieldType::U32,
            },
            offset: 16 * i as u32,
        })
        .collect();
    let size = 16 * members.len() as u32;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(&format!("{} settings", step.name)),
        size: u64::from(size),
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    vec![UniformSlot {
        buffer,
        size,
        members,
        source: UniformSource::Params(params.into_iter().cloned().collect()),
    }]
}

/// A host step's inputs on their way back: their copies were submitted with the work that
/// produced them, and the GPU may go on with later work while they are read.
pub(crate) struct HostInputs {
    reads: Vec<Input>,
    submission: wgpu::SubmissionIndex,
}

enum Input {
    Pending(PendingRead),
    /// Read already (a texture that cannot be copied to a buffer, read through a shader).
    Read(ImageF32),
}

/// Submits `before` (what the frame encoded up to the step, which its inputs come from) with
/// the copies of the step's inputs, and asks for them to be mapped, without waiting.
pub(crate) fn begin_host(
    gpu: &Gpu,
    step: &HostStep,
    textures: &IdVec<PhysicalId, Leased>,
    mut before: wgpu::CommandEncoder,
) -> Result<HostInputs, GpuError> {
    let mut reads: Vec<Option<Input>> = Vec::with_capacity(step.inputs.len());
    for (_, physical, format, name) in &step.inputs {
        let texture = &textures[*physical].texture;
        reads.push((!crate::shader_copy::needed(gpu, texture)).then(|| {
            let texel = format.bytes_per_texel() as u32;
            Input::Pending(PendingRead::encode(
                &gpu.device,
                &mut before,
                texture,
                texel,
                name,
            ))
        }));
    }
    let submission = gpu.queue.submit([before.finish()]);
    for (read, (_, physical, format, name)) in reads.iter_mut().zip(&step.inputs) {
        match read {
            Some(Input::Pending(pending)) => pending.map(),
            _ => {
                let texture = &textures[*physical].texture;
                *read = Some(Input::Read(read_texture(gpu, texture, *format, name)?));
            }
        }
    }
    let reads = reads.into_iter().flatten().collect();
    Ok(HostInputs { reads, submission })
}

/// Waits for the step's inputs (not for what was submitted after them), runs the kernel and
/// uploads its output, which the queue orders before any later submission.
pub(crate) fn finish_host(
    gpu: &Gpu,
    step: &HostStep,
    pending: HostInputs,
    textures: &IdVec<PhysicalId, Leased>,
    params: &ParamValues,
) -> Result<(), GpuError> {
    let mut images = Vec::with_capacity(step.inputs.len());
    for ((_, physical, format, _), input) in step.inputs.iter().zip(pending.reads) {
        images.push(match input {
            Input::Read(image) => image,
            Input::Pending(read) => {
                let bytes = read.bytes(&gpu.device, pending.submission.clone())?;
                decode_image(&textures[*physical].texture, *format, &bytes)
            }
        });
    }
    let inputs: Vec<HostImage> = step
        .inputs
        .iter()
        .zip(&images)
        .map(|((binding, ..), image)| HostImage {
            name: binding,
            image,
        })
        .collect();
    let settings: Vec<(String, bounce_graph::ParamValue)> = step
        .settings
        .iter()
        .filter_map(|(setting, param)| Some((setting.clone(), params.get(param)?.clone())))
        .collect();
    let target = &textures[step.output.0].texture;
    let (width, height) = (target.width(), target.height());
    let mut output = ImageF32 {
        width,
        height,
        data: vec![[0.0; 4]; (width * height) as usize],
    };
    step.kernel
        .run(&inputs, &settings, &mut output)
        .map_err(|reason| {
            GpuError::Host(HostError::Failed {
                kernel: step.kernel_name.clone(),
                reason: format!("pass `{}`: {reason}", step.name),
            })
        })?;
    upload(gpu, target, step.output.1, &output);
    Ok(())
}

fn upload(gpu: &Gpu, target: &wgpu::Texture, format: Format, image: &ImageF32) {
    let (bytes, texel): (Vec<u8>, u32) = match format {
        Format::Rgba16Float => (
            image
                .data
                .iter()
                .flatten()
                .flat_map(|c| half::f16::from_f32(*c).to_le_bytes())
                .collect(),
            8,
        ),
        _ => (bytemuck::cast_slice(&image.data).to_vec(), 16),
    };
    gpu.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: target,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(image.width * texel),
            rows_per_image: Some(image.height),
        },
        wgpu::Extent3d {
            width: image.width,
            height: image.height,
            depth_or_array_layers: 1,
        },
    );
}

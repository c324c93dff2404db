//! Whether a device's timestamp queries measure the passes they bracket.
//!
//! A timestamp is written when the driver's queue reaches it, which need not be around the
//! pass's work. On a software rasteriser (lavapipe, llvmpipe) the work runs on the CPU threads
//! that replay the commands and the timestamps are taken by the rasteriser's own queue: in this
//! project's frames on lavapipe most compute passes read a small fraction of their own wall
//! clock (docs/backends.md#timings). There the device is the CPU and a submission's work runs
//! alone, so a pass submitted alone and timed by the wall clock is the measurement, and its
//! timestamps are not trusted. On other devices a known amount of work of each kind of pass (a
//! chain of passes, each reading what the previous one wrote, as a frame's do) is timed twice,
//! by its timestamps and by the wall clock of its submission, and the timestamps are trusted
//! only where the two agree.

use crate::Gpu;
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};
use std::time::Instant;

/// The work is grown until its submission outlasts an empty one by this much: shorter, the
/// submission's own overhead would decide the comparison.
const JUDGE_MS: f64 = 4.0;
/// Nor is it grown past this: a device this slow is judged on what it did.
const LONGEST_MS: f64 = 400.0;
/// Timestamps are trusted when they read this share of the work's wall clock or more (and at
/// most its inverse): a timer that misses the work reads near zero, one that measures it near 1.
const AGREEMENT: f64 = 0.5;

/// What the check found for one kind of pass.
#[derive(Debug, Clone, PartialEq)]
pub struct TimerCheck {
    /// Whether this kind of pass's timestamps measure its work.
    pub trusted: bool,
    /// What was measured, in a line (printed where times are).
    pub finding: String,
}

/// The check for both kinds of pass of one device.
#[derive(Debug, Clone, PartialEq)]
pub struct PassTimers {
    pub compute: TimerCheck,
    /// Render passes, clears included.
    pub render: TimerCheck,
}

impl PassTimers {
    /// Whether every kind of pass can be timed by its timestamps.
    pub fn all_trusted(&self) -> bool {
        self.compute.trusted && self.render.trusted
    }

    fn software() -> PassTimers {
        let software = TimerCheck {
            trusted: false,
            finding: "a software rasteriser: its timestamps are taken by its own queue, not \
                      around each pass (docs/backends.md#timings)"
                .to_owned(),
        };
        PassTimers {
            compute: software.clone(),
            render: software,
        }
    }

    fn without_queries() -> PassTimers {
        let none = TimerCheck {
            trusted: false,
            finding: "this device has no timestamp queries".to_owned(),
        };
        PassTimers {
            compute: none.clone(),
            render: none,
        }
    }
}

impl Gpu {
    /// Whether the device is a software rasteriser on the CPU (lavapipe, llvmpipe).
    pub fn is_software(&self) -> bool {
        self.adapter.get_info().device_type == wgpu::DeviceType::Cpu
    }

    /// Whether this device's timestamps measure compute and render passes: checked once per
    /// adapter and process (a few milliseconds of known work), then remembered.
    pub fn pass_timers(&self) -> PassTimers {
        static CHECKED: OnceLock<Mutex<HashMap<String, PassTimers>>> = OnceLock::new();
        let key = self.description();
        let checked = CHECKED.get_or_init(Mutex::default);
        let mut checked = checked.lock().unwrap_or_else(|p| p.into_inner());
        checked
            .entry(key)
            .or_insert_with(|| {
                if !self.timestamps {
                    PassTimers::without_queries()
                } else if self.is_software() {
                    PassTimers::software()
                } else {
                    check_known_work(self)
                }
            })
            .clone()
    }
}

// Each pass reads the texture the previous one wrote, as a frame's passes do: a driver's timer
// may measure a lone pass and miss passes that wait on one another.
const SHADER: &str = r#"
struct Work { iterations: u32, pad0: u32, pad1: u32, pad2: u32 }
@group(0) @binding(0) var<uniform> work: Work;
@group(0) @binding(1) var src: texture_2d<f32>;
@group(0) @binding(2) var dst: texture_storage_2d<rgba8unorm, write>;

fn spin(seed: f32) -> f32 {
    var x = seed;
    for (var i = 0u; i < work.iterations; i++) {
        x = fract(x * 1.618034 + 0.2);
    }
    return x;
}

@compute @workgroup_size(8, 8)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let p = vec2<i32>(id.xy);
    let seed = textureLoad(src, p, 0).x + f32(id.x) * 1e-3;
    textureStore(dst, p, vec4<f32>(spin(seed), 0.0, 0.0, 1.0));
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * 2.0 - 1.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let seed = textureLoad(src, vec2<i32>(p.xy), 0).x + p.x * 1e-3;
    return vec4<f32>(spin(seed), 0.0, 0.0, 1.0);
}
"#;

/// The side of the two textures the passes read and write in turn (one invocation or fragment
/// per texel), and the passes of one submission.
const SIDE: u32 = 128;
const PASSES: u32 = 4;

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Compute,
    Render,
}

/// The pipelines and buffers of the known work.
struct Work {
    compute: wgpu::ComputePipeline,
    render: wgpu::RenderPipeline,
    /// By the texture read (0 or 1), which pass k reads as k % 2.
    compute_groups: [wgpu::BindGroup; 2],
    render_groups: [wgpu::BindGroup; 2],
    textures: [wgpu::TextureView; 2],
    uniform: wgpu::Buffer,
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
}

/// Times a known amount of work of each kind of pass by its timestamps and by the wall clock,
/// and says whether they agree (what [`Gpu::pass_timers`] does on a hardware device).
pub fn check_known_work(gpu: &Gpu) -> PassTimers {
    let outcome = gpu.scoped("checking the timestamp queries", || {
        let work = Work::new(gpu);
        let empty = empty_submission_ms(gpu);
        PassTimers {
            compute: judge(gpu, &work, Kind::Compute, empty),
            render: judge(gpu, &work, Kind::Render, empty),
        }
    });
    outcome.unwrap_or_else(|e| {
        let failed = TimerCheck {
            trusted: false,
            finding: format!("the timestamp check failed: {e}"),
        };
        PassTimers {
            compute: failed.clone(),
            render: failed,
        }
    })
}

/// The median wall clock of submitting nothing and waiting for it.
fn empty_submission_ms(gpu: &Gpu) -> f64 {
    let mut times: Vec<f64> = (0..5)
        .map(|_| {
            let encoder = gpu.device.create_command_encoder(&Default::default());
            let started = Instant::now();
            gpu.queue.submit([encoder.finish()]);
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            started.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// Grows the work of `kind` until it is long enough to judge, then compares each pass's
/// timestamps with its share of the wall clock (less an empty submission's): the passes do the
/// same work, so a timer that measures them reads each near a quarter of it.
fn judge(gpu: &Gpu, work: &Work, kind: Kind, empty_ms: f64) -> TimerCheck {
    let what = match kind {
        Kind::Compute => "compute passes",
        Kind::Render => "render passes",
    };
    let mut iterations = 16u32;
    // Drivers compile a pipeline at its first use (llvmpipe does): untimed, so that the
    // judged run is the work alone.
    if work.time(gpu, kind, iterations).is_none() {
        return TimerCheck {
            trusted: false,
            finding: format!("the timestamps of {what} could not be read back"),
        };
    }
    let mut attempts = 0;
    let (stamped, work_ms) = loop {
        let Some((stamped, wall)) = work.time(gpu, kind, iterations) else {
            return TimerCheck {
                trusted: false,
                finding: format!("the timestamps of {what} could not be read back"),
            };
        };
        attempts += 1;
        let work_ms = wall - empty_ms;
        if work_ms >= JUDGE_MS || wall >= LONGEST_MS || attempts == 10 {
            break (stamped, work_ms);
        }
        iterations = iterations.saturating_mul(4);
    };
    if work_ms < JUDGE_MS {
        // The device is fast enough that the longest work was too short to compare: its times
        // are small beside a frame's either way.
        return TimerCheck {
            trusted: true,
            finding: format!("{PASSES} {what} too short to compare ({work_ms:.2} ms wall clock)"),
        };
    }
    let share = work_ms / f64::from(PASSES);
    let ratios: Vec<f64> = stamped.iter().map(|ms| ms / share).collect();
    let trusted = ratios
        .iter()
        .all(|r| (AGREEMENT..=1.0 / AGREEMENT).contains(r));
    let read: Vec<String> = stamped.iter().map(|ms| format!("{ms:.2}")).collect();
    TimerCheck {
        trusted,
        finding: format!(
            "timestamps read [{}] ms of {PASSES} equal {what} that took {work_ms:.2} ms of wall \
             clock in all",
            read.join(", ")
        ),
    }
}

impl Work {
    fn new(gpu: &Gpu) -> Work {
        let device = &gpu.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("timer check"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("timer check work"),
            size: 16,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let textures = [0, 1].map(|_| texture(device));
        let compute = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("timer check"),
            layout: None,
            module: &module,
            entry_point: Some("cs_main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let render = render_pipeline(device, &module);
        let (cl, rl) = (
            compute.get_bind_group_layout(0),
            render.get_bind_group_layout(0),
        );
        let group = |layout: &wgpu::BindGroupLayout, read: usize, store: bool| {
            bind_group(device, layout, (&uniform, &textures), read, store)
        };
        let compute_groups = [0, 1].map(|read| group(&cl, read, true));
        let render_groups = [0, 1].map(|read| group(&rl, read, false));
        let queries = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("timer check"),
            ty: wgpu::QueryType::Timestamp,
            count: 2 * PASSES,
        });
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: u64::from(PASSES) * 16,
                usage,
                mapped_at_creation: false,
            })
        };
        let resolve = buffer(
            "timer check resolve",
            wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        );
        let readback = buffer(
            "timer check readback",
            wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        );
        Work {
            compute,
            render,
            compute_groups,
            render_groups,
            textures,
            uniform,
            queries,
            resolve,
            readback,
        }
    }

    /// Runs the passes of `kind` with `iterations` of work each, alone in a submission: the
    /// milliseconds each pass's timestamps read, and the wall clock from submission to
    /// completion.
    fn time(&self, gpu: &Gpu, kind: Kind, iterations: u32) -> Option<(Vec<f64>, f64)> {
        gpu.queue.write_buffer(
            &self.uniform,
            0,
            bytemuck::cast_slice(&[iterations, 0, 0, 0]),
        );
        // The upload goes first, so the timed submission holds the work alone.
        gpu.queue.submit([]);
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        for pass in 0..PASSES {
            self.encode(&mut encoder, kind, pass);
        }
        let size = u64::from(PASSES) * 16;
        encoder.resolve_query_set(&self.queries, 0..2 * PASSES, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, size);
        let started = Instant::now();
        gpu.queue.submit([encoder.finish()]);
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        let wall = started.elapsed().as_secs_f64() * 1e3;
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        gpu.device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
        let ticks: Vec<u64> = bytemuck::cast_slice(&slice.get_mapped_range().ok()?).to_vec();
        self.readback.unmap();
        let period = f64::from(gpu.queue.get_timestamp_period());
        let stamped = ticks
            .chunks_exact(2)
            .map(|q| q[1].saturating_sub(q[0]) as f64 * period * 1e-6)
            .collect();
        Some((stamped, wall))
    }

    /// Pass `k` of the work: reads texture `k % 2`, writes the other, timestamps at 2k, 2k + 1.
    fn encode(&self, encoder: &mut wgpu::CommandEncoder, kind: Kind, k: u32) {
        let read = (k % 2) as usize;
        let (begin, end) = (Some(2 * k), Some(2 * k + 1));
        match kind {
            Kind::Compute => {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("timer check"),
                    timestamp_writes: Some(wgpu::ComputePassTimestampWrites {
                        query_set: &self.queries,
                        beginning_of_pass_write_index: begin,
                        end_of_pass_write_index: end,
                    }),
                });
                pass.set_pipeline(&self.compute);
                pass.set_bind_group(0, &self.compute_groups[read], &[]);
                pass.dispatch_workgroups(SIDE / 8, SIDE / 8, 1);
            }
            Kind::Render => {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some("timer check"),
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &self.textures[1 - read],
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: Some(wgpu::RenderPassTimestampWrites {
                        query_set: &self.queries,
                        beginning_of_pass_write_index: begin,
                        end_of_pass_write_index: end,
                    }),
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_pipeline(&self.render);
                pass.set_bind_group(0, &self.render_groups[read], &[]);
                pass.draw(0..3, 0..1);
            }
        }
    }
}

/// The work's bindings: the uniform, texture `read`, and (for the compute pass, `store`) the
/// other texture to write.
fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    (uniform, textures): (&wgpu::Buffer, &[wgpu::TextureView; 2]),
    read: usize,
    store: bool,
) -> wgpu::BindGroup {
    let mut entries = vec![
        wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        },
        wgpu::BindGroupEntry {
            binding: 1,
            resource: wgpu::BindingResource::TextureView(&textures[read]),
        },
    ];
    if store {
        entries.push(wgpu::BindGroupEntry {
            binding: 2,
            resource: wgpu::BindingResource::TextureView(&textures[1 - read]),
        });
    }
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("timer check"),
        layout,
        entries: &entries,
    })
}

fn texture(device: &wgpu::Device) -> wgpu::TextureView {
    device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("timer check texture"),
            size: wgpu::Extent3d {
                width: SIDE,
                height: SIDE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::STORAGE_BINDING
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

fn render_pipeline(device: &wgpu::Device, module: &wgpu::ShaderModule) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("timer check"),
        layout: None,
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: wgpu::TextureFormat::Rgba8Unorm,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

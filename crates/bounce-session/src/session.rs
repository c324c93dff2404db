//! A pipeline, a scene and a device, ready to render frames.

use anyhow::{Context, Result, bail};
use bounce_gpu::{
    CameraInput, FrameInputs, FrameReport, Gpu, GpuCache, GpuOptions, LightInput, Renderer,
};
use bounce_graph::{CompileOptions, Graph, LightKind, ParamValues, Plan, SceneLight};
use bounce_scene::{Light, Scene};
use bounce_shader::PipelineShaders;
use std::path::Path;
use std::sync::Arc;

pub struct Session {
    pub gpu: Gpu,
    pub graph: Arc<Graph>,
    pub shaders: PipelineShaders,
    pub scene: Scene,
    /// GPU objects kept across plans: every renderer this session builds takes from it.
    pub cache: GpuCache,
}

/// What to render: a view of the pipeline at a size, with parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameRequest {
    pub view: Option<String>,
    pub size: (u32, u32),
    pub params: ParamValues,
    /// Keep every texture readable after the frame (tests that inspect all resources).
    pub keep_all: bool,
}

impl Session {
    /// Opens the device, then loads the pipeline and validates its shaders with the device's
    /// own capabilities.
    pub fn new(pipeline: &Path, scene: Scene, gpu: &GpuOptions) -> Result<Session> {
        let gpu = Gpu::new(gpu).context("opening the GPU")?;
        Session::with_gpu(gpu, pipeline, scene)
    }

    /// Like [`Session::new`] on a device the caller opened (the viewer's, compatible with its
    /// window).
    pub fn with_gpu(gpu: Gpu, pipeline: &Path, scene: Scene) -> Result<Session> {
        let (graph, shaders) = load_pipeline(pipeline, &gpu, &scene_lights(&scene))?;
        Ok(Session {
            gpu,
            graph: Arc::new(graph),
            shaders,
            scene,
            cache: GpuCache::new(),
        })
    }

    pub fn default_params(&self) -> ParamValues {
        ParamValues::defaults(&self.graph.loaded.pipeline.parameters)
    }

    pub fn compile(&self, request: &FrameRequest) -> Result<Plan> {
        let mut options = CompileOptions::new(&self.graph, request.size);
        options.view = request.view.clone();
        options.params = request.params.clone();
        options.features = self
            .scene
            .features()
            .into_iter()
            .map(str::to_owned)
            .collect();
        options.keep_all = request.keep_all;
        // Renderers skip steps whose dependencies did not change, so persistent textures must
        // not be pooled.
        options.change_driven = true;
        Ok(bounce_graph::compile(&self.graph, &options)?)
    }

    /// The camera, light and bounds of this frame, from the scene.
    pub fn frame_inputs(&self, request: &FrameRequest) -> Result<FrameInputs> {
        self.frame_inputs_with_camera(request, &self.scene.camera)
    }

    /// [`Session::frame_inputs`] seen by another camera (an orbit, a scripted move).
    pub fn frame_inputs_with_camera(
        &self,
        request: &FrameRequest,
        camera: &bounce_scene::Camera,
    ) -> Result<FrameInputs> {
        let bounds = self.scene.bounds;
        let aspect = request.size.0 as f32 / request.size.1.max(1) as f32;
        camera.validate()?;
        let lights = match &bounds {
            // An empty scene has nothing to fit a light to, and nothing to light.
            None => Vec::new(),
            Some(b) => self
                .scene
                .lights
                .iter()
                .map(|light| light_input(light, b))
                .collect::<Result<Vec<_>>>()?,
        };
        let (bounds_min, bounds_max) =
            bounds.map_or((glam::Vec3::ZERO, glam::Vec3::ONE), |b| (b.min, b.max));
        Ok(FrameInputs {
            camera: CameraInput {
                view: camera.view(),
                projection: camera.projection(aspect, bounds.as_ref()),
                position: camera.position,
            },
            lights,
            bounds_min,
            bounds_max,
            params: request.params.clone(),
            last: false,
        })
    }

    /// Compiles, builds the GPU objects (taking what it can from the session's cache) and
    /// renders one frame.
    pub fn render(&self, request: &FrameRequest) -> Result<(Renderer, FrameReport)> {
        let renderer = self.renderer(request)?;
        let inputs = self.frame_inputs(request)?;
        let report = renderer.render(&self.gpu, &inputs)?;
        Ok((renderer, report))
    }

    /// Compiles and builds the GPU objects for `request`, from the session's cache.
    pub fn renderer(&self, request: &FrameRequest) -> Result<Renderer> {
        if request.size.0 == 0 || request.size.1 == 0 {
            bail!("the output size must be at least 1x1");
        }
        let plan = self.compile(request)?;
        Ok(Renderer::with_cache(
            &self.gpu,
            &self.cache,
            self.graph.clone(),
            &self.shaders,
            plan,
            &bounce_gpu::SceneGeometry::of_scene(&self.scene),
        )?)
    }
}

/// What the compiler instantiates the pipeline's templates for: the scene's lights, in order.
pub fn scene_lights(scene: &Scene) -> Vec<SceneLight> {
    scene
        .light_instances()
        .into_iter()
        .map(|l| {
            let parts: &[&str] = if l.indirect { &["indirect"] } else { &[] };
            SceneLight::new(&l.name, l.kind, parts)
        })
        .collect()
}

/// Parses and resolves a pipeline for a scene with `lights` and validates its shaders with
/// `gpu`'s capabilities: every error, one per line, each with its `file:line:col`.
pub fn load_pipeline(
    pipeline: &Path,
    gpu: &Gpu,
    lights: &[SceneLight],
) -> Result<(Graph, PipelineShaders)> {
    let graph = bounce_graph::load_graph(pipeline, lights).map_err(|e| anyhow::anyhow!("{e}"))?;
    let shaders = bounce_shader::load_pipeline_shaders(&graph, gpu.naga_capabilities()).map_err(
        |errors| {
            anyhow::anyhow!(
                "{}",
                errors
                    .iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join("\n")
            )
        },
    )?;
    Ok((graph, shaders))
}

/// A light's block values for this scene's bounds.
fn light_input(light: &Light, bounds: &bounce_scene::Bounds) -> Result<LightInput> {
    Ok(match light {
        Light::Directional(light) => {
            let view = light.fit(bounds)?;
            LightInput::directional(
                view.view_projection,
                view.direction_to_light,
                light.irradiance,
                view.extent,
                (view.depth_range.y - view.depth_range.x).abs(),
            )
        }
        Light::Spot(spot) => {
            let view = spot.view(bounds)?;
            LightInput {
                kind: LightKind::Spot,
                view_proj: view.view_projection,
                faces: [view.view_projection; 6],
                direction_to_light: -view.direction,
                position: view.position,
                radiometry: spot.intensity,
                extent: glam::Vec2::splat(2.0 * view.tan_half),
                depth_range: view.far - view.near,
                near_far: glam::Vec2::new(view.near, view.far),
                cone: glam::Vec2::new(spot.cos_outer(), spot.cos_inner()),
            }
        }
        Light::Point(point) => {
            let cube = point.cube(bounds)?;
            LightInput {
                kind: LightKind::Point,
                view_proj: cube.faces[0],
                faces: cube.faces,
                direction_to_light: glam::Vec3::ZERO,
                position: cube.position,
                radiometry: point.intensity,
                // Each face spans 90 degrees: tan(45) = 1 either side of its axis.
                extent: glam::Vec2::splat(2.0),
                depth_range: cube.far - cube.near,
                near_far: glam::Vec2::new(cube.near, cube.far),
                cone: glam::Vec2::new(-1.0, -1.0),
            }
        }
    })
}

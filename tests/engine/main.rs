//! The integration tests of the `bounce` binary and the shipped pipelines, in one test binary.
//!
//! One binary links wgpu once instead of once per file, which is most of a clean test build. It has
//! its own harness (libtest-mimic) so that a GPU test on a machine without an adapter (or a viewer
//! test without a display) is reported as *ignored*, with the reason, instead of passing; with
//! `BOUNCE_REQUIRE_GPU=1` (CI) it fails with that reason. Each module lists its tests at its end
//! with `tests!`; a test function left out of that list is dead code, which clippy's `-D warnings`
//! refuses, so none is forgotten. docs/tests.md is the catalogue.
//!
//! Filter as with the standard harness: `cargo test --test engine -- golden::` runs one module.

/// Declares a module's tests: `tests!(Gpu: [a, b], Cpu: [c]);`. `Gpu` and `Core` tests need an
/// adapter, `Viewer` ones an adapter and an X display; `Core` ones also run on the OpenGL backend
/// in CI (see `harness::Kind`).
macro_rules! tests {
    ($($kind:ident: [$($name:ident),* $(,)?]),* $(,)?) => {
        pub fn trials() -> Vec<crate::harness::Test> {
            vec![$($(crate::harness::Test {
                module: module_path!(),
                name: stringify!($name),
                kind: crate::harness::Kind::$kind,
                run: $name,
            },)*)*]
        }
    };
}

mod harness;

mod common;
mod hard_common;

mod antialias;
mod backends;
mod bounces;
mod change_driven;
mod cli;
mod effects;
mod effects_oracle;
mod effects_running;
mod frame_facts;
mod gltf;
mod golden;
mod gpu_cache;
mod gpu_closed_form;
mod gpu_rsm;
mod gpu_samplers;
mod hard_cli;
mod hard_energy;
mod hard_fuzz;
mod hard_mesh;
mod hard_params;
mod hard_scene;
mod host_pass;
mod interpolation;
mod light_gradients;
mod lights;
mod motion;
mod objects;
mod occlusion;
mod receiver_sampling;
mod render_errors;
mod render_outputs;
mod shadow_size;
mod shipped_scenes;
mod staging;
mod sweep;
mod temporal;
mod timing;
mod viewer;
mod whole_gather;

fn main() -> std::process::ExitCode {
    let modules = [
        antialias::trials(),
        backends::trials(),
        gpu_cache::trials(),
        bounces::trials(),
        change_driven::trials(),
        cli::trials(),
        effects::trials(),
        effects_oracle::trials(),
        effects_running::trials(),
        frame_facts::trials(),
        gltf::trials(),
        golden::trials(),
        gpu_closed_form::trials(),
        gpu_rsm::trials(),
        gpu_samplers::trials(),
        hard_cli::trials(),
        hard_energy::trials(),
        hard_fuzz::pipeline::trials(),
        hard_fuzz::scene::trials(),
        hard_fuzz::obj::trials(),
        hard_mesh::trials(),
        hard_params::trials(),
        hard_scene::trials(),
        host_pass::trials(),
        interpolation::trials(),
        lights::frames::trials(),
        lights::seams::trials(),
        lights::spot_plane::trials(),
        lights::maps::trials(),
        motion::trials(),
        light_gradients::trials(),
        objects::trials(),
        occlusion::trials(),
        receiver_sampling::trials(),
        render_errors::trials(),
        render_outputs::trials(),
        shadow_size::trials(),
        shipped_scenes::trials(),
        staging::trials(),
        sweep::trials(),
        temporal::history::trials(),
        temporal::filter::trials(),
        temporal::energy::trials(),
        temporal::edges::trials(),
        timing::trials(),
        viewer::effects::trials(),
        viewer::frames::trials(),
        viewer::objects::trials(),
        viewer::lights::trials(),
        viewer::reload::trials(),
        whole_gather::trials(),
    ];
    harness::run(modules.into_iter().flatten().collect())
}

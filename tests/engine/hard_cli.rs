//! Every error path of `bounce render`, through the binary: a missing file, an unreadable one (a
//! folder where a file is expected), a wrong extension, bad `--set` syntax, an unknown parameter,
//! a value out of its declared range or of the wrong type, bad vectors and sizes, non-finite
//! positions, and textures beyond what the device can hold. Each must exit with status 1 (not
//! clap's 2, not a panic's 101), name the culprit on stderr, never print "panicked", and write
//! nothing. The `--set` and file errors come before the device is opened, so they hold on a
//! machine without a GPU; the few checks that need one are GPU tests, which the harness ignores,
//! with its reason, where there is no adapter.

use crate::common::run::{self, assert_ran, assert_refused_writing_nothing};
use crate::common::scratch;
use std::path::Path;
use std::process::Output;

/// `bounce render` with `args`, at 32x24 into `dir/out.png` unless `args` say otherwise.
fn render(dir: &Path, args: &[&str]) -> Output {
    run::render(&dir.join("out.png"), args)
}

/// Status 1, every `culprit` on stderr, no panic, no output file.
fn assert_refused(dir: &Path, o: &Output, what: &str, culprits: &[&str]) {
    assert_refused_writing_nothing(o, &dir.join("out.png"), what, culprits);
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn render_missing_files() {
    let dir = scratch("missing");
    let scene = dir.join("nope.ron");
    let o = render(&dir, &["--scene", path(&scene)]);
    assert_refused(&dir, &o, "missing scene", &["nope.ron", "cannot read"]);
    let obj = dir.join("nope.obj");
    let o = render(&dir, &["--scene", path(&obj)]);
    assert_refused(&dir, &o, "missing obj", &["nope.obj", "cannot read"]);
    let pipeline = dir.join("nope_pipeline.ron");
    let o = render(&dir, &["--pipeline", path(&pipeline)]);
    assert_refused(
        &dir,
        &o,
        "missing pipeline",
        &["nope_pipeline.ron", "cannot read"],
    );
    // A scene file whose mesh is missing names the mesh.
    let ron = dir.join("scene.ron");
    std::fs::write(&ron, "Scene(mesh: \"gone.obj\")").expect("write");
    let o = render(&dir, &["--scene", path(&ron)]);
    assert_refused(&dir, &o, "missing mesh", &["gone.obj", "cannot read"]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_unreadable_files_folders_passed_as_files() {
    let dir = scratch("unreadable");
    for name in ["folder.ron", "folder.obj"] {
        std::fs::create_dir_all(dir.join(name)).expect("a folder");
        let o = render(&dir, &["--scene", path(&dir.join(name))]);
        assert_refused(&dir, &o, name, &[name, "cannot read"]);
    }
    let o = render(&dir, &["--pipeline", path(&dir.join("folder.ron"))]);
    assert_refused(&dir, &o, "pipeline folder", &["folder.ron", "cannot read"]);
    // Not UTF-8 text.
    let binary = dir.join("binary.obj");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x80]).expect("write");
    let o = render(&dir, &["--scene", path(&binary)]);
    assert_refused(&dir, &o, "binary obj", &["binary.obj"]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_wrong_extensions() {
    let dir = scratch("extension");
    for name in ["scene.txt", "scene"] {
        let file = dir.join(name);
        std::fs::write(&file, "Scene(mesh: \"m.obj\")").expect("write");
        let o = render(&dir, &["--scene", path(&file)]);
        assert_refused(&dir, &o, name, &[name, "unsupported scene file"]);
    }
    let file = dir.join("pipeline.txt");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("pipelines/rsm.ron"),
        &file,
    )
    .expect("copy");
    let o = render(&dir, &["--pipeline", path(&file)]);
    assert_refused(&dir, &o, "pipeline.txt", &["pipeline.txt", ".ron"]);
    let jpg = dir.join("frame.jpg");
    let o = render(&dir, &["--out", path(&jpg)]);
    assert_refused(&dir, &o, "frame.jpg", &["frame.jpg", ".png", ".exr"]);
    assert!(!jpg.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_bad_set_syntax() {
    let dir = scratch("set_syntax");
    for arg in ["rsm.size", "=3", "", " =1"] {
        let o = render(&dir, &["--set", arg]);
        assert_refused(&dir, &o, arg, &[&format!("--set {arg}"), "name=value"]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_unknown_parameter() {
    let dir = scratch("unknown");
    let o = render(&dir, &["--set", "rsm.bogus=1"]);
    assert_refused(&dir, &o, "unknown", &["rsm.bogus", "rsm.vpl_count"]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_value_out_of_range() {
    let dir = scratch("range");
    for (arg, name, range) in [
        ("rsm.vpl_count=0", "rsm.vpl_count", "1"),
        ("rsm.vpl_count=1025", "rsm.vpl_count", "1024"),
        ("rsm.strength=21", "rsm.strength", "20"),
        ("rsm.radius=-1", "rsm.radius", "1024"),
        ("rsm.size=0", "rsm.size", "16384"),
        ("rsm.size=16385", "rsm.size", "16384"),
    ] {
        let o = render(&dir, &["--set", arg]);
        assert_refused(&dir, &o, arg, &[name, range, "range"]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_value_of_the_wrong_type() {
    let dir = scratch("type");
    for (arg, name) in [
        ("rsm.vpl_count=many", "rsm.vpl_count"),
        ("rsm.vpl_count=1.5", "rsm.vpl_count"),
        ("rsm.enabled=maybe", "rsm.enabled"),
        ("rsm.sampler=bogus", "paper"),
        ("rsm.radius=nan", "rsm.radius"),
        ("rsm.radius=inf", "rsm.radius"),
    ] {
        let o = render(&dir, &["--set", arg]);
        assert_refused(&dir, &o, arg, &[name]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_bad_vectors_and_sizes() {
    let dir = scratch("vectors");
    for (args, culprit) in [
        (&["--camera-pos", "1,2"][..], "--camera-pos"),
        (&["--camera-target", "1,2,nan"][..], "--camera-target"),
        (
            &["--camera-pos", "278,273,0", "--camera-target", "278,273,0"][..],
            "--camera-pos, --camera-target: invalid camera",
        ),
        (&["--light-dir", "0,0,0"][..], "--light-dir 0,0,0"),
        (
            &["--light-irradiance", "-1,1,1"][..],
            "--light-irradiance -1,1,1",
        ),
        (&["--fov", "180"][..], "--fov"),
        (&["--size", "10"][..], "--size 10"),
        (&["--size", "axb"][..], "--size axb"),
        (&["--frames", "0"][..], "--frames"),
    ] {
        let o = render(&dir, args);
        assert_refused(&dir, &o, &args.join(" "), &[culprit]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_inf_position_in_a_scene_files_mesh() {
    let dir = scratch("inf");
    std::fs::write(
        dir.join("inf.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -inf 1\nf 1 2 3\nf 1 2 4\n",
    )
    .expect("write");
    let ron = dir.join("inf.ron");
    std::fs::write(&ron, "Scene(mesh: \"inf.obj\")").expect("write");
    let o = render(&dir, &["--scene", path(&ron)]);
    assert_refused(&dir, &o, "inf", &["inf.obj", "vertex 4", "non-finite"]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_empty_mesh_renders_background() {
    let dir = scratch("empty");
    let obj = dir.join("empty.obj");
    std::fs::write(&obj, "# no faces\nv 0 0 0\nv 1 0 0\n").expect("write");
    assert_ran(&render(&dir, &["--scene", path(&obj)]), "an empty mesh");
    let image = image::open(dir.join("out.png")).expect("a PNG").into_rgb8();
    assert_eq!(image.dimensions(), (32, 24));
    assert!(
        image.pixels().all(|p| p.0 == [0, 0, 0]),
        "not the background"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `rsm.size=16384` is in the declared range and at lavapipe's texture limit, but its 16384^2
/// 32-bit position map alone is 4 GiB: the device refuses the allocation, which must come out as
/// an error naming the texture, its size and the memory, not as an abort. (A device that can
/// hold it renders it.)
fn render_rsm_size_16384() {
    let dir = scratch("rsm_16384");
    let o = render(&dir, &["--set", "rsm.size=16384"]);
    if o.status.code() == Some(0) {
        assert!(
            dir.join("out.png").is_file(),
            "a success writes its picture"
        );
        eprintln!("this device holds a 16384^2 RSM");
        return;
    }
    assert_refused(&dir, &o, "rsm.size=16384", &["rsm.", "16384x16384"]);
    let err = run::stderr(&o);
    assert!(
        err.contains("out of GPU memory") || err.contains("beyond this device's limit"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn render_size_beyond_the_device_limit() {
    let dir = scratch("size_limit");
    let o = render(&dir, &["--size", "1000000x2"]);
    assert_refused(&dir, &o, "--size 1000000x2", &["1000000x2", "limit"]);
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(
    Cpu: [
        render_missing_files,
        render_unreadable_files_folders_passed_as_files,
        render_wrong_extensions,
        render_bad_set_syntax,
        render_unknown_parameter,
        render_value_out_of_range,
        render_value_of_the_wrong_type,
        render_bad_vectors_and_sizes,
        render_inf_position_in_a_scene_files_mesh,
    ],
    Gpu: [
        render_empty_mesh_renders_background,
        render_rsm_size_16384,
        render_size_beyond_the_device_limit,
    ],
);

//! Golden images of the default scene (final, direct, indirect), compared with a relative
//! tolerance. Regenerate after an intended change with `BOUNCE_UPDATE_GOLDEN=1 cargo test --test engine -- golden::`
//! and look at the new images before committing them.

use crate::common::{image4, read, repo, request, session};
use bounce_reference::{Image4, mean_rgb, relative_rmse};

const SIZE: (u32, u32) = (160, 120);

fn load_golden(name: &str) -> Option<Image4> {
    let path = repo(format!("tests/golden/{name}.exr"));
    let image = image::open(&path).ok()?.into_rgba32f();
    let (width, height) = image.dimensions();
    let data = image.pixels().map(|p| p.0).collect();
    Some(Image4 {
        width,
        height,
        data,
    })
}

fn save_golden(name: &str, image: &Image4) {
    let floats: Vec<f32> = image.data.iter().flatten().copied().collect();
    let buffer = image::Rgba32FImage::from_raw(image.width, image.height, floats)
        .expect("image size matches its data");
    let path = repo(format!("tests/golden/{name}.exr"));
    std::fs::create_dir_all(path.parent().expect("golden folder")).expect("create tests/golden");
    image::DynamicImage::ImageRgba32F(buffer)
        .save(&path)
        .expect("write the golden image");
}

fn default_scene_matches_its_golden_images() {
    let s = session("pipelines/rsm.ron", "assets/scenes/cornell_box.ron");
    let (renderer, _) = s.render(&request(&s, SIZE, &[])).expect("frame renders");
    let update = std::env::var("BOUNCE_UPDATE_GOLDEN").is_ok_and(|v| v == "1");
    for name in ["hdr", "direct", "indirect"] {
        let image = image4(read(&s, &renderer, name));
        let everything = vec![true; image.data.len()];
        // Not blank: a golden of a black frame would pass against a black frame.
        let mean = mean_rgb(&image, &everything).expect("non-empty image");
        assert!(
            mean.iter().all(|c| *c > 1e-4),
            "`{name}` is (nearly) black: {mean:?}"
        );
        if update {
            save_golden(name, &image);
            continue;
        }
        let golden = load_golden(name).unwrap_or_else(|| {
            panic!("tests/golden/{name}.exr is missing: run with BOUNCE_UPDATE_GOLDEN=1")
        });
        let error = relative_rmse(&image, &golden, &everything).expect("same size as the golden");
        // Same shaders on the same device give the same image up to float reordering; 1% leaves
        // room for another driver's transcendental functions, not for a changed estimator.
        assert!(
            error < 0.01,
            "`{name}` differs from its golden image: relative RMSE {error:.4}"
        );
    }
}

/// Renders `scene` at 160x120 with the defaults and compares `hdr`, `direct` and `indirect` with
/// `tests/golden/{prefix}_{name}.exr` (written instead with `BOUNCE_UPDATE_GOLDEN=1`).
fn matches_golden(scene: &str, prefix: &str) {
    let s = session("pipelines/rsm.ron", scene);
    let (renderer, _) = s.render(&request(&s, SIZE, &[])).expect("frame renders");
    let update = std::env::var("BOUNCE_UPDATE_GOLDEN").is_ok_and(|v| v == "1");
    for name in ["hdr", "direct", "indirect"] {
        let file = format!("{prefix}_{name}");
        let image = image4(read(&s, &renderer, name));
        let everything = vec![true; image.data.len()];
        // Not blank: a golden of a black frame would pass against a black frame.
        let mean = mean_rgb(&image, &everything).expect("non-empty image");
        assert!(
            mean.iter().all(|c| *c > 1e-4),
            "{scene}: `{name}` is (nearly) black: {mean:?}"
        );
        if update {
            save_golden(&file, &image);
            continue;
        }
        let golden = load_golden(&file).unwrap_or_else(|| {
            panic!("tests/golden/{file}.exr is missing: run with BOUNCE_UPDATE_GOLDEN=1")
        });
        let error = relative_rmse(&image, &golden, &everything).expect("same size as the golden");
        // As for the default scene: float reordering and another driver's transcendentals.
        assert!(
            error < 0.01,
            "{scene}: `{name}` differs from its golden image: relative RMSE {error:.4}"
        );
    }
}

/// The Cornell box lit by one spot light (assets/scenes/cornell_box_spot.ron).
fn spot_lit_box_matches_its_golden_images() {
    matches_golden("assets/scenes/cornell_box_spot.ron", "spot");
}

/// The Cornell box lit by one point light (assets/scenes/cornell_box_point.ron).
fn point_lit_box_matches_its_golden_images() {
    matches_golden("assets/scenes/cornell_box_point.ron", "point");
}

tests!(Core: [
    default_scene_matches_its_golden_images,
    spot_lit_box_matches_its_golden_images,
    point_lit_box_matches_its_golden_images,
]);

//! Parameters at their limits and lights at extreme irradiance, on the GPU (lavapipe in CI).
//!
//! Every frame: no NaN/Inf in any resource, direct within `rho/pi E_L cos`, indirect within the
//! clamp's bound (see `hard_common`), and the GPU gather equal to the CPU reference on the same
//! textures. Where a parameter has an exact consequence (radius 0 gathers nothing, strength is a
//! factor, a radius covering the map is the whole-RSM sum, irradiance scales every image) that
//! consequence is asserted to f32 precision.

use crate::common::copy_dir;
use crate::hard_common::*;
use bounce_reference::{GatherParams, Sampler, max_relative_error};
use bounce_scene::glam::Vec3;

const SIZE: (u32, u32) = (64, 48);

fn checked(s: &bounce::session::Session, case: &str, sets: &[&str]) -> Frame {
    let frame = render(s, case, SIZE, sets);
    frame.assert_finite();
    frame.assert_direct_bounded();
    frame.assert_indirect_bounded();
    frame.assert_matches_reference(&frame.gather_params());
    frame
}

fn max_value(frame: &Frame, name: &str) -> f32 {
    frame
        .image(name)
        .data
        .iter()
        .flat_map(|p| p[..3].iter().copied())
        .fold(0.0, f32::max)
}

/// Largest relative difference between `a` and `scale * b` over the geometry, counting only
/// pixels where `scale * b` is above `floor` times its peak.
fn scaled_error(a: &Frame, b: &Frame, name: &str, scale: [f32; 3], floor: f64) -> f64 {
    let mut expected = b.image4(name);
    for p in &mut expected.data {
        for c in 0..3 {
            p[c] *= scale[c];
        }
    }
    let peak = expected
        .data
        .iter()
        .flat_map(|p| p[..3].iter().copied())
        .fold(0.0f32, f32::max);
    let mask: Vec<bool> = (0..a.pixels()).map(|i| a.is_geometry(i)).collect();
    max_relative_error(&a.image4(name), &expected, &mask, floor * f64::from(peak))
        .expect("same sizes")
}

fn vpl_count_1_and_1024() {
    let s = session(cornell());
    for sampler in ["paper", "unbiased"] {
        for count in [1, 1024] {
            let case = format!("vpl_count_{count}_{sampler}");
            let frame = checked(
                &s,
                &case,
                &[
                    &format!("rsm.sampler={sampler}"),
                    &format!("rsm.vpl_count={count}"),
                    "rsm.size=64",
                ],
            );
            assert!(frame.mean("indirect") > 0.0, "{case}: no indirect light");
        }
    }
}

fn radius_0_gathers_nothing() {
    let s = session(cornell());
    for sampler in ["paper", "unbiased", "full"] {
        let case = format!("radius_0_{sampler}");
        let frame = checked(
            &s,
            &case,
            &[&format!("rsm.sampler={sampler}"), "rsm.radius=0"],
        );
        // A disk of radius 0 has no area: the weights (3 pi r^2 / N, 2 pi r^2) are 0, and no texel
        // centre lies within distance 0 of a receiver's RSM coordinate (measure zero).
        assert_eq!(max_value(&frame, "indirect"), 0.0, "{case}");
        assert_eq!(
            frame.image("hdr").data,
            frame.image("direct").data,
            "{case}"
        );
        assert!(frame.mean("direct") > 0.0);
    }
}

fn radius_larger_than_the_rsm() {
    let s = session(cornell());
    // 1024 texels around every receiver of a 32^2 map: the full sampler visits every texel, so
    // it is the whole-RSM sum (the reference's `whole`, which ignores the radius).
    let sets = ["rsm.sampler=full", "rsm.radius=1024", "rsm.size=32"];
    let frame = checked(&s, "radius_1024_full", &sets);
    let whole = GatherParams {
        sampler: Sampler::Whole,
        ..frame.gather_params()
    };
    frame.assert_matches_reference(&whole);
    assert!(frame.mean("indirect") > 0.0);
    // The stochastic samplers throw most samples off the map, which contribute 0.
    for sampler in ["paper", "unbiased"] {
        let case = format!("radius_1024_{sampler}");
        checked(
            &s,
            &case,
            &[
                &format!("rsm.sampler={sampler}"),
                "rsm.radius=1024",
                "rsm.size=32",
            ],
        );
    }
}

fn rsm_size_1() {
    let s = session(cornell());
    for sampler in ["paper", "unbiased", "full"] {
        let case = format!("rsm_size_1_{sampler}");
        let frame = checked(
            &s,
            &case,
            &[&format!("rsm.sampler={sampler}"), "rsm.size=1"],
        );
        assert_eq!(frame.rsm_size(), (1, 1));
        // One texel for the whole light: A_t is the whole rectangle, the clamp distance its size.
        assert!(frame.texel_area() > 1e5, "{}", frame.texel_area());
    }
}

/// One texel more than the device's largest texture side: a clear error naming the light's maps
/// and the limit, from a pipeline whose range allows it (the shipped one stops at 16384).
fn rsm_size_beyond_the_device_limit() {
    // A copy of the pipelines (the seed's includes its parts) and the shaders they name, with
    // the maps' sizes allowed up to 2^20.
    let dir = scratch("rsm_size_beyond_the_device_limit");
    copy_dir(&repo("pipelines"), &dir.join("pipelines"));
    copy_dir(&repo("shaders"), &dir.join("shaders"));
    let mut widened = 0;
    for folder in ["pipelines", "pipelines/parts"] {
        for entry in std::fs::read_dir(dir.join(folder)).expect("the copied pipelines") {
            let path = entry.expect("a folder entry").path();
            if path.extension().is_some_and(|e| e == "ron") {
                let text = std::fs::read_to_string(&path).expect("a pipeline file");
                let wide = text.replace("range: (1, 16384)", "range: (1, 1048576)");
                if wide != text {
                    widened += 1;
                    std::fs::write(&path, wide).expect("write the widened file");
                }
            }
        }
    }
    assert!(
        widened > 0,
        "no `range: (1, 16384)` in the shipped pipelines"
    );
    let s = session_of(dir.join(PIPELINE), cornell());
    let limit = s.gpu.max_texture_side();
    let beyond = format!("rsm.size={}", limit + 1);
    let req = request(&s, SIZE, &[&beyond]);
    let error = s.render(&req).err().expect("beyond the device limit");
    let gpu = error
        .downcast_ref::<bounce_gpu::GpuError>()
        .unwrap_or_else(|| panic!("not a GPU error: {error:#}"));
    let message = gpu.to_string();
    assert!(
        matches!(gpu, bounce_gpu::GpuError::TooLarge { width, .. } if *width == limit + 1),
        "{message}"
    );
    assert!(
        message.contains("rsm.") || message.contains("shadow.sun.depth"),
        "{message}"
    );
    assert!(message.contains(&limit.to_string()), "{message}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn strength_20_is_20_times_strength_1() {
    let s = session(cornell());
    let sets = ["rsm.sampler=full", "rsm.size=64", "rsm.radius=16"];
    let one = checked(&s, "strength_1", &sets);
    let mut strong_sets = sets.to_vec();
    strong_sets.push("rsm.strength=20");
    let twenty = checked(&s, "strength_20", &strong_sets);
    // The same f32 sum, times 20 before the final product: equal to a few ulps.
    let error = scaled_error(&twenty, &one, "indirect", [20.0; 3], 1e-6);
    assert!(
        error < 1e-5,
        "indirect at strength 20 vs 20 x strength 1: {error:e}"
    );
    assert_eq!(twenty.image("direct").data, one.image("direct").data);
    assert!(max_value(&twenty, "indirect") > max_value(&twenty, "direct") * 0.5);
}

fn clamp_k_0_and_16() {
    let s = session(cornell());
    // k = 0 turns the clamp off: 1/d^2 is unbounded near the walls' edges but stays finite.
    for k in ["0", "16"] {
        let case = format!("clamp_k_{k}");
        let frame = checked(
            &s,
            &case,
            &[
                "rsm.sampler=full",
                "rsm.size=64",
                "rsm.radius=16",
                &format!("rsm.clamp_k={k}"),
            ],
        );
        assert!(frame.mean("indirect") > 0.0, "{case}");
    }
}

/// Irradiance 1e5 and 1e-5 with the 16-bit flux texture: the RSM stores only the reflectance `rho`,
/// so the flux texture is the same texel for texel, and every lighting image (32-bit float) scales
/// by E_L exactly: no Inf at 1e5 (f16 would overflow above 65504), no flush to zero at 1e-5.
fn precision_irradiance_1e5_and_1e_minus_5() {
    let sets = ["rsm.sampler=full", "rsm.size=64", "rsm.radius=16"];
    let s = session(cornell());
    let one = checked(&s, "irradiance_1", &sets);
    for e in [1e5f32, 1e-5] {
        let case = format!("irradiance_{e:e}");
        let s = session(with_light(
            cornell(),
            Vec3::new(0.3, -1.0, -0.06),
            Vec3::splat(e),
        ));
        let frame = checked(&s, &case, &sets);
        assert_eq!(
            frame.image("rsm.sun.flux").data,
            one.image("rsm.sun.flux").data,
            "{case}: the stored flux depends on the irradiance"
        );
        for name in ["direct", "indirect", "hdr"] {
            let error = scaled_error(&frame, &one, name, [e; 3], 1e-6);
            eprintln!("{case}: `{name}` max relative error against E x image(1): {error:e}");
            assert!(
                error < 1e-5,
                "{case}: `{name}` is not E times the image at 1"
            );
            assert!(frame.mean(name) > 0.0, "{case}: `{name}` is black");
        }
    }
}

/// A coloured light of 1e5 with channels at 1, 0.3 and 0.01: each channel of each image is its
/// irradiance times the image of a white light of 1, to f32 rounding (1e-5, as above): the RSM
/// stores the reflectance alone, the same texels as for the white light, and the light's colour
/// is in the f32 texel flux. (When the RSM stored `rho * E_L / max(E_L)`, the f16 rounding of
/// `rho * 0.3` against `rho` allowed up to 2 * 2^-11 = 9.8e-4 here.)
fn precision_coloured_irradiance() {
    let sets = ["rsm.sampler=full", "rsm.size=64", "rsm.radius=16"];
    let s = session(cornell());
    let one = checked(&s, "irradiance_1", &sets);
    let e = [1e5f32, 3e4, 1e3];
    let s = session(with_light(
        cornell(),
        Vec3::new(0.3, -1.0, -0.06),
        Vec3::from(e),
    ));
    let frame = checked(&s, "irradiance_coloured", &sets);
    let direct = scaled_error(&frame, &one, "direct", e, 1e-6);
    let indirect = scaled_error(&frame, &one, "indirect", e, 1e-6);
    eprintln!("coloured: direct {direct:e}, indirect {indirect:e}");
    assert!(direct < 1e-5, "direct {direct:e}");
    assert!(indirect < 1e-5, "indirect {indirect:e}");
}

/// A light whose channels differ by 1e9, irradiance (1, 1e-9, 1): the weak channel must survive
/// the 16-bit flux texture. The RSM stores only the reflectance (`rho`, at most 1, kept to 11
/// bits); the per-channel texel flux `E_L * A_t` is an f32 uniform, so the green channel of the
/// indirect image is 1e-9 times that of a white light of 1, pixel for pixel, to f32 rounding.
/// (Storing `rho * E_L / max(E_L)` in f16 flushed `rho * 1e-9` to zero: its smallest subnormal
/// is 6e-8.) Tolerance: 1e-5 relative, as for the scale tests above (f32 products and sums of
/// the same terms scaled by one constant; measured below).
fn precision_colour_ratio_1e_minus_9() {
    let sets = ["rsm.sampler=full", "rsm.size=64", "rsm.radius=16"];
    let s = session(cornell());
    let one = checked(&s, "irradiance_1", &sets);
    let weak = 1e-9f32;
    let s = session(with_light(
        cornell(),
        Vec3::new(0.3, -1.0, -0.06),
        Vec3::new(1.0, weak, 1.0),
    ));
    let frame = checked(&s, "irradiance_1_1e-9_1", &sets);
    let (a, b) = (frame.image("indirect"), one.image("indirect"));
    let peak_green = b.data.iter().map(|p| p[1]).fold(0.0f32, f32::max);
    assert!(
        peak_green > 0.0,
        "the white light's indirect green is black"
    );
    let (mut counted, mut worst) = (0usize, 0.0f64);
    for i in 0..frame.pixels() {
        let reference = f64::from(b.data[i][1]);
        if !frame.is_geometry(i) || reference <= 1e-3 * f64::from(peak_green) {
            continue;
        }
        let value = f64::from(a.data[i][1]);
        assert!(
            value > 0.0,
            "pixel {i}: the weak channel of the indirect image is {value:e} (lost to f16 underflow)"
        );
        let ratio = value / reference;
        worst = worst.max((ratio / f64::from(weak) - 1.0).abs());
        counted += 1;
        // The strong channels are those of the white light.
        for c in [0, 2] {
            let (v, r) = (f64::from(a.data[i][c]), f64::from(b.data[i][c]));
            assert!(
                (v - r).abs() <= 1e-5 * r,
                "pixel {i} channel {c}: {v:e} against {r:e} for the white light"
            );
        }
    }
    eprintln!(
        "colour ratio: {counted} pixels, weak/white indirect green = 1e-9 x (1 +- {worst:e})"
    );
    assert!(counted > 100, "only {counted} pixels with indirect green");
    assert!(
        worst < 1e-5,
        "the weak channel's ratio is off by {worst:e} of 1e-9"
    );
}

tests!(Gpu: [
    vpl_count_1_and_1024,
    radius_0_gathers_nothing,
    radius_larger_than_the_rsm,
    rsm_size_1,
    rsm_size_beyond_the_device_limit,
    strength_20_is_20_times_strength_1,
    clamp_k_0_and_16,
    precision_irradiance_1e5_and_1e_minus_5,
    precision_coloured_irradiance,
    precision_colour_ratio_1e_minus_9,
]);

//! Supersampled images: a frame rendered at N times the size, box-filtered down, so that each
//! pixel is the mean over its whole footprint (what an anti-aliased reference, or Mitsuba's box
//! filter, gives) rather than the value at its centre.
//!
//! Linear images (an EXR view's radiance, normals, positions as stored) are averaged as they
//! are. Display images (the PNG's sRGB-encoded output) are averaged as light: decoded, averaged
//! and encoded again, so a pixel half covered by a white edge shows the light of half a white
//! pixel, as N² display pixels seen from afar would, not a darker grey.

use bounce_gpu::ImageF32;
use bounce_scene::{srgb_decode, srgb_encode};

/// The N x N blocks of `image` averaged (its size a multiple of N; alpha averaged too: an edge
/// pixel covered in part by geometry has the covered share).
pub fn box_filter(image: &ImageF32, n: u32) -> ImageF32 {
    filter_with(image, n, |c| c, |c| c)
}

/// [`box_filter`] of sRGB-encoded display values (0..1), averaged as linear light; alpha as it is.
pub fn box_filter_display(image: &ImageF32, n: u32) -> ImageF32 {
    filter_with(image, n, srgb_decode, srgb_encode)
}

fn filter_with(
    image: &ImageF32,
    n: u32,
    decode: impl Fn(f32) -> f32,
    encode: impl Fn(f32) -> f32,
) -> ImageF32 {
    let n = n.max(1);
    let (width, height) = (image.width / n, image.height / n);
    let weight = 1.0 / f64::from(n * n);
    let mut data = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let mut sum = [0.0f64; 4];
            for dy in 0..n {
                let row = ((y * n + dy) * image.width) as usize;
                for dx in 0..n {
                    let p = image.data[row + (x * n + dx) as usize];
                    for c in 0..3 {
                        sum[c] += f64::from(decode(p[c]));
                    }
                    sum[3] += f64::from(p[3]);
                }
            }
            let mean = |c: usize| (sum[c] * weight) as f32;
            data.push([encode(mean(0)), encode(mean(1)), encode(mean(2)), mean(3)]);
        }
    }
    ImageF32 {
        width,
        height,
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(width: u32, height: u32, f: impl Fn(u32, u32) -> [f32; 4]) -> ImageF32 {
        let data = (0..height)
            .flat_map(|y| (0..width).map(move |x| (x, y)))
            .map(|(x, y)| f(x, y))
            .collect();
        ImageF32 {
            width,
            height,
            data,
        }
    }

    #[test]
    fn linear_blocks_are_their_means() {
        let fine = image(4, 2, |x, y| [x as f32, y as f32, 1.0, f32::from(x < 1)]);
        let coarse = box_filter(&fine, 2);
        assert_eq!((coarse.width, coarse.height), (2, 1));
        assert_eq!(coarse.data[0], [0.5, 0.5, 1.0, 0.5]);
        assert_eq!(coarse.data[1], [2.5, 0.5, 1.0, 0.0]);
    }

    #[test]
    fn display_blocks_average_light_not_codes() {
        // Half white, half black: half the light, whose code is 0.735, not 0.5.
        let fine = image(2, 2, |x, _| {
            let v = if x == 0 { 1.0 } else { 0.0 };
            [v, v, v, 1.0]
        });
        let coarse = box_filter_display(&fine, 2);
        let half = srgb_encode(0.5);
        assert!((half - 0.7354).abs() < 1e-3, "{half}");
        assert_eq!((coarse.width, coarse.height), (1, 1));
        assert!(
            (coarse.data[0][0] - half).abs() < 1e-6,
            "{:?}",
            coarse.data[0]
        );
        assert!((srgb_decode(srgb_encode(0.2)) - 0.2).abs() < 1e-6);
    }

    #[test]
    fn a_factor_of_one_changes_nothing() {
        let fine = image(3, 2, |x, y| [x as f32 * 0.1, y as f32, 0.25, 1.0]);
        assert_eq!(box_filter(&fine, 1).data, fine.data);
    }
}

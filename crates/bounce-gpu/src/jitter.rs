//! The sub-pixel jitter of a pipeline that accumulates an anti-aliased image (its `jitter`
//! parameter): frame `index` of a history shifts the camera's projection by the `index + 1`-th
//! point of the Halton (2, 3) sequence, less one half, in pixels. The points of any prefix of the
//! sequence cover the pixel evenly, so the mean of the first n frames is the mean over each
//! pixel's footprint (what a box-filtered, supersampled image shows) to within O(log² n / n),
//! where n frames at the pixel centre stay at the centre's value.

use glam::{Mat4, Vec2, Vec3};

/// The radical inverse of `index` in `base`: its digits mirrored about the point.
fn radical_inverse(mut index: u32, base: u32) -> f32 {
    let mut inverse = 0.0f64;
    let mut digit_weight = 1.0 / f64::from(base);
    while index > 0 {
        inverse += f64::from(index % base) * digit_weight;
        index /= base;
        digit_weight /= f64::from(base);
    }
    inverse as f32
}

/// Frame `index`'s offset in pixels, each component in [-0.5, 0.5): +x right, +y down the image.
pub fn offset(index: u32) -> Vec2 {
    let i = index.wrapping_add(1);
    Vec2::new(radical_inverse(i, 2), radical_inverse(i, 3)) - Vec2::splat(0.5)
}

/// The clip-space translation that moves the image by `offset` pixels of an image of `size`
/// pixels: applied after a projection (`shift * projection`), a point that was at a pixel's
/// centre is then drawn `offset` away from it. Clip y points up the image, pixels down it.
pub fn shift(offset: Vec2, size: (u32, u32)) -> Mat4 {
    let (w, h) = (size.0.max(1) as f32, size.1.max(1) as f32);
    Mat4::from_translation(Vec3::new(2.0 * offset.x / w, -2.0 * offset.y / h, 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn the_offsets_cover_the_pixel_evenly() {
        // Every quarter of the pixel holds a quarter of the first 16 points, and their mean is
        // near its centre.
        let points: Vec<Vec2> = (0..16).map(offset).collect();
        for quadrant in 0..4 {
            let (right, below) = (quadrant & 1 == 1, quadrant & 2 == 2);
            let n = points
                .iter()
                .filter(|p| (p.x >= 0.0) == right && (p.y >= 0.0) == below)
                .count();
            assert!((3..=5).contains(&n), "quadrant {quadrant} holds {n} of 16");
        }
        let mean = points.iter().copied().sum::<Vec2>() / 16.0;
        assert!(mean.length() < 0.05, "mean offset {mean}");
        assert!(points.iter().all(|p| p.abs().max_element() <= 0.5));
    }

    #[test]
    fn the_shift_moves_a_point_by_the_offset_in_pixels() {
        let size = (320, 180);
        let offset = Vec2::new(0.25, -0.375);
        // A point at clip (0, 0), w 2: the image's centre.
        let clip = shift(offset, size) * Vec4::new(0.0, 0.0, 0.5, 2.0);
        let ndc = clip.truncate() / clip.w;
        let pixel = Vec2::new(
            (ndc.x * 0.5 + 0.5) * size.0 as f32,
            (0.5 - ndc.y * 0.5) * size.1 as f32,
        );
        let centre = Vec2::new(160.0, 90.0);
        assert!((pixel - centre - offset).length() < 1e-4, "{pixel}");
    }
}

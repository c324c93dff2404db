//! `Image4`: a GPU readback as plain f32 RGBA texels, the common currency of the crate.

use crate::ReferenceError;

/// A row-major RGBA f32 image, y down: texel `(x, y)` is `data[y * width + x]`.
///
/// The fields are public so readback code can build one directly; [`Image4::validate`] (which every
/// fallible entry point of the crate calls) checks that `data` really holds `width * height` texels.
#[derive(Debug, Clone, PartialEq)]
pub struct Image4 {
    pub width: u32,
    pub height: u32,
    pub data: Vec<[f32; 4]>,
}

impl Image4 {
    /// An image from its texels; fails when `data` is not `width * height` long.
    pub fn new(width: u32, height: u32, data: Vec<[f32; 4]>) -> Result<Self, ReferenceError> {
        let image = Self {
            width,
            height,
            data,
        };
        image.validate("image")?;
        Ok(image)
    }

    /// Every texel set to `value`.
    pub fn filled(width: u32, height: u32, value: [f32; 4]) -> Self {
        Self {
            width,
            height,
            data: vec![value; pixel_count(width, height)],
        }
    }

    /// Texel `(x, y)` set to `f(x, y)`, in row-major order.
    pub fn from_fn(width: u32, height: u32, mut f: impl FnMut(u32, u32) -> [f32; 4]) -> Self {
        let mut data = Vec::with_capacity(pixel_count(width, height));
        for y in 0..height {
            for x in 0..width {
                data.push(f(x, y));
            }
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// Adds `other`'s rgb to this image's, texel by texel (alpha kept; a shorter `other` adds to
    /// as many texels as it has): summing lights, bounces or frames.
    pub fn add_rgb(&mut self, other: &Image4) {
        for (t, o) in self.data.iter_mut().zip(&other.data) {
            for (a, b) in t.iter_mut().zip(o).take(3) {
                *a += b;
            }
        }
    }

    /// Texel `(x, y)`, or `None` outside the image (or past the end of a short `data`), so that a
    /// lookup never panics, whatever the readback held.
    pub fn get(&self, x: u32, y: u32) -> Option<[f32; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let index = usize::try_from(u64::from(y) * u64::from(self.width) + u64::from(x)).ok()?;
        self.data.get(index).copied()
    }

    /// Texel at signed coordinates, `None` outside; sample positions can fall off any edge.
    pub fn get_signed(&self, x: i64, y: i64) -> Option<[f32; 4]> {
        let x = u32::try_from(x).ok()?;
        let y = u32::try_from(y).ok()?;
        self.get(x, y)
    }

    /// The number of texels the size calls for (`width * height`).
    pub fn pixel_count(&self) -> usize {
        pixel_count(self.width, self.height)
    }

    /// Checks that `data` holds exactly `width * height` texels; `name` labels the error.
    pub fn validate(&self, name: &'static str) -> Result<(), ReferenceError> {
        let expected = self.pixel_count();
        if self.data.len() == expected {
            Ok(())
        } else {
            Err(ReferenceError::DataLength {
                image: name,
                width: self.width,
                height: self.height,
                expected,
                actual: self.data.len(),
            })
        }
    }

    /// Checks that `self` (called `name`) has the size of `other` (called `other_name`).
    pub fn check_same_size(
        &self,
        name: &'static str,
        other: &Image4,
        other_name: &'static str,
    ) -> Result<(), ReferenceError> {
        if self.width == other.width && self.height == other.height {
            Ok(())
        } else {
            Err(ReferenceError::SizeMismatch {
                image: name,
                width: self.width,
                height: self.height,
                other: other_name,
                other_width: other.width,
                other_height: other.height,
            })
        }
    }
}

/// `width * height`, saturating: a size that does not fit in memory can never match a `Vec` length,
/// so saturation turns it into a length error instead of an overflow.
fn pixel_count(width: u32, height: u32) -> usize {
    usize::try_from(u64::from(width) * u64::from(height)).unwrap_or(usize::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_rejects_a_short_buffer() {
        let err = Image4::new(2, 2, vec![[0.0; 4]; 3]).unwrap_err();
        assert!(matches!(
            err,
            ReferenceError::DataLength {
                expected: 4,
                actual: 3,
                ..
            }
        ));
    }

    #[test]
    fn get_is_row_major_and_none_outside() {
        let image = Image4::from_fn(3, 2, |x, y| [x as f32, y as f32, 0.0, 1.0]);
        assert_eq!(image.data[3 + 2], [2.0, 1.0, 0.0, 1.0]);
        assert_eq!(image.get(2, 1), Some([2.0, 1.0, 0.0, 1.0]));
        assert_eq!(image.get(3, 0), None);
        assert_eq!(image.get(0, 2), None);
        assert_eq!(image.get_signed(-1, 0), None);
        assert_eq!(image.get_signed(1, 1), Some([1.0, 1.0, 0.0, 1.0]));
    }

    #[test]
    fn get_never_panics_on_a_malformed_image() {
        let image = Image4 {
            width: 4,
            height: 4,
            data: vec![[1.0; 4]; 5],
        };
        assert_eq!(image.get(0, 1), Some([1.0; 4]));
        assert_eq!(image.get(3, 3), None);
        assert!(image.validate("short").is_err());
    }
}

//! A frame larger than the device's textures (a `--supersample` reference at a large size),
//! rendered as tiles: each tile is a frame of its own whose projection is the part of the whole
//! frame's it covers, rendered with a margin around it so that the screen-space passes (the
//! grid, its edges, the edge-aware filter) see the same neighbourhood as in the whole frame, and
//! only its inside kept. Each kept part is a multiple of the grid's largest factor and of the
//! supersampling factor, so the grid's samples fall where they would in the whole frame and each
//! output pixel's block lies inside one tile.

use bounce_gpu::ImageF32;
use glam::{Mat4, Vec3};

/// The margin rendered around each tile and dropped, in pixels of the whole frame: more than the
/// edge-aware filter's reach (three passes of steps 1, 2 and 4 grid texels at a factor of 2).
pub const MARGIN: u32 = 32;
/// The grid's largest factor (pipelines/converge.ron's `interp.factor` range).
const GRID: u32 = 8;

/// A rectangle of the whole frame, in pixels, y down.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// One tile: the part of the frame it keeps and the larger part it renders.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tile {
    pub kept: Rect,
    pub rendered: Rect,
}

/// The tiles of a frame of `size` pixels rendered at most `side` pixels a side, each kept part a
/// multiple of `multiple` (the supersampling factor) and of the grid's factors; `None` where
/// `side` leaves no room for a tile inside its margins.
pub fn layout(size: (u32, u32), side: u32, multiple: u32) -> Option<Vec<Tile>> {
    let step = GRID * multiple.max(1);
    let kept = side.checked_sub(2 * MARGIN)? / step * step;
    if kept == 0 {
        return None;
    }
    let starts = |extent: u32| (0..extent.div_ceil(kept)).map(move |i| i * kept);
    let span = |start: u32, extent: u32| {
        let end = (start + kept).min(extent);
        let from = start.saturating_sub(MARGIN);
        (start, end - start, from, (end + MARGIN).min(extent) - from)
    };
    let mut tiles = Vec::new();
    for y in starts(size.1) {
        for x in starts(size.0) {
            let (kx, kw, rx, rw) = span(x, size.0);
            let (ky, kh, ry, rh) = span(y, size.1);
            tiles.push(Tile {
                kept: Rect {
                    x: kx,
                    y: ky,
                    width: kw,
                    height: kh,
                },
                rendered: Rect {
                    x: rx,
                    y: ry,
                    width: rw,
                    height: rh,
                },
            });
        }
    }
    Some(tiles)
}

/// The clip-space transform that maps the part `rect` of a frame of `size` pixels onto a whole
/// frame: applied after the frame's projection (`tile * projection`), a point drawn at a pixel
/// of `rect` is drawn at the same place of a frame of `rect`'s size.
pub fn projection(size: (u32, u32), rect: Rect) -> Mat4 {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let (rw, rh) = (rect.width.max(1) as f32, rect.height.max(1) as f32);
    let (sx, sy) = (w / rw, h / rh);
    let tx = sx - 1.0 - 2.0 * rect.x as f32 / rw;
    let ty = 1.0 - sy + 2.0 * rect.y as f32 / rh;
    Mat4::from_translation(Vec3::new(tx, ty, 0.0)) * Mat4::from_scale(Vec3::new(sx, sy, 1.0))
}

/// The kept part of a tile's rendered image.
pub fn kept(image: &ImageF32, tile: &Tile) -> ImageF32 {
    let (ox, oy) = (tile.kept.x - tile.rendered.x, tile.kept.y - tile.rendered.y);
    let mut data = Vec::with_capacity((tile.kept.width * tile.kept.height) as usize);
    for y in 0..tile.kept.height {
        let row = ((oy + y) * image.width + ox) as usize;
        data.extend_from_slice(&image.data[row..row + tile.kept.width as usize]);
    }
    ImageF32 {
        width: tile.kept.width,
        height: tile.kept.height,
        data,
    }
}

/// Copies `part` into `whole` with its top-left pixel at (x, y).
pub fn paste(whole: &mut ImageF32, part: &ImageF32, x: u32, y: u32) {
    for row in 0..part.height {
        let from = (row * part.width) as usize;
        let to = ((y + row) * whole.width + x) as usize;
        whole.data[to..to + part.width as usize]
            .copy_from_slice(&part.data[from..from + part.width as usize]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    #[test]
    fn the_kept_parts_cover_the_frame_once_on_aligned_bounds() {
        let size = (1000, 700);
        let tiles = layout(size, 512, 4).expect("room for tiles");
        let mut covered = vec![0u8; (size.0 * size.1) as usize];
        for t in &tiles {
            assert_eq!(t.kept.x % 32, 0);
            assert_eq!(t.kept.y % 32, 0);
            assert!(t.rendered.width <= 512 && t.rendered.height <= 512, "{t:?}");
            assert!(t.rendered.x <= t.kept.x && t.rendered.y <= t.kept.y);
            assert!(t.rendered.x + t.rendered.width >= t.kept.x + t.kept.width);
            for y in t.kept.y..t.kept.y + t.kept.height {
                for x in t.kept.x..t.kept.x + t.kept.width {
                    covered[(y * size.0 + x) as usize] += 1;
                }
            }
        }
        assert!(
            covered.iter().all(|c| *c == 1),
            "every pixel kept by one tile"
        );
        assert!(
            layout(size, 2 * MARGIN + 8, 4).is_none(),
            "no room inside the margins"
        );
    }

    #[test]
    fn a_tiles_projection_draws_a_point_where_the_whole_frame_does() {
        let size = (640, 480);
        let rect = Rect {
            x: 96,
            y: 160,
            width: 256,
            height: 128,
        };
        // A point the whole frame draws at pixel (200.5, 210.25): clip x, y at w = 3.
        let (px, py) = (200.5f32, 210.25f32);
        let ndc = (2.0 * px / 640.0 - 1.0, 1.0 - 2.0 * py / 480.0);
        let clip = Vec4::new(3.0 * ndc.0, 3.0 * ndc.1, 0.4, 3.0);
        let t = projection(size, rect) * clip;
        let (tx, ty) = (t.x / t.w, t.y / t.w);
        let pixel = ((tx + 1.0) * 0.5 * 256.0, (1.0 - ty) * 0.5 * 128.0);
        assert!((pixel.0 - (px - 96.0)).abs() < 1e-3, "{pixel:?}");
        assert!((pixel.1 - (py - 160.0)).abs() < 1e-3, "{pixel:?}");
    }

    #[test]
    fn kept_and_paste_move_the_inside_of_a_tile() {
        let tile = Tile {
            kept: Rect {
                x: 2,
                y: 1,
                width: 2,
                height: 1,
            },
            rendered: Rect {
                x: 1,
                y: 0,
                width: 4,
                height: 3,
            },
        };
        let image = ImageF32 {
            width: 4,
            height: 3,
            data: (0..12).map(|i| [i as f32; 4]).collect(),
        };
        let part = kept(&image, &tile);
        assert_eq!(part.data, vec![[5.0; 4], [6.0; 4]]);
        let mut whole = ImageF32 {
            width: 5,
            height: 2,
            data: vec![[0.0; 4]; 10],
        };
        paste(&mut whole, &part, 2, 1);
        assert_eq!(whole.data[7], [5.0; 4]);
        assert_eq!(whole.data[8], [6.0; 4]);
    }
}

//! `bounce render --supersample N` past the tile side: the large frame as tiles
//! (bounce::tiles), each a renderer of its own that renders every frame, its inside kept,
//! box-filtered and put in its place.

use super::frame_report::print_timings;
use super::render::{RenderArgs, Rendered, filtered, read_output, render_frames};
use anyhow::{Context, Result};
use bounce::output::OutputKind;
use bounce::session::{FrameRequest, Session};
use bounce::tiles::{self, Tile};
use bounce_gpu::ImageF32;

/// The large frame of `request` in tiles of at most `side` pixels a side.
pub fn render(
    args: &RenderArgs,
    session: &mut Session,
    request: &FrameRequest,
    kind: OutputKind,
    side: u32,
) -> Result<Rendered> {
    let n = args.supersample;
    let layout = tiles::layout(request.size, side, n).with_context(|| {
        format!(
            "--tile {side} leaves no room for a tile inside its margins of {}",
            tiles::MARGIN
        )
    })?;
    eprintln!(
        "rendering {}x{} in {} tiles of at most {side}x{side}",
        request.size.0,
        request.size.1,
        layout.len()
    );
    let mut image = ImageF32 {
        width: request.size.0 / n,
        height: request.size.1 / n,
        data: vec![[0.0; 4]; ((request.size.0 / n) * (request.size.1 / n)) as usize],
    };
    let mut reports = Vec::new();
    let mut view = String::new();
    for tile in &layout {
        let (part, tile_reports, tile_view) = render_tile(args, session, request, kind, tile)?;
        tiles::paste(&mut image, &part, tile.kept.x / n, tile.kept.y / n);
        reports.extend(tile_reports);
        view = tile_view;
    }
    Ok(Rendered {
        image,
        reports,
        view,
    })
}

/// One tile's frames, from the scene as it stands at `--time`: its kept part box-filtered, its
/// frames' reports and the view's name.
fn render_tile(
    args: &RenderArgs,
    session: &mut Session,
    request: &FrameRequest,
    kind: OutputKind,
    tile: &Tile,
) -> Result<(ImageF32, Vec<bounce_gpu::FrameReport>, String)> {
    if session.scene.is_animated() {
        session.scene.place_at(args.time)?;
    }
    let r = tile.rendered;
    let tile_request = FrameRequest {
        size: (r.width, r.height),
        ..request.clone()
    };
    let renderer = session.renderer(&tile_request)?;
    let shift = tiles::projection(request.size, r);
    let reports = render_frames(
        args,
        session,
        &renderer,
        &tile_request,
        Some((request.size, shift)),
    )?;
    eprintln!("tile at ({}, {}), {}x{}:", r.x, r.y, r.width, r.height);
    print_timings(&reports, renderer.pass_timers());
    let rendered = read_output(session, &renderer, kind)?;
    let part = filtered(kind, &tiles::kept(&rendered, tile), args.supersample);
    Ok((part, reports, renderer.plan().view.clone()))
}

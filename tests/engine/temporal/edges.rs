//! The grid's edge pixels are listed and gathered at full resolution with a history of their
//! own; the default room holds the default view's edges; those beyond it keep the grid's value.

use super::*;

/// The edge list's entries (lib/pixel_list.wgsl): texel 0 holds the count and the pixels that
/// found no room, texels 1..=n the pixels.
fn edge_list(s: &Session, renderer: &Renderer) -> (Vec<(u32, u32)>, u32) {
    let list = read(s, renderer, "edge.list");
    let count = list.data[0][0] as usize;
    let left_out = list.data[0][1] as u32;
    let entries = list.data[1..=count]
        .iter()
        .map(|e| (e[0] as u32, e[1] as u32))
        .collect();
    (entries, left_out)
}

fn flagged(s: &Session, renderer: &Renderer) -> Vec<(u32, u32)> {
    let flags = read(s, renderer, "edge.flags");
    (0..flags.data.len())
        .filter(|&i| flags.data[i][0] > 0.0)
        .map(|i| (i as u32 % flags.width, i as u32 / flags.width))
        .collect()
}

fn the_grids_edges_are_gathered_at_full_resolution_with_a_history_of_their_own() {
    // Room for every edge pixel at this small size (a quarter of the pixels).
    let (s, mut req) = converge(&["edge.enabled=true", "edge.list_divisor=2"]);
    req.size = (128, 96);
    let renderer = s.renderer(&req).expect("renderer");
    let camera = s.scene.camera;
    for _ in 0..6 {
        frame(&s, &renderer, &req, &camera);
    }
    // The list holds the pixels the upsampling flagged (the previous frame's, the same in a
    // still view), each once, in raster order.
    let edges = flagged(&s, &renderer);
    let (listed, left_out) = edge_list(&s, &renderer);
    assert_eq!(left_out, 0, "every edge pixel found room");
    assert_eq!(
        listed, edges,
        "the list is the flagged pixels in raster order"
    );
    let pixels = (req.size.0 * req.size.1) as usize;
    assert!(
        edges.len() > 20 && edges.len() < pixels / 10,
        "{} edge pixels of {pixels}: the lines where the surfaces meet",
        edges.len()
    );
    // Each has its own history in list space, and shows it times its albedo.
    let list = read(&s, &renderer, "edge.list");
    let history = read(&s, &renderer, "edge.lighting");
    let albedo = read(&s, &renderer, "gbuffer.albedo");
    let indirect = read(&s, &renderer, "indirect.denoised");
    let count = list.data[0][0] as usize;
    for k in 1..=count {
        let (x, y) = (list.data[k][0] as u32, list.data[k][1] as u32);
        let i = (y * req.size.0 + x) as usize;
        // Listed from the second frame on (the first has no previous frame's flags).
        assert_eq!(
            history.data[k][3], 5.0,
            "edge pixel ({x}, {y}) accumulated 5 frames"
        );
        for c in 0..3 {
            let want = history.data[k][c] * albedo.data[i][c];
            // indirect.denoised is a half float: its rounding, no more.
            assert!(
                (indirect.data[i][c] - want).abs() <= HALF_ROUNDING * want.abs().max(1e-3),
                "edge pixel ({x}, {y}): {:?}, its history gives {want}",
                indirect.data[i]
            );
        }
    }
}

/// The default room (`edge.list_divisor` 8: 1.6% of the pixels) holds every edge of the default
/// view at the size the converging pipeline is measured at, so its error (docs/converging.md)
/// is the one with all its edges.
fn the_default_room_holds_the_default_views_edges() {
    let s = session(PIPELINE, SCENE);
    let req = request(&s, (640, 360), &[]);
    let renderer = s.renderer(&req).expect("renderer");
    let camera = s.scene.camera;
    for _ in 0..2 {
        frame(&s, &renderer, &req, &camera);
    }
    let (listed, left_out) = edge_list(&s, &renderer);
    assert_eq!(
        left_out,
        0,
        "{} edge pixels listed, {left_out} left out",
        listed.len()
    );
    assert!(
        listed.len() > 1000,
        "the box's edges at 640x360 are over a thousand pixels: {}",
        listed.len()
    );
}

fn edge_pixels_beyond_the_lists_room_keep_the_grids_value() {
    let render = |sets: &[&str]| {
        let (s, mut req) = converge(sets);
        req.size = (128, 96);
        let renderer = s.renderer(&req).expect("renderer");
        let camera = s.scene.camera;
        for _ in 0..6 {
            frame(&s, &renderer, &req, &camera);
        }
        (s, renderer)
    };
    // Room for 16x12 - 1 = 191 entries, fewer than the edge pixels at this size.
    let (s, renderer) = render(&["edge.enabled=true", "edge.list_divisor=8"]);
    let (listed, left_out) = edge_list(&s, &renderer);
    let edges = flagged(&s, &renderer);
    assert_eq!(listed.len(), 191, "the list is full");
    assert_eq!(
        listed.len() + left_out as usize,
        edges.len(),
        "the list counts the pixels it had no room for"
    );
    assert_eq!(
        listed,
        edges[..191],
        "the first pixels in raster order found room"
    );
    let with = read(&s, &renderer, "indirect.denoised");
    let (s_off, renderer_off) = render(&["edge.enabled=false"]);
    let without = read(&s_off, &renderer_off, "indirect.denoised");
    // The grid is the same either way (its samples do not depend on the edges): a pixel off the
    // list shows exactly what it shows without edges, a listed one its own history.
    let mut changed = 0;
    for (i, (a, b)) in with.data.iter().zip(&without.data).enumerate() {
        let pixel = (i as u32 % with.width, i as u32 / with.width);
        if listed.contains(&pixel) {
            changed += usize::from(a != b);
        } else {
            assert_eq!(a, b, "pixel {pixel:?} is not on the list: the grid's value");
        }
    }
    assert!(
        changed > listed.len() / 2,
        "the listed pixels show their own gathers ({changed} of {} differ)",
        listed.len()
    );
}

/// A second renderer of the same session may be handed the first one's textures (the GPU
/// cache), its edge flags among them; its frames must still be a fresh renderer's, bit for bit.
fn a_second_renderer_lists_the_same_edges_as_the_first() {
    let (s, mut req) = converge(&["edge.enabled=true"]);
    req.size = (128, 96);
    let render = || {
        let renderer = s.renderer(&req).expect("renderer");
        let inputs = s.frame_inputs(&req).expect("frame inputs");
        for _ in 0..4 {
            renderer.render(&s.gpu, &inputs).expect("the frame renders");
        }
        (
            edge_list(&s, &renderer),
            read(&s, &renderer, "indirect.denoised").data,
        )
    };
    let (first_list, first) = render();
    let (second_list, second) = render();
    assert!(!first_list.0.is_empty(), "the view has edge pixels");
    assert_eq!(first_list, second_list, "the same edge list");
    assert!(first == second, "the same indirect light, bit for bit");
}

tests!(Core: [
    the_grids_edges_are_gathered_at_full_resolution_with_a_history_of_their_own,
    a_second_renderer_lists_the_same_edges_as_the_first,
    the_default_room_holds_the_default_views_edges,
    edge_pixels_beyond_the_lists_room_keep_the_grids_value,
]);

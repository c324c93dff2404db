//! Lifetimes and pooling: exact first/last uses, physical assignments and bytes.

mod common;

use bounce_graph::lifetime::Lifetime;
use bounce_graph::plan::PlannedStep;
use bounce_graph::{CompileOptions, Format, Graph, PhysicalId, Plan, StepId, compile};
use common::{graph, resource};

// These tests pin the pooling algorithm itself, for an executor that runs every step of every
// frame: change-driven planning is off. What it keeps apart is pinned in `change_driven.rs`.
fn options(graph: &Graph, sets: &[&str]) -> CompileOptions {
    let mut options = common::options(graph, sets);
    options.change_driven = false;
    options
}

fn plan(graph: &Graph, view: Option<&str>, sets: &[&str]) -> Plan {
    let mut options = options(graph, sets);
    options.view = view.map(str::to_owned);
    compile(graph, &options).unwrap_or_else(|e| panic!("compile should succeed: {e}"))
}

const POOLING: &str = "tests/fixtures/valid/pooling.ron";

// Bytes at 1280x720.
const FULL_RGBA16F: u64 = 1280 * 720 * 8;
const FULL_RGBA32F: u64 = 1280 * 720 * 16;
const HALF_RGBA16F: u64 = 640 * 360 * 8;
const FULL_RGBA8: u64 = 1280 * 720 * 4;

/// The physical texture of each resource of pooling.ron, in declaration order.
fn physical() -> Vec<(&'static str, usize)> {
    let g = graph(POOLING);
    let p = plan(&g, None, &[]);
    ["a", "b", "c", "d", "h", "e", "output"]
        .into_iter()
        .map(|r| {
            let id = resource(&g, r);
            let physical = p.physical_of(id).unwrap_or_else(|| panic!("{r} unused"));
            (r, physical.index())
        })
        .collect()
}

#[test]
fn lifetimes_are_first_and_last_use() {
    let g = graph(POOLING);
    let p = plan(&g, None, &[]);
    assert_eq!(p.steps.len(), 7);
    let life = |r: &str| p.texture(resource(&g, r)).map(|t| t.lifetime);
    let l = |first, last| {
        Some(Lifetime {
            first: StepId::new(first),
            last: StepId::new(last),
        })
    };
    assert_eq!(life("a"), l(0, 1));
    assert_eq!(life("b"), l(1, 2));
    assert_eq!(life("c"), l(2, 3));
    assert_eq!(life("d"), l(3, 4));
    assert_eq!(life("h"), l(4, 5));
    // The view and the output are read after the frame: `last` is one past the last step.
    assert_eq!(life("e"), l(5, 7));
    assert_eq!(life("output"), l(6, 7));
}

#[test]
fn textures_are_reused_once_their_last_use_is_over() {
    // a dies at step 1, so c (born at 2) takes its texture; d is Rgba32Float and h half-size, so
    // they get their own; e (born at 5) takes the first free equal texture, a's again.
    assert_eq!(
        physical(),
        [
            ("a", 0),
            ("b", 1),
            ("c", 0),
            ("d", 2),
            ("h", 3),
            ("e", 0),
            ("output", 4)
        ]
    );
    let g = graph(POOLING);
    let p = plan(&g, None, &[]);
    let formats: Vec<(Format, u32, u32)> = p
        .physical
        .iter()
        .map(|t| (t.desc.format, t.desc.width, t.desc.height))
        .collect();
    assert_eq!(
        formats,
        [
            (Format::Rgba16Float, 1280, 720),
            (Format::Rgba16Float, 1280, 720),
            (Format::Rgba32Float, 1280, 720),
            (Format::Rgba16Float, 640, 360),
            (Format::Rgba8Unorm, 1280, 720),
        ]
    );
    let residents: Vec<Vec<&str>> = p
        .physical
        .iter()
        .map(|t| {
            t.residents
                .iter()
                .map(|&r| g.resources[r].name.as_str())
                .collect()
        })
        .collect();
    assert_eq!(
        residents,
        [
            vec!["a", "c", "e"],
            vec!["b"],
            vec!["d"],
            vec!["h"],
            vec!["output"]
        ]
    );
    assert_eq!(
        p.bytes_pooled(),
        2 * FULL_RGBA16F + FULL_RGBA32F + HALF_RGBA16F + FULL_RGBA8
    );
    assert_eq!(p.bytes_pooled(), 35_020_800);
    assert_eq!(
        p.bytes_unpooled(),
        4 * FULL_RGBA16F + FULL_RGBA32F + HALF_RGBA16F + FULL_RGBA8
    );
    assert_eq!(p.bytes_unpooled(), 49_766_400);
    assert!(
        p.dump(&g)
            .ends_with("memory: 33.40 MiB with pooling, 47.46 MiB without (30% saved)\n"),
        "{}",
        p.dump(&g)
    );
}

#[test]
fn without_pooling_every_texture_is_its_own() {
    let g = graph(POOLING);
    let mut o = options(&g, &[]);
    o.pooling = false;
    let p = compile(&g, &o).expect("compiles");
    let assigned: Vec<usize> = ["a", "b", "c", "d", "h", "e", "output"]
        .iter()
        .map(|r| p.physical_of(resource(&g, r)).expect("allocated").index())
        .collect();
    assert_eq!(assigned, [0, 1, 2, 3, 4, 5, 6]);
    assert_eq!(p.bytes_pooled(), p.bytes_unpooled());
    assert_eq!(p.bytes_unpooled(), 49_766_400);
}

#[test]
fn keep_all_keeps_every_texture_to_the_end_unshared() {
    let g = graph(POOLING);
    let mut o = options(&g, &[]);
    o.keep_all = true;
    let p = compile(&g, &o).expect("compiles");
    assert_eq!(p.physical.len(), 7);
    for t in &p.textures {
        assert_eq!(
            t.lifetime.last,
            p.steps.end(),
            "{}",
            g.resources[t.resource].name
        );
        assert!(p.physical[t.physical].usage.exported);
    }
}

#[test]
fn reuse_requires_an_equal_descriptor() {
    // At 1280x720 h (half size) gets a texture of its own. At an output of 1x1 every texture
    // is 1x1, so h takes t0 (free since c's last use at step 3), and e, born while h still
    // holds t0, takes b's t1.
    let g = graph(POOLING);
    let mut o = options(&g, &[]);
    o.output_size = (1, 1);
    let p = compile(&g, &o).expect("compiles");
    let h = p.texture(resource(&g, "h")).expect("h");
    assert_eq!((h.desc.width, h.desc.height), (1, 1));
    let assigned: Vec<usize> = ["a", "b", "c", "d", "h", "e", "output"]
        .iter()
        .map(|r| p.physical_of(resource(&g, r)).expect("allocated").index())
        .collect();
    assert_eq!(assigned, [0, 1, 0, 2, 0, 1, 3]);
}

#[test]
fn the_rsm_pipeline_pools_the_gbuffer_position_into_hdr() {
    let g = graph("pipelines/rsm.ron");
    let p = plan(&g, None, &[]);
    let expected = [
        ("gbuffer.albedo", 0),
        ("gbuffer.normal", 1),
        ("gbuffer.position", 2),
        ("gbuffer.depth", 3),
        ("shadow.sun.depth", 4),
        ("rsm.sun.flux", 5),
        ("rsm.sun.normal", 6),
        ("rsm.sun.position", 7),
        ("rsm.sun.depth", 8),
        // The zeros the two sums start from, one texel each: no direct pass is ever disabled to
        // forward its start; the gather may be, and would forward a whole image of zeros to the
        // composite (`indirect@start`), but it runs, and reads its own one texel.
        ("direct@start", 9),
        ("direct", 10),
        // Its lifetime ends before the gather's start: the same texel.
        ("indirect@zero", 9),
        ("indirect", 11),
        ("hdr", 2),
        ("output", 12),
    ];
    for (name, index) in expected {
        assert_eq!(
            p.physical_of(resource(&g, name)),
            Some(PhysicalId::new(index)),
            "physical texture of {name}"
        );
    }
    assert_eq!(p.physical.len(), 13);
    let mib = |b: u64| b as f64 / (1024.0 * 1024.0);
    assert_eq!(p.bytes_unpooled() - p.bytes_pooled(), 1280 * 720 * 16 + 16);
    // With the directional light's 2048² shadow map (`shadow.size_directional`); 95.59 MiB
    // while the gather read a whole image of zeros.
    assert!(
        (mib(p.bytes_pooled()) - 81.53).abs() < 0.01,
        "{}",
        mib(p.bytes_pooled())
    );
}

#[test]
fn load_and_store_ops_follow_the_lifetimes() {
    let g = graph("pipelines/rsm.ron");
    let p = plan(&g, None, &[]);
    let PlannedStep::Pass { targets, depth, .. } = &p.steps[StepId::new(0)] else {
        panic!("gbuffer is a pass");
    };
    // The G-buffer colour targets are read later: cleared, then stored. Its depth is not: discard.
    assert!(targets.iter().all(|t| t.clear && !t.discard));
    let depth = depth.expect("gbuffer has depth");
    assert!(depth.clear && depth.discard);
    // The output is exported: stored, never discarded.
    let PlannedStep::Pass { targets, .. } = p.steps.last().expect("steps") else {
        panic!("display is a pass");
    };
    assert_eq!(targets.len(), 1);
    assert!(targets[0].clear && !targets[0].discard);
    assert!(p.physical[targets[0].physical].usage.exported);
    assert!(p.physical[targets[0].physical].usage.render_target);
}

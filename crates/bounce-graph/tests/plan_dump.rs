//! The plan dump of every shipped pipeline, snapshot-tested; its determinism; the DOT export.

mod common;

use bounce_graph::to_dot;
use bounce_graph::{LightKind, SceneLight};
use common::{graph, graph_for_lights, plan, root, text};

/// Every `pipelines/*.ron`, by its path from the repository root, in name order.
fn shipped_pipelines() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("pipelines"))
        .expect("pipelines/ exists")
        .map(|e| {
            e.expect("a directory entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|n| n.ends_with(".ron"))
        .map(|n| format!("pipelines/{n}"))
        .collect();
    names.sort();
    assert!(names.len() >= 2, "{names:?}");
    names
}

fn stem(rel: &str) -> &str {
    rel.trim_start_matches("pipelines/")
        .trim_end_matches(".ron")
}

#[test]
fn snapshot_of_every_shipped_pipeline_at_defaults() {
    // A new pipeline without a snapshot fails here until its snapshot is accepted.
    for rel in shipped_pipelines() {
        let g = graph(&rel);
        let dump = plan(&g, None, &[]).dump(&g);
        insta::assert_snapshot!(stem(&rel).to_owned(), dump);
    }
}

#[test]
fn snapshot_of_rsm_disabled() {
    let g = graph("pipelines/rsm.ron");
    insta::assert_snapshot!(
        "rsm_disabled",
        plan(&g, None, &["rsm.enabled=false"]).dump(&g)
    );
}

#[test]
fn snapshot_of_the_albedo_view() {
    let g = graph("pipelines/rsm.ron");
    insta::assert_snapshot!("rsm_albedo", plan(&g, Some("albedo"), &[]).dump(&g));
}

#[test]
fn the_dump_is_deterministic() {
    for rel in shipped_pipelines() {
        // Two independent loads and compiles give the same plan and the same text.
        let (g1, g2) = (graph(&rel), graph(&rel));
        for view in g1.loaded.pipeline.views.keys() {
            let (a, b) = (plan(&g1, Some(view), &[]), plan(&g2, Some(view), &[]));
            assert_eq!(a, b, "{rel} view {view}");
            assert_eq!(a.dump(&g1), b.dump(&g2), "{rel} view {view}");
            // Compiling again from the same graph changes nothing either.
            assert_eq!(plan(&g1, Some(view), &[]).dump(&g1), a.dump(&g1));
        }
    }
}

#[test]
fn dot_contains_every_pass_and_marks_the_culled_ones() {
    let g = graph("pipelines/rsm.ron");
    let p = plan(&g, None, &["rsm.enabled=false"]);
    let dot = to_dot(&g, &p);
    assert!(dot.starts_with("digraph pipeline {\n"), "{dot}");
    assert!(dot.trim_end().ends_with('}'), "{dot}");
    for pass in &g.passes {
        let node = format!("\"pass:{}\" [", pass.name);
        let line = dot
            .lines()
            .find(|l| l.trim_start().starts_with(&node))
            .unwrap_or_else(|| panic!("no node for {}:\n{dot}", pass.name));
        let culled = matches!(
            pass.name.as_str(),
            "rsm.sun"
                | "indirect.sun"
                | "indirect_reservoir.sun"
                | "occlusion"
                | "bounce2.sun"
                | "bounce3.sun"
        );
        assert_eq!(line.contains("style=dashed"), culled, "{line}");
        if pass.name == "occlusion" {
            assert!(
                line.contains("tooltip=\"disabled: (`rsm.enabled` and `rsm.occlusion`)"),
                "{line}"
            );
        } else if culled {
            assert!(
                line.contains("tooltip=\"disabled for light `sun`: (`rsm.enabled` and"),
                "{line}"
            );
        } else {
            assert!(line.contains("fillcolor=lightblue"), "{line}");
        }
    }
    // Every texture is a node, and the edges follow the reads and writes.
    for r in &g.resources {
        if r.kind.is_texture() {
            assert!(dot.contains(&format!("\"res:{}\" [", r.name)), "{}", r.name);
        }
    }
    assert!(dot.contains("\"pass:gbuffer\" -> \"res:gbuffer.albedo\";"));
    // The gather reads the bounces' total, which is the map itself with rsm.bounces 1.
    assert!(dot.contains("\"res:rsm.sun.total3\" -> \"pass:indirect.sun\";"));
    assert!(dot.contains("\"res:rsm.sun.flux\" -> \"pass:bounce2.sun\";"));
    assert!(dot.contains("\"res:hdr\" -> \"pass:display\" [style=bold, label=\"view final\"];"));
    // Unused RSM textures are dashed.
    let flux = dot
        .lines()
        .find(|l| l.trim_start().starts_with("\"res:rsm.sun.flux\" ["))
        .expect("rsm.sun.flux node");
    assert!(flux.contains("style=dashed"), "{flux}");
}

#[test]
fn dot_of_the_albedo_view() {
    let g = graph("pipelines/rsm.ron");
    let p = plan(&g, Some("albedo"), &[]);
    let dot = to_dot(&g, &p);
    let running: Vec<&str> = dot
        .lines()
        .filter(|l| l.contains("fillcolor=lightblue"))
        .collect();
    assert_eq!(running.len(), 2, "{running:#?}");
    assert!(running[0].contains("label=\"0. gbuffer\\nraster(camera)\""));
    assert!(running[1].contains("label=\"1. display\\nfullscreen\""));
}

/// The seed pipeline compiled for scenes with no light, one light of each kind, and a mix where
/// the point light has `indirect: false`: which per-light passes exist, and why the others do not.
#[test]
fn snapshots_per_scene_lights() {
    let rel = "pipelines/rsm.ron";
    let sun = SceneLight::new("sun", LightKind::Directional, &["indirect"]);
    let lamp = SceneLight::new("lamp", LightKind::Spot, &["indirect"]);
    let bulb = SceneLight::new("bulb", LightKind::Point, &["indirect"]);
    let dim_bulb = SceneLight::new("bulb", LightKind::Point, &[]);
    let scenes: [(&str, Vec<SceneLight>); 5] = [
        ("rsm_no_light", vec![]),
        ("rsm_directional", vec![sun.clone()]),
        ("rsm_spot", vec![lamp.clone()]),
        ("rsm_point", vec![bulb]),
        ("rsm_mixed", vec![sun, lamp, dim_bulb]),
    ];
    for (name, lights) in scenes {
        let g = graph_for_lights(rel, &text(rel), &lights);
        let dump = plan(&g, None, &[]).dump(&g);
        // Without a point light no cube pass is scheduled; with one, its maps are cubes.
        let has_point = lights.iter().any(|l| l.kind == LightKind::Point);
        assert_eq!(dump.contains("raster(light point)"), has_point, "{name}");
        insta::assert_snapshot!(name, dump);
    }
}

/// The default pipeline in a scene with no light: the grid's gather is an accumulation no light
/// reaches, which the frame clears, and its history (the gradients read last frame's gather) is
/// those zeros rather than a refusal.
#[test]
fn the_default_compiles_for_a_scene_with_no_light() {
    let rel = "pipelines/converge.ron";
    let g = graph_for_lights(rel, &text(rel), &[]);
    let gather = g
        .resources
        .iter()
        .find(|r| r.name == "indirect.lowres")
        .expect("the grid's gather");
    assert!(gather.cleared.is_some(), "no light writes it: cleared");
    let history = g
        .resources
        .iter()
        .find(|r| r.name == "indirect.lowres@last_frame")
        .expect("its history, which the gradients read");
    assert!(history.history_of.is_some());
    let dump = plan(&g, None, &[]).dump(&g);
    assert!(dump.contains("gradient"), "{dump}");
}

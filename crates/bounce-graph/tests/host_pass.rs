//! Host passes in the graph: a pass with a kernel's name and no shader. Its bindings are reads
//! and its one write like any pass's, its `params` are declared parameters and its dependency,
//! a disabled one falls back, and fields it has not are refused at their line.

mod common;

use bounce_graph::SceneLight;
use bounce_graph::depends::Dependency;
use bounce_graph::graph::PassKind;
use bounce_graph::resolve;
use common::{compose, graph_from_text, pass, plan, resource};

const HOST: &str = r#"Pipeline(
    parameters: {
        "k.on": Bool(default: true, label: "On"),
        "k.quality": Enum(default: "high", options: ["high", "fast"], label: "Quality"),
    },
    resources: {
        "camera": Builtin(Camera),
        "a": Texture(format: Rgba32Float, size: Output(1.0)),
        "b": Texture(format: Rgba32Float, size: Output(1.0)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    },
    passes: [
        Raster(name: "draw", view: Camera, shader: "s.wgsl", writes: ["a"],
            bind: { "camera": "camera" }),
        Host(name: "denoise", kernel: "k", writes: ["b"],
            enabled_if: Param("k.on"), fallback: Forward(from: "a", to: "b"),
            bind: { "color": "a", "output": "b" }, params: { "quality": "k.quality" }),
        Fullscreen(name: "show", shader: "d.wgsl", writes: ["output"], bind: { "src": "b" }),
    ],
    views: { "final": (resource: "output") },
)"#;

#[test]
fn a_host_pass_reads_its_bindings_and_depends_on_its_params() {
    let g = graph_from_text("p.ron", HOST);
    let p = &g.passes[pass(&g, "denoise")];
    assert_eq!(
        p.kind,
        PassKind::Host {
            kernel: "k".to_owned(),
            params: vec![("quality".to_owned(), "k.quality".to_owned())],
            once_settled: None,
        }
    );
    assert_eq!(p.reads, vec![resource(&g, "a")]);
    assert_eq!(p.writes, vec![resource(&g, "b")]);
    let planned = plan(&g, None, &[]);
    let order: Vec<&str> = planned
        .steps
        .iter()
        .filter_map(|s| match s {
            bounce_graph::plan::PlannedStep::Pass { pass, .. } => {
                Some(g.passes[*pass].name.as_str())
            }
            _ => None,
        })
        .collect();
    assert_eq!(order, ["draw", "denoise", "show"]);
    let deps = planned
        .steps
        .iter()
        .zip(planned.dependencies.iter())
        .find(|(s, _)| {
            matches!(s, bounce_graph::plan::PlannedStep::Pass { pass, .. }
                if g.passes[*pass].name == "denoise")
        })
        .map(|(_, d)| d)
        .expect("the host pass is planned");
    assert!(
        deps.direct
            .contains(&Dependency::Params(vec!["k.quality".to_owned()])),
        "{:?}",
        deps.direct
    );
    let dump = planned.dump(&g);
    assert!(dump.contains("denoise [host k] (on the CPU"), "{dump}");
}

#[test]
fn a_disabled_host_pass_falls_back_and_is_culled() {
    let g = graph_from_text("p.ron", HOST);
    let planned = plan(&g, None, &["k.on=false"]);
    let names: Vec<String> = planned
        .steps
        .iter()
        .filter_map(|s| match s {
            bounce_graph::plan::PlannedStep::Pass { pass, .. } => {
                Some(g.passes[*pass].name.clone())
            }
            _ => None,
        })
        .collect();
    assert_eq!(names, ["draw", "show"]);
}

#[test]
fn an_undeclared_param_and_a_foreign_field_are_errors() {
    let text = HOST.replace("\"quality\": \"k.quality\"", "\"quality\": \"k.qualty\"");
    let loaded = compose(&[("p.ron", &text)], "p.ron").unwrap_or_else(|e| panic!("{e}"));
    let e = resolve(&loaded, &SceneLight::probe())
        .err()
        .map(|e| e.to_string());
    let e = e.unwrap_or_default();
    assert!(
        e.contains("k.qualty") && e.contains("in `params` of `denoise`"),
        "{e}"
    );

    let text = HOST.replace("kernel: \"k\",", "kernel: \"k\", shader: \"x.wgsl\",");
    let e = compose(&[("p.ron", &text)], "p.ron")
        .err()
        .map(|e| e.to_string());
    assert!(
        e.unwrap_or_default().contains("shader"),
        "a host pass has no shader"
    );

    let child = r#"Pipeline(extends: "p.ron", patch: { "denoise": (entry: "main") })"#;
    let e = compose(&[("p.ron", HOST), ("c.ron", child)], "c.ron")
        .err()
        .map(|e| e.to_string());
    let e = e.unwrap_or_default();
    assert!(e.contains("a host pass has no `entry` to patch"), "{e}");
}

#[test]
fn once_settled_names_a_bool_parameter_and_is_a_dependency() {
    let with = |param: &str| {
        HOST.replace(
            "kernel: \"k\",",
            &format!("kernel: \"k\", once_settled: \"{param}\","),
        )
    };
    let g = graph_from_text("p.ron", &with("k.on"));
    let p = &g.passes[pass(&g, "denoise")];
    assert!(
        matches!(&p.kind, PassKind::Host { once_settled: Some(n), .. } if n == "k.on"),
        "{:?}",
        p.kind
    );
    let planned = plan(&g, None, &[]);
    let deps = planned
        .steps
        .iter()
        .zip(planned.dependencies.iter())
        .find(|(s, _)| {
            matches!(s, bounce_graph::plan::PlannedStep::Pass { pass, .. }
                if g.passes[*pass].name == "denoise")
        })
        .map(|(_, d)| d)
        .expect("the host pass is planned");
    // Its switch is a dependency as its settings are: turning it on or off reruns the pass.
    let params = vec!["k.quality".to_owned(), "k.on".to_owned()];
    assert!(
        deps.direct.contains(&Dependency::Params(params)),
        "{:?}",
        deps.direct
    );
    for (param, says) in [("k.quality", "must be a Bool"), ("k.of", "k.of")] {
        let loaded = compose(&[("p.ron", &with(param))], "p.ron").unwrap_or_else(|e| panic!("{e}"));
        let e = resolve(&loaded, &SceneLight::probe())
            .err()
            .map(|e| e.to_string());
        let e = e.unwrap_or_default();
        assert!(
            e.contains(says) && e.contains("once_settled"),
            "{param}: {e}"
        );
    }
}

//! Frame-to-frame state in the graph: `NAME@last_frame` is a resource of its own with no writer,
//! its texture and it are never shared, the plan lists the copy, the frame keeps the writer of a
//! texture whose history it reads, and the mistakes are errors at their line.

mod common;

use bounce_graph::{GraphError, SceneLight, parse_with, resolve};
use common::{at, graph_from_text, plan, resource};

const REL: &str = "history.ron";

/// A pass that blends this frame's `fresh` into `sum` with `sum@last_frame`; `extra` goes into
/// its `bind` map.
fn pipeline(extra: &str) -> String {
    format!(
        r#"Pipeline(
    resources: {{
        "frame": Builtin(Frame),
        "fresh": Texture(format: Rgba32Float, size: Output(1.0)),
        "sum": Texture(format: Rgba32Float, size: Output(1.0)),
        "output": Texture(format: Rgba8Unorm, size: Output(1.0)),
    }},
    passes: [
        Compute(name: "noise", shader: "n.wgsl", dispatch: PerTexel("fresh"), writes: ["fresh"],
            bind: {{ "frame": "frame", "out": "fresh" }}),
        Compute(name: "blend", shader: "b.wgsl", dispatch: PerTexel("sum"), writes: ["sum"],
            bind: {{ "now": "fresh", "out": "sum", {extra} }}),
        Fullscreen(name: "display", shader: "d.wgsl", writes: ["output"], bind: {{ "src": "@view" }}),
    ],
    views: {{ "sum": (resource: "sum"), "fresh": (resource: "fresh") }},
)"#
    )
}

fn resolve_errors(text: &str) -> Vec<GraphError> {
    let loaded = parse_with(bounce_graph::SourceFile::new(REL, text.to_owned()), &|_| {
        Err(std::io::Error::other("no includes"))
    })
    .expect("parses");
    match resolve(&loaded, &SceneLight::probe()) {
        Ok(_) => panic!("should not resolve"),
        Err(e) => e.0,
    }
}

#[test]
fn a_history_is_its_own_unshared_texture_copied_after_the_frame() {
    let text = pipeline(r#""history": "sum@last_frame""#);
    let g = graph_from_text(REL, &text);
    let sum = resource(&g, "sum");
    let hist = resource(&g, "sum@last_frame");
    assert_eq!(g.resources[hist].history_of, Some(sum));
    assert_eq!(g.writer[hist], None, "no pass writes a history");
    let p = plan(&g, None, &[]);
    assert_eq!(p.history.len(), 1);
    let copy = p.history[0];
    assert_eq!((copy.source, copy.history), (sum, hist));
    assert_ne!(copy.from, copy.to);
    for id in [copy.from, copy.to] {
        assert_eq!(
            p.physical[id].residents.len(),
            1,
            "{:?}",
            p.physical[id].residents
        );
    }
    assert!(p.physical[copy.to].usage.history);
    let dump = p.dump(&g);
    assert!(
        dump.contains("history (copied after each frame that writes it):"),
        "{dump}"
    );
    assert!(dump.contains("sum -> sum@last_frame"), "{dump}");
}

#[test]
fn reading_a_history_keeps_the_writer_of_its_texture() {
    // The view shows `fresh`, whose pass reads the history of `sum`: nothing of this frame reads
    // `sum` itself, but `blend` runs to write it for the next frame.
    let text = pipeline(r#""history": "sum@last_frame""#).replace(
        r#"bind: { "frame": "frame", "out": "fresh" }"#,
        r#"bind: { "frame": "frame", "out": "fresh", "echo": "sum@last_frame" }"#,
    );
    let g = graph_from_text(REL, &text);
    let p = plan(&g, Some("fresh"), &[]);
    let blend = common::pass(&g, "blend");
    assert!(
        p.steps.iter().any(
            |s| matches!(s, bounce_graph::plan::PlannedStep::Pass { pass, .. } if *pass == blend)
        ),
        "{}",
        p.dump(&g)
    );
    assert_eq!(p.history.len(), 1);
}

#[test]
fn the_history_of_a_texture_no_pass_writes_is_an_error_at_its_line() {
    // A texture declared, but written by no pass.
    let text = pipeline(r#""history": "unwritten@last_frame""#).replace(
        r#""output": Texture(format: Rgba8Unorm, size: Output(1.0)),"#,
        r#""output": Texture(format: Rgba8Unorm, size: Output(1.0)),
        "unwritten": Texture(format: Rgba32Float, size: Output(1.0)),"#,
    );
    let errors = resolve_errors(&text);
    assert_eq!(errors.len(), 1, "{errors:#?}");
    let message = errors[0].to_string();
    let location = at(REL, &text, &["name: \"blend\"", "\"unwritten@last_frame\""]);
    assert!(message.starts_with(&format!("{location}: ")), "{message}");
    assert!(message.contains("which no pass writes"), "{message}");
}

#[test]
fn a_history_of_an_unknown_name_or_written_by_a_pass_is_an_error() {
    let text = pipeline(r#""history": "summ@last_frame""#);
    let errors = resolve_errors(&text);
    assert!(
        errors.iter().any(
            |e| matches!(e, GraphError::UnknownResource { resource, .. } if resource == "summ")
        ),
        "{errors:#?}"
    );
    let text = pipeline(r#""history": "sum@last_frame""#).replace(
        r#"writes: ["fresh"],
            bind: { "frame": "frame", "out": "fresh" }"#,
        r#"writes: ["fresh", "sum@last_frame"],
            bind: { "frame": "frame", "out": "fresh", "h": "sum@last_frame" }"#,
    );
    let errors = resolve_errors(&text);
    assert!(
        errors
            .iter()
            .any(|e| e.to_string().contains("a previous frame's texture")),
        "{errors:#?}"
    );
}

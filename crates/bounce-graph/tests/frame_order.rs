//! pipelines/converge.ron lists the frame's passes in the order they run, and says at which
//! places each light's passes run (`// per light: a.L, b.L`): the compiled plan must run them in
//! that order, so the file cannot drift from the frame.

mod common;

use common::{graph, plan, text};

const CONVERGE: &str = "pipelines/converge.ron";

/// The passes the file declares, in its order, with each `// per light:` line spelled for the
/// light `light`.
fn declared_order(rel: &str, light: &str) -> Vec<String> {
    // As composed: the file's own passes, the templates not yet instantiated.
    let loaded = common::loaded(rel);
    let own: Vec<&str> = loaded
        .pipeline
        .passes
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    let templates: Vec<&str> = loaded
        .pipeline
        .templates
        .iter()
        .flat_map(|t| t.passes.iter().map(|p| p.name.as_str()))
        .collect();
    let mut order = Vec::new();
    for line in text(rel).lines() {
        let line = line.trim();
        if let Some(list) = line.strip_prefix("// per light:") {
            for name in list.split(',').map(str::trim) {
                let spelled = name
                    .strip_suffix(".L")
                    .unwrap_or_else(|| panic!("`{name}`: a per-light pass is spelled `name.L`"));
                let template = format!("{spelled}.{{light}}");
                assert!(
                    templates.contains(&template.as_str()),
                    "`{name}` in {rel} is no template pass: {templates:?}"
                );
                order.push(format!("{spelled}.{light}"));
            }
        } else if let Some(name) = line
            .split("(name: \"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            && own.contains(&name)
        {
            order.push(name.to_owned());
        }
    }
    assert_eq!(
        order.iter().filter(|n| own.contains(&n.as_str())).count(),
        own.len(),
        "every pass of {rel} is declared once: {order:?}"
    );
    order
}

#[test]
fn the_default_pipeline_runs_its_passes_in_the_order_it_declares_them() {
    let declared = declared_order(CONVERGE, "sun");
    let g = graph(CONVERGE);
    let mut seen: Vec<String> = Vec::new();
    for (view, sets) in [
        (None, &[][..]),
        (None, &["rsm.occlusion=true"]),
        (None, &["rsm.bounces=3"]),
        (None, &["rsm.bounces=3", "rsm.occlusion=true"]),
        (None, &["edge.enabled=false"]),
        (None, &["denoise.enabled=false"]),
        (None, &["reuse.enabled=true"]),
        (None, &["reuse.enabled=true", "rsm.occlusion=true"]),
        // The views with anti-aliased images of their own.
        (Some("direct"), &[]),
        (Some("indirect"), &[]),
        // The frame's sum, which the colour history adds up itself: without it, and its view.
        (None, &["taa.enabled=false"]),
        (Some("final-frame"), &[]),
    ] {
        let planned: Vec<String> = plan(&g, view, sets)
            .pass_names(&g)
            .into_iter()
            .map(str::to_owned)
            .collect();
        let expected: Vec<String> = declared
            .iter()
            .filter(|n| planned.contains(n))
            .cloned()
            .collect();
        assert_eq!(
            planned, expected,
            "with {sets:?} ({view:?}) the plan runs the passes in another order than {CONVERGE} declares"
        );
        seen.extend(planned);
    }
    // Every pass the file lists runs in one of these frames, so no line of it goes unchecked.
    for name in &declared {
        assert!(
            seen.contains(name),
            "`{name}` runs in none of the frames checked"
        );
    }
}

fn pass_of(g: &bounce_graph::Graph, name: &str) -> bounce_graph::PassId {
    g.pass_id(name)
        .unwrap_or_else(|| panic!("no pass `{name}`"))
}

/// The diagram at the top of the file: the comment lines between its first two `//` lines.
fn header_diagram(rel: &str) -> Vec<String> {
    text(rel)
        .lines()
        .skip_while(|l| l.trim() != "//")
        .skip(1)
        .take_while(|l| l.trim() != "//")
        .map(|l| l.trim_start_matches("//   ").to_owned())
        .collect()
}

#[test]
fn the_frame_diagram_of_the_file_and_the_docs_follow_the_declared_order() {
    let diagram = header_diagram(CONVERGE);
    assert!(diagram.len() > 5, "{diagram:?}");
    let declared = declared_order(CONVERGE, "sun");
    let g = graph(CONVERGE);
    // Every pass name the diagram mentions, in its order, as the plan names it for `sun`.
    let mut named: Vec<String> = Vec::new();
    for word in diagram
        .iter()
        .flat_map(|l| l.split(|c: char| c.is_whitespace() || ",;()".contains(c)))
    {
        let name = match word.strip_suffix(".L") {
            Some(base) => format!("{base}.sun"),
            None => word.to_owned(),
        };
        if declared.contains(&name) && !named.contains(&name) {
            named.push(name);
        }
    }
    let position = |n: &String| declared.iter().position(|d| d == n);
    let positions: Vec<Option<usize>> = named.iter().map(position).collect();
    assert!(
        positions.windows(2).all(|w| w[0] < w[1]),
        "the diagram of {CONVERGE} names the passes in another order than the file: {named:?}"
    );
    for pass in declared
        .iter()
        .filter(|n| g.pass_light(pass_of(&g, n)).is_none())
    {
        assert!(named.contains(pass), "the diagram leaves out `{pass}`");
    }
    // docs/pipeline-format.md shows the same diagram.
    let docs = text("docs/pipeline-format.md");
    let block = docs
        .split("## The default pipeline's frame")
        .nth(1)
        .and_then(|s| s.split("```text\n").nth(1))
        .and_then(|s| s.split("```").next())
        .expect("docs/pipeline-format.md shows the default pipeline's frame");
    let shown: Vec<&str> = block.lines().collect();
    assert_eq!(
        shown, diagram,
        "docs/pipeline-format.md and {CONVERGE} show different frames"
    );
}

//! pipelines/converge.ron lists the frame's passes in the order they run, and says at which
//! places each light's passes run (`// per light: a.L, b.L`): the compiled plan must run them in
//! that order, so the file cannot drift from the frame.

mod common;

use common::{graph, plan, text};

const CONVERGE: &str = "pipelines/converge.ron";

/// The passes the file declares, in its order, with each `// per light:` line spelled for the
/// light `light`.
fn declared_order(rel: &str, light: &str) -> Vec<String> {
    let g = graph(rel);
    let own: Vec<&str> = g
        .loaded
        .pipeline
        .passes
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    let templates: Vec<&str> = g
        .loaded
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
    for sets in [
        &[][..],
        &["rsm.occlusion=true"],
        &["rsm.bounces=3"],
        &["rsm.bounces=3", "rsm.occlusion=true"],
        &["edge.enabled=false"],
        &["denoise.enabled=false"],
    ] {
        let planned: Vec<String> = plan(&g, None, sets)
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
            "with {sets:?} the plan runs the passes in another order than {CONVERGE} declares"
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

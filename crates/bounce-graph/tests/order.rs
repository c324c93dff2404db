//! Order: a topological sort of the steps, ties broken by declaration order.

mod common;

use common::{graph, graph_from_text, plan, text};

#[test]
fn a_pipeline_declared_out_of_dependency_order_is_sorted() {
    let g = graph("tests/fixtures/valid/out_of_order.ron");
    let names: Vec<&str> = g.passes.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["display", "mix", "copy_y", "fill_y0", "fill_x"]);
    let p = plan(&g, None, &[]);
    // fill_y0 (declared 3rd) beats fill_x (4th); then copy_y (2nd) is ready and is declared
    // before fill_x, so it runs before it although fill_x was ready first.
    assert_eq!(
        p.pass_names(&g),
        ["fill_y0", "copy_y", "fill_x", "mix", "display"]
    );
}

#[test]
fn ties_are_broken_by_declaration_order() {
    // The same graph with the two fills swapped in the file: fill_x now comes first.
    let rel = "tests/fixtures/valid/out_of_order.ron";
    let original = text(rel);
    let fill_y0 = original
        .lines()
        .skip_while(|l| !l.contains("name: \"fill_y0\""))
        .take(2)
        .collect::<Vec<_>>()
        .join("\n");
    let fill_x = original
        .lines()
        .skip_while(|l| !l.contains("name: \"fill_x\""))
        .take(2)
        .collect::<Vec<_>>()
        .join("\n");
    let swapped = original
        .replace(&fill_y0, "@@Y0@@")
        .replace(&fill_x, &fill_y0)
        .replace("@@Y0@@", &fill_x);
    assert_ne!(swapped, original);
    let g = graph_from_text(rel, &swapped);
    let p = plan(&g, None, &[]);
    assert_eq!(
        p.pass_names(&g),
        ["fill_x", "fill_y0", "copy_y", "mix", "display"]
    );
}

#[test]
fn independent_passes_keep_the_file_order() {
    // gbuffer, shadow and rsm depend on nothing: they run as declared, whatever their names.
    let g = graph("pipelines/rsm.ron");
    let p = plan(&g, None, &[]);
    assert_eq!(
        p.pass_names(&g),
        [
            "gbuffer",
            "shadow.sun",
            "rsm.sun",
            "direct.sun",
            "indirect.sun",
            "composite",
            "display"
        ]
    );
    // Declaring rsm before shadow in the template (in the file rsm.ron includes) swaps them, and
    // nothing else.
    let rel = "pipelines/parts/lights.ron";
    let text = text(rel);
    let start = text
        .find("                Raster(name: \"rsm.{light}\"")
        .expect("rsm pass");
    let end = start
        + text[start..]
            .find("                Compute(name: \"direct.{light}\"")
            .expect("direct follows rsm");
    let rsm_pass = &text[start..end];
    let shadow = text
        .find("                // Depth only")
        .expect("the shadow pass");
    let moved = format!(
        "{}{}{}{}",
        &text[..shadow],
        rsm_pass,
        &text[shadow..start],
        &text[end..]
    );
    let read = |path: &std::path::Path| match path == std::path::Path::new(rel) {
        true => Ok(moved.clone()),
        false => std::fs::read_to_string(common::root().join(path)),
    };
    let loaded = bounce_graph::parse_with(common::source("pipelines/rsm.ron"), &read)
        .unwrap_or_else(|e| panic!("{e}"));
    let g = bounce_graph::resolve(&loaded, &common::sun()).unwrap_or_else(|e| panic!("{e}"));
    let p = plan(&g, None, &[]);
    assert_eq!(
        p.pass_names(&g),
        [
            "gbuffer",
            "rsm.sun",
            "shadow.sun",
            "direct.sun",
            "indirect.sun",
            "composite",
            "display"
        ]
    );
}

#[test]
fn every_step_runs_after_the_producers_of_what_it_reads() {
    let g = graph("pipelines/rsm.ron");
    for sets in [&[][..], &["rsm.enabled=false"][..]] {
        let p = plan(&g, None, sets);
        let names = p.pass_names(&g);
        let position = |n: &str| names.iter().position(|x| *x == n);
        for (i, name) in names.iter().enumerate() {
            let id = common::pass(&g, name);
            for &r in &g.passes[id].reads {
                if let Some(w) = g.writer[p.alias[r]]
                    && let Some(j) = position(&g.passes[w].name)
                {
                    assert!(
                        j < i,
                        "{name} runs before its producer {}",
                        g.passes[w].name
                    );
                }
            }
        }
    }
}

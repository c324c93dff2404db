//! The shipped pipelines: the default and the seed share their parts and extend neither, the small
//! variants extend the seed, and the README's example of a pipeline of one's own composes.

mod common;

use bounce_graph::{SourceFile, resolve};
use common::plan;
use std::path::Path;

#[test]
fn the_shipped_pipelines_share_parts_and_the_small_variants_extend_rsm() {
    let parts = [
        "pipelines/parts/gbuffer.ron",
        "pipelines/parts/lights.ron",
        "pipelines/parts/display.ron",
    ];
    // Neither the default nor the seed pipeline is a diff of the other: both include the parts.
    for rel in ["pipelines/rsm.ron", "pipelines/converge.ron"] {
        let loaded = common::loaded(rel);
        let mut files: Vec<&Path> = parts.iter().map(Path::new).collect();
        files.push(Path::new(rel));
        assert_eq!(loaded.files(), files, "{rel}");
    }
    for rel in [
        "pipelines/rsm_interpolated.ron",
        "pipelines/direct_only.ron",
    ] {
        let loaded = common::loaded(rel);
        let mut files: Vec<&Path> = parts.iter().map(Path::new).collect();
        files.extend([Path::new("pipelines/rsm.ron"), Path::new(rel)]);
        assert_eq!(loaded.files(), files, "{rel}");
    }
    let g = common::graph("pipelines/rsm_interpolated.ron");
    let from = g.pass_provenance(
        g.pass_id("indirect_lowres.sun")
            .expect("the low-res gather"),
    );
    assert!(
        from.starts_with("pipelines/rsm_interpolated.ron:")
            && from.contains("(a copy of pipelines/rsm.ron:"),
        "{from}"
    );
}

/// The README's example of a user pipeline (`rsm.ron` and one more pass), read from README.md
/// so that the two cannot drift apart: the lines of its `ron` block from its first comment on.
fn readme_example() -> String {
    let readme = common::text("README.md");
    let start = readme
        .find("// pipelines/tinted.ron")
        .expect("README.md shows pipelines/tinted.ron");
    let end = readme[start..].find("```").expect("the block ends");
    readme[start..start + end].to_owned()
}

#[test]
fn the_readme_example_adds_one_pass_to_rsm() {
    let source = SourceFile::new("pipelines/tinted.ron", readme_example());
    let loaded = common::parse(source).unwrap_or_else(|e| panic!("{e}"));
    let g = resolve(&loaded, &common::sun()).unwrap_or_else(|e| panic!("{e}"));
    let p = plan(&g, None, &[]);
    let order = p.pass_names(&g);
    let index = |name: &str| order.iter().position(|p| *p == name);
    assert!(
        index("composite") < index("tint") && index("tint") < index("display"),
        "{order:?}"
    );
    let dump = p.dump(&g);
    // Line 6 of the block: its comment, `Pipeline(`, `extends`, `resources`, `insert`, the pass.
    assert!(dump.contains("from: pipelines/tinted.ron:6"), "{dump}");
}

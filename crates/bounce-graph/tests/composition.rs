//! Pipelines that extend others: every kind of change by name, the order and provenance of what
//! they compose, errors located in whichever file spells the name, cycles and missing bases.
//! (Templates for several light kinds: light_templates.rs; the shipped pipelines: shipped.rs.)

mod common;

use bounce_graph::{DeclaredKind, GraphError, LoadedPipeline, Pass, resolve};
use common::{at, compose, pass_at, plan, text, the_compose_error, three_lights};
use std::path::Path;

const BASE: &str = "crates/bounce-graph/tests/fixtures/compose/base.ron";
const CHILD: &str = "crates/bounce-graph/tests/fixtures/compose/child.ron";

fn child() -> LoadedPipeline {
    common::loaded(CHILD)
}

fn pass_names(passes: &[Pass]) -> Vec<&str> {
    passes.iter().map(|p| p.name.as_str()).collect()
}

#[test]
fn a_child_adds_replaces_and_removes_parameters_resources_and_views() {
    let p = child().pipeline;
    assert_eq!(p.description, "child");
    let params: Vec<&str> = p.parameters.keys().collect();
    assert_eq!(params, ["a.enabled", "a.strength", "b.radius"]);
    match p.parameters.get("a.strength") {
        Some(bounce_graph::Parameter::Float { default, range, .. }) => {
            assert_eq!((*default, *range), (0.5, (0.0, 4.0)));
        }
        other => panic!("a.strength should be the replacement: {other:?}"),
    }
    // Replacements keep their place; additions go last; removals leave no gap.
    let resources: Vec<&str> = p.resources.keys().collect();
    assert_eq!(
        resources,
        [
            "camera", "params", "color", "blurred", "output", "sharp", "b.params"
        ]
    );
    assert!(matches!(
        p.resources.get("blurred"),
        Some(bounce_graph::Resource::Texture {
            format: bounce_graph::Format::Rgba32Float,
            ..
        })
    ));
    let views: Vec<&str> = p.views.keys().collect();
    assert_eq!(views, ["final", "sharp"]);
    assert_eq!(
        p.views.get("final").map(|v| v.mode),
        Some(bounce_graph::ViewMode::Color)
    );
}

#[test]
fn a_child_inserts_before_and_after_replaces_patches_and_appends_passes() {
    let p = child().pipeline;
    assert_eq!(
        pass_names(&p.passes),
        ["first", "scene", "sharpen", "blur", "display", "last"]
    );
    let shader = |name: &str| {
        p.passes
            .iter()
            .find(|q| q.name == name)
            .map(|q| q.shader.clone())
    };
    assert_eq!(shader("blur").as_deref(), Some("shaders/blur2.wgsl"));
    // A patch changes the fields it names and keeps the others.
    assert_eq!(shader("display").as_deref(), Some("shaders/display2.wgsl"));
    let display = p.passes.iter().find(|q| q.name == "display");
    assert_eq!(
        display.map(|d| d.bind.get("src").cloned()),
        Some(Some("@view".to_owned()))
    );
}

#[test]
fn a_child_adds_removes_and_edits_templates_and_their_passes() {
    let p = child().pipeline;
    let names: Vec<&str> = p.templates.iter().map(|t| t.name.as_str()).collect();
    assert_eq!(names, ["lights", "points"]);
    let lit = &p.templates[0];
    assert_eq!(
        pass_names(&lit.passes),
        ["shadow.{light}", "shadow2.{light}", "soft.{light}"]
    );
    let resources: Vec<&str> = lit.resources.keys().collect();
    assert_eq!(
        resources,
        ["shadow.{light}", "soft.{light}", "shadow2.{light}"]
    );
    // The copy is of the pass as patched, with the fields `with` names changed.
    match &lit.passes[1].kind {
        DeclaredKind::Raster { depth, .. } => {
            assert_eq!(lit.passes[1].shader, "shaders/shadow2.wgsl");
            assert_eq!(depth.as_deref(), Some("shadow2.{light}"));
        }
        other => panic!("the copy should be a raster pass: {other:?}"),
    }
    // Instantiated for the three kinds, the composed pipeline resolves and compiles.
    let g = resolve(&child(), &three_lights()).unwrap_or_else(|e| panic!("{e}"));
    for pass in [
        "shadow.sun",
        "shadow2.lamp",
        "soft.sun",
        "cube.bulb",
        "sharpen",
    ] {
        assert!(g.pass_id(pass).is_some(), "no pass {pass}");
    }
    assert!(g.pass_id("mask.sun").is_none() && g.pass_id("bulb.bulb").is_none());
    let dump = plan(&g, None, &[]).dump(&g);
    assert!(dump.contains("sharpen [compute]"), "{dump}");
}

#[test]
fn the_plan_says_which_file_each_pass_came_from() {
    let g = resolve(&child(), &three_lights()).unwrap_or_else(|e| panic!("{e}"));
    let (base, child) = (text(BASE), text(CHILD));
    let line = |rel: &str, text: &str, pass: &str| {
        let at = pass_at(rel, text, pass);
        at.rsplit_once(':').map(|(l, _)| l.to_owned()).unwrap_or(at)
    };
    let from = |pass: &str| g.pass_provenance(g.pass_id(pass).unwrap_or_else(|| panic!("{pass}")));
    assert_eq!(from("scene"), line(BASE, &base, "scene"));
    assert_eq!(from("sharpen"), line(CHILD, &child, "sharpen"));
    assert_eq!(from("blur"), line(CHILD, &child, "blur"));
    // Patched: declared in the base, changed in the child.
    let patch = at(CHILD, &child, &["patch:", "\"display\""]);
    let patch_line = patch
        .rsplit_once(':')
        .map_or(patch.clone(), |(l, _)| l.to_owned());
    assert_eq!(
        from("display"),
        format!("{}; patched at {patch_line}", line(BASE, &base, "display"))
    );
    // An instance's pass: its template's line, in the file of the template.
    assert_eq!(from("cube.bulb"), line(CHILD, &child, "cube.{light}"));
    let copy = from("shadow2.sun");
    assert!(
        copy.starts_with(&line(CHILD, &child, "shadow2.{light}"))
            && copy.contains(&format!(
                "(a copy of {}",
                line(BASE, &base, "shadow.{light}")
            )),
        "{copy}"
    );
    let dump = plan(&g, None, &[]).dump(&g);
    let scene = format!("from: {}", line(BASE, &base, "scene"));
    assert!(dump.contains(&scene), "{dump}");
    // Every file of the chain, for hot reload, the base first.
    let loaded = common::loaded(CHILD);
    assert_eq!(loaded.files(), [Path::new(BASE), Path::new(CHILD)]);
}

#[test]
fn an_error_in_the_base_points_at_the_base() {
    let base = text(BASE).replace(
        "bind: { \"src\": \"color\", \"params\": \"params\"",
        "bind: { \"src\": \"nosuch\", \"params\": \"params\"",
    );
    let child = "Pipeline(extends: \"base.ron\", description: \"c\")";
    let loaded = compose(
        &[("p/base.ron", &base), ("p/child.ron", child)],
        "p/child.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let errors = resolve(&loaded, &three_lights())
        .expect_err("nosuch is not declared")
        .0;
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert_eq!(
        errors[0].location().to_string(),
        at("p/base.ron", &base, &["name: \"blur\"", "\"nosuch\""])
    );
    assert!(errors[0].to_string().contains("`nosuch`"), "{}", errors[0]);
}

#[test]
fn an_error_in_a_patch_or_a_copy_points_at_the_child() {
    let base = text(BASE);
    let child = r#"Pipeline(extends: "base.ron",
    patch: {
        "blur": (bind: { "src": "nosuch" }),
    },
    insert: [
        (after: "blur", copy: "blur", with: (name: "blur2",
            writes: ["missing"])),
    ],
)"#;
    let loaded = compose(
        &[("p/base.ron", &base), ("p/child.ron", child)],
        "p/child.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let errors = resolve(&loaded, &three_lights())
        .expect_err("two unknown names")
        .0;
    let locations: Vec<String> = errors.iter().map(|e| e.location().to_string()).collect();
    assert!(
        locations.contains(&at("p/child.ron", child, &["patch:", "\"nosuch\""])),
        "{errors:#?}"
    );
    assert!(
        locations.contains(&at("p/child.ron", child, &["with:", "\"missing\""])),
        "{errors:#?}"
    );
}

#[test]
fn a_cycle_of_extends_is_an_error_naming_the_files() {
    let a = "Pipeline(\n    extends: \"b.ron\",\n)";
    let b = "Pipeline(\n    extends: \"a.ron\",\n)";
    let e = the_compose_error(compose(&[("p/a.ron", a), ("p/b.ron", b)], "p/a.ron"));
    assert!(matches!(e, GraphError::ExtendsCycle { .. }), "{e:?}");
    assert_eq!(e.location().to_string(), at("p/b.ron", b, &["\"a.ron\""]));
    assert!(
        e.to_string().contains("p/a.ron -> p/b.ron -> p/a.ron"),
        "{e}"
    );
    // A file that extends itself.
    let own = "Pipeline(extends: \"own.ron\")";
    let e = the_compose_error(compose(&[("p/own.ron", own)], "p/own.ron"));
    assert!(e.to_string().contains("p/own.ron -> p/own.ron"), "{e}");
}

#[test]
fn a_missing_base_names_the_including_file_and_line() {
    let child = "// a user's pipeline\nPipeline(\n    extends: \"../nope/rsm.ron\",\n)";
    let e = the_compose_error(compose(&[("p/user/child.ron", child)], "p/user/child.ron"));
    assert_eq!(
        e.location().to_string(),
        at("p/user/child.ron", child, &["\"../nope/rsm.ron\""])
    );
    let message = e.to_string();
    assert!(
        message.contains("cannot read `p/nope/rsm.ron`"),
        "{message}"
    );
    assert!(
        message.contains("the pipeline this file extends"),
        "{message}"
    );
}

/// A change by name that does not fit is an error in the child, at the name.
fn compose_error(child_body: &str, needles: &[&str], expected: &[&str]) {
    let base = text(BASE);
    let child = format!("Pipeline(extends: \"base.ron\",\n{child_body}\n)");
    let e = the_compose_error(compose(
        &[("p/base.ron", &base), ("p/child.ron", &child)],
        "p/child.ron",
    ));
    assert!(matches!(e, GraphError::Compose { .. }), "{e:?}");
    assert_eq!(e.location().to_string(), at("p/child.ron", &child, needles));
    for fragment in expected {
        assert!(e.to_string().contains(fragment), "{e}\nlacks: {fragment}");
    }
}

#[test]
fn adding_a_name_the_base_declares_is_an_error() {
    let base = text(BASE);
    let declared = at("p/base.ron", &base, &["\"a.strength\""]);
    compose_error(
        "parameters: { \"a.strength\": Float(default: 1.0, range: (0.0, 2.0), label: \"S\") },",
        &["\"a.strength\""],
        &[
            "parameter `a.strength` is already declared",
            &format!("(at {declared})"),
            "`replace`",
        ],
    );
    compose_error(
        "passes: [Compute(name: \"blur\", shader: \"x.wgsl\", dispatch: Workgroups(1, 1, 1), writes: [])],",
        &["\"blur\""],
        &["pass `blur` is already declared"],
    );
    compose_error(
        "views: { \"color\": (resource: \"color\") },",
        &["\"color\""],
        &["view `color` is already declared"],
    );
    compose_error(
        "edit_templates: [(templates: [\"lights\"], resources: { \"mask.{light}\": Sampler(Linear) })],",
        &["\"mask.{light}\""],
        &["resource `mask.{light}` of template `lights` is already declared"],
    );
}

#[test]
fn replacing_removing_or_patching_a_name_the_base_lacks_is_an_error() {
    compose_error(
        "replace: (parameters: { \"a.strenght\": Bool(default: true, label: \"typo\") }),",
        &["\"a.strenght\""],
        &[
            "parameter `a.strenght` is not declared, so `replace` cannot name it",
            "declare it in `parameters`",
        ],
    );
    compose_error(
        "remove: (resources: [\"nosuch\"]),",
        &["\"nosuch\""],
        &["resource `nosuch` is not declared, so `remove` cannot name it"],
    );
    compose_error(
        "patch: { \"blurr\": (shader: \"x.wgsl\") },",
        &["\"blurr\""],
        &["pass `blurr` is not declared, so `patch` cannot name it"],
    );
    compose_error(
        "insert: [(after: \"nosuch\", passes: [])],",
        &["\"nosuch\""],
        &["pass `nosuch` is not declared, so `insert` cannot name it"],
    );
    compose_error(
        "edit_templates: [(templates: [\"lights\"], remove: (passes: [\"shadow\"]))],",
        &["\"shadow\""],
        &["pass `shadow` of template `lights` is not declared"],
    );
    compose_error(
        "edit_templates: [(templates: [\"nosuch\"])],",
        &["\"nosuch\""],
        &["template `nosuch` is not declared, so `edit_templates` cannot name it"],
    );
}

#[test]
fn a_patch_must_fit_the_pass() {
    let base = text(BASE);
    let child = "Pipeline(extends: \"base.ron\",\n    patch: {\n        \"blur\": (bind: { \"source\": \"color\" }),\n    },\n)";
    let e = the_compose_error(compose(
        &[("p/base.ron", &base), ("p/child.ron", child)],
        "p/child.ron",
    ));
    assert_eq!(
        e.location().to_string(),
        at("p/child.ron", child, &["\"blur\""])
    );
    assert!(e.to_string().contains("binds no `source`"), "{e}");
    let child = "Pipeline(extends: \"base.ron\", patch: { \"blur\": (view: Camera) })";
    let e = the_compose_error(compose(
        &[("p/base.ron", &base), ("p/child.ron", child)],
        "p/child.ron",
    ));
    assert!(
        e.to_string().contains("a compute pass has no `view`"),
        "{e}"
    );
}

#[test]
fn shaders_of_a_base_in_another_folder_stay_relative_to_it() {
    let base = text(BASE);
    let child =
        "Pipeline(extends: \"../base.ron\",\n    patch: { \"blur\": (shader: \"own.wgsl\") })";
    let loaded = compose(
        &[("p/base.ron", &base), ("p/user/child.ron", child)],
        "p/user/child.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let shader = |name: &str| {
        loaded
            .pipeline
            .passes
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.shader.clone())
    };
    // Seen from p/user/: the base's `shaders/scene.wgsl` is `../shaders/scene.wgsl`.
    assert_eq!(shader("scene").as_deref(), Some("../shaders/scene.wgsl"));
    assert_eq!(shader("blur").as_deref(), Some("own.wgsl"));
    let template_shader = loaded.pipeline.templates[0].passes[0].shader.clone();
    assert_eq!(template_shader, "../shaders/shadow.wgsl");
    assert_eq!(
        loaded.files(),
        [Path::new("p/base.ron"), Path::new("p/user/child.ron")]
    );
}

#[test]
fn a_chain_of_three_files_composes_in_order() {
    let base = text(BASE);
    let middle = "Pipeline(extends: \"base.ron\", description: \"middle\",\n    parameters: { \"m\": Bool(default: true, label: \"M\") })";
    let top = "Pipeline(extends: \"middle.ron\",\n    remove: (parameters: [\"m\"]),\n    replace: (parameters: { \"gone\": Bool(default: false, label: \"G\") }))";
    let loaded = compose(
        &[
            ("p/base.ron", &base),
            ("p/middle.ron", middle),
            ("p/top.ron", top),
        ],
        "p/top.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.pipeline.description, "middle");
    let params: Vec<&str> = loaded.pipeline.parameters.keys().collect();
    assert_eq!(params, ["a.enabled", "a.strength", "gone"]);
    assert_eq!(loaded.files().len(), 3);
    // An error about a name the base declares and the top replaced points at the top.
    let top_bad = top.replace("Bool(default: false", "Int(default: 9, range: (0, 1)");
    let loaded = compose(
        &[
            ("p/base.ron", &base),
            ("p/middle.ron", middle),
            ("p/top.ron", &top_bad),
        ],
        "p/top.ron",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let errors = resolve(&loaded, &[])
        .expect_err("default outside its range")
        .0;
    assert_eq!(
        errors[0].location().to_string(),
        at("p/top.ron", &top_bad, &["replace:", "\"gone\""]),
        "{errors:#?}"
    );
}

#[test]
fn a_file_says_how_its_effects_are_chosen_and_a_child_keeps_or_changes_it() {
    let auto = |x: f64| bounce_graph::EffectsSetting::Auto {
        budget_x: Some(x),
        budget_ms: None,
    };
    let base = text(BASE).replacen(
        "Pipeline(",
        "Pipeline(\n    effects: Auto(budget_x: 2.5),",
        1,
    );
    let composed = |child: &str| {
        compose(
            &[("p/base.ron", &base), ("p/child.ron", child)],
            "p/child.ron",
        )
        .expect("composes")
        .pipeline
        .effects
    };
    assert_eq!(composed("Pipeline(extends: \"base.ron\")"), auto(2.5));
    assert_eq!(
        composed("Pipeline(extends: \"base.ron\", effects: Auto(budget_x: 1.0))"),
        auto(1.0)
    );
    assert_eq!(
        composed("Pipeline(extends: \"base.ron\", effects: Manual)"),
        bounce_graph::EffectsSetting::Manual
    );
    assert_eq!(
        common::loaded(BASE).pipeline.effects,
        bounce_graph::EffectsSetting::Manual
    );
    compose_error(
        "effects: Auto(budget_x: 2.0, budget_ms: 40.0),",
        &["Auto(budget_x: 2.0"],
        &["`effects`: give budget_x or budget_ms, not both"],
    );
    compose_error(
        "effects: Auto(budget_ms: -3.0),",
        &["Auto(budget_ms"],
        &["`effects`: the budget must be a positive number, not -3"],
    );
}

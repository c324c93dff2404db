//! `--effects auto` while the scene moves: the estimates are made again whenever a light or an
//! object has moved far, and the choice switches with the scene, once
//! (docs/effects.md#while-the-scene-moves).

/// The lid of cornell_box_lid.ron slides off the sun-lit box, 43.75 mm a frame. Closed, nothing
/// the camera sees is lit: every estimate is 0 and no effect is worth anything. Open, the
/// VPLs' visibility blocks about a fifth of the indirect light. The budget fits every
/// configuration (1e9 ms), so timing cannot decide the choice, only the estimates do: of equal
/// estimated errors the fewest effects win, not the cheapest measured, and a previous choice
/// is replaced only for one better by the hysteresis' margin (0.05 of the light).
fn the_choice_switches_once_as_the_roof_opens_to_the_sun() {
    let dir = crate::common::scratch("effects_running");
    let (out_png, report) = (dir.join("lid.png"), dir.join("lid.json"));
    let out = crate::common::run::bounce(&[
        "render",
        "--pipeline",
        "pipelines/rsm.ron",
        "--scene",
        "assets/scenes/cornell_box_lid.ron",
        "--size",
        "64x36",
        "--frames",
        "16",
        "--time-step",
        "0.25",
        "--effects",
        "auto",
        "--budget-ms",
        "1000000000",
        "--calibration-frames",
        "1",
        "--out",
        out_png.to_str().expect("path"),
        "--report",
        report.to_str().expect("path"),
    ]);
    let err = crate::common::stderr(&out);
    assert!(out.status.success(), "{err}");
    let text = std::fs::read_to_string(&report).expect("the report");
    let json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let effects = &json["effects"];
    let config = |v: &serde_json::Value| (v["rsm.occlusion"].clone(), v["rsm.bounces"].clone());
    let none = (false.into(), 1.into());
    assert_eq!(config(&effects["first"]), none, "closed: {text}");
    let first = &effects["first"];
    assert_eq!(first["blocked_share"].as_f64(), Some(0.0), "{text}");
    assert_eq!(
        first["bounce_relative_to_first"][0].as_f64(),
        Some(0.0),
        "{text}"
    );
    // Estimated again past 103 mm (a tenth of the scene's diagonal): every third frame, five
    // times in the 15 steps, and never on a frame between.
    let again = effects["estimated_again"].as_array().expect("estimates");
    let times: Vec<f64> = again.iter().filter_map(|e| e["time"].as_f64()).collect();
    assert_eq!(times, [0.75, 1.5, 2.25, 3.0, 3.75], "{text}");
    // Open, visibility is worth something (and more than the margin) at every estimate.
    for e in again {
        let blocked = e["blocked_share"].as_f64().expect("blocked");
        assert!(blocked > 0.1, "{e}");
    }
    // And a second bounce carries more than the 0.01 worth any cost at some of them: without
    // the hysteresis' margin the choice would switch again, to two bounces.
    let second = |e: &serde_json::Value| {
        let r: Vec<f64> = e["bounce_relative_to_first"]
            .as_array()
            .expect("ratios")
            .iter()
            .filter_map(|v| v.as_f64())
            .collect();
        r[0] / (1.0 + r.iter().sum::<f64>())
    };
    assert!(
        again.iter().any(|e| second(e) > 0.01 && second(e) < 0.05),
        "the hysteresis is what holds it: {text}"
    );
    let switches = effects["switches"].as_array().expect("switches");
    assert_eq!(switches.len(), 1, "once, not back and forth: {text}");
    let s = &switches[0];
    assert_eq!(
        s["time"].as_f64(),
        Some(0.75),
        "at the first estimate: {text}"
    );
    assert_eq!(config(&s["from"]), none, "{text}");
    assert_eq!(s["to"]["rsm.occlusion"], true, "{text}");
    assert_eq!(config(&effects["chosen"]), config(&s["to"]), "{text}");
    assert!(err.contains("moved far"), "{err}");
}

tests!(Gpu: [the_choice_switches_once_as_the_roof_opens_to_the_sun]);

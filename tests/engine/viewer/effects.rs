//! The panel's Effects section (`bounce view --effects auto`): auto's choice is applied to the
//! frame and explained in the log, made again when an object moved far, and an explicit
//! `--set` of an effect wins (docs/effects.md#in-the-viewer).

use super::{display, scripted};
use crate::common::scratch;

const SCENE: &str = "assets/scenes/cornell_box_lid.ron";

/// The lid of cornell_box_lid.ron closed: nothing is worth anything and auto turns nothing on;
/// moved off the box at frame 3 (a scripted move, what the Objects section's fields do), the
/// estimates are made again and visibility comes on. With `--set rsm.occlusion=false` it stays
/// off, set by --set. The budget (100 seed frames) fits everything: only the estimates decide.
fn the_effects_section_chooses_and_follows_the_lid() {
    let (display, _xvfb) = display(179);
    let dir = scratch("viewer_effects");
    let auto = [
        "--scene",
        SCENE,
        "--pipeline",
        "pipelines/rsm.ron",
        "--effects",
        "auto",
        "--budget-x",
        "100",
        "--calibration-frames",
        "1",
        "--script",
        "3:move=lid:678,555,280",
    ];
    let log = scripted(&display, 5, &dir.join("effects.png"), &auto);
    let chosen: Vec<&str> = log
        .lines()
        .filter(|l| l.contains(": effects: auto on "))
        .collect();
    assert_eq!(
        chosen.len(),
        2,
        "chosen at frame 1, again after the move:\n{log}"
    );
    assert!(chosen[0].starts_with("frame 1: "), "{log}");
    assert!(
        log.contains("rsm.occlusion = false: visibility blocks 0.00"),
        "closed, nothing to block:\n{log}"
    );
    assert!(
        log.contains("rsm.occlusion = true: visibility blocks"),
        "open, visibility on:\n{log}"
    );
    assert!(log.contains("budget") && log.contains("100.0x"), "{log}");

    let mut set = auto.to_vec();
    set.extend(["--set", "rsm.occlusion=false"]);
    let log = scripted(&display, 5, &dir.join("effects_set.png"), &set);
    assert!(
        !log.contains("rsm.occlusion = true"),
        "--set rsm.occlusion=false wins:\n{log}"
    );
    assert!(log.contains("left off: set by --set"), "{log}");
    let _ = std::fs::remove_dir_all(&dir);
}

tests!(Viewer: [the_effects_section_chooses_and_follows_the_lid]);

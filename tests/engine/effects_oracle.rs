//! `--effects auto` against the oracle: per shipped scene (`assets/scenes/*.ron`, so a scene
//! added later is covered) and budget (1.0x, 1.5x and 2.5x the seed's frame), the configuration
//! the estimates choose against the best one within the budget, each ranked by its converged
//! error against the exact reference (exact visibility, three bounces; bounce::effects::oracle),
//! both with the same frame times measured here. Prints the table of docs/effects.md.

use crate::common::session;
use bounce::effects::oracle::converged_errors;
use bounce::effects::{
    EstimateOptions, MAX_BOUNCES, estimate_inputs, estimate_on, frame_times, seed_frame_ms,
};
use bounce_effects::{Budget, Candidate, Config, Fixed, Hysteresis, choose};

const SIZE: (u32, u32) = (320, 180);
const OPTIONS: EstimateOptions = EstimateOptions {
    map_size: 16,
    width: 48,
    rays: 1000,
    paths: 2000,
    seed: 27,
};
const DEFAULT: Config = Config {
    occlusion: false,
    bounces: 1,
};

fn name(c: Config) -> String {
    format!(
        "{}, {}",
        if c.occlusion { "vis" } else { "no vis" },
        c.bounces
    )
}

/// The best configuration within `budget_ms` by the exact error (the fewest effects if none
/// fits), and its error.
fn oracle(errors: &[(Config, f64)], times: &[Candidate], budget_ms: f64) -> (Config, f64) {
    let ms = |c: Config| {
        times
            .iter()
            .find(|t| t.config == c)
            .expect("timed")
            .frame_ms
    };
    let within = errors
        .iter()
        .filter(|(c, _)| ms(*c) <= budget_ms)
        .min_by(|a, b| a.1.total_cmp(&b.1).then(ms(a.0).total_cmp(&ms(b.0))));
    *within.unwrap_or(&errors[0])
}

/// What auto's choice at 2.5x must be against the pipeline's default (visibility off, one
/// bounce), besides within 10% of the oracle at every budget.
#[derive(PartialEq)]
enum AgainstDefault {
    /// Whenever the oracle is closer than the default at 2.5x.
    Closer,
    NoFarther,
    /// Docs/effects.md says why not.
    Either,
}

/// Auto against the oracle in `scene` at the three budgets: every problem found (empty: none),
/// or `None` where there is nothing to rank, every configuration converging to the exact light
/// (the light reaches nothing in view).
fn auto_is_near_the_oracle(scene: &str, against: AgainstDefault) -> Option<Vec<String>> {
    let mut problems = Vec::new();
    let s = session("pipelines/converge.ron", scene);
    let seed = session("pipelines/rsm.ron", scene);
    let aspect = f64::from(SIZE.0) / f64::from(SIZE.1);
    let inputs = estimate_inputs(&seed, aspect, &OPTIONS).expect("inputs");
    let worth = estimate_on(&inputs, &OPTIONS).expect("estimates");
    let errors = converged_errors(&inputs).expect("exact images");
    if errors.iter().all(|(_, e)| *e == 0.0) {
        return None;
    }
    let times = frame_times(&s, SIZE, &[], &Config::all(MAX_BOUNCES), 3).expect("timed");
    let seed_ms = seed_frame_ms(&seed, SIZE, 3).expect("seed timed");
    let error = |c: Config| errors.iter().find(|e| e.0 == c).expect("every config").1;
    for (c, e) in &errors {
        let ms = times
            .candidates
            .iter()
            .find(|t| t.config == *c)
            .expect("timed");
        eprintln!(
            "| {scene} | {} | {:.2} | {:.2}% |",
            name(*c),
            ms.frame_ms / seed_ms,
            100.0 * e
        );
    }
    for x in [1.0, 1.5, 2.5] {
        let budget = Budget {
            ms: x * seed_ms,
            label: format!("{x:.1}x"),
        };
        let (best, best_error) = oracle(&errors, &times.candidates, budget.ms);
        let no_hysteresis = Hysteresis {
            previous: None,
            margin: 0.0,
            cost_slack: 0.0,
        };
        let choice = choose(
            &worth,
            &times.candidates,
            budget,
            Fixed::default(),
            no_hysteresis,
        )
        .expect("a choice");
        let auto_error = error(choice.config);
        let auto_ms = choice.frame_ms(choice.config).expect("timed");
        if !(choice.over_budget || auto_ms <= choice.budget.ms) {
            problems.push(format!("{scene} at {x}x: {auto_ms} ms over the budget"));
        }
        eprintln!(
            "{scene} at {x:.1}x: oracle {} ({:.2}%), auto {} ({:.2}%), default {:.2}%",
            name(best),
            100.0 * best_error,
            name(choice.config),
            100.0 * auto_error,
            100.0 * error(DEFAULT)
        );
        // Auto leaves off what changes less than `min_share` of the light (not worth any cost:
        // less than the converged image's own error), so two choices whose errors differ by
        // less than that are as near as auto tells apart: the occluder room's second bounce
        // (0.2% of its light) fits 2.5x in some runs of this loaded machine and not in others.
        if auto_error > 1.1 * best_error + worth.min_share {
            problems.push(format!(
                "{scene} at {x}x: auto's {} is {auto_error}, the oracle's {} {best_error}",
                name(choice.config),
                name(best)
            ));
        }
        // Whether anything closer fits 2.5x depends on this machine's load (the skylight
        // interior's frame with visibility measured 1.1x to 3.1x the seed's in four runs): where
        // the oracle finds something closer than the default, auto must too.
        let closer = auto_error < error(DEFAULT);
        if x == 2.5 && against == AgainstDefault::Closer && best_error < error(DEFAULT) && !closer {
            problems.push(format!("{scene}: no closer than the default at 2.5x"));
        }
        if x == 2.5 && against == AgainstDefault::NoFarther && auto_error > error(DEFAULT) {
            problems.push(format!("{scene}: farther than the default at 2.5x"));
        }
    }
    Some(problems)
}

/// What each shipped scene's choice at 2.5x must be against the default; the scenes not named
/// need only be near the oracle.
fn against_default(scene: &str) -> AgainstDefault {
    match scene {
        "cornell_box.ron" => AgainstDefault::NoFarther,
        "skylight_interior.ron" | "occluder_room.ron" => AgainstDefault::Closer,
        // Not better than the default at 2.5x on lavapipe: a further bounce of the 256² cube
        // costs over 9 seed frames, and visibility alone moves the converged light away from
        // the exact one (its darkening adds to what the missing bounces lack): docs/effects.md.
        "cornell_box_point_closed.ron" => AgainstDefault::Either,
        // Two bounces with visibility, the one better configuration, cost about 2.7 seed frames.
        "long_room_spot.ron" => AgainstDefault::Either,
        _ => AgainstDefault::Either,
    }
}

/// Every shipped scene whose light reaches what the camera sees; the others (no light; the
/// closed boxes, whose sun lights only their roofs) are named and left out, as the oracle has
/// nothing to rank there.
fn auto_is_near_the_oracle_in_every_shipped_scene() {
    let (mut tested, mut problems) = (0, Vec::new());
    for path in crate::common::ron_files("assets/scenes") {
        let name = path.rsplit('/').next().unwrap_or(&path).to_owned();
        let scene = path.clone();
        let seed = session("pipelines/rsm.ron", &scene);
        if seed.scene.lights.iter().all(|l| !l.indirect()) {
            eprintln!("{name}: no light with indirect light, nothing to rank");
            continue;
        }
        let Some(found) = auto_is_near_the_oracle(&scene, against_default(&name)) else {
            eprintln!("{name}: every configuration converges to the exact light, nothing to rank");
            continue;
        };
        problems.extend(found);
        tested += 1;
    }
    assert!(tested >= 10, "the shipped scenes ranked: {tested}");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

tests!(Gpu: [auto_is_near_the_oracle_in_every_shipped_scene]);

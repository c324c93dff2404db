//! The choice within a budget: the least estimated error that fits, explicit settings win, a
//! share too small to matter is not paid for, the hysteresis keeps a moving light's choice from
//! flickering, and the explanation says all of it.

use bounce_effects::{
    BouncePowers, Budget, Candidate, Choice, Config, Estimate, Fixed, Hysteresis, Worth, choose,
};

fn est(value: f64, std_error: f64) -> Estimate {
    Estimate {
        value,
        std_error,
        samples: 400,
    }
}

fn worth(blocked: f64, relative: &[f64]) -> Worth {
    Worth {
        blocked: est(blocked, 0.02),
        powers: BouncePowers {
            first: 1.0,
            relative: relative.iter().map(|&r| est(r, 0.03)).collect(),
        },
        min_share: 0.01,
    }
}

/// Frame times: 100 ms without effects, visibility +25, bounce 2 +50, bounce 3 +50 more, and
/// visibility on bounces costs more again.
fn candidates(max_bounces: u32) -> Vec<Candidate> {
    Config::all(max_bounces)
        .into_iter()
        .map(|config| {
            let bounces = 50.0 * (config.bounces - 1) as f64;
            let occlusion = if config.occlusion {
                25.0 + 0.3 * bounces
            } else {
                0.0
            };
            Candidate {
                config,
                frame_ms: 100.0 + bounces + occlusion,
            }
        })
        .collect()
}

fn budget(x: f64) -> Budget {
    Budget {
        ms: 100.0 * x,
        label: format!("{x:.1}x"),
    }
}

const NO_HYSTERESIS: Hysteresis = Hysteresis {
    previous: None,
    margin: 0.0,
    cost_slack: 0.0,
};

fn pick(w: &Worth, x: f64, fixed: Fixed) -> Choice {
    choose(w, &candidates(3), budget(x), fixed, NO_HYSTERESIS).expect("a choice")
}

fn config(occlusion: bool, bounces: u32) -> Config {
    Config { occlusion, bounces }
}

#[test]
fn the_least_error_within_each_budget() {
    let w = worth(0.16, &[0.48, 0.23]);
    assert_eq!(pick(&w, 1.0, Fixed::default()).config, config(false, 1));
    // 150 ms: visibility (0.16) or bounce 2 (0.48 / 1.71 = 0.28 of the light): bounce 2.
    assert_eq!(pick(&w, 1.5, Fixed::default()).config, config(false, 2));
    // 250 ms: everything (100 + 100 + 25 + 30 = 255 does not fit; 2 bounces and visibility do).
    assert_eq!(pick(&w, 2.5, Fixed::default()).config, config(true, 2));
    assert_eq!(pick(&w, 2.6, Fixed::default()).config, config(true, 3));
    // Too small a budget for anything: the fewest effects, and it says so, even where an effect
    // measured cheaper (timing noise).
    let tight = pick(&w, 0.5, Fixed::default());
    assert!(tight.over_budget);
    assert_eq!(tight.config, config(false, 1));
    let mut noisy = candidates(3);
    noisy[3].frame_ms = 90.0;
    assert_eq!(noisy[3].config, config(true, 1));
    let c = choose(&w, &noisy, budget(0.5), Fixed::default(), NO_HYSTERESIS).expect("a choice");
    assert_eq!(c.config, config(false, 1));
}

#[test]
fn an_explicit_setting_always_wins() {
    let w = worth(0.16, &[0.48, 0.23]);
    let fixed = Fixed {
        occlusion: Some(false),
        bounces: None,
    };
    assert_eq!(pick(&w, 2.6, fixed).config, config(false, 3));
    let fixed = Fixed {
        occlusion: Some(true),
        bounces: Some(1),
    };
    let c = pick(&w, 1.0, fixed);
    assert_eq!(c.config, config(true, 1));
    assert!(
        c.over_budget,
        "125 ms is over the 100 ms budget, and it says so"
    );
}

#[test]
fn a_negligible_share_is_not_paid_for() {
    // The open box lit from above: bounce 2 carries little, visibility much.
    let w = worth(0.16, &[0.005, 0.001]);
    assert_eq!(pick(&w, 2.6, Fixed::default()).config, config(true, 1));
    let lines = pick(&w, 2.6, Fixed::default()).explain();
    assert!(
        lines[1].contains("for less than the 0.01 worth any cost"),
        "{lines:?}"
    );
}

#[test]
fn the_explanation_gives_share_cost_and_reason() {
    let w = worth(0.16, &[0.48, 0.23]);
    let lines = pick(&w, 1.5, Fixed::default()).explain();
    assert_eq!(
        lines[0],
        "rsm.occlusion = false: visibility blocks 0.16 (+/-0.02) of the indirect light; \
         left off: +40 ms would exceed the 1.5x budget"
    );
    assert_eq!(
        lines[1],
        "rsm.bounces = 2: bounce 2 carries 0.48 (+/-0.03) of bounce 1, +50 ms; \
         bounce 3 left off: 0.23 (+/-0.03) of bounce 1, +50 ms would exceed the 1.5x budget"
    );
    let on = pick(&w, 2.6, Fixed::default()).explain();
    assert!(
        on[0].starts_with("rsm.occlusion = true: visibility blocks 0.16"),
        "{on:?}"
    );
    assert!(on[1].contains("bounce 3 carries 0.48 (+/-"), "{on:?}");
}

/// The light moves from where bounce 2 is worth more to where visibility is, with noise in the
/// estimates; the budget fits one of the two. Each step's choice is fed to the next.
fn switches(margin: f64) -> usize {
    let mut previous = None;
    let mut switches = 0;
    for step in 0..40 {
        let trend = 0.05 + 0.3 * step as f64 / 39.0;
        let noise = if step % 2 == 0 { 0.02 } else { -0.02 };
        let w = worth(trend + noise, &[0.25]);
        let hysteresis = Hysteresis {
            previous,
            margin,
            cost_slack: 0.05,
        };
        let c = choose(
            &w,
            &candidates(2),
            budget(1.6),
            Fixed::default(),
            hysteresis,
        )
        .expect("a choice");
        if previous.is_some_and(|p| p != c.config) {
            switches += 1;
        }
        previous = Some(c.config);
    }
    switches
}

#[test]
fn a_moving_light_switches_once_not_back_and_forth() {
    assert!(switches(0.0) > 1, "without hysteresis the noise flips it");
    assert_eq!(switches(0.05), 1);
}

#[test]
fn a_previous_choice_that_pays_for_nothing_is_dropped() {
    // The light left the room: nothing it lights is seen, every estimate is 0 and every
    // configuration's error too. The previous choice is as good by the errors, but pays for
    // effects that carry nothing: the fewest effects win, even where one measured cheaper.
    let dark = worth(0.0, &[0.0, 0.0]);
    let mut noisy = candidates(3);
    noisy[5].frame_ms = 90.0;
    assert_eq!(noisy[5].config, config(true, 3));
    let hysteresis = Hysteresis {
        previous: Some(config(true, 3)),
        margin: 0.05,
        cost_slack: 0.05,
    };
    let c = choose(&dark, &noisy, budget(10.0), Fixed::default(), hysteresis).expect("a choice");
    assert_eq!(c.config, config(false, 1));
    // While they carry something the hysteresis keeps them.
    let lit = worth(0.09, &[0.3, 0.1]);
    let c = choose(&lit, &noisy, budget(10.0), Fixed::default(), hysteresis).expect("a choice");
    assert_eq!(c.config, config(true, 3));
}

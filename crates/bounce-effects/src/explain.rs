//! Why the choice is what it is, per effect, in words: the share of the light the effect
//! changes, its cost on this device, on or off, and the reason.

use crate::{Choice, Config, Estimate};

fn share(e: Estimate) -> String {
    if e.std_error < 0.005 {
        format!("{:.2} (+/-<0.01)", e.value)
    } else {
        format!("{:.2} (+/-{:.2})", e.value, e.std_error)
    }
}

/// A measured cost; a negative difference of two frames is timing noise, and says so.
fn plus_ms(ms: f64) -> String {
    if ms < 0.0 {
        format!("+0 ms (measured {ms:.0}: within the timing noise)")
    } else {
        format!("{ms:+.0} ms")
    }
}

impl Choice {
    /// What `other` costs over `base`, where both were measured.
    fn extra_ms(&self, base: Config, other: Config) -> Option<f64> {
        Some(self.frame_ms(other)? - self.frame_ms(base)?)
    }

    /// Why an effect that would turn `self.config` into `on` is off, or `None` if nothing stops it.
    fn left_off(&self, on: Config, share: f64, set_by_user: bool) -> String {
        let extra = self.extra_ms(self.config, on);
        let cost = extra.map_or("not measured".to_owned(), plus_ms);
        if set_by_user {
            "set by --set".to_owned()
        } else if share < self.worth.min_share {
            format!(
                "{cost} for less than the {:.2} worth any cost",
                self.worth.min_share
            )
        } else if self.frame_ms(on).is_some_and(|ms| ms > self.budget.ms) {
            format!("{cost} would exceed the {} budget", self.budget.label)
        } else if self.kept_previous {
            format!("{cost}; kept off from the previous choice (hysteresis)")
        } else {
            cost
        }
    }

    fn occlusion_line(&self) -> String {
        let c = self.config;
        let blocked = self.worth.blocked;
        let what = format!("visibility blocks {} of the indirect light", share(blocked));
        let by_user = self.fixed.occlusion.is_some();
        if c.occlusion {
            let off = Config {
                occlusion: false,
                ..c
            };
            let cost = self
                .extra_ms(off, c)
                .map_or("not measured".to_owned(), plus_ms);
            let why = if by_user { ", set by --set" } else { "" };
            return format!("rsm.occlusion = true: {what}, {cost}{why}");
        }
        let on = Config {
            occlusion: true,
            ..c
        };
        let why = self.left_off(on, blocked.value, by_user);
        format!("rsm.occlusion = false: {what}; left off: {why}")
    }

    fn bounces_line(&self) -> String {
        let c = self.config;
        let mut parts = Vec::new();
        for k in 2..=c.bounces {
            let (Some(ratio), prev) = (
                self.worth.powers.ratio(k),
                Config {
                    bounces: k - 1,
                    ..c
                },
            ) else {
                continue;
            };
            let cost = self
                .extra_ms(prev, Config { bounces: k, ..c })
                .map_or("not measured".to_owned(), plus_ms);
            parts.push(format!(
                "bounce {k} carries {} of bounce {}, {cost}",
                share(ratio),
                k - 1
            ));
        }
        let next = c.bounces + 1;
        if let Some(rel) = self.worth.powers.relative_to_first(next) {
            let on = Config { bounces: next, ..c };
            let by_user = self.fixed.bounces.is_some();
            let why = self.left_off(on, self.worth.bounce_share(next), by_user);
            parts.push(format!(
                "bounce {next} left off: {} of bounce 1, {why}",
                share(rel)
            ));
        }
        if c.bounces == 1 && parts.is_empty() {
            parts.push("no further bounce estimated".to_owned());
        }
        format!("rsm.bounces = {}: {}", c.bounces, parts.join("; "))
    }

    /// One line per effect.
    pub fn explain(&self) -> Vec<String> {
        vec![self.occlusion_line(), self.bounces_line()]
    }
}

//! Compute pipelines specialised on what is known of a frame before it runs.
//!
//! A shader may declare the frame facts of `bounce_shader::contract::FRAME_FACTS` as WGSL
//! `override` constants; for such a pass one pipeline is compiled per combination of its facts
//! that can occur, and each frame encodes the one its clock selects. `false` is always correct
//! (the shader then tests the Frame block's fields at run time), so [`FrameFacts::NONE`] gives
//! the unspecialised image every variant must reproduce (a test renders both).

use crate::history::Clock;
use bounce_shader::Shader;

/// The frame facts a clock establishes, as the shaders' overrides name them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct FrameFacts {
    /// `FRAME_STILL`: camera, objects and lights as in the previous frame; the history goes on.
    pub still: bool,
    /// `FRAME_LIGHTS_STEADY`: no light feeding a history changed since the previous frame.
    pub lights_steady: bool,
}

use bounce_shader::contract::{FRAME_LIGHTS_STEADY as LIGHTS_STEADY, FRAME_STILL as STILL};

impl FrameFacts {
    /// Nothing promised: the variant that is right in every frame.
    pub const NONE: FrameFacts = FrameFacts {
        still: false,
        lights_steady: false,
    };

    pub fn of(clock: &Clock) -> FrameFacts {
        FrameFacts {
            still: clock.index > 0 && !clock.moved && !clock.objects_moved && !clock.lights_changed,
            lights_steady: !clock.lights_changed,
        }
    }

    /// The facts entry point `entry` of `shader` reads, as `true`.
    pub fn declared_by(shader: &Shader, entry: &str) -> FrameFacts {
        let declares = |name: &str| shader.frame_facts(entry).any(|f| f == name);
        FrameFacts {
            still: declares(STILL),
            lights_steady: declares(LIGHTS_STEADY),
        }
    }

    /// These facts as far as `declared` has them.
    pub fn within(self, declared: FrameFacts) -> FrameFacts {
        FrameFacts {
            still: self.still && declared.still,
            lights_steady: self.lights_steady && declared.lights_steady,
        }
    }

    /// Every variant entry point `entry` of `shader` needs: each combination of the facts it
    /// reads that a clock can give (a still frame has steady lights), [`FrameFacts::NONE`] first.
    pub fn variants(shader: &Shader, entry: &str) -> Vec<FrameFacts> {
        let declared = FrameFacts::declared_by(shader, entry);
        let mut out = vec![FrameFacts::NONE];
        for still in [false, true] {
            for lights_steady in [false, true] {
                let facts = FrameFacts {
                    still,
                    lights_steady: lights_steady || still,
                }
                .within(declared);
                if !out.contains(&facts) {
                    out.push(facts);
                }
            }
        }
        out
    }

    /// The pipeline constants of this variant: a value for every fact `shader` declares (naga
    /// wants one for each override of the module, whichever entry point reads it).
    pub fn constants(self, shader: &Shader) -> Vec<(&'static str, f64)> {
        [(STILL, self.still), (LIGHTS_STEADY, self.lights_steady)]
            .into_iter()
            .filter(|(name, _)| shader.overrides.iter().any(|o| o.name == *name))
            .map(|(name, on)| (name, f64::from(u8::from(on))))
            .collect()
    }
}

/// A compute pass's pipelines: one per variant of [`FrameFacts::variants`].
pub(crate) struct Specialised {
    /// The facts its shader declares.
    pub declared: FrameFacts,
    pub variants: Vec<(FrameFacts, wgpu::ComputePipeline)>,
}

impl Specialised {
    /// The pipeline for a frame with `facts`; the unspecialised one where no variant matches.
    pub fn pick(&self, facts: FrameFacts) -> &wgpu::ComputePipeline {
        let facts = facts.within(self.declared);
        &self
            .variants
            .iter()
            .find(|(f, _)| *f == facts)
            .unwrap_or(&self.variants[0])
            .1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entry points `main` (reads FRAME_STILL), `both` (both facts) and `none` (neither).
    fn shader() -> Shader {
        let source = "override FRAME_STILL: bool;\noverride FRAME_LIGHTS_STEADY: bool = false;\n\
             @group(0) @binding(0) var<storage, read_write> out: array<u32>;\n\
             @compute @workgroup_size(1) fn main() { out[0] = u32(FRAME_STILL); }\n\
             @compute @workgroup_size(1) fn both() {\n\
                 out[0] = u32(FRAME_STILL) + u32(FRAME_LIGHTS_STEADY);\n\
             }\n\
             @compute @workgroup_size(1) fn none() { out[0] = 1u; }";
        Shader::from_source(
            std::path::Path::new("test.wgsl"),
            source.to_owned(),
            bounce_shader::baseline_capabilities(),
        )
        .expect("the test shader validates")
    }

    #[test]
    fn an_entry_point_that_reads_no_fact_has_one_variant() {
        assert_eq!(
            FrameFacts::variants(&shader(), "none"),
            vec![FrameFacts::NONE]
        );
    }

    #[test]
    fn a_still_frame_implies_steady_lights() {
        let variants = FrameFacts::variants(&shader(), "both");
        assert_eq!(variants.len(), 3, "{variants:?}");
        assert!(!variants.iter().any(|f| f.still && !f.lights_steady));
    }

    #[test]
    fn facts_an_entry_point_does_not_read_select_nothing() {
        let shader = shader();
        let declared = FrameFacts::declared_by(&shader, "main");
        let facts = FrameFacts::of(&Clock {
            index: 3,
            ..Clock::default()
        });
        assert!(facts.still && facts.lights_steady);
        let narrowed = facts.within(declared);
        let still_only = FrameFacts {
            still: true,
            lights_steady: false,
        };
        assert_eq!(narrowed, still_only);
        // A value for both of the module's overrides, which naga requires.
        assert_eq!(
            narrowed.constants(&shader),
            vec![(STILL, 1.0), (LIGHTS_STEADY, 0.0)]
        );
        let moved = FrameFacts::of(&Clock {
            index: 3,
            moved: true,
            ..Clock::default()
        });
        assert_eq!(moved.within(declared), FrameFacts::NONE);
    }

    #[test]
    fn the_first_frame_of_a_history_is_not_still() {
        assert!(!FrameFacts::of(&Clock::default()).still);
    }
}

// The option indices of the `rsm.sampler` parameter: the order of its `options` in
// pipelines/rsm.ron and rsm_interpolated.ron and of bounce_reference::Sampler::ALL. These
// constants exist only here; crates/bounce-shader/tests/samplers.rs proves the three agree.
// Append only: the index of an option is what a uniform holds.

const SAMPLER_PAPER: u32 = 0u;
const SAMPLER_UNBIASED: u32 = 1u;
const SAMPLER_FULL: u32 = 2u;
const SAMPLER_WHOLE: u32 = 3u;
const SAMPLER_ROTATED: u32 = 4u;
const SAMPLER_HAMMERSLEY: u32 = 5u;
const SAMPLER_MAP: u32 = 6u;

// The builtin `Frame` block (bounce_shader::contract, Builtin::Frame): where a frame stands in
// its history. Each shader binds it: `@group(0) @binding(N) var<uniform> frame: Frame;`.

struct Frame {
    // frames since the history was reset: 0 on its first frame, when nothing may be reused
    index: u32,
    // a different random number each frame (the same for the same index)
    seed: u32,
    // the camera's view-projection in the previous frame (the current one at index 0)
    prev_view_proj: mat4x4<f32>,
    // 1 if the camera moved since the previous frame
    moved: u32,
    // 1 if an object moved since the previous frame (the lighting may have changed anywhere)
    objects_moved: u32,
    // frames since the camera, an object or a light last moved, or since the reset (0 in the
    // frame that moved): how much of a still view a history has seen
    steady: u32,
    // this frame's sub-pixel offset of the projection, in pixels (+x right, +y down): zero unless
    // the pipeline jitters its frames. Camera.view_proj and prev_view_proj include it, so a point
    // that did not move reprojects to its own pixel.
    jitter: vec2<f32>,
    // 1 if a light feeding a history changed since the previous frame: the history is kept,
    // weighed per pixel by the temporal gradients (gradient.wgsl)
    lights_changed: u32,
    // the previous frame's seed: the random numbers the gradients re-evaluate
    prev_seed: u32,
}

// Frame facts (bounce_shader::contract::FRAME_FACTS): what the engine knows of this frame before
// it runs, as constants it compiles a variant of each compute pass for (false is always correct).
// A shader tests a fact together with the Frame fields it stands for,
// `if FRAME_STILL || frame.moved == 0u ...`, so both variants compute the same; the variant for
// the fact has the paths the frame cannot take removed (which a software rasteriser, running
// both sides of every branch, would otherwise pay for).
//
// The camera, the objects and the lights are as in the previous frame and the history goes on
// (index > 0; moved, objects_moved and lights_changed 0).
override FRAME_STILL: bool = false;
// No light feeding a history changed since the previous frame (lights_changed 0).
override FRAME_LIGHTS_STEADY: bool = false;

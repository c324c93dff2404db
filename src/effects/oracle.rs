//! What each configuration of the effects converges to, against the exact reference (exact
//! visibility, three bounces), on the read-back inputs the estimates take: the converged error
//! that the oracle of docs/effects.md ranks the configurations by. A CPU computation of every
//! pixel-texel pair (and texel pair, per bounce), for tests and the docs' table on small maps.

use super::{EstimateInputs, MAX_BOUNCES};
use anyhow::Result;
use bounce_effects::Config;
use bounce_reference::{
    Bvh, GatherParams, Gatherer, Image4, Rsm, geometry_mask, next_bounce, relative_rmse,
};

/// The indirect light of 1, 2, ... `MAX_BOUNCES` bounces summed (entry `k - 1`: bounces up to
/// `k`), every light's, with exact visibility against `occluders` or none at all.
fn converged_images(inputs: &EstimateInputs, occluders: Option<&Bvh>) -> Result<Vec<Image4>> {
    let params = GatherParams::whole(inputs.clamp_k);
    let (w, h) = (inputs.gbuffer.width(), inputs.gbuffer.height());
    let mut totals = vec![Image4::filled(w, h, [0.0; 4]); MAX_BOUNCES as usize];
    for m in &inputs.lights {
        let direct = |x, n| m.direct.at(x, n);
        let mut map = m.rsm.clone();
        for k in 0..MAX_BOUNCES as usize {
            if k > 0 {
                let next = next_bounce(&m.rsm, &map, &m.space, &params, occluders, direct)?;
                map = Rsm {
                    flux: next,
                    ..m.rsm.clone()
                };
            }
            let mut gatherer = Gatherer::new(&map, &m.space, &params)?;
            if let Some(bvh) = occluders {
                gatherer = gatherer.with_visibility(bvh);
            }
            let image = gatherer.image(&inputs.gbuffer)?;
            for total in &mut totals[k..] {
                total.add_rgb(&image);
            }
        }
    }
    Ok(totals)
}

/// The relative RMSE over the geometry of each configuration's converged indirect light against
/// the exact reference's (visibility on, [`MAX_BOUNCES`] bounces), in [`Config::all`]'s order.
pub fn converged_errors(inputs: &EstimateInputs) -> Result<Vec<(Config, f64)>> {
    let without = converged_images(inputs, None)?;
    let with = converged_images(inputs, Some(&inputs.bvh))?;
    let exact = with.last().expect("bounces");
    let mask = geometry_mask(&inputs.gbuffer);
    Config::all(MAX_BOUNCES)
        .into_iter()
        .map(|c| {
            let images = if c.occlusion { &with } else { &without };
            let image = &images[c.bounces as usize - 1];
            Ok((c, relative_rmse(image, exact, &mask)?))
        })
        .collect()
}

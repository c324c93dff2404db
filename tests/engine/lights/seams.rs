//! A point light's cube map shows no seams at the faces' edges.

use super::*;

/// Discontinuity residuals between neighbouring pixels of one surface, split into the pairs whose
/// directions from the lamp fall on different cube faces ("across") and those within one face.
struct Residuals {
    across: Vec<f64>,
    within: Vec<f64>,
}

/// Which surface of the box a pixel is on: its normal rounded to an axis (the blocks' faces are
/// not axis-aligned and are left out), and `None` for the background.
fn surface(position: &ImageF32, normal: &ImageF32, i: usize) -> Option<usize> {
    if position.data[i][3] < 0.5 {
        return None;
    }
    let n = xyz(normal.data[i]);
    (0..3)
        .flat_map(|axis| [(axis, 1.0f32), (axis, -1.0)])
        .position(|(axis, sign)| n[axis] * sign > 0.999)
}

/// For four consecutive pixels a, b, c, e of one surface along a row or a column (each at most
/// `gap` from the next in the world: no depth edge), the residual of the step b -> c against the
/// steps either side of it, `|(v_c - v_b) - ((v_b - v_a) + (v_e - v_c)) / 2|`, relative to the
/// surface's mean value: a smooth image gives its second difference (small), a step of height h
/// between b and c gives about h. `v` is r + g + b of `value`; `step` times the surface's mean is
/// added to the pixels whose face is `stepped_face` (a synthetic seam, to check that the measure
/// sees one).
fn residuals(
    position: &ImageF32,
    normal: &ImageF32,
    value: &ImageF32,
    lamp: Vec3,
    gap: f32,
    stepped_face: Option<usize>,
    step: f64,
) -> Vec<Residuals> {
    let (w, h) = (position.width as i64, position.height as i64);
    let face = |i: usize| cube_face_uv(xyz(position.data[i]) - lamp).0;
    // How far the direction from the lamp is from a face boundary: 1 - (second largest
    // coordinate magnitude) / (largest), 0 on the boundary.
    let off_boundary = |i: usize| {
        let mut a = (xyz(position.data[i]) - lamp).abs().to_array();
        a.sort_by(f32::total_cmp);
        1.0 - a[1] / a[2]
    };
    let raw = |i: usize| f64::from(sum(value.data[i]));
    let mut out: Vec<Residuals> = (0..6)
        .map(|_| Residuals {
            across: Vec::new(),
            within: Vec::new(),
        })
        .collect();
    let mut means = [(0.0f64, 0usize); 6];
    for i in 0..(w * h) as usize {
        if let Some(s) = surface(position, normal, i) {
            means[s].0 += raw(i);
            means[s].1 += 1;
        }
    }
    for y in 0..h {
        for x in 0..w {
            for (dx, dy) in [(1i64, 0i64), (0, 1)] {
                let at = |k: i64| {
                    let (px, py) = (x + k * dx, y + k * dy);
                    (px >= 0 && py >= 0 && px < w && py < h).then_some((py * w + px) as usize)
                };
                let Some([a, b, c, e]) = [-1, 0, 1, 2]
                    .map(at)
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
                    .map(|v| [v[0], v[1], v[2], v[3]])
                else {
                    continue;
                };
                let Some(s) = surface(position, normal, b) else {
                    continue;
                };
                let same = [a, c, e]
                    .iter()
                    .all(|&k| surface(position, normal, k) == Some(s));
                let close = [(a, b), (b, c), (c, e)]
                    .iter()
                    .all(|&(p, q)| (xyz(position.data[p]) - xyz(position.data[q])).length() <= gap);
                let mean = means[s].0 / means[s].1 as f64;
                if !same || !close || mean.is_nan() || mean <= 0.0 {
                    continue;
                }
                let v = |i: usize| {
                    let seam = if Some(face(i)) == stepped_face {
                        step
                    } else {
                        0.0
                    };
                    raw(i) + seam * mean
                };
                let step = v(c) - v(b);
                let around = 0.5 * ((v(b) - v(a)) + (v(e) - v(c)));
                let residual = (step - around).abs() / mean;
                let faces = [face(a), face(b), face(c), face(e)];
                if faces[1] != faces[2] {
                    out[s].across.push(residual);
                } else if faces.iter().all(|&f| f == faces[1]) && off_boundary(b) < BAND {
                    out[s].within.push(residual);
                }
            }
        }
    }
    out
}

/// The neighbourhood of the face boundaries whose pairs within one face are the comparison:
/// directions whose two largest coordinates differ by less than this fraction (about 0.1 rad of
/// the boundary), the same walls at the same distances as the pairs across.
const BAND: f32 = 0.1;

fn quantile(values: &[f64], q: f64) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// The worst surface's ratio of the median residual across face boundaries to the 90th
/// percentile of the residuals within faces, over surfaces with at least 20 pairs across; and
/// the number of pairs across.
fn seam_ratio(all: &[Residuals]) -> (f64, usize) {
    let mut worst = 0.0f64;
    let mut pairs = 0;
    for r in all {
        if r.across.len() < 20 || r.within.len() < 100 {
            continue;
        }
        pairs += r.across.len();
        eprintln!(
            "  surface: {} across (median {:.4}, p90 {:.4}), {} within (median {:.4}, p90 {:.4})",
            r.across.len(),
            quantile(&r.across, 0.5),
            quantile(&r.across, 0.9),
            r.within.len(),
            quantile(&r.within, 0.5),
            quantile(&r.within, 0.9)
        );
        let within = quantile(&r.within, 0.9).max(1e-9);
        worst = worst.max(quantile(&r.across, 0.5) / within);
    }
    (worst, pairs)
}

/// Point light: neither the direct nor the indirect image of the point-lit box has a
/// discontinuity where the direction from the lamp passes from one cube face to the next. In this
/// scene the face boundaries cross both side walls (y = 202 mm and z = 428 mm; the back wall's at
/// y = 71 mm is mostly hidden by the blocks and has too few pairs to count). The measure is the
/// second difference across a pair of neighbours (`residuals`): on each wall, the median over the
/// pairs whose pixels lie on two faces must not exceed the 90th percentile over the pairs within
/// one face near a boundary (bound: ratio <= 1). A seam makes every pair across it jump, so it
/// moves the median; shadow edges that happen to cross a boundary are a few pairs and do not.
/// The measure is checked to bite: a step of 3% of the wall's mean added to the pixels of one
/// face gives a ratio above 1 (10% for the per-pixel rotated pattern, whose noise between
/// neighbours is about 4% of the mean: a smaller step is hidden in it, and is no visible seam).
///
/// The indirect images use a 40-texel cone (17 degrees): at the default 25 texels (11 degrees)
/// the line where the cone around a green-wall receiver's direction stops reaching the back wall,
/// beyond which its indirect light is exactly 0, happens to lie on the face boundary z = 428 mm in
/// this scene (measured along rows of the wall: 0.0025, 0.0007, 0.0001, 0 across it: smooth, but
/// a kink into 0, which a second difference flags wherever it is). At 15 and 40 texels it is
/// elsewhere and the ratio is below 1.
fn point_light_has_no_seams_at_the_cube_faces() {
    let s = session(PIPELINE, POINT);
    let lamp = point_of(&s).position;
    let size = (320, 240);
    // One pattern for all pixels (paper: smooth, so a seam would stand out), with 32 and 1024
    // directions, and the per-pixel rotated Hammersley set.
    for (sets, images, step) in [
        (vec![], vec!["direct"], 0.03),
        (vec!["rsm.radius=40"], vec!["indirect"], 0.03),
        (
            vec!["rsm.radius=40", "rsm.vpl_count=1024"],
            vec!["indirect"],
            0.03,
        ),
        (
            vec![
                "rsm.radius=40",
                "rsm.sampler=hammersley",
                "rsm.vpl_count=256",
            ],
            vec!["indirect"],
            0.1,
        ),
    ] {
        let req = request(&s, size, &sets);
        let (renderer, _) = s.render(&req).expect("frame renders");
        let position = read(&s, &renderer, "gbuffer.position");
        let normal = read(&s, &renderer, "gbuffer.normal");
        // Neighbouring pixels of one wall are about 3-6 mm apart at 320x240; 20 mm means no edge.
        let gap = 20.0;
        for name in images {
            let value = read(&s, &renderer, name);
            let (ratio, pairs) =
                seam_ratio(&residuals(&position, &normal, &value, lamp, gap, None, 0.0));
            eprintln!("{name} {sets:?}: seam ratio {ratio:.3} over {pairs} pairs across faces");
            assert!(
                pairs > 100,
                "{name}: only {pairs} pairs across face boundaries"
            );
            assert!(
                ratio <= 1.0,
                "{name} {sets:?}: a seam at the cube faces: ratio {ratio}"
            );
            // +X is the red wall's upper part: the step there must be caught.
            let (stepped, _) = seam_ratio(&residuals(
                &position,
                &normal,
                &value,
                lamp,
                gap,
                Some(0),
                step,
            ));
            eprintln!("{name} {sets:?}: with a synthetic {step} step on +X: ratio {stepped:.3}");
            assert!(
                stepped > 1.0,
                "{name}: a seam of {step} is not detected ({stepped})"
            );
        }
    }
}

tests!(Gpu: [
    point_light_has_no_seams_at_the_cube_faces,
]);

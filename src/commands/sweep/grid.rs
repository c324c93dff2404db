//! The points of a sweep: products of the axes (VPL count, RSM resolution, sampler, interpolation,
//! output size), from the command line's axis flags or `--grid` specs.

use anyhow::{Context, Result, bail};
use bounce_reference::Sampler;

/// One setting to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub size: (u32, u32),
    pub rsm: u32,
    /// The gather radius as a fraction of the RSM side (the same world radius at every
    /// resolution).
    pub radius: f64,
    pub sampler: Sampler,
    /// Samples per pixel; 0 for the samplers that enumerate texels (full, whole).
    pub vpl: u32,
    pub interp: bool,
}

/// The values of each axis; a sweep runs their product.
#[derive(Debug, Clone, PartialEq)]
pub struct Axes {
    pub vpl: Vec<u32>,
    pub rsm: Vec<u32>,
    pub radius: Vec<f64>,
    pub sampler: Vec<Sampler>,
    pub interp: Vec<bool>,
    pub size: Vec<(u32, u32)>,
}

impl Axes {
    /// These axes with the ones a spec names replaced: `vpl=8,32;rsm=256;radius=0.1,0.5;
    /// sampler=paper,hammersley;interp=off,on;size=640x360,1280x720` (any subset of the keys, in
    /// any order).
    pub fn with_spec(&self, spec: &str) -> Result<Axes> {
        let mut axes = self.clone();
        for part in spec.split(';').map(str::trim).filter(|p| !p.is_empty()) {
            let (key, values) = part
                .split_once('=')
                .with_context(|| format!("--grid {spec}: `{part}` is not key=values"))?;
            let values = values.trim();
            match key.trim() {
                "vpl" => axes.vpl = parse_list(values, parse_u32)?,
                "rsm" => axes.rsm = parse_list(values, parse_u32)?,
                "radius" => axes.radius = parse_list(values, parse_fraction)?,
                "sampler" => axes.sampler = parse_list(values, parse_sampler)?,
                "interp" => axes.interp = parse_list(values, parse_interp)?,
                "size" => axes.size = parse_list(values, parse_size)?,
                other => bail!(
                    "--grid {spec}: unknown axis `{other}` (axes: vpl, rsm, radius, sampler, interp, size)"
                ),
            }
        }
        Ok(axes)
    }

    /// The product, in the order output size, RSM resolution, radius, sampler, interpolation, VPL
    /// count.
    /// The enumerating samplers (full, whole) ignore the VPL count: they get one point, `vpl = 0`.
    pub fn points(&self) -> Vec<Point> {
        let mut points = Vec::new();
        for &size in &self.size {
            for &rsm in &self.rsm {
                for &radius in &self.radius {
                    for &sampler in &self.sampler {
                        for &interp in &self.interp {
                            let counts: Vec<u32> = if sampler.is_stochastic() {
                                self.vpl.clone()
                            } else {
                                vec![0]
                            };
                            for vpl in counts {
                                points.push(Point {
                                    size,
                                    rsm,
                                    radius,
                                    sampler,
                                    vpl,
                                    interp,
                                });
                            }
                        }
                    }
                }
            }
        }
        points
    }
}

/// The points of every grid (the axes alone when there is none), without repeats, grouped by
/// output size and RSM resolution so that each reference is computed once.
pub fn points(axes: &Axes, grids: &[String]) -> Result<Vec<Point>> {
    let mut all = Vec::new();
    if grids.is_empty() {
        all = axes.points();
    }
    for spec in grids {
        all.extend(axes.with_spec(spec)?.points());
    }
    let mut unique: Vec<Point> = Vec::new();
    for p in all {
        if !unique.contains(&p) {
            unique.push(p);
        }
    }
    let sizes: Vec<(u32, u32)> = unique.iter().fold(Vec::new(), |mut v, p| {
        if !v.contains(&p.size) {
            v.push(p.size);
        }
        v
    });
    // A stable sort keeps the declared order within a group.
    unique.sort_by_key(|p| {
        let size = sizes.iter().position(|s| *s == p.size).unwrap_or(0);
        (size, p.rsm)
    });
    for p in &unique {
        if p.vpl == 0 && p.sampler.is_stochastic() {
            bail!("sampler {} needs a VPL count of at least 1", p.sampler);
        }
        if p.rsm == 0 {
            bail!("an RSM resolution must be at least 1");
        }
    }
    if unique.is_empty() {
        bail!("the sweep has no points (an axis is empty)");
    }
    Ok(unique)
}

pub fn parse_list<T>(text: &str, parse: impl Fn(&str) -> Result<T>) -> Result<Vec<T>> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(parse)
        .collect()
}

pub fn parse_u32(text: &str) -> Result<u32> {
    text.parse()
        .with_context(|| format!("`{text}` is not a non-negative integer"))
}

/// A positive fraction (of the RSM side).
pub fn parse_fraction(text: &str) -> Result<f64> {
    let value: f64 = text
        .parse()
        .with_context(|| format!("`{text}` is not a number"))?;
    if !(value.is_finite() && value > 0.0) {
        bail!("radius `{text}`: must be a positive fraction of the RSM side");
    }
    Ok(value)
}

pub fn parse_sampler(text: &str) -> Result<Sampler> {
    Ok(Sampler::from_name(text)?)
}

pub fn parse_interp(text: &str) -> Result<bool> {
    match text {
        "on" | "true" => Ok(true),
        "off" | "false" => Ok(false),
        _ => bail!("interp `{text}`: expected on or off"),
    }
}

pub fn parse_size(text: &str) -> Result<(u32, u32)> {
    crate::load::parse_size(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axes() -> Axes {
        Axes {
            vpl: vec![8, 32],
            rsm: vec![256],
            radius: vec![0.1],
            sampler: vec![Sampler::Paper, Sampler::Full],
            interp: vec![false, true],
            size: vec![(64, 36)],
        }
    }

    #[test]
    fn the_product_gives_enumerating_samplers_one_point() {
        let points = axes().points();
        // paper: 2 interp x 2 vpl; full: 2 interp x 1.
        assert_eq!(points.len(), 6);
        assert!(
            points
                .iter()
                .filter(|p| p.sampler == Sampler::Full)
                .all(|p| p.vpl == 0)
        );
    }

    #[test]
    fn a_spec_replaces_the_axes_it_names() {
        let a = axes()
            .with_spec("vpl=1,2,3; sampler=hammersley ;size=640x360")
            .unwrap();
        assert_eq!(a.vpl, [1, 2, 3]);
        assert_eq!(a.sampler, [Sampler::Hammersley]);
        assert_eq!(a.size, [(640, 360)]);
        assert_eq!(a.rsm, [256]);
        assert!(axes().with_spec("bogus=1").is_err());
        assert!(axes().with_spec("vpl").is_err());
        assert!(axes().with_spec("sampler=nope").is_err());
        assert!(axes().with_spec("interp=maybe").is_err());
    }

    #[test]
    fn grids_are_united_without_repeats_and_grouped_by_size_and_rsm() {
        let grids = vec![
            "rsm=512;sampler=paper;interp=off;vpl=8".to_owned(),
            "rsm=256,512;sampler=paper;interp=off;vpl=8".to_owned(),
        ];
        let points = points(&axes(), &grids).unwrap();
        assert_eq!(points.len(), 2);
        assert_eq!(points[0].rsm, 256);
        assert_eq!(points[1].rsm, 512);
        assert!(super::points(&axes(), &["vpl=0;sampler=paper".to_owned()]).is_err());
    }
}

//! `bounce compare TEST.exr REFERENCE.exr`: how far one linear image is from another, over the
//! reference's geometry pixels (alpha > 0.5): the relative RMSE `sqrt(sum (a - b)^2 / sum b^2)`
//! over rgb, and the ratio of the means. The measure README's convergence figures are made with.

use anyhow::{Context, Result, bail};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct CompareArgs {
    /// The image under test (.exr, as `bounce render --out x.exr` writes it).
    test: PathBuf,
    /// The reference image (.exr), of the same size.
    reference: PathBuf,
}

/// What [`compare`] measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    pub relative_rmse: f64,
    /// mean(test) / mean(reference) over the compared pixels and channels.
    pub mean_ratio: f64,
    pub pixels: usize,
}

fn read(path: &Path) -> Result<image::Rgba32FImage> {
    let image =
        image::open(path).with_context(|| format!("{}: cannot read the image", path.display()))?;
    Ok(image.into_rgba32f())
}

/// The comparison of `test` with `reference` over the reference's pixels with alpha > 0.5.
pub fn compare(test: &image::Rgba32FImage, reference: &image::Rgba32FImage) -> Result<Comparison> {
    if test.dimensions() != reference.dimensions() {
        bail!(
            "the images differ in size: {:?} and {:?}",
            test.dimensions(),
            reference.dimensions()
        );
    }
    let (mut err2, mut ref2, mut sum_a, mut sum_b, mut pixels) = (0.0f64, 0.0f64, 0.0, 0.0, 0);
    for (a, b) in test.pixels().zip(reference.pixels()) {
        if b[3] <= 0.5 {
            continue;
        }
        pixels += 1;
        for c in 0..3 {
            let (x, y) = (f64::from(a[c]), f64::from(b[c]));
            err2 += (x - y) * (x - y);
            ref2 += y * y;
            sum_a += x;
            sum_b += y;
        }
    }
    Ok(Comparison {
        relative_rmse: (err2 / ref2).sqrt(),
        mean_ratio: sum_a / sum_b,
        pixels,
    })
}

pub fn run(args: CompareArgs) -> Result<ExitCode> {
    let c = compare(&read(&args.test)?, &read(&args.reference)?)?;
    if c.pixels == 0 {
        bail!(
            "{}: no pixel has geometry (alpha > 0.5)",
            args.reference.display()
        );
    }
    println!(
        "relative RMSE {:.4} ({:.2}%), mean ratio {:.4}, over {} pixels",
        c.relative_rmse,
        100.0 * c.relative_rmse,
        c.mean_ratio,
        c.pixels
    );
    Ok(ExitCode::SUCCESS)
}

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
    /// Also write where the error is: a PNG of |test - reference| per pixel (the rgb norm),
    /// white at the largest reference value and above.
    #[arg(long, value_name = "OUT.png")]
    diff: Option<PathBuf>,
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

/// |test - reference| as a grey image scaled by the reference's largest value.
fn diff_image(test: &image::Rgba32FImage, reference: &image::Rgba32FImage) -> image::GrayImage {
    let peak = reference
        .pixels()
        .map(|p| p[0].max(p[1]).max(p[2]))
        .fold(0.0f32, f32::max)
        .max(f32::MIN_POSITIVE);
    image::GrayImage::from_fn(test.width(), test.height(), |x, y| {
        let (a, b) = (test.get_pixel(x, y), reference.get_pixel(x, y));
        let d = (0..3).map(|c| (a[c] - b[c]).powi(2)).sum::<f32>().sqrt();
        image::Luma([((d / peak).clamp(0.0, 1.0).sqrt() * 255.0) as u8])
    })
}

pub fn run(args: CompareArgs) -> Result<ExitCode> {
    let (test, reference) = (read(&args.test)?, read(&args.reference)?);
    let c = compare(&test, &reference)?;
    if let Some(path) = &args.diff {
        diff_image(&test, &reference)
            .save(path)
            .with_context(|| format!("{}: cannot write", path.display()))?;
    }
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

//! The kernel registry and the kernels that need nothing outside this crate.

use super::HostError;
use crate::readback::ImageF32;
use bounce_graph::ParamValue;
use std::sync::Arc;

/// One image a kernel reads: the name it is bound to in the pass (`color`, `albedo`, ...).
pub struct HostImage<'a> {
    pub name: &'a str,
    pub image: &'a ImageF32,
}

/// The kernel's settings this frame: (its name for the setting, the parameter's value).
pub type HostSettings = [(String, ParamValue)];

/// Code a host pass runs: reads its input images, fills `output` (already of the output's
/// size). It must not leave a NaN or infinity in `output`.
pub trait HostKernel: Send + Sync {
    fn run(
        &self,
        inputs: &[HostImage<'_>],
        settings: &HostSettings,
        output: &mut ImageF32,
    ) -> Result<(), String>;
}

const KNOWN: &str = "`sanitize`, `oidn` (with the `oidn` feature)";

/// The kernel a pass names; `pass` is for the error.
pub fn kernel(pass: &str, name: &str) -> Result<Arc<dyn HostKernel>, HostError> {
    match name {
        "sanitize" => Ok(Arc::new(Sanitize)),
        "oidn" => oidn_kernel(pass),
        _ => Err(HostError::Unknown {
            pass: pass.to_owned(),
            kernel: name.to_owned(),
            known: KNOWN.to_owned(),
        }),
    }
}

#[cfg(feature = "oidn")]
fn oidn_kernel(pass: &str) -> Result<Arc<dyn HostKernel>, HostError> {
    super::oidn::Oidn::load()
        .map(|k| Arc::new(k) as Arc<dyn HostKernel>)
        .map_err(|reason| HostError::Unavailable {
            pass: pass.to_owned(),
            kernel: "oidn".to_owned(),
            reason,
        })
}

#[cfg(not(feature = "oidn"))]
fn oidn_kernel(pass: &str) -> Result<Arc<dyn HostKernel>, HostError> {
    Err(HostError::Unavailable {
        pass: pass.to_owned(),
        kernel: "oidn".to_owned(),
        reason: "this build of bounce has no Open Image Denoise: build it with `--features oidn` \
                 and OIDN_DIR set to the folder `bash scripts/fetch_oidn.sh` prints \
                 (README, *Denoising with Open Image Denoise*)"
            .to_owned(),
    })
}

/// Replaces every non-finite channel by zero: what a host pass may not pass on.
pub fn sanitize(data: &mut [[f32; 4]]) -> usize {
    let mut replaced = 0;
    for texel in data {
        for c in texel.iter_mut() {
            if !c.is_finite() {
                *c = 0.0;
                replaced += 1;
            }
        }
    }
    replaced
}

/// Copies its `color` input with NaN and infinities set to zero: a kernel with no library, so
/// the host pass machinery is tested in every build.
struct Sanitize;

impl HostKernel for Sanitize {
    fn run(
        &self,
        inputs: &[HostImage<'_>],
        _settings: &HostSettings,
        output: &mut ImageF32,
    ) -> Result<(), String> {
        let color = color_input(inputs, output)?;
        output.data.copy_from_slice(&color.data);
        sanitize(&mut output.data);
        Ok(())
    }
}

/// The `color` input, which must have the output's size.
pub(crate) fn color_input<'a>(
    inputs: &[HostImage<'a>],
    output: &ImageF32,
) -> Result<&'a ImageF32, String> {
    let color = inputs
        .iter()
        .find(|i| i.name == "color")
        .ok_or("binds no `color` image")?
        .image;
    if (color.width, color.height) != (output.width, output.height) {
        return Err(format!(
            "`color` is {}x{}, the output {}x{}: they must be the same size",
            color.width, color.height, output.width, output.height
        ));
    }
    Ok(color)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitize_removes_nan_and_infinities_only() {
        let mut d = vec![[f32::NAN, 1.0, f32::INFINITY, f32::NEG_INFINITY], [0.5; 4]];
        assert_eq!(sanitize(&mut d), 3);
        assert_eq!(d, vec![[0.0, 1.0, 0.0, 0.0], [0.5; 4]]);
    }

    #[test]
    fn an_unknown_kernel_names_the_known_ones() {
        let e = kernel("p", "nope").err().map(|e| e.to_string());
        assert_eq!(
            e.as_deref(),
            Some(
                "pass `p`: unknown host kernel `nope` (this build has: `sanitize`, `oidn` (with the `oidn` feature))"
            )
        );
    }

    #[cfg(not(feature = "oidn"))]
    #[test]
    fn oidn_without_the_feature_says_how_to_enable_it() {
        let e = kernel("denoise", "oidn").err().map(|e| e.to_string());
        let e = e.unwrap_or_default();
        assert!(
            e.starts_with("pass `denoise`: host kernel `oidn` is not available"),
            "{e}"
        );
        assert!(
            e.contains("--features oidn") && e.contains("scripts/fetch_oidn.sh"),
            "{e}"
        );
    }
}

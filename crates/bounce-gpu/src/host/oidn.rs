//! Intel Open Image Denoise (2.x, its CPU device) as a host kernel, loaded at run time.
//!
//! The library is opened with `dlopen` rather than linked, so a machine without it gets one
//! error when a pipeline names the kernel (at load), not a binary that cannot start. Its C API
//! is called directly: settings go by OIDN's own names (`cleanAux`, not the `clean_aux` a
//! wrapper once sent, which OIDN ignores).
//!
//! Settings the pass may map (`params: {"quality": "oidn.quality", ..}`): `quality` (an enum
//! whose option names `high`, `balanced` or `fast`), `albedo` and `normal` (bools: use the
//! bound `albedo` / `normal` images). The aux images are the G-buffer's, noise-free, so
//! `cleanAux` is set whenever one is given.

use super::kernels::{HostImage, HostKernel, HostSettings, color_input, sanitize};
use crate::readback::ImageF32;
use bounce_graph::ParamValue;
use libloading::Library;
use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

const SONAME: &str = "libOpenImageDenoise.so.2";
const DEVICE_CPU: c_uint = 1;
const FORMAT_FLOAT3: c_uint = 3;
const QUALITY_FAST: c_int = 4;
const QUALITY_BALANCED: c_int = 5;
const QUALITY_HIGH: c_int = 6;

type Device = *mut c_void;
type Filter = *mut c_void;

/// The C functions bounce calls, looked up once.
struct Api {
    new_device: unsafe extern "C" fn(c_uint) -> Device,
    commit_device: unsafe extern "C" fn(Device),
    device_error: unsafe extern "C" fn(Device, *mut *const c_char) -> c_int,
    new_filter: unsafe extern "C" fn(Device, *const c_char) -> Filter,
    shared_image: unsafe extern "C" fn(
        Filter,
        *const c_char,
        *mut c_void,
        c_uint,
        usize,
        usize,
        usize,
        usize,
        usize,
    ),
    set_bool: unsafe extern "C" fn(Filter, *const c_char, bool),
    get_bool: unsafe extern "C" fn(Filter, *const c_char) -> bool,
    set_int: unsafe extern "C" fn(Filter, *const c_char, c_int),
    commit_filter: unsafe extern "C" fn(Filter),
    execute_filter: unsafe extern "C" fn(Filter),
    release_filter: unsafe extern "C" fn(Filter),
    /// Keeps the functions above valid.
    _library: Library,
}

/// Where the library is looked for: `$OIDN_DIR/lib` when the variable is set (and only
/// there, so a wrong folder is an error, not a silent other copy), else the `OIDN_DIR` the
/// build saw, else the loader's own search (`LD_LIBRARY_PATH`, the system's folders).
pub fn candidates() -> Vec<PathBuf> {
    if let Some(dir) = std::env::var_os("OIDN_DIR") {
        return vec![PathBuf::from(dir).join("lib").join(SONAME)];
    }
    let mut out = Vec::new();
    if let Some(dir) = option_env!("OIDN_DIR") {
        out.push(PathBuf::from(dir).join("lib").join(SONAME));
    }
    out.push(PathBuf::from(SONAME));
    out
}

fn open_api(candidates: Vec<PathBuf>) -> Result<Api, String> {
    let mut tried = Vec::new();
    for path in candidates {
        // SAFETY: loading OIDN runs its initialisers, which have no preconditions.
        match unsafe { Library::new(&path) } {
            Ok(library) => return api(library).map_err(|e| format!("{}: {e}", path.display())),
            Err(e) => tried.push(format!("{}: {e}", path.display())),
        }
    }
    Err(format!(
        "cannot load Open Image Denoise ({}); run `bash scripts/fetch_oidn.sh` and set OIDN_DIR \
         to the folder it prints (its lib/ holds the library)",
        tried.join("; ")
    ))
}

fn api(library: Library) -> Result<Api, String> {
    // SAFETY: each symbol is declared with its signature from OIDN 2's oidn.h.
    unsafe {
        macro_rules! sym {
            ($name:literal) => {
                *library
                    .get(concat!($name, "\0").as_bytes())
                    .map_err(|e| e.to_string())?
            };
        }
        Ok(Api {
            new_device: sym!("oidnNewDevice"),
            commit_device: sym!("oidnCommitDevice"),
            device_error: sym!("oidnGetDeviceError"),
            new_filter: sym!("oidnNewFilter"),
            shared_image: sym!("oidnSetSharedFilterImage"),
            set_bool: sym!("oidnSetFilterBool"),
            get_bool: sym!("oidnGetFilterBool"),
            set_int: sym!("oidnSetFilterInt"),
            commit_filter: sym!("oidnCommitFilter"),
            execute_filter: sym!("oidnExecuteFilter"),
            release_filter: sym!("oidnReleaseFilter"),
            _library: library,
        })
    }
}

/// A committed CPU device. OIDN devices may be used from one thread at a time: the mutex.
struct DeviceHandle(Device);
// SAFETY: the handle is only used under the kernel's mutex.
unsafe impl Send for DeviceHandle {}

/// The process's one OIDN device (loading the library and its weights once).
struct Shared {
    api: Api,
    device: Mutex<DeviceHandle>,
}

fn shared() -> Result<&'static Shared, String> {
    static SHARED: OnceLock<Result<Shared, String>> = OnceLock::new();
    SHARED
        .get_or_init(|| {
            let api = open_api(candidates())?;
            // SAFETY: a new device of a valid type; errors are read back right after.
            let device = unsafe { (api.new_device)(DEVICE_CPU) };
            if device.is_null() {
                return Err("Open Image Denoise made no CPU device".to_owned());
            }
            // SAFETY: `device` is the non-null device just made, not yet shared.
            unsafe { (api.commit_device)(device) };
            check(&api, device)?;
            Ok(Shared {
                api,
                device: Mutex::new(DeviceHandle(device)),
            })
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// The device's pending error, if any.
fn check(api: &Api, device: Device) -> Result<(), String> {
    let mut message: *const c_char = std::ptr::null();
    // SAFETY: `device` is live; the message is OIDN's until the next call on it.
    let code = unsafe { (api.device_error)(device, &mut message) };
    if code == 0 {
        return Ok(());
    }
    let text = if message.is_null() {
        String::new()
    } else {
        // SAFETY: OIDN set `message` to a NUL-terminated string it keeps until the next call
        // on the device, and it is copied out before any.
        unsafe { CStr::from_ptr(message) }
            .to_string_lossy()
            .into_owned()
    };
    Err(format!("Open Image Denoise error {code}: {text}"))
}

/// The OIDN kernel: the "RT" filter (ray-traced images: HDR colour, optional albedo, normal).
pub struct Oidn {
    shared: &'static Shared,
}

/// What one run sets on the filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FilterSetup {
    pub quality: c_int,
    pub albedo: bool,
    pub normal: bool,
}

impl FilterSetup {
    fn from_settings(settings: &HostSettings) -> FilterSetup {
        let mut setup = FilterSetup {
            quality: QUALITY_HIGH,
            albedo: true,
            normal: true,
        };
        for (name, value) in settings {
            match (name.as_str(), value) {
                ("quality", ParamValue::Enum(option, _)) => {
                    setup.quality = match option.as_str() {
                        "fast" => QUALITY_FAST,
                        "balanced" => QUALITY_BALANCED,
                        _ => QUALITY_HIGH,
                    }
                }
                ("albedo", ParamValue::Bool(b)) => setup.albedo = *b,
                ("normal", ParamValue::Bool(b)) => setup.normal = *b,
                _ => {}
            }
        }
        setup
    }
}

/// What a run reports back of the filter (for tests: that the settings reached OIDN).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Applied {
    pub albedo: bool,
    pub normal: bool,
    /// OIDN's own `cleanAux`, read back from the filter.
    pub clean_aux: bool,
}

impl Oidn {
    pub fn load() -> Result<Oidn, String> {
        Ok(Oidn { shared: shared()? })
    }

    /// Denoises `color` into `output` with the aux images `setup` asks for (and `inputs`
    /// has); non-finite input is zeroed first, and output after.
    pub fn denoise(
        &self,
        inputs: &[HostImage<'_>],
        setup: FilterSetup,
        output: &mut ImageF32,
    ) -> Result<Applied, String> {
        let color = color_input(inputs, output)?;
        let aux = |name: &str, wanted: bool| -> Result<Option<Vec<[f32; 4]>>, String> {
            let Some(i) = inputs.iter().find(|i| i.name == name).filter(|_| wanted) else {
                return Ok(None);
            };
            if (i.image.width, i.image.height) != (output.width, output.height) {
                return Err(format!("`{name}` is not the size of `color`"));
            }
            let mut data = i.image.data.clone();
            sanitize(&mut data);
            Ok(Some(data))
        };
        let mut albedo = aux("albedo", setup.albedo)?;
        // OIDN takes a normal only with an albedo.
        let mut normal = if albedo.is_some() {
            aux("normal", setup.normal)?
        } else {
            None
        };
        let mut colour = color.data.clone();
        sanitize(&mut colour);
        let applied = self.execute(
            Images {
                colour: &mut colour,
                albedo: albedo.as_deref_mut(),
                normal: normal.as_deref_mut(),
            },
            setup.quality,
            output,
        )?;
        for (out, input) in output.data.iter_mut().zip(&color.data) {
            out[3] = if input[3].is_finite() { input[3] } else { 1.0 };
        }
        sanitize(&mut output.data);
        Ok(applied)
    }

    /// Runs the RT filter on `images` into `output` (every image `output`'s size).
    fn execute(
        &self,
        images: Images<'_>,
        quality: c_int,
        output: &mut ImageF32,
    ) -> Result<Applied, String> {
        let (w, h) = (output.width as usize, output.height as usize);
        let texels = w * h;
        let sizes = [
            Some(images.colour.len()),
            images.albedo.as_ref().map(|a| a.len()),
            images.normal.as_ref().map(|n| n.len()),
            Some(output.data.len()),
        ];
        if sizes.into_iter().flatten().any(|n| n != texels) {
            return Err(format!("an image is not {w}x{h}"));
        }
        let api = &self.shared.api;
        let device = self.shared.device.lock().unwrap_or_else(|p| p.into_inner());
        let cs = |s: &str| CString::new(s).unwrap_or_default();
        // SAFETY: every image was checked above to hold w*h RGBA f32 texels (16-byte stride,
        // 3 channels used) and is borrowed for this whole block, past the filter's execution
        // and release; the device is held under its mutex, so no other thread uses it.
        unsafe {
            let filter = (api.new_filter)(device.0, cs("RT").as_ptr());
            check(api, device.0)?;
            let image = |name: &str, data: *mut [f32; 4]| {
                (api.shared_image)(
                    filter,
                    cs(name).as_ptr(),
                    data.cast(),
                    FORMAT_FLOAT3,
                    w,
                    h,
                    0,
                    16,
                    16 * w,
                )
            };
            image("color", images.colour.as_mut_ptr());
            image("output", output.data.as_mut_ptr());
            let albedo = images
                .albedo
                .map(|a| image("albedo", a.as_mut_ptr()))
                .is_some();
            let normal = images
                .normal
                .map(|n| image("normal", n.as_mut_ptr()))
                .is_some();
            (api.set_bool)(filter, cs("hdr").as_ptr(), true);
            (api.set_bool)(filter, cs("cleanAux").as_ptr(), albedo);
            (api.set_int)(filter, cs("quality").as_ptr(), quality);
            (api.commit_filter)(filter);
            (api.execute_filter)(filter);
            let clean_aux = (api.get_bool)(filter, cs("cleanAux").as_ptr());
            let done = check(api, device.0);
            (api.release_filter)(filter);
            done?;
            Ok(Applied {
                albedo,
                normal,
                clean_aux,
            })
        }
    }
}

/// The images a filter reads, each w*h RGBA f32 texels.
struct Images<'a> {
    colour: &'a mut [[f32; 4]],
    albedo: Option<&'a mut [[f32; 4]]>,
    normal: Option<&'a mut [[f32; 4]]>,
}

impl HostKernel for Oidn {
    fn run(
        &self,
        inputs: &[HostImage<'_>],
        settings: &HostSettings,
        output: &mut ImageF32,
    ) -> Result<(), String> {
        self.denoise(inputs, FilterSetup::from_settings(settings), output)
            .map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: u32 = 64;
    const H: u32 = 48;

    fn image(f: impl Fn(u32, u32) -> [f32; 4]) -> ImageF32 {
        let data = (0..H)
            .flat_map(|y| (0..W).map(move |x| (x, y)))
            .map(|(x, y)| f(x, y))
            .collect();
        ImageF32 {
            width: W,
            height: H,
            data,
        }
    }

    /// A smooth gradient lit from the left, and its darker right half a different material.
    fn clean() -> ImageF32 {
        image(|x, y| {
            let light = 0.2 + 0.8 * x as f32 / W as f32 + 0.1 * y as f32 / H as f32;
            let albedo = if x < W / 2 { 0.8 } else { 0.3 };
            [
                light * albedo,
                light * albedo * 0.7,
                light * albedo * 0.5,
                1.0,
            ]
        })
    }

    /// `clean` with multiplicative noise of a fixed seed (a few samples per pixel's look).
    fn noisy(clean: &ImageF32) -> ImageF32 {
        let mut state = 0x2545_f491_u32;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state as f32 / u32::MAX as f32
        };
        let data = clean
            .data
            .iter()
            .map(|p| {
                let n = 2.0 * next();
                [p[0] * n, p[1] * n, p[2] * n, 1.0]
            })
            .collect();
        ImageF32 {
            width: W,
            height: H,
            data,
        }
    }

    fn albedo() -> ImageF32 {
        image(|x, _| {
            if x < W / 2 {
                [0.8, 0.56, 0.4, 1.0]
            } else {
                [0.3, 0.21, 0.15, 1.0]
            }
        })
    }

    fn normal() -> ImageF32 {
        image(|_, _| [0.0, 0.0, -1.0, 0.0])
    }

    fn mse(a: &ImageF32, b: &ImageF32) -> f64 {
        let sum: f64 = a
            .data
            .iter()
            .zip(&b.data)
            .flat_map(|(p, q)| (0..3).map(move |c| f64::from(p[c] - q[c]).powi(2)))
            .sum();
        sum / (a.data.len() * 3) as f64
    }

    fn blank() -> ImageF32 {
        image(|_, _| [0.0; 4])
    }

    fn run(inputs: &[HostImage<'_>], setup: FilterSetup) -> (ImageF32, Applied) {
        let kernel = Oidn::load().expect("OIDN loads (OIDN_DIR: bash scripts/fetch_oidn.sh)");
        let mut out = blank();
        let applied = kernel
            .denoise(inputs, setup, &mut out)
            .expect("OIDN denoises");
        (out, applied)
    }

    /// The colour with both auxiliary images, as a pipeline binds them.
    fn guided<'a>(
        color: &'a ImageF32,
        albedo: &'a ImageF32,
        normal: &'a ImageF32,
    ) -> [HostImage<'a>; 3] {
        [
            HostImage {
                name: "color",
                image: color,
            },
            HostImage {
                name: "albedo",
                image: albedo,
            },
            HostImage {
                name: "normal",
                image: normal,
            },
        ]
    }

    const HIGH: FilterSetup = FilterSetup {
        quality: QUALITY_HIGH,
        albedo: true,
        normal: true,
    };

    #[test]
    fn denoising_a_noisy_gradient_brings_it_closer_to_the_clean_one() {
        let (clean, albedo, normal) = (clean(), albedo(), normal());
        let noisy = noisy(&clean);
        let inputs = guided(&noisy, &albedo, &normal);
        let (out, _) = run(&inputs, HIGH);
        let (before, after) = (mse(&noisy, &clean), mse(&out, &clean));
        assert!(before > 0.01, "the input is noisy: MSE {before}");
        assert!(
            after < before / 10.0,
            "MSE {before} -> {after}: not a tenth"
        );
        let fast = FilterSetup {
            quality: QUALITY_FAST,
            ..HIGH
        };
        let (out_fast, _) = run(&inputs, fast);
        assert!(
            mse(&out_fast, &clean) < before / 5.0,
            "fast quality denoises too"
        );
    }

    #[test]
    fn albedo_and_normal_reach_the_filter_with_clean_aux_set_by_its_name() {
        let (clean, albedo, normal) = (clean(), albedo(), normal());
        let noisy = noisy(&clean);
        let color = HostImage {
            name: "color",
            image: &noisy,
        };
        let all = guided(&noisy, &albedo, &normal);
        let (guided, applied) = run(&all, HIGH);
        assert_eq!(
            applied,
            Applied {
                albedo: true,
                normal: true,
                clean_aux: true
            }
        );
        let (alone, applied) = run(
            &all,
            FilterSetup {
                albedo: false,
                ..HIGH
            },
        );
        assert_eq!(
            applied,
            Applied {
                albedo: false,
                normal: false,
                clean_aux: false
            }
        );
        let (unbound, applied) = run(&[color], HIGH);
        assert!(
            !applied.albedo,
            "an albedo setting without an image binds none"
        );
        assert_eq!(
            unbound.data, alone.data,
            "no albedo bound is no albedo asked for"
        );
        // The albedo's edge at the middle is what only the guided filter knows of.
        assert_ne!(guided.data, alone.data, "the aux images change the result");
        assert!(
            mse(&guided, &clean) < mse(&alone, &clean),
            "the guide helps on this image"
        );
    }

    #[test]
    fn nan_and_infinity_in_any_input_do_not_reach_the_output() {
        let (clean, mut albedo, normal) = (clean(), albedo(), normal());
        let mut noisy = noisy(&clean);
        noisy.data[5] = [f32::NAN, 0.5, 0.5, 1.0];
        noisy.data[W as usize * 20 + 30] = [f32::INFINITY, f32::NEG_INFINITY, 1.0, f32::NAN];
        albedo.data[7] = [f32::NAN; 4];
        let inputs = guided(&noisy, &albedo, &normal);
        let (out, _) = run(&inputs, HIGH);
        assert_eq!(
            out.first_non_finite(),
            None,
            "a non-finite texel reached the output"
        );
        let peak = out.data.iter().map(|p| p[0]).fold(0.0f32, f32::max);
        assert!(peak > 0.1, "the output is not black: peak {peak}");
    }

    #[test]
    fn a_missing_library_is_one_error_saying_how_to_get_it() {
        let missing = PathBuf::from("/nonexistent/oidn/lib").join(SONAME);
        let e = open_api(vec![missing]).err().unwrap_or_default();
        assert!(
            e.starts_with("cannot load Open Image Denoise (/nonexistent/oidn/lib/"),
            "{e}"
        );
        assert!(
            e.contains("bash scripts/fetch_oidn.sh") && e.contains("OIDN_DIR"),
            "{e}"
        );
    }
}

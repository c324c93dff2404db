//! The environment the system's GPU drivers read, prepared once at process start.
//!
//! Two facts about the drivers a machine without a GPU renders on (Mesa's lavapipe and llvmpipe),
//! each handled here rather than left to the user:
//! - **OpenGL float render targets.** wgpu's OpenGL backend allows rendering to `rgba32float` only
//!   where the context advertises `GL_EXT_color_buffer_float` or `GL_ARB_color_buffer_float`. Mesa's
//!   core-profile contexts advertise neither (float colour buffers are core since GL 3.0, so the
//!   extension is not listed), its compatibility-profile contexts list the ARB one. Without it the
//!   G-buffer cannot hold positions on llvmpipe OpenGL. Mesa's `MESA_GL_VERSION_OVERRIDE=4.5COMPAT`
//!   asks for the compatibility profile; GL 4.5 is what llvmpipe and every current Mesa driver
//!   provide, and the compute shaders need 4.3. A value the user set is kept.
//! - **`XDG_RUNTIME_DIR`.** Mesa's device-select Vulkan layer (`VK_LAYER_MESA_device_select`,
//!   part of mesa-vulkan-drivers) connects to a Wayland display while listing the devices, even for
//!   headless work (seen with gdb: `vkEnumeratePhysicalDevices` -> `wl_display_connect`), and
//!   libwayland prints `error: XDG_RUNTIME_DIR is invalid or not set` twice
//!   where the variable is unset (a root shell, CI). Where it is unset, it is pointed at a private
//!   directory of this user (`$TMPDIR/bounce-runtime-UID`, mode 0700), where no compositor listens.

use std::path::PathBuf;

/// Sets the variables described in the module documentation where they are unset.
///
/// # Safety
/// No other thread may exist: `std::env::set_var` races with any concurrent read of the
/// environment (`getenv` in a driver thread included). Call it first thing in `main`.
pub unsafe fn prepare() {
    if std::env::var_os("MESA_GL_VERSION_OVERRIDE").is_none() {
        // SAFETY: the caller guarantees that this is the only thread.
        unsafe { std::env::set_var("MESA_GL_VERSION_OVERRIDE", "4.5COMPAT") };
    }
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
        && let Some(dir) = private_runtime_dir()
    {
        // SAFETY: the caller guarantees that this is the only thread.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", dir) };
    }
}

/// A directory only this user can enter, created if missing; `None` where one exists that is not
/// ours or is open to others (then libwayland's warning is the lesser harm).
fn private_runtime_dir() -> Option<PathBuf> {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    let uid = std::fs::metadata("/proc/self").ok()?.uid();
    let dir = std::env::temp_dir().join(format!("bounce-runtime-{uid}"));
    match std::fs::DirBuilder::new().mode(0o700).create(&dir) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(_) => return None,
    }
    let meta = std::fs::symlink_metadata(&dir).ok()?;
    let private = meta.is_dir() && meta.uid() == uid && meta.permissions().mode() & 0o077 == 0;
    private.then_some(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_runtime_dir_is_private_and_reused() {
        let first = private_runtime_dir().expect("a private directory in the temp dir");
        let second = private_runtime_dir().expect("the same directory again");
        assert_eq!(first, second);
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&first)
            .expect("exists")
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o700, "{}", first.display());
    }
}

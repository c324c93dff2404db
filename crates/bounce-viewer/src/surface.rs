//! The window's surface: configured on resize, and the next texture to draw to, whatever state
//! the surface is in.

use crate::viewer::Viewer;
use anyhow::{Context, Result};
use bounce_gpu::Gpu;
use std::time::{Duration, Instant};
use winit::dpi::PhysicalSize;

impl Viewer {
    pub(crate) fn resize(&mut self, size: PhysicalSize<u32>) {
        if self.options.frames.is_some() {
            eprintln!("resized: {}x{}", size.width, size.height);
        }
        self.minimized = size.width == 0 || size.height == 0;
        if self.minimized {
            return;
        }
        self.config.width = size.width;
        self.config.height = size.height;
        self.surface
            .configure(&self.session.gpu.device, &self.config);
        self.window.request_redraw();
    }

    /// The surface's next texture, or `None` for a frame that cannot be shown (occluded, timed
    /// out, outdated or lost: the surface is reconfigured or recreated for the next frame).
    pub(crate) fn acquire(&mut self) -> Option<wgpu::SurfaceTexture> {
        let device = &self.session.gpu.device;
        if std::mem::take(&mut self.needs_configure) {
            let size = self.window.inner_size();
            if size.width == 0 || size.height == 0 {
                return None;
            }
            self.config.width = size.width;
            self.config.height = size.height;
            self.surface.configure(device, &self.config);
        }
        let texture = self.surface.get_current_texture();
        if self.options.frames.is_some() {
            let kind = match &texture {
                wgpu::CurrentSurfaceTexture::Success(_) => None,
                wgpu::CurrentSurfaceTexture::Suboptimal(_) => Some("suboptimal"),
                wgpu::CurrentSurfaceTexture::Timeout => Some("timeout"),
                wgpu::CurrentSurfaceTexture::Occluded => Some("occluded"),
                wgpu::CurrentSurfaceTexture::Outdated => Some("outdated"),
                wgpu::CurrentSurfaceTexture::Lost => Some("lost"),
                wgpu::CurrentSurfaceTexture::Validation => Some("validation"),
            };
            if let Some(kind) = kind {
                eprintln!("surface texture: {kind}");
            }
        }
        match texture {
            wgpu::CurrentSurfaceTexture::Success(t) => Some(t),
            wgpu::CurrentSurfaceTexture::Suboptimal(t) => {
                // Shown as is; the next frame gets a surface that matches the window again.
                self.window.request_redraw();
                self.needs_configure = true;
                Some(t)
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                self.repaint_at = Some(Instant::now() + Duration::from_millis(100));
                None
            }
            wgpu::CurrentSurfaceTexture::Outdated => {
                self.surface.configure(device, &self.config);
                self.window.request_redraw();
                None
            }
            wgpu::CurrentSurfaceTexture::Lost => {
                match self
                    .session
                    .gpu
                    .instance
                    .create_surface(self.window.clone())
                {
                    Ok(surface) => {
                        surface.configure(device, &self.config);
                        self.surface = surface;
                    }
                    Err(e) => {
                        eprintln!("warning: the surface was lost and cannot be recreated: {e}")
                    }
                }
                self.window.request_redraw();
                None
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                eprintln!("warning: acquiring the surface texture raised a validation error");
                self.repaint_at = Some(Instant::now() + Duration::from_millis(100));
                None
            }
        }
    }
}

/// The surface's configuration for a window of `size`: a non-sRGB format, vsync.
pub(crate) fn configuration(
    surface: &wgpu::Surface<'_>,
    gpu: &Gpu,
    size: PhysicalSize<u32>,
) -> Result<wgpu::SurfaceConfiguration> {
    let caps = surface.get_capabilities(&gpu.adapter);
    // The pipeline's output already holds sRGB-encoded values: a non-sRGB surface shows
    // them as they are (an sRGB one would encode them a second time).
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| {
            matches!(
                f,
                wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
            )
        })
        .context("the surface offers no Bgra8Unorm or Rgba8Unorm format")?;
    Ok(wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        color_space: wgpu::SurfaceColorSpace::Auto,
        width: size.width.max(1),
        height: size.height.max(1),
        present_mode: wgpu::PresentMode::AutoVsync,
        desired_maximum_frame_latency: 2,
        alpha_mode: caps
            .alpha_modes
            .first()
            .copied()
            .unwrap_or(wgpu::CompositeAlphaMode::Auto),
        view_formats: vec![],
    })
}

//! GPU code and nothing else: the device, the instanced block renderer and the
//! off-screen target. Input is plain per-instance data built elsewhere.

mod gpu;
mod mesh;
mod scene;
mod target;

pub use gpu::{Gpu, RenderError};
pub use scene::{BlockInstance, Ground, SceneRenderer, View};
pub use target::OffscreenTarget;

/// Depth format of every pass that draws the scene.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Background colour (linear), matched by the ground's fade.
pub const BACKGROUND: wgpu::Color = wgpu::Color {
    r: 0.62,
    g: 0.68,
    b: 0.75,
    a: 1.0,
};

/// Colour format of off-screen targets.
pub fn target_format() -> wgpu::TextureFormat {
    target::OFFSCREEN_FORMAT
}

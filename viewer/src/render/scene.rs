//! The scene pipeline: one unit cube drawn instanced for all blocks, and the ground
//! grid, into any colour target with a depth buffer.

use wgpu::util::DeviceExt;

use super::DEPTH_FORMAT;
use super::mesh::{CubeVertex, cube};

/// Per-block data on the GPU (56 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct BlockInstance {
    pub centre: [f32; 3],
    pub half_extents: [f32; 3],
    /// Unit quaternion `(x, y, z, w)`.
    pub orientation: [f32; 4],
    /// Linear RGB; alpha > 0.5 marks the block selected.
    pub colour: [f32; 4],
}

/// The ground square with its grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    pub centre: [f32; 2],
    pub height: f32,
    pub half_extent: f32,
    /// Minor grid spacing \[m\]; every fifth line is darker.
    pub spacing: f32,
}

/// Camera and options for one draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    pub view_projection: glam::Mat4,
    pub eye: glam::Vec3,
    pub edges: bool,
    pub ground: Option<Ground>,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    eye: [f32; 4],
    light: [f32; 4],
    ground: [f32; 4],
    options: [f32; 4],
}

/// Pipelines and buffers for drawing blocks into targets of one colour format.
pub struct SceneRenderer {
    block_pipeline: wgpu::RenderPipeline,
    ground_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    cube_vertices: wgpu::Buffer,
    cube_indices: wgpu::Buffer,
    index_count: u32,
    instances: wgpu::Buffer,
    instance_capacity: usize,
    instance_count: u32,
    draw_ground: bool,
}

const INSTANCE_ATTRIBUTES: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![
    2 => Float32x3, 3 => Float32x3, 4 => Float32x4, 5 => Float32x4
];
const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];

impl SceneRenderer {
    pub fn new(device: &wgpu::Device, colour_format: wgpu::TextureFormat) -> SceneRenderer {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene"),
            source: wgpu::ShaderSource::Wgsl(include_str!("shader.wgsl").into()),
        });
        let layout_globals = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&layout_globals)],
            immediate_size: 0,
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &layout_globals,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let depth = |write: bool| wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(write),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        };
        let target = [Some(wgpu::ColorTargetState {
            format: colour_format,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let block_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("blocks"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_block"),
                compilation_options: Default::default(),
                buffers: &[
                    Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<CubeVertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &VERTEX_ATTRIBUTES,
                    }),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<BlockInstance>() as u64,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: &INSTANCE_ATTRIBUTES,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(depth(true)),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_block"),
                compilation_options: Default::default(),
                targets: &target,
            }),
            multiview_mask: None,
            cache: None,
        });
        let ground_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("ground"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &shader,
                entry_point: Some("vs_ground"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: Some(depth(true)),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &shader,
                entry_point: Some("fs_ground"),
                compilation_options: Default::default(),
                targets: &target,
            }),
            multiview_mask: None,
            cache: None,
        });
        let (vertices, indices) = cube();
        let cube_vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cube vertices"),
            contents: bytemuck::cast_slice(&vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let cube_indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cube indices"),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        let instance_capacity = 64;
        let instances = Self::instance_buffer(device, instance_capacity);
        SceneRenderer {
            block_pipeline,
            ground_pipeline,
            globals,
            bind_group,
            cube_vertices,
            cube_indices,
            index_count: indices.len() as u32,
            instances,
            instance_capacity,
            instance_count: 0,
            draw_ground: false,
        }
    }

    fn instance_buffer(device: &wgpu::Device, capacity: usize) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("block instances"),
            size: (capacity * std::mem::size_of::<BlockInstance>()) as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Uploads the blocks and the camera for the next [`SceneRenderer::draw`].
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        view: &View,
        blocks: &[BlockInstance],
    ) {
        if blocks.len() > self.instance_capacity {
            self.instance_capacity = blocks.len().next_power_of_two();
            self.instances = Self::instance_buffer(device, self.instance_capacity);
        }
        if !blocks.is_empty() {
            queue.write_buffer(&self.instances, 0, bytemuck::cast_slice(blocks));
        }
        self.instance_count = blocks.len() as u32;
        let ground = view.ground.unwrap_or(Ground {
            centre: [0.0; 2],
            height: 0.0,
            half_extent: 1.0,
            spacing: 1.0,
        });
        self.draw_ground = view.ground.is_some();
        // Key light from the front-right, high: tops brightest, the two visible sides
        // of an iso view in two different shades.
        let light = glam::Vec3::new(0.45, -0.75, 1.0).normalize();
        let globals = Globals {
            view_proj: view.view_projection.to_cols_array_2d(),
            eye: view.eye.extend(1.0).to_array(),
            light: light.extend(0.0).to_array(),
            ground: [
                ground.centre[0],
                ground.centre[1],
                ground.height,
                ground.half_extent,
            ],
            options: [if view.edges { 1.0 } else { 0.0 }, ground.spacing, 0.0, 0.0],
        };
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
    }

    /// Records the draw into a pass that has a [`DEPTH_FORMAT`] depth attachment.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.bind_group, &[]);
        if self.draw_ground {
            pass.set_pipeline(&self.ground_pipeline);
            pass.draw(0..6, 0..1);
        }
        if self.instance_count > 0 {
            pass.set_pipeline(&self.block_pipeline);
            pass.set_vertex_buffer(0, self.cube_vertices.slice(..));
            pass.set_vertex_buffer(1, self.instances.slice(..));
            pass.set_index_buffer(self.cube_indices.slice(..), wgpu::IndexFormat::Uint16);
            pass.draw_indexed(0..self.index_count, 0, 0..self.instance_count);
        }
    }
}

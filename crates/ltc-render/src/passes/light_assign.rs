use super::{buffer_entry, compute_pipeline, storage_entry};
use crate::frame::{LightSet, Uploads};
use crate::{Camera, RenderError};

/// Screen tiles across.
pub const CLUSTERS_X: u32 = 32;
/// Screen tiles down.
pub const CLUSTERS_Y: u32 = 18;
/// Depth slices, exponentially spaced between the camera's near and far planes.
pub const CLUSTERS_Z: u32 = 48;
const CLUSTER_COUNT: u64 = (CLUSTERS_X * CLUSTERS_Y * CLUSTERS_Z) as u64;
/// List slots: two per cluster, its point lights and its spot lights.
const SLOT_COUNT: u64 = 2 * CLUSTER_COUNT;

/// What the last light assignment produced, read back from the GPU.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct ClusterStats {
    /// Light references over all clusters (the length the index list needed).
    pub total: u32,
    /// Most lights in one cluster.
    pub max_per_cluster: u32,
    /// Whether `total` exceeded the index list's capacity (the frame was then incomplete).
    pub overflowed: bool,
    /// The index list's capacity when the frame was assigned.
    pub capacity: u32,
}

/// The cluster grid uniform (`ClusterGrid` in `clusters.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct GridUniform {
    pub(crate) dims: [u32; 4],
    pub(crate) view: [[f32; 4]; 4],
    pub(crate) proj: [f32; 4],
    pub(crate) limits: [u32; 4],
    pub(crate) lights: [u32; 4],
}

/// The assignment's statistics (`ClusterStats` in `light_assign.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct ClusterStatsRaw {
    pub(crate) total: u32,
    pub(crate) max_count: u32,
    pub(crate) overflow: u32,
    pub(crate) capacity: u32,
}

/// The light-assignment pass of the clustered loop: three dispatches (count, prefix sum, fill)
/// that build exact per-cluster light lists on the GPU every frame, into the [`LightSet`]'s
/// index list. It owns the cluster grid's fixed-size buffers (grid uniform, counts, offsets,
/// cursors, statistics).
pub struct LightAssignPass {
    layout: wgpu::BindGroupLayout,
    /// For point lights only, and for sets with other types.
    count: [wgpu::ComputePipeline; 2],
    scan: [wgpu::ComputePipeline; 2],
    fill: [wgpu::ComputePipeline; 2],
    pub(crate) grid: wgpu::Buffer,
    pub(crate) counts: wgpu::Buffer,
    pub(crate) offsets: wgpu::Buffer,
    cursors: wgpu::Buffer,
    stats: wgpu::Buffer,
    stats_readback: wgpu::Buffer,
}

impl LightAssignPass {
    /// Builds the pipelines and the cluster grid's buffers.
    pub fn new(device: &wgpu::Device) -> Result<Self, RenderError> {
        let c = wgpu::ShaderStages::COMPUTE;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("light assignment"),
            entries: &[
                storage_entry(0, c, true),
                storage_entry(1, c, true),
                storage_entry(2, c, false),
                storage_entry(3, c, false),
                storage_entry(4, c, false),
                storage_entry(5, c, false),
                storage_entry(6, c, false),
                storage_entry(7, c, true),
            ],
        });
        let module = crate::shaders::module(device, crate::shaders::LIGHT_ASSIGN)?;
        // For point lights only (one list slot per cluster), and for sets with other types (two
        // slots, points then spots, and the spot lights' cone test).
        let others = [0.0, 1.0];
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("light assignment"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let buf = |label, size: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        let rw = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        Ok(Self {
            count: others.map(|o| {
                compute_pipeline(device, &pl, &module, "cluster_count", &[("OTHER_LIGHT_TYPES", o)])
            }),
            scan: others
                .map(|o| compute_pipeline(device, &pl, &module, "cluster_scan", &[("OTHER_LIGHT_TYPES", o)])),
            fill: others
                .map(|o| compute_pipeline(device, &pl, &module, "cluster_fill", &[("OTHER_LIGHT_TYPES", o)])),
            grid: buf(
                "cluster grid",
                std::mem::size_of::<GridUniform>() as u64,
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            ),
            counts: buf("cluster counts", SLOT_COUNT * 4, rw),
            offsets: buf("cluster offsets", SLOT_COUNT * 4, rw),
            cursors: buf("cluster cursors", SLOT_COUNT * 4, rw),
            stats: buf("cluster stats", std::mem::size_of::<ClusterStatsRaw>() as u64, rw),
            stats_readback: buf(
                "cluster stats readback",
                std::mem::size_of::<ClusterStatsRaw>() as u64,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
            layout,
        })
    }

    /// Group 0 over a light list's buffer and cluster index list.
    pub(crate) fn bind(
        &self,
        device: &wgpu::Device,
        lights: &wgpu::Buffer,
        cones: &wgpu::Buffer,
        indices: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("light assignment"),
            layout: &self.layout,
            entries: &[
                buffer_entry(0, &self.grid),
                buffer_entry(1, lights),
                buffer_entry(2, &self.counts),
                buffer_entry(3, &self.offsets),
                buffer_entry(4, &self.cursors),
                buffer_entry(5, indices),
                buffer_entry(6, &self.stats),
                buffer_entry(7, cones),
            ],
        })
    }

    /// Queues this frame's grid (camera, frame size, light count, list capacity) and cleared
    /// statistics.
    pub(crate) fn upload<'a>(
        &'a self,
        uploads: &mut Uploads<'a>,
        camera: &Camera,
        size: (u32, u32),
        lights: &LightSet,
    ) {
        let aspect = size.0 as f32 / size.1 as f32;
        // NDC = P00 x / depth (perspective) or P00 x (orthographic), and likewise for y; an
        // orthographic near plane at 0 gets a small positive one for the exponential slices.
        let (t, ortho, near) = match camera.projection {
            crate::Projection::Perspective => ((0.5 * camera.fov_y).tan(), 0, camera.near),
            crate::Projection::Orthographic { ymag, .. } => (ymag, 1, camera.near.max(camera.far * 1e-4)),
        };
        let capacity = lights.cluster_capacity();
        let [points, spots, directionals] = lights.type_counts();
        let grid = GridUniform {
            dims: [CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z, points + spots],
            view: glam::Mat4::look_at_rh(camera.position, camera.target, glam::Vec3::Y).to_cols_array_2d(),
            proj: [1.0 / (t * aspect), 1.0 / t, near, camera.far],
            limits: [capacity, size.0, size.1, ortho],
            lights: [points, spots, directionals, 0],
        };
        uploads.write(&self.grid, bytemuck::bytes_of(&grid));
        let stats = ClusterStatsRaw { total: 0, max_count: 0, overflow: 0, capacity };
        uploads.write(&self.stats, bytemuck::bytes_of(&stats));
    }

    /// Records the light assignment (count, prefix sum, fill) of a light set, and the copy of
    /// its statistics for [`LightAssignPass::read_stats`].
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        lights: &LightSet,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let others = usize::from(lights.has_other_types());
        // One list slot per cluster for point lights only, two with other types.
        encoder.clear_buffer(&self.counts, 0, Some(CLUSTER_COUNT * 4 * (1 + others as u64)));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("light assignment"),
            timestamp_writes: timestamps,
        });
        pass.set_bind_group(0, &lights.assign_group, &[]);
        let [points, spots, _] = lights.type_counts();
        let groups = (points + spots).div_ceil(64).max(1);
        pass.set_pipeline(&self.count[others]);
        pass.dispatch_workgroups(groups, 1, 1);
        pass.set_pipeline(&self.scan[others]);
        pass.dispatch_workgroups(1, 1, 1);
        pass.set_pipeline(&self.fill[others]);
        pass.dispatch_workgroups(groups, 1, 1);
        drop(pass);
        encoder.copy_buffer_to_buffer(&self.stats, 0, &self.stats_readback, 0, self.stats.size());
    }

    /// Reads the statistics of the last submitted assignment (blocks until the GPU is done).
    pub fn read_stats(&self, device: &wgpu::Device) -> Result<ClusterStats, RenderError> {
        let b = crate::readback::map_buffer(device, &self.stats_readback)?;
        let s: ClusterStatsRaw = bytemuck::pod_read_unaligned(&b);
        Ok(ClusterStats {
            total: s.total,
            max_per_cluster: s.max_count,
            overflowed: s.overflow != 0,
            capacity: s.capacity,
        })
    }
}

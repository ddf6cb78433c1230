use super::{
    compute_pipeline, storage_entry, uniform_entry, FrameBindings, LightBuffer, ModePipelines, ShadingMode,
};
use crate::{Camera, LtcGpuTables, RenderError};

/// Screen tiles across.
pub const CLUSTERS_X: u32 = 32;
/// Screen tiles down.
pub const CLUSTERS_Y: u32 = 18;
/// Depth slices, exponentially spaced between the camera's near and far planes.
pub const CLUSTERS_Z: u32 = 48;
const CLUSTER_COUNT: u64 = (CLUSTERS_X * CLUSTERS_Y * CLUSTERS_Z) as u64;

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

/// The most light references one index list can hold on a device.
fn max_refs(device: &wgpu::Device) -> u32 {
    let l = device.limits();
    (l.max_storage_buffer_binding_size.min(l.max_buffer_size) / 4).min(u64::from(u32::MAX)) as u32
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct GridUniform {
    dims: [u32; 4],
    view: [[f32; 4]; 4],
    proj: [f32; 4],
    limits: [u32; 4],
}

/// Clustered light culling: a light-assignment pass (count, prefix sum, fill) that builds exact
/// per-cluster light lists on the GPU every frame, and an accumulation pass that loops over the
/// pixel's cluster only, in LTC, BRDF or floor mode.
pub struct ClusterPass {
    assign_layout: wgpu::BindGroupLayout,
    shade_layout: wgpu::BindGroupLayout,
    count: wgpu::ComputePipeline,
    scan: wgpu::ComputePipeline,
    fill: wgpu::ComputePipeline,
    shade: ModePipelines,
    grid: wgpu::Buffer,
    counts: wgpu::Buffer,
    offsets: wgpu::Buffer,
    cursors: wgpu::Buffer,
    stats: wgpu::Buffer,
    stats_readback: wgpu::Buffer,
    indices: wgpu::Buffer,
    capacity: u32,
}

/// The bind groups of one light list and sums buffer.
pub struct ClusterBindings {
    assign: wgpu::BindGroup,
    shade: wgpu::BindGroup,
    light_count: u32,
}

impl ClusterPass {
    /// Builds the pipelines and the cluster buffers, with room for `capacity` light references.
    pub fn new(device: &wgpu::Device, frame: &FrameBindings, tables: &LtcGpuTables, capacity: u32) -> Self {
        let c = wgpu::ShaderStages::COMPUTE;
        let assign_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cluster assign"),
            entries: &[
                uniform_entry(0, c),
                storage_entry(1, c, true),
                storage_entry(2, c, false),
                storage_entry(3, c, false),
                storage_entry(4, c, false),
                storage_entry(5, c, false),
                storage_entry(6, c, false),
            ],
        });
        let shade_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("clustered lights"),
            entries: &[
                uniform_entry(0, c),
                storage_entry(1, c, true),
                storage_entry(2, c, true),
                storage_entry(3, c, true),
                storage_entry(4, c, true),
                storage_entry(5, c, false),
            ],
        });
        let assign_module = crate::shaders::module(
            device,
            "cluster_assign.wgsl",
            crate::shaders::CLUSTER_ASSIGN_SOURCE_FILES,
        );
        let shade_module =
            crate::shaders::module(device, "clustered.wgsl", crate::shaders::CLUSTERED_SOURCE_FILES);
        let assign_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cluster assign"),
            bind_group_layouts: &[Some(&assign_layout)],
            immediate_size: 0,
        });
        let shade_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("clustered accumulate"),
            bind_group_layouts: &[Some(&frame.layout), Some(&tables.layout), Some(&shade_layout)],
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
        let capacity = capacity.clamp(1, max_refs(device));
        Self {
            count: compute_pipeline(device, &assign_pl, &assign_module, "cluster_count"),
            scan: compute_pipeline(device, &assign_pl, &assign_module, "cluster_scan"),
            fill: compute_pipeline(device, &assign_pl, &assign_module, "cluster_fill"),
            shade: ModePipelines::new(device, &shade_pl, &shade_module, "clustered"),
            grid: buf(
                "cluster grid",
                std::mem::size_of::<GridUniform>() as u64,
                wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            ),
            counts: buf("cluster counts", CLUSTER_COUNT * 4, rw),
            offsets: buf("cluster offsets", CLUSTER_COUNT * 4, rw),
            cursors: buf("cluster cursors", CLUSTER_COUNT * 4, rw),
            stats: buf("cluster stats", 16, rw),
            stats_readback: buf(
                "cluster stats readback",
                16,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
            indices: buf("cluster light indices", u64::from(capacity) * 4, rw),
            capacity,
            assign_layout,
            shade_layout,
        }
    }

    /// Light references the index list holds.
    pub fn capacity(&self) -> u32 {
        self.capacity
    }

    /// Grows the index list to at least `capacity` references (bind groups must be rebuilt).
    pub fn grow(&mut self, device: &wgpu::Device, capacity: u32) -> Result<(), RenderError> {
        let max = max_refs(device);
        if capacity > max {
            return Err(RenderError::Unsupported(format!(
                "the cluster lists need {capacity} light references, over this device's {max}"
            )));
        }
        self.capacity = capacity.next_power_of_two().min(max);
        self.indices = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cluster light indices"),
            size: u64::from(self.capacity) * 4,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Ok(())
    }

    /// Bind groups for a light list and its sums.
    pub fn bind(&self, device: &wgpu::Device, lights: &LightBuffer) -> ClusterBindings {
        fn e(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
            wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() }
        }
        let assign = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cluster assign"),
            layout: &self.assign_layout,
            entries: &[
                e(0, &self.grid),
                e(1, lights.light_buffer()),
                e(2, &self.counts),
                e(3, &self.offsets),
                e(4, &self.cursors),
                e(5, &self.indices),
                e(6, &self.stats),
            ],
        });
        let shade = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("clustered lights"),
            layout: &self.shade_layout,
            entries: &[
                e(0, &self.grid),
                e(1, lights.light_buffer()),
                e(2, &self.counts),
                e(3, &self.offsets),
                e(4, &self.indices),
                e(5, &lights.sums),
            ],
        });
        ClusterBindings { assign, shade, light_count: lights.len() }
    }

    /// Writes the grid for a camera and frame size.
    pub fn set_camera(&self, queue: &wgpu::Queue, camera: &Camera, size: (u32, u32), light_count: u32) {
        let aspect = size.0 as f32 / size.1 as f32;
        let t = (0.5 * camera.fov_y).tan();
        let u = GridUniform {
            dims: [CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z, light_count],
            view: glam::Mat4::look_at_rh(camera.position, camera.target, glam::Vec3::Y).to_cols_array_2d(),
            proj: [1.0 / (t * aspect), 1.0 / t, camera.near, camera.far],
            limits: [self.capacity, size.0, size.1, 0],
        };
        queue.write_buffer(&self.grid, 0, bytemuck::bytes_of(&u));
        queue.write_buffer(&self.stats, 0, bytemuck::cast_slice(&[0u32, 0, 0, self.capacity]));
    }

    /// Records the light assignment (count, prefix sum, fill).
    pub fn encode_assign(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        b: &ClusterBindings,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        encoder.clear_buffer(&self.counts, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cluster assign"),
            timestamp_writes: timestamps,
        });
        pass.set_bind_group(0, &b.assign, &[]);
        let groups = b.light_count.div_ceil(64).max(1);
        pass.set_pipeline(&self.count);
        pass.dispatch_workgroups(groups, 1, 1);
        pass.set_pipeline(&self.scan);
        pass.dispatch_workgroups(1, 1, 1);
        pass.set_pipeline(&self.fill);
        pass.dispatch_workgroups(groups, 1, 1);
        drop(pass);
        encoder.copy_buffer_to_buffer(&self.stats, 0, &self.stats_readback, 0, 16);
    }

    /// Records the clustered accumulation (it overwrites every covered pixel's sums).
    #[allow(clippy::too_many_arguments)]
    pub fn encode_accumulate(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        mode: ShadingMode,
        frame: &FrameBindings,
        tables: &LtcGpuTables,
        b: &ClusterBindings,
        lights: &LightBuffer,
        size: (u32, u32),
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        encoder.clear_buffer(&lights.sums, 0, None);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("clustered accumulate"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(self.shade.get(mode));
        pass.set_bind_group(0, frame.bind_group(), &[]);
        pass.set_bind_group(1, &tables.bind_group, &[]);
        pass.set_bind_group(2, &b.shade, &[]);
        pass.dispatch_workgroups(size.0.div_ceil(8), size.1.div_ceil(8), 1);
    }

    /// Reads the stats of the last submitted assignment (blocks until the GPU is done).
    pub fn read_stats(&self, device: &wgpu::Device) -> Result<ClusterStats, RenderError> {
        let b = crate::readback::map_buffer(device, &self.stats_readback)?;
        let w = |i: usize| u32::from_le_bytes([b[4 * i], b[4 * i + 1], b[4 * i + 2], b[4 * i + 3]]);
        Ok(ClusterStats { total: w(0), max_per_cluster: w(1), overflowed: w(2) != 0, capacity: w(3) })
    }
}

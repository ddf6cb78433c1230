use super::compute_pipeline;
use crate::frame::{FrameInputs, GridUniform, LightSet, Uploads};
use crate::shaders::Entry;
use crate::{Camera, RenderError};

/// The light-assignment pass of the clustered loop: three dispatches (count, prefix sum, fill)
/// that build exact per-cluster light lists on the GPU every frame, into the [`LightSet`]'s
/// cluster lists.
pub struct LightAssignPass {
    /// For point lights only, and for sets with other types.
    count: [wgpu::ComputePipeline; 2],
    scan: [wgpu::ComputePipeline; 2],
    fill: [wgpu::ComputePipeline; 2],
}

impl LightAssignPass {
    /// Builds the pipelines on the light assignment's layout of `inputs`.
    pub fn new(device: &wgpu::Device, inputs: &FrameInputs) -> Result<Self, RenderError> {
        let module = crate::shaders::module(device, Entry::LightAssign, &[]);
        // For point lights only (one list slot per cluster), and for sets with other types (a
        // slot per clustered type, and each type's own culling test).
        let others = [0.0, 1.0];
        let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("light assignment"),
            bind_group_layouts: &[Some(&inputs.assign_layout)],
            immediate_size: 0,
        });
        let pipelines = |entry| {
            others.map(|o| compute_pipeline(device, &pl, &module, entry, &[("OTHER_LIGHT_TYPES", o)]))
        };
        Ok(Self {
            count: pipelines("cluster_count"),
            scan: pipelines("cluster_scan"),
            fill: pipelines("cluster_fill"),
        })
    }

    /// Queues this frame's grid (camera, frame size, light count, list capacity), cleared
    /// statistics, and its wide lights ([`crate::frame::wide_lights`]): the bits that keep them
    /// out of the lists and the batches the lighting pass shades them in.
    pub(crate) fn upload<'a>(
        &self,
        uploads: &mut Uploads<'a>,
        camera: &Camera,
        size: (u32, u32),
        lights: &'a LightSet,
    ) {
        let capacity = lights.cluster_capacity();
        let grid = GridUniform::new(camera, size, lights.clustered_len(), lights.type_begin(), capacity);
        lights.upload_grid(uploads, &grid);
        let stats = crate::frame::ClusterStatsRaw { total: 0, max_count: 0, overflow: 0, capacity };
        uploads.write(&lights.clusters.stats, bytemuck::bytes_of(&stats));
    }

    /// Records the light assignment (count, prefix sum, fill) of a light set, and the copy of
    /// its statistics for [`LightSet::read_cluster_stats`].
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        lights: &LightSet,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let others = usize::from(lights.has_other_types());
        // One list slot per cluster for point lights only, one per clustered type with others.
        let c = &lights.clusters;
        encoder.clear_buffer(&c.counts, 0, Some(c.count_bytes(others == 1)));
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("light assignment"),
            timestamp_writes: timestamps,
        });
        pass.set_bind_group(0, &lights.assign_group, &[]);
        let groups = lights.clustered_len().div_ceil(64).max(1);
        pass.set_pipeline(&self.count[others]);
        pass.dispatch_workgroups(groups, 1, 1);
        pass.set_pipeline(&self.scan[others]);
        pass.dispatch_workgroups(1, 1, 1);
        pass.set_pipeline(&self.fill[others]);
        pass.dispatch_workgroups(groups, 1, 1);
        drop(pass);
        encoder.copy_buffer_to_buffer(&c.stats, 0, &c.stats_readback, 0, c.stats.size());
    }
}

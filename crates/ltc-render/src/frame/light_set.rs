//! [`LightSet`]: everything whose lifetime is the light list's.

use crate::lights::{GpuLight, GpuLightCone, Light};
use crate::passes::{LightAssignPass, LightingPass, BATCH_SIZE};
use crate::RenderError;

pub(crate) const LIGHT_BYTES: u64 = std::mem::size_of::<GpuLight>() as u64;

/// Bytes of one brute-force batch: the uniform window one dispatch binds.
pub(crate) const BATCH_BYTES: u64 = BATCH_SIZE as u64 * LIGHT_BYTES;

/// Light references the cluster lists of a new light set hold before they first grow.
pub(crate) const INITIAL_CLUSTER_CAPACITY: u32 = 1 << 20;

/// The uniform of one brute-force batch (`Batch` in `lighting.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct BatchUniform {
    pub(crate) first: u32,
    pub(crate) count: u32,
    pub(crate) spot_begin: u32,
    pub(crate) directional_begin: u32,
}

/// A light list on the GPU: the light buffer, the per-batch uniforms of the brute-force loop,
/// the cluster index list of the clustered loop, and the bind groups over them.
/// [`crate::Renderer::set_lights`] rebuilds it; a resize does not touch it.
///
/// The light buffer holds the lights in type order — point, spot, directional lights, each type
/// in the order given — so that each loop runs over one type.
pub struct LightSet {
    lights: Vec<Light>,
    type_counts: [u32; 3],
    pub(crate) buffer: wgpu::Buffer,
    pub(crate) cones: wgpu::Buffer,
    batches: wgpu::Buffer,
    pub(crate) batch_stride: u64,
    pub(crate) cluster_indices: wgpu::Buffer,
    pub(crate) cluster_capacity: u32,
    /// Group 3 of the lighting pass.
    pub(crate) lighting_group: wgpu::BindGroup,
    /// Group 0 of the light-assignment pass.
    pub(crate) assign_group: wgpu::BindGroup,
}

impl LightSet {
    /// The most lights one light set can hold on a device: the light buffer is also bound whole
    /// as a storage buffer (by the clustered loop and the light assignment).
    pub fn max_lights(device: &wgpu::Device) -> usize {
        (Self::max_bytes(device) / LIGHT_BYTES) as usize / BATCH_SIZE as usize * BATCH_SIZE as usize
    }

    fn max_bytes(device: &wgpu::Device) -> u64 {
        let l = device.limits();
        l.max_buffer_size.min(l.max_storage_buffer_binding_size).min(u64::from(u32::MAX))
    }

    /// The most light references a cluster index list can hold on a device.
    pub(crate) fn max_cluster_refs(device: &wgpu::Device) -> u32 {
        let l = device.limits();
        (l.max_storage_buffer_binding_size.min(l.max_buffer_size) / 4).min(u64::from(u32::MAX)) as u32
    }

    pub(crate) fn new(
        device: &wgpu::Device,
        lighting: &LightingPass,
        assign: &LightAssignPass,
        lights: &[Light],
        cluster_capacity: u32,
    ) -> Result<Self, RenderError> {
        use wgpu::util::DeviceExt;
        let max = Self::max_lights(device);
        if lights.len() > max {
            return Err(RenderError::TooManyLights {
                count: lights.len(),
                bytes: lights.len() as u64 * LIGHT_BYTES,
                limit: Self::max_bytes(device),
                max,
            });
        }
        let batch = BATCH_SIZE as usize;
        let nbatches = lights.len().div_ceil(batch).max(1);
        let type_counts = type_counts(lights);
        let (mut raw, mut raw_cones) = gpu_lights(lights);
        // Whole batches: each binds a full BATCH_SIZE window; the padding is never read.
        raw.resize(nbatches * batch, bytemuck::Zeroable::zeroed());
        // At least one entry: a storage binding cannot be empty.
        raw_cones.resize(raw_cones.len().max(1), bytemuck::Zeroable::zeroed());
        let usage = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("lights"),
            contents: bytemuck::cast_slice(&raw),
            usage,
        });
        let cones = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("light cones"),
            contents: bytemuck::cast_slice(&raw_cones),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let batch_stride = u64::from(device.limits().min_uniform_buffer_offset_alignment).max(16);
        let mut batch_bytes = vec![0u8; nbatches * batch_stride as usize];
        let spots_at = type_counts[0];
        let directionals_at = type_counts[0] + type_counts[1];
        for b in 0..nbatches {
            let first = (b * batch) as u32;
            let count = (lights.len() as u32).saturating_sub(first).min(BATCH_SIZE);
            let within = |at: u32| at.saturating_sub(first).min(count);
            let o = b * batch_stride as usize;
            batch_bytes[o..o + 16].copy_from_slice(bytemuck::bytes_of(&BatchUniform {
                first,
                count,
                spot_begin: within(spots_at),
                directional_begin: within(directionals_at),
            }));
        }
        let batches = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("light batches"),
            contents: &batch_bytes,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let cluster_capacity = cluster_capacity.clamp(1, Self::max_cluster_refs(device));
        let cluster_indices = cluster_index_buffer(device, cluster_capacity);
        Ok(Self {
            lighting_group: lighting.bind_lights(device, &buffer, &cones, &batches, assign, &cluster_indices),
            assign_group: assign.bind(device, &buffer, &cones, &cluster_indices),
            lights: lights.to_vec(),
            type_counts,
            buffer,
            cones,
            batches,
            batch_stride,
            cluster_indices,
            cluster_capacity,
        })
    }

    /// The lights, as given.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// How many point, spot and directional lights the set holds.
    pub fn type_counts(&self) -> [u32; 3] {
        self.type_counts
    }

    /// Whether the set holds spot or directional lights (the passes then use their pipelines
    /// for every type; a set of point lights only, those without the other types' loops).
    pub fn has_other_types(&self) -> bool {
        self.type_counts[1] + self.type_counts[2] > 0
    }

    /// Number of lights.
    pub fn len(&self) -> usize {
        self.lights.len()
    }

    /// Whether there are no lights.
    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// Dispatches the brute-force loop makes per frame (one per batch of [`BATCH_SIZE`]).
    pub fn batch_count(&self) -> u32 {
        (self.lights.len() as u32).div_ceil(BATCH_SIZE)
    }

    /// The light buffer: [`crate::GpuLight`]s in type order (points, spots, directionals),
    /// padded to whole batches.
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Light references the cluster lists hold now.
    pub fn cluster_capacity(&self) -> u32 {
        self.cluster_capacity
    }

    /// Overwrites the lights in place (one buffer write) when the count of each type is
    /// unchanged; returns `false`, changing nothing, when it is not.
    pub(crate) fn write(&mut self, queue: &wgpu::Queue, lights: &[Light]) -> bool {
        if lights.len() != self.lights.len() || type_counts(lights) != self.type_counts {
            return false;
        }
        let (raw, raw_cones) = gpu_lights(lights);
        queue.write_buffer(&self.buffer, 0, bytemuck::cast_slice(&raw));
        queue.write_buffer(&self.cones, 0, bytemuck::cast_slice(&raw_cones));
        self.lights.clear();
        self.lights.extend_from_slice(lights);
        true
    }

    /// Reallocates the cluster lists for at least `refs` light references.
    pub(crate) fn grow_clusters(
        &mut self,
        device: &wgpu::Device,
        lighting: &LightingPass,
        assign: &LightAssignPass,
        refs: u32,
    ) -> Result<(), RenderError> {
        let max = Self::max_cluster_refs(device);
        if refs > max {
            return Err(RenderError::ClusterOverflow { needed: refs, max });
        }
        self.cluster_capacity = refs.next_power_of_two().min(max);
        self.cluster_indices = cluster_index_buffer(device, self.cluster_capacity);
        self.lighting_group = lighting.bind_lights(
            device,
            &self.buffer,
            &self.cones,
            &self.batches,
            assign,
            &self.cluster_indices,
        );
        self.assign_group = assign.bind(device, &self.buffer, &self.cones, &self.cluster_indices);
        Ok(())
    }
}

/// How many lights of each type (by [`crate::LightKind::code`]).
fn type_counts(lights: &[Light]) -> [u32; 3] {
    let mut n = [0u32; 3];
    for l in lights {
        n[l.kind.code() as usize] += 1;
    }
    n
}

/// The GPU records and their cones in type order, each type in the order given.
fn gpu_lights(lights: &[Light]) -> (Vec<GpuLight>, Vec<GpuLightCone>) {
    let mut raw = Vec::with_capacity(lights.len());
    let mut cones = Vec::with_capacity(lights.len());
    for code in 0..3 {
        for l in lights.iter().filter(|l| l.kind.code() == code) {
            raw.push(GpuLight::from(l));
            cones.push(GpuLightCone::from(l));
        }
    }
    (raw, cones)
}

fn cluster_index_buffer(device: &wgpu::Device, capacity: u32) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("cluster light indices"),
        size: u64::from(capacity) * 4,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

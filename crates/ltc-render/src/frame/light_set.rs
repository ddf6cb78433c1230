//! [`LightSet`]: everything whose lifetime is the light list's — the lights in type order, the
//! brute-force batches, and the cluster grid's buffers and index list.

use super::{buffer_entry, FrameInputs};
use crate::lights::{count_types, gpu_shape, GpuLight, Light, LightType, PerType};
use crate::RenderError;

/// Lights one brute-force dispatch adds (`BATCH_SIZE` in the shaders): one 32 KiB uniform
/// binding. Bounded batches also keep every dispatch short.
pub const BATCH_SIZE: u32 = 1024;

pub(crate) const LIGHT_BYTES: u64 = std::mem::size_of::<GpuLight>() as u64;

/// Bytes of one brute-force batch: the uniform window one dispatch binds.
pub(crate) const BATCH_BYTES: u64 = BATCH_SIZE as u64 * LIGHT_BYTES;

/// Light references the cluster lists of a new light set hold before they first grow.
pub(crate) const INITIAL_CLUSTER_CAPACITY: u32 = 1 << 20;

/// Screen tiles across.
pub const CLUSTERS_X: u32 = 32;
/// Screen tiles down.
pub const CLUSTERS_Y: u32 = 18;
/// Depth slices, exponentially spaced between the camera's near and far planes.
pub const CLUSTERS_Z: u32 = 48;
const CLUSTER_COUNT: u64 = (CLUSTERS_X * CLUSTERS_Y * CLUSTERS_Z) as u64;

/// Entries of a `type_begin` table (`Batch`, `ClusterGrid`): where each light type begins, and
/// where the last ends.
const TYPE_BEGIN_LEN: usize = 8;
const _: () = assert!(LightType::COUNT < TYPE_BEGIN_LEN, "type_begin holds a begin per type and an end");

/// Where each type's lights begin among `counts` lights in type order, and where they end.
fn type_begin(counts: &PerType<u32>) -> [u32; TYPE_BEGIN_LEN] {
    let mut table = [0; TYPE_BEGIN_LEN];
    let mut at = 0;
    for (t, n) in counts.iter() {
        table[t as usize] = at;
        at += n;
    }
    table[LightType::COUNT..].fill(at);
    table
}

/// The uniform of one brute-force batch (`Batch` in `lighting.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct BatchUniform {
    pub(crate) first: u32,
    pub(crate) count: u32,
    /// The area lights the dispatch shades, [x, y) of each pixel's, and its punctual lights
    /// where x is 0 ([`AreaWindows`]).
    pub(crate) area_window: [u32; 2],
    pub(crate) type_begin: [u32; TYPE_BEGIN_LEN],
    /// 1 where the dispatch writes the sums (the frame's first), 0 where it adds to them.
    pub(crate) writes: u32,
    /// 1 where the dispatch adds its lights to the light-count view's figure (the clustered
    /// loop's dispatches and its wide lights' batches), 0 for brute force.
    pub(crate) counts: u32,
    pub(crate) _pad: [u32; 2],
}

impl BatchUniform {
    /// The record with another window of the area lights.
    fn with_window(mut self, area_window: [u32; 2]) -> Self {
        self.area_window = area_window;
        self.writes = u32::from(self.writes != 0 && area_window[0] == 0);
        self
    }
}

/// Which loop a light list's batch records serve.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Batches {
    /// The brute-force loop over the whole list: its first dispatch writes the sums.
    BruteForce,
    /// The clustered loop's wide lights ([`super::wide_lights`]): after the clustered dispatch,
    /// they add to the sums and to the light count.
    Wide,
}

/// The batch records of `len` lights in type order (`begin` where each type begins): per batch,
/// the whole batch, followed by a record per window of its area lights where it has more than one
/// window; and per batch where its records begin and how many windows follow (0: none).
fn batch_records(
    begin: [u32; TYPE_BEGIN_LEN],
    len: u32,
    windows: AreaWindows,
    role: Batches,
) -> (Vec<BatchUniform>, Vec<(u32, u32)>) {
    let area_of = |first: u32, count: u32| {
        let [a, b] = [LightType::Rect as usize, LightType::Tube as usize + 1]
            .map(|t| begin[t].saturating_sub(first).min(count));
        b - a
    };
    let nbatches = len.div_ceil(BATCH_SIZE).max(1);
    let mut records = Vec::new();
    let mut starts = Vec::with_capacity(nbatches as usize);
    for b in 0..nbatches {
        let first = b * BATCH_SIZE;
        let count = len.saturating_sub(first).min(BATCH_SIZE);
        let record = BatchUniform {
            first,
            count,
            area_window: [0, u32::MAX],
            type_begin: begin.map(|at| at.saturating_sub(first).min(count)),
            writes: u32::from(role == Batches::BruteForce && first == 0),
            counts: u32::from(role == Batches::Wide),
            _pad: [0; 2],
        };
        let n = windows.count_for(area_of(first, count));
        starts.push((records.len() as u32, if n > 1 { n } else { 0 }));
        records.push(record);
        if n > 1 {
            records.extend((0..n).map(|k| record.with_window(windows.window(k, n))));
        }
    }
    (records, starts)
}

/// Records laid out `stride` bytes apart, as their dynamic offsets bind them.
fn record_bytes(records: &[BatchUniform], stride: u64) -> Vec<u8> {
    let size = std::mem::size_of::<BatchUniform>();
    let mut bytes = vec![0u8; records.len() * stride as usize];
    for (i, r) in records.iter().enumerate() {
        let o = i * stride as usize;
        bytes[o..o + size].copy_from_slice(bytemuck::bytes_of(r));
    }
    bytes
}

/// The records (byte offsets, `stride` apart) of batch `b`'s dispatches: the whole batch, or one
/// per window of its area lights where `windowed` and it has several.
fn dispatches_of(starts: &[(u32, u32)], b: usize, windowed: bool, stride: u64) -> impl Iterator<Item = u32> {
    let (whole, n) = starts[b];
    let (first, n) = if windowed && n > 1 { (whole + 1, n) } else { (whole, 1) };
    (first..first + n).map(move |r| (u64::from(r) * stride) as u32)
}

/// How many of a pixel's area lights one lighting dispatch shades. On a GPU every dispatch
/// shades them all. Mesa's llvmpipe (lavapipe, and its OpenGL driver) ends every loop of a shader
/// invocation once its loops have run 65,535 iterations in all, silently, and it runs a subgroup's
/// invocations as the lanes of one loop; BRDF mode's quadrature runs n² + n + 1 iterations per
/// area light (n × n cells), so on a CPU adapter a dispatch in BRDF mode shades a window of each
/// pixel's area lights that stays under that count, and the lighting pass dispatches one window
/// after the other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct AreaWindows {
    /// Area lights per brute-force dispatch in BRDF mode (`u32::MAX`: all of them). Every lane
    /// of a subgroup has the batch's lights.
    pub(crate) width: u32,
}

impl AreaWindows {
    /// Iterations per invocation after which llvmpipe ends every loop (`LP_MAX_TGSI_LOOP_ITERATIONS`).
    pub(crate) const LLVMPIPE_LOOP_LIMIT: u32 = 65_535;
    /// Iterations the loops around the area lights may take (the punctual lights of a batch in
    /// groups, the per-type loops), kept out of the area lights' share.
    const OTHER_LOOPS: u32 = 2048;

    /// The windows for a device of this type and BRDF mode's n × n cells per area light; an error
    /// where a light of each area type needs more iterations than llvmpipe allows.
    pub(crate) fn for_device(
        device_type: wgpu::DeviceType,
        cells_per_side: u32,
    ) -> Result<Self, RenderError> {
        if device_type != wgpu::DeviceType::Cpu {
            return Ok(Self { width: u32::MAX });
        }
        let n = u64::from(cells_per_side.max(1));
        let per_light = n * n + n + 1;
        let budget = u64::from(Self::LLVMPIPE_LOOP_LIMIT - Self::OTHER_LOOPS);
        // A clustered window holds at least one light of each area type.
        let area_types = u64::from(Self::area_types());
        if area_types * per_light > budget {
            let most = (1..n).take_while(|m| area_types * (m * m + m + 1) <= budget).last().unwrap_or(1);
            return Err(RenderError::Unsupported {
                reason: format!(
                    "BRDF mode at {n} x {n} cells per area light needs {per_light} loop iterations per light, and a clustered dispatch {} for a light of each area type, more than a CPU adapter (llvmpipe) runs in one shader invocation ({}); use at most {most} cells per side",
                    area_types * per_light,
                    Self::LLVMPIPE_LOOP_LIMIT
                ),
            });
        }
        Ok(Self { width: (budget / per_light) as u32 })
    }

    /// The windows of the clustered loop, a quarter as wide: each lane of a subgroup walks its own
    /// cluster's list, and each area type's loop runs as often as its longest lane needs, so a
    /// subgroup may run up to one window per area type.
    fn clustered(self) -> Self {
        if self.width == u32::MAX {
            return self;
        }
        Self { width: (self.width / Self::area_types()).max(1) }
    }

    /// The area light types (each has a loop of its own).
    fn area_types() -> u32 {
        LightType::ALL.iter().filter(|t| t.is_area()).count() as u32
    }

    /// Windows that cover `count` area lights (at least one window).
    fn count_for(self, count: u32) -> u32 {
        count.div_ceil(self.width).max(1)
    }

    /// Window `k`: [k w, (k + 1) w), the last one open-ended.
    fn window(self, k: u32, windows: u32) -> [u32; 2] {
        let first = k.saturating_mul(self.width);
        [first, if k + 1 >= windows { u32::MAX } else { first + self.width }]
    }
}

/// The cluster grid (`ClusterGrid` in `clusters.wgsl`).
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct GridUniform {
    pub(crate) dims: [u32; 4],
    pub(crate) view: [[f32; 4]; 4],
    pub(crate) proj: [f32; 4],
    pub(crate) limits: [u32; 4],
    pub(crate) slicing: [f32; 4],
    pub(crate) type_begin: [u32; TYPE_BEGIN_LEN],
}

impl GridUniform {
    /// The grid of a frame: the camera's view and projection, the frame size, the clustered
    /// lights' count and where each type begins, and the index list's capacity.
    pub(crate) fn new(
        camera: &crate::Camera,
        size: (u32, u32),
        clustered: u32,
        type_begin: [u32; TYPE_BEGIN_LEN],
        capacity: u32,
    ) -> Self {
        let aspect = size.0 as f32 / size.1 as f32;
        // NDC = P00 x / depth (perspective) or P00 x (orthographic), and likewise for y.
        let (t, ortho) = match camera.projection {
            crate::Projection::Perspective => ((0.5 * camera.fov_y).tan(), 0),
            crate::Projection::Orthographic { ymag, .. } => (ymag, 1),
        };
        Self {
            dims: [CLUSTERS_X, CLUSTERS_Y, CLUSTERS_Z, clustered],
            view: glam::Mat4::look_at_rh(camera.position, camera.target, glam::Vec3::Y).to_cols_array_2d(),
            proj: [1.0 / (t * aspect), 1.0 / t, super::slicing_near(camera), camera.far],
            limits: [capacity, size.0, size.1, ortho],
            slicing: super::cluster_map(camera, size),
            type_begin,
        }
    }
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
    /// The lights that reached so much of the view that every pixel shaded them, outside the
    /// cluster lists ([`LightSet::wide_light_count`]).
    pub wide_lights: u32,
}

/// Bytes of the bits of `clustered` lights after the grid: whole 16-byte rows, as WGSL sizes a
/// struct that ends in a runtime-sized array (at least one row).
pub(crate) fn wide_bits_bytes(clustered: u32) -> u64 {
    16 * u64::from(clustered.div_ceil(128).max(1))
}

/// The buffers of the clustered loop: the grid, the per-cluster counts, offsets and fill
/// cursors (one slot per cluster and clustered light type), the statistics and the index list.
pub(crate) struct ClusterLists {
    /// The grid ([`GridUniform`]), followed by a bit per clustered light, set for the frame's wide
    /// lights (`AssignGrid` in `light_assign.wgsl`).
    pub(crate) grid: wgpu::Buffer,
    pub(crate) counts: wgpu::Buffer,
    pub(crate) offsets: wgpu::Buffer,
    pub(crate) cursors: wgpu::Buffer,
    pub(crate) stats: wgpu::Buffer,
    pub(crate) stats_readback: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) capacity: u32,
}

impl ClusterLists {
    /// Bytes of the counts a light set uses: one slot per cluster for point lights only, one
    /// per cluster and clustered type with other types.
    pub(crate) fn count_bytes(&self, other_types: bool) -> u64 {
        if other_types {
            self.counts.size()
        } else {
            CLUSTER_COUNT * 4
        }
    }

    /// The buffers for `capacity` light references and `clustered` lights of the clustered types.
    fn new(device: &wgpu::Device, capacity: u32, clustered: u32) -> Self {
        let buf = |label, size: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        let rw = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC;
        let slots = CLUSTER_COUNT * LightType::clustered_count() as u64;
        let stats = std::mem::size_of::<ClusterStatsRaw>() as u64;
        Self {
            grid: buf(
                "cluster grid",
                std::mem::size_of::<GridUniform>() as u64 + wide_bits_bytes(clustered),
                wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            ),
            counts: buf("cluster counts", slots * 4, rw),
            offsets: buf("cluster offsets", slots * 4, rw),
            cursors: buf("cluster cursors", slots * 4, rw),
            stats: buf("cluster stats", stats, rw),
            stats_readback: buf(
                "cluster stats readback",
                stats,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
            indices: buf("cluster light indices", u64::from(capacity) * 4, rw),
            capacity,
        }
    }
}

/// A light list on the GPU: the light buffer, the per-batch uniforms of the brute-force loop,
/// the cluster grid's buffers and index list of the clustered loop, and the bind groups over
/// them. [`crate::Renderer::set_lights`] rebuilds it; a resize does not touch it.
///
/// The light buffer holds the lights in type order ([`LightType::ALL`]), each type in the order
/// given, so that each loop runs over one type.
pub struct LightSet {
    lights: Vec<Light>,
    type_counts: PerType<u32>,
    buffer: wgpu::Buffer,
    shapes: wgpu::Buffer,
    /// The area lights' surfaces, one instance each (`EmitterIn` in `gbuffer.wgsl`).
    emitters: wgpu::Buffer,
    emitter_count: u32,
    batches: wgpu::Buffer,
    batch_stride: u64,
    /// The windows the records were made for, and the records: per batch, where its records
    /// begin (the whole batch first, then its windows where it has more than one); then the
    /// clustered loop's whole list and where its windows begin, and how many.
    windows: AreaWindows,
    batch_records: Vec<(u32, u32)>,
    clustered_windows: (u32, u32),
    /// The most area lights a pixel held in the last clustered frame (as its fullest cluster's
    /// count), every area light of the set until one was read back: the clustered loop's windows
    /// cover this many.
    area_per_pixel: std::sync::atomic::AtomicU32,
    pub(crate) clusters: ClusterLists,
    /// The lights of the clustered types in the light buffer's order (they come first in it).
    clustered_lights: Vec<Light>,
    /// The wide lights' buffers, and the last frame's pick of them.
    wide: WideBuffers,
    wide_shares: super::wide_lights::WideLightShares,
    wide_plan: std::sync::Mutex<WidePlan>,
    /// Group 3 of the lighting pass.
    pub(crate) lighting_group: wgpu::BindGroup,
    /// Group 3 of the lighting pass over the wide lights' batches.
    pub(crate) wide_group: wgpu::BindGroup,
    /// Group 0 of the light-assignment pass.
    pub(crate) assign_group: wgpu::BindGroup,
}

/// The buffers of the clustered loop's wide lights ([`super::wide_lights`]), as large as the
/// set's clustered lights could need: the wide lights' records, shapes and batch records, which
/// the brute-force kernel reads. Rewritten every clustered frame. (The light assignment's bit per
/// clustered light follows the grid in its buffer, [`ClusterLists::grid`].)
pub(crate) struct WideBuffers {
    lights: wgpu::Buffer,
    shapes: wgpu::Buffer,
    batches: wgpu::Buffer,
}

impl WideBuffers {
    fn new(device: &wgpu::Device, clustered: u32, windows: AreaWindows, stride: u64) -> Self {
        let nbatches = u64::from(clustered.div_ceil(BATCH_SIZE).max(1));
        // A batch's records: the whole batch and at most one per window of BATCH_SIZE area lights.
        let per_batch = 1 + u64::from(windows.count_for(BATCH_SIZE));
        let buf = |label, size: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        let storage = wgpu::BufferUsages::STORAGE;
        Self {
            lights: buf("wide lights", nbatches * BATCH_BYTES, wgpu::BufferUsages::UNIFORM | storage),
            shapes: buf("wide light shapes", 32 * u64::from(clustered.max(1)), storage),
            batches: buf("wide light batches", nbatches * per_batch * stride, wgpu::BufferUsages::UNIFORM),
        }
    }
}

/// What the last clustered frame shades as wide lights: their count, and per batch of them where
/// its records begin and how many windows follow (as [`LightSet`]'s own batches).
#[derive(Clone, Debug, Default)]
struct WidePlan {
    count: u32,
    batch_records: Vec<(u32, u32)>,
}

impl LightSet {
    /// Returns the most lights one light set can hold on a device: the light buffer is also
    /// bound whole as a storage buffer (by the clustered loop and the light assignment).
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
        inputs: &FrameInputs,
        lights: &[Light],
        cluster_capacity: u32,
        windows: AreaWindows,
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
        let type_counts = count_types(lights);
        let (mut raw, mut raw_shapes) = gpu_lights(lights);
        // Whole batches: each binds a full BATCH_SIZE window; the padding is never read.
        raw.resize(nbatches * batch, bytemuck::Zeroable::zeroed());
        // At least one entry: a storage binding cannot be empty.
        raw_shapes.resize(raw_shapes.len().max(1), [[0.0; 4]; 2]);
        let usage = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("lights"),
            contents: bytemuck::cast_slice(&raw),
            usage,
        });
        let shapes = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("light shapes"),
            contents: bytemuck::cast_slice(&raw_shapes),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        let raw_emitters = gpu_emitters(lights);
        let emitter_count = raw_emitters.len() as u32;
        let emitters = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("light emitters"),
            contents: bytemuck::cast_slice(&if raw_emitters.is_empty() {
                vec![[[0.0; 4]; 4]]
            } else {
                raw_emitters
            }),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
        });
        let batch_size = std::mem::size_of::<BatchUniform>();
        let batch_stride =
            u64::from(device.limits().min_uniform_buffer_offset_alignment).max(batch_size as u64);
        let begin = type_begin(&type_counts);
        let (mut records, batch_records) =
            batch_records(begin, lights.len() as u32, windows, Batches::BruteForce);
        // The clustered loop reads only the window of its records, and counts its lights.
        let area_total = begin[LightType::Tube as usize + 1] - begin[LightType::Rect as usize];
        let n = windows.clustered().count_for(area_total);
        let whole = BatchUniform { writes: 1, counts: 1, ..records[0] };
        records.push(whole);
        let clustered_windows = (records.len() as u32, n);
        records.extend((0..n).map(|k| whole.with_window(windows.clustered().window(k, n))));
        let batches = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("light batches"),
            contents: &record_bytes(&records, batch_stride),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let clustered_lights = clustered_in_type_order(lights);
        let wide = WideBuffers::new(device, clustered_lights.len() as u32, windows, batch_stride);
        let capacity = cluster_capacity.clamp(1, Self::max_cluster_refs(device));
        let clusters = ClusterLists::new(device, capacity, clustered_lights.len() as u32);
        let (lighting_group, assign_group, wide_group) =
            bind(device, inputs, &buffer, &shapes, &batches, &clusters, &wide);
        Ok(Self {
            lighting_group,
            assign_group,
            wide_group,
            lights: lights.to_vec(),
            clustered_lights,
            type_counts,
            buffer,
            shapes,
            emitters,
            emitter_count,
            batches,
            batch_stride,
            windows,
            batch_records,
            clustered_windows,
            area_per_pixel: area_total.into(),
            clusters,
            wide,
            wide_shares: super::wide_lights::WideLightShares::for_device_type(
                device.adapter_info().device_type,
            ),
            wide_plan: std::sync::Mutex::new(WidePlan::default()),
        })
    }

    /// Returns the area windows the set was made for.
    pub(crate) fn area_windows(&self) -> AreaWindows {
        self.windows
    }

    /// Returns the batch records (offsets into the records' buffer, in bytes) of batch `b`'s
    /// dispatches: the whole batch, or one per window of its area lights where `windowed`.
    pub(crate) fn batch_dispatches(&self, b: u32, windowed: bool) -> impl Iterator<Item = u32> + '_ {
        dispatches_of(&self.batch_records, b as usize, windowed, self.batch_stride)
    }

    /// Returns the records (byte offsets) of the clustered loop's dispatches: the whole list, or
    /// where `windowed` the first windows, enough for the area lights a pixel held in the last
    /// clustered frame ([`LightSet::note_area_per_pixel`]; at most every window, the last of
    /// which is open-ended).
    pub(crate) fn clustered_dispatches(&self, windowed: bool) -> impl Iterator<Item = u32> + '_ {
        let (windows, all) = self.clustered_windows;
        let area_per_pixel = self.area_per_pixel.load(std::sync::atomic::Ordering::Relaxed);
        // The whole list's record precedes its windows' (the loop reads only its window).
        let (first, n) = if windowed {
            (windows, self.windows.clustered().count_for(area_per_pixel).min(all))
        } else {
            (windows - 1, 1)
        };
        (first..first + n).map(|r| (u64::from(r) * self.batch_stride) as u32)
    }

    /// Queues the clustered loop's grid for a frame, followed by the bits of the frame's wide
    /// lights ([`super::wide_lights`]) for the light assignment, and their batches for the
    /// lighting pass.
    pub(crate) fn upload_grid<'a>(&'a self, uploads: &mut super::Uploads<'a>, grid: &GridUniform) {
        let pick = super::wide_lights::pick(grid, &self.clustered_lights, self.wide_shares);
        let grid_and_bits = [bytemuck::bytes_of(grid), bytemuck::cast_slice(&pick.mask)].concat();
        uploads.write(&self.clusters.grid, &grid_and_bits);
        let count = pick.lights.len() as u32;
        let mut plan = WidePlan { count, batch_records: Vec::new() };
        if count > 0 {
            let lights: Vec<Light> = pick.lights.into_iter().copied().collect();
            let (raw, raw_shapes) = gpu_lights(&lights);
            uploads.write(&self.wide.lights, bytemuck::cast_slice(&raw));
            uploads.write(&self.wide.shapes, bytemuck::cast_slice(&raw_shapes));
            let (records, starts) =
                batch_records(type_begin(&count_types(&lights)), count, self.windows, Batches::Wide);
            uploads.write(&self.wide.batches, &record_bytes(&records, self.batch_stride));
            plan.batch_records = starts;
        }
        *self.wide_plan.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = plan;
    }

    /// Returns the dispatches of the last clustered frame's wide lights, after its clustered
    /// dispatches: per batch of them, the light window's offset and the record's (bytes), the
    /// whole batch or, where `windowed`, one per window of its area lights.
    pub(crate) fn wide_dispatches(&self, windowed: bool) -> Vec<(u32, u32)> {
        let plan = self.wide_plan.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        (0..plan.batch_records.len())
            .flat_map(|b| {
                let lights = (b as u64 * BATCH_BYTES) as u32;
                dispatches_of(&plan.batch_records, b, windowed, self.batch_stride).map(move |r| (lights, r))
            })
            .collect()
    }

    /// Counts the lights the last clustered frame shaded at every pixel rather than in the
    /// cluster lists: those whose box of clusters covers their type's share of the grid or more
    /// ([`super::wide_lights::WideLightShares`]).
    pub fn wide_light_count(&self) -> u32 {
        self.wide_plan.lock().unwrap_or_else(std::sync::PoisonError::into_inner).count
    }

    /// Notes the most area lights a pixel of the last clustered frame held (an upper bound: its
    /// fullest cluster's count) and tells whether that frame's windows covered them; where not,
    /// the next frame's windows do.
    pub(crate) fn note_area_per_pixel(&self, most: u32) -> bool {
        use std::sync::atomic::Ordering::Relaxed;
        let (_, all) = self.clustered_windows;
        let clustered = self.windows.clustered();
        let windows = clustered.count_for(self.area_per_pixel.swap(most, Relaxed)).min(all);
        windows == all || most <= windows * clustered.width
    }

    /// Returns the lights, as given.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// Counts the set's lights of each type.
    pub fn type_counts(&self) -> PerType<u32> {
        self.type_counts
    }

    /// Tells whether the set holds lights of other types than point lights (the passes then use
    /// their pipelines for every type; a set of point lights only, those without the other
    /// types' loops).
    pub fn has_other_types(&self) -> bool {
        self.type_counts.total() > self.type_counts[LightType::Point]
    }

    /// Tells whether the set holds area lights (the lighting pass then uses its pipelines with
    /// the area lights' loops; a set of punctual lights, those without them).
    pub fn has_area_types(&self) -> bool {
        self.type_counts.iter().any(|(t, n)| t.is_area() && n > 0)
    }

    /// Where each type's lights begin in the light buffer, and where the last type's end.
    pub(crate) fn type_begin(&self) -> [u32; TYPE_BEGIN_LEN] {
        type_begin(&self.type_counts)
    }

    /// Counts the lights of the clustered types (they come first in the light buffer).
    pub(crate) fn clustered_len(&self) -> u32 {
        self.type_counts.iter().filter(|(t, _)| t.is_clustered()).map(|(_, n)| n).sum()
    }

    /// Returns the number of lights.
    pub fn len(&self) -> usize {
        self.lights.len()
    }

    /// Tells whether there are no lights.
    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    /// Returns the dispatches the brute-force loop makes per frame (one per batch of
    /// [`BATCH_SIZE`]).
    pub fn batch_count(&self) -> u32 {
        (self.lights.len() as u32).div_ceil(BATCH_SIZE)
    }

    /// Returns the area lights' surfaces as an instance buffer (centre, half axes, colour ×
    /// luminance: four vec4 each) and their count, for the G-buffer pass.
    pub(crate) fn emitters(&self) -> (&wgpu::Buffer, u32) {
        (&self.emitters, self.emitter_count)
    }

    /// Returns the light buffer: 32-byte records in type order, padded to whole batches.
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Returns the light references the cluster lists hold now.
    pub fn cluster_capacity(&self) -> u32 {
        self.clusters.capacity
    }

    /// Overwrites the lights in place (one buffer write) when the count of each type is
    /// unchanged; returns `false`, changing nothing, when it is not.
    pub(crate) fn write(&mut self, queue: &wgpu::Queue, lights: &[Light]) -> bool {
        if lights.len() != self.lights.len() || count_types(lights) != self.type_counts {
            return false;
        }
        let (raw, raw_shapes) = gpu_lights(lights);
        queue.write_buffer(&self.buffer, 0, bytemuck::cast_slice(&raw));
        queue.write_buffer(&self.shapes, 0, bytemuck::cast_slice(&raw_shapes));
        let raw_emitters = gpu_emitters(lights);
        if !raw_emitters.is_empty() {
            queue.write_buffer(&self.emitters, 0, bytemuck::cast_slice(&raw_emitters));
        }
        self.lights.clear();
        self.lights.extend_from_slice(lights);
        self.clustered_lights = clustered_in_type_order(lights);
        true
    }

    /// Reallocates the cluster lists for at least `refs` light references.
    pub(crate) fn grow_clusters(
        &mut self,
        device: &wgpu::Device,
        inputs: &FrameInputs,
        refs: u32,
    ) -> Result<(), RenderError> {
        let max = Self::max_cluster_refs(device);
        if refs > max {
            return Err(RenderError::ClusterOverflow { needed: refs, max });
        }
        let clustered = self.clustered_lights.len() as u32;
        self.clusters = ClusterLists::new(device, refs.next_power_of_two().min(max), clustered);
        (self.lighting_group, self.assign_group, self.wide_group) =
            bind(device, inputs, &self.buffer, &self.shapes, &self.batches, &self.clusters, &self.wide);
        Ok(())
    }

    /// Reads the statistics of the last submitted light assignment (blocks until the GPU is
    /// done).
    pub fn read_cluster_stats(&self, device: &wgpu::Device) -> Result<ClusterStats, RenderError> {
        let b = crate::readback::map_buffer(device, &self.clusters.stats_readback)?;
        let s: ClusterStatsRaw = bytemuck::pod_read_unaligned(&b);
        Ok(ClusterStats {
            total: s.total,
            max_per_cluster: s.max_count,
            overflowed: s.overflow != 0,
            capacity: s.capacity,
            wide_lights: self.wide_light_count(),
        })
    }
}

/// The lighting pass's group 3 and the light assignment's group 0 over a light list, and the
/// lighting pass's group 3 over its wide lights.
fn bind(
    device: &wgpu::Device,
    inputs: &FrameInputs,
    lights: &wgpu::Buffer,
    shapes: &wgpu::Buffer,
    batches: &wgpu::Buffer,
    c: &ClusterLists,
    wide: &WideBuffers,
) -> (wgpu::BindGroup, wgpu::BindGroup, wgpu::BindGroup) {
    let window = |buffer, size| {
        wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer,
            offset: 0,
            size: wgpu::BufferSize::new(size),
        })
    };
    let lighting = |label, lights, batches, shapes| {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &inputs.lights_layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: window(lights, BATCH_BYTES) },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: window(batches, std::mem::size_of::<BatchUniform>() as u64),
                },
                buffer_entry(2, &c.grid),
                buffer_entry(3, lights),
                buffer_entry(4, &c.counts),
                buffer_entry(5, &c.offsets),
                buffer_entry(6, &c.indices),
                buffer_entry(7, shapes),
            ],
        })
    };
    let assign = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("light assignment"),
        layout: &inputs.assign_layout,
        entries: &[
            buffer_entry(0, &c.grid),
            buffer_entry(1, lights),
            buffer_entry(2, &c.counts),
            buffer_entry(3, &c.offsets),
            buffer_entry(4, &c.cursors),
            buffer_entry(5, &c.indices),
            buffer_entry(6, &c.stats),
            buffer_entry(7, shapes),
        ],
    });
    (
        lighting("lighting lights", lights, batches, shapes),
        assign,
        lighting("lighting wide lights", &wide.lights, &wide.batches, &wide.shapes),
    )
}

/// The lights in type order ([`LightType::ALL`]), each type in the order given: the light
/// buffer's order, which every array the set builds from its lights follows.
fn in_type_order(lights: &[Light]) -> impl Iterator<Item = &Light> {
    LightType::ALL.into_iter().flat_map(move |t| lights.iter().filter(move |l| l.kind.light_type() == t))
}

/// The lights of the clustered types in type order: the first of the light buffer.
fn clustered_in_type_order(lights: &[Light]) -> Vec<Light> {
    in_type_order(lights).filter(|l| l.kind.light_type().is_clustered()).copied().collect()
}

/// The area lights' surfaces, in type order.
fn gpu_emitters(lights: &[Light]) -> Vec<[[f32; 4]; 4]> {
    in_type_order(lights).filter_map(crate::lights::gpu_emitter).collect()
}

/// The GPU records and their shape entries in type order.
fn gpu_lights(lights: &[Light]) -> (Vec<GpuLight>, Vec<[[f32; 4]; 2]>) {
    in_type_order(lights).map(|l| (GpuLight::from(l), gpu_shape(l))).unzip()
}

#[cfg(test)]
mod tests {
    use super::{clustered_in_type_order, in_type_order, AreaWindows};
    use crate::lights::{Light, LightType};
    use glam::Vec3;
    use wgpu::DeviceType::{Cpu, DiscreteGpu};

    #[test]
    fn lights_go_in_type_order_each_type_in_the_order_given_clustered_types_first() {
        let at = |x: f32| Vec3::new(x, 0.0, 0.0);
        let lights = [
            Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0),
            Light::sphere(at(1.0), 0.1, Vec3::ONE, 1.0),
            Light::point(at(2.0), Vec3::ONE, 1.0),
            Light::spot(at(3.0), Vec3::NEG_Y, Vec3::ONE, 1.0, 0.2, 0.4),
            Light::point(at(4.0), Vec3::ONE, 1.0),
        ];
        let order: Vec<(LightType, f32)> =
            in_type_order(&lights).map(|l| (l.kind.light_type(), l.position.x)).collect();
        let mut expected: Vec<(LightType, f32)> =
            lights.iter().map(|l| (l.kind.light_type(), l.position.x)).collect();
        expected.sort_by_key(|&(t, _)| t);
        assert_eq!(order, expected, "types in LightType::ALL's order, a stable sort");
        let clustered = clustered_in_type_order(&lights);
        assert!(clustered.iter().all(|l| l.kind.light_type().is_clustered()));
        let prefix: Vec<Light> = in_type_order(&lights).take(clustered.len()).copied().collect();
        assert_eq!(clustered, prefix, "the clustered types come first");
    }

    #[test]
    fn area_windows_stay_under_llvmpipes_loop_limit_and_are_whole_on_a_gpu() {
        assert_eq!(AreaWindows::for_device(DiscreteGpu, 1000).expect("a GPU").width, u32::MAX);
        assert_eq!(AreaWindows::for_device(DiscreteGpu, 8).expect("a GPU").clustered().width, u32::MAX);
        for (n, brute, clustered) in [(8, 869, 217), (48, 26, 6), (125, 4, 1)] {
            let w = AreaWindows::for_device(Cpu, n).expect("within the limit");
            assert_eq!((w.width, w.clustered().width), (brute, clustered), "{n} cells per side");
            // Four area types of one window each, and the loops around them, under the limit.
            let per_light = n * n + n + 1;
            assert!(
                4 * w.clustered().width * per_light + AreaWindows::OTHER_LOOPS
                    <= AreaWindows::LLVMPIPE_LOOP_LIMIT
            );
            assert!(w.width * per_light + AreaWindows::OTHER_LOOPS <= AreaWindows::LLVMPIPE_LOOP_LIMIT);
        }
        let e = AreaWindows::for_device(Cpu, 126).expect_err("a light of each area type past the limit");
        assert!(e.to_string().contains("at most 125 cells per side"), "{e}");
        let w = AreaWindows { width: 26 };
        assert_eq!(w.count_for(0), 1);
        assert_eq!(w.count_for(53), 3);
        assert_eq!([w.window(0, 3), w.window(1, 3), w.window(2, 3)], [[0, 26], [26, 52], [52, u32::MAX]]);
    }
}

//! The LTC tables on the GPU, bound at a [`TableSlot`] of the caller's choosing: a storage buffer
//! holding their header (`LtcTables` in `shaders/ltc.wgsl`) at the slot's binding, and as a
//! texture array (`ltc_nodes`) at the binding after it both tables' nodes in interpolation form
//! and the horizon-clipped sphere's table of area lights
//! ([`ltc_fit::form_factor::FormFactorTable`]). Nodes and cells are texels, not storage-buffer
//! entries, because a texel load is what a CPU adapter vectorizes: on lavapipe the brute-force LTC
//! pass with one light took 13.8–16.0 ms with the nodes in the buffer and 7.1–8.0 ms as texels, and
//! over 1000 area lights about half the time with the cells as texels (`docs/measurements.md`,
//! 2026-12-22); on a GPU they cost about alike (the ISA report).

use ltc_fit::form_factor::FormFactorTable;
use ltc_fit::{Interpolation, LtcTable};
use wgpu::util::DeviceExt;

/// The header of `ltc.wgsl`'s `LtcTables`, ahead of the nodes.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct LtcTablesHeader {
    pub(crate) dims: [u32; 4],
    pub(crate) params: [f32; 4],
    /// The horizon-clipped sphere's table (area lights): its layer of the nodes' texture array
    /// ([`HORIZON_LAYER`]), its nodes per axis, 0, 0.
    pub(crate) form_factor: [u32; 4],
}

/// Where a shader finds the LTC tables: the group and binding of `ltc_tables` in the WGSL module
/// `ltc_render::ltc` (`shaders/ltc.wgsl`), given to it as the shader defs `LTC_TABLES_GROUP` and
/// `LTC_TABLES_BINDING`; the tables' nodes (`ltc_nodes`) take the binding after it,
/// `LTC_NODES_BINDING`, so a slot uses two bindings of its group.
///
/// ```
/// let slot = ltc_render::TableSlot { group: 2, binding: 5 };
/// assert_eq!(slot.shader_defs(), [("LTC_TABLES_GROUP", 2), ("LTC_TABLES_BINDING", 5), ("LTC_NODES_BINDING", 6)]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TableSlot {
    /// Bind group index.
    pub group: u32,
    /// Binding within the group.
    pub binding: u32,
}

impl TableSlot {
    /// The slot of the crate's own lighting and resolve passes.
    pub const RENDERER: TableSlot = TableSlot { group: 1, binding: 0 };

    /// Returns the shader defs that place the module's two bindings here, by name.
    pub fn shader_defs(self) -> [(&'static str, u32); 3] {
        [
            ("LTC_TABLES_GROUP", self.group),
            ("LTC_TABLES_BINDING", self.binding),
            ("LTC_NODES_BINDING", self.binding + 1),
        ]
    }
}

/// Both LTC tables uploaded once, a storage buffer (their header) and a texture array (their
/// nodes and the horizon table), with a bind group layout and bind group that hold them alone at
/// a binding and the one after it.
///
/// To add the tables to a bind group of your own instead, put [`LtcGpuTables::layout_entries`]
/// in its layout and [`LtcGpuTables::buffer`] and [`LtcGpuTables::nodes`] in the group.
///
/// ```no_run
/// # let gpu = ltc_render::GpuContext::new()?;
/// # let device = &gpu.device;
/// // The tables at bindings 5 and 6 of their own group, read by fragment shaders.
/// let spec = ltc_fit::embedded_table(ltc_fit::Lobe::Specular);
/// let diff = ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse);
/// let tables =
///     ltc_render::LtcGpuTables::with_binding(device, &gpu.queue, &spec, &diff, 5, wgpu::ShaderStages::FRAGMENT)?;
/// // ... create the pipeline layout with &tables.layout at the group of your TableSlot, then
/// // pass.set_bind_group(slot.group, &tables.bind_group, &[]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct LtcGpuTables {
    /// The layout of a group holding the tables alone at their two bindings.
    pub layout: wgpu::BindGroupLayout,
    /// That group.
    pub bind_group: wgpu::BindGroup,
    buffer: wgpu::Buffer,
    nodes: wgpu::TextureView,
    binding: u32,
}

/// Tables that cannot be uploaded together.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "the specular table is {spec:?} nodes and the diffuse table {diff:?} (roughness x angle): \
     both must have one size, as one fit writes them"
)]
pub struct TableSizeMismatch {
    /// The specular table's size.
    pub spec: (usize, usize),
    /// The diffuse table's size.
    pub diff: (usize, usize),
}

impl LtcGpuTables {
    /// Uploads the tables the crate embeds ([`ltc_fit::embedded_table`]) at the renderer's own
    /// slot ([`TableSlot::RENDERER`]), for compute and fragment shaders.
    pub fn embedded(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let spec = ltc_fit::embedded_table(ltc_fit::Lobe::Specular);
        let diff = ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse);
        // One fit wrote both embedded tables; the crate's tests check their sizes.
        Self::new(device, queue, &spec, &diff).expect("the embedded tables have one size")
    }

    /// Uploads a specular and a diffuse table of the same size at the renderer's own slot.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        specular: &LtcTable,
        diffuse: &LtcTable,
    ) -> Result<Self, TableSizeMismatch> {
        let vis = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
        Self::with_binding(device, queue, specular, diffuse, TableSlot::RENDERER.binding, vis)
    }

    /// Uploads a specular and a diffuse table of the same size, for shaders that import the
    /// module with `binding` as their slot's binding (the nodes at `binding + 1`), in the stages
    /// `visibility`.
    pub fn with_binding(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        specular: &LtcTable,
        diffuse: &LtcTable,
        binding: u32,
        visibility: wgpu::ShaderStages,
    ) -> Result<Self, TableSizeMismatch> {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ltc tables"),
            entries: &Self::layout_entries(binding, visibility),
        });
        let buffer = upload(device, specular, diffuse)?;
        let nodes = upload_nodes(device, queue, specular, diffuse);
        let bind_group = bind(device, &layout, &buffer, &nodes, binding);
        Ok(Self { layout, bind_group, buffer, nodes, binding })
    }

    /// Returns the layout entries of the tables at `binding` and of their nodes at `binding + 1`,
    /// for a bind group layout of your own.
    ///
    /// ```
    /// let [buffer, nodes] = ltc_render::LtcGpuTables::layout_entries(3, wgpu::ShaderStages::FRAGMENT);
    /// assert_eq!((buffer.binding, nodes.binding), (3, 4));
    /// ```
    pub fn layout_entries(binding: u32, visibility: wgpu::ShaderStages) -> [wgpu::BindGroupLayoutEntry; 2] {
        [Self::buffer_layout_entry(binding, visibility), Self::nodes_layout_entry(binding + 1, visibility)]
    }

    fn buffer_layout_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<LtcTablesHeader>() as u64),
            },
            count: None,
        }
    }

    fn nodes_layout_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2Array,
                multisampled: false,
            },
            count: None,
        }
    }

    /// Returns the storage buffer holding the tables' header, for a bind group of your own (at
    /// the slot's binding).
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Returns the view of the tables' nodes and the horizon table, for a bind group of your own
    /// (at the slot's binding + 1).
    pub fn nodes(&self) -> &wgpu::TextureView {
        &self.nodes
    }

    /// Replaces the tables (any size the fitter writes), keeping the layout the pipelines use.
    pub fn replace(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        specular: &LtcTable,
        diffuse: &LtcTable,
    ) -> Result<(), TableSizeMismatch> {
        self.buffer = upload(device, specular, diffuse)?;
        self.nodes = upload_nodes(device, queue, specular, diffuse);
        self.bind_group = bind(device, &self.layout, &self.buffer, &self.nodes, self.binding);
        Ok(())
    }
}

fn upload(
    device: &wgpu::Device,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> Result<wgpu::Buffer, TableSizeMismatch> {
    let (spec, diff) =
        ((specular.n_roughness(), specular.n_theta()), (diffuse.n_roughness(), diffuse.n_theta()));
    if spec != diff {
        return Err(TableSizeMismatch { spec, diff });
    }
    let form_factor = FormFactorTable::renderer();
    let header = LtcTablesHeader {
        dims: [
            specular.n_roughness() as u32,
            specular.n_theta() as u32,
            u32::from(specular.interpolation() == Interpolation::AlphaFactored),
            DIFFUSE_LAYER,
        ],
        params: [specular.alpha_min() as f32, 0.0, 0.0, 0.0],
        form_factor: [HORIZON_LAYER, form_factor.size() as u32, 0, 0],
    };
    Ok(device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("ltc tables"),
        contents: bytemuck::bytes_of(&header),
        usage: wgpu::BufferUsages::STORAGE,
    }))
}

fn bind(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    buffer: &wgpu::Buffer,
    nodes: &wgpu::TextureView,
    binding: u32,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("ltc tables"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() },
            wgpu::BindGroupEntry {
                binding: binding + 1,
                resource: wgpu::BindingResource::TextureView(nodes),
            },
        ],
    })
}

/// The first layer of the diffuse table's nodes (`LTC_DIFFUSE_LAYER` in `ltc.wgsl`).
const DIFFUSE_LAYER: u32 = 2;

/// The horizon-clipped sphere's layer in the nodes' texture array (`LTC_HORIZON_LAYER` in
/// `ltc.wgsl`).
const HORIZON_LAYER: u32 = 4;

/// The nodes of both tables and the horizon-clipped sphere's cells as a texture array, five
/// layers: the specular table's M⁻¹ entries (m00, m02, m20′, m22′), its magnitude and Fresnel
/// (n_D, f_D, 0, 0), then the diffuse table's two, each node of roughness node a and angle node t
/// at texel (a, t); then the horizon table, cell (u, v) at texel (u, v) (its four corners, as
/// [`FormFactorTable::cells`] holds them). The array is as wide and high as the larger of the two
/// (a coarse fitted table can be smaller than the horizon table), the rest of a layer zero. f32
/// texels, read without a sampler: the shader interpolates, as the CPU twin does.
fn upload_nodes(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    specular: &LtcTable,
    diffuse: &LtcTable,
) -> wgpu::TextureView {
    let (nr, nt) = (specular.n_roughness(), specular.n_theta());
    let horizon = FormFactorTable::renderer();
    let cells = horizon.size() - 1;
    let (width, height) = (nr.max(cells), nt.max(cells));
    let layer = width * height;
    let mut texels = vec![[0.0f32; 4]; layer * (HORIZON_LAYER as usize + 1)];
    for (k, table) in [specular, diffuse].into_iter().enumerate() {
        for (i, n) in table.interpolation_form().iter().enumerate() {
            let at = i % nr + width * (i / nr);
            for half in 0..2 {
                texels[(2 * k + half) * layer + at].copy_from_slice(&n[4 * half..4 * half + 4]);
            }
        }
    }
    for (i, c) in horizon.cells().iter().enumerate() {
        texels[HORIZON_LAYER as usize * layer + i % cells + width * (i / cells)] = *c;
    }
    let texture = device.create_texture_with_data(
        queue,
        &wgpu::TextureDescriptor {
            label: Some("ltc table nodes"),
            size: wgpu::Extent3d {
                width: width as u32,
                height: height as u32,
                depth_or_array_layers: HORIZON_LAYER + 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        bytemuck::cast_slice(&texels),
    );
    texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ltc.wgsl` addresses the horizon-clipped sphere's table and the diffuse table's layers by
    /// constants of its own (`LTC_HORIZON_NODES`, `LTC_HORIZON_LAYER`, `LTC_DIFFUSE_LAYER`): they
    /// must be what the renderer uploads.
    #[test]
    fn the_shaders_table_constants_are_the_uploaded_tables() {
        let source = include_str!("../shaders/ltc.wgsl");
        for constant in [
            format!("const LTC_HORIZON_NODES: u32 = {}u;", FormFactorTable::renderer().size()),
            format!("const LTC_DIFFUSE_LAYER: u32 = {DIFFUSE_LAYER}u;"),
            format!("const LTC_HORIZON_LAYER: u32 = {HORIZON_LAYER}u;"),
        ] {
            assert!(source.contains(&constant), "ltc.wgsl lacks `{constant}`");
        }
    }
}

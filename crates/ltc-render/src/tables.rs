//! The LTC tables on the GPU: one storage buffer holding a header, both tables in
//! interpolation form and the horizon-clipped sphere's table of area lights
//! ([`ltc_fit::form_factor::FormFactorTable`]) (`LtcTables` in `shaders/ltc.wgsl`), bound at a
//! [`TableSlot`] of the caller's choosing.

use ltc_fit::form_factor::FormFactorTable;
use ltc_fit::{Interpolation, LtcTable};
use wgpu::util::DeviceExt;

/// The header of `ltc.wgsl`'s `LtcTables`, ahead of the nodes.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct LtcTablesHeader {
    pub(crate) dims: [u32; 4],
    pub(crate) params: [f32; 4],
    /// The horizon-clipped sphere's table (area lights): its first vec4 among the nodes, its
    /// nodes per axis, 0, 0.
    pub(crate) form_factor: [u32; 4],
}

/// Where a shader finds the LTC tables: the group and binding of `ltc_tables` in the WGSL module
/// `ltc_render::ltc` (`shaders/ltc.wgsl`), given to it as the shader defs `LTC_TABLES_GROUP` and
/// `LTC_TABLES_BINDING`.
///
/// ```
/// let slot = ltc_render::TableSlot { group: 2, binding: 5 };
/// assert_eq!(slot.shader_defs(), [("LTC_TABLES_GROUP", 2), ("LTC_TABLES_BINDING", 5)]);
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

    /// Returns the shader defs that place the module's binding here, by name.
    pub fn shader_defs(self) -> [(&'static str, u32); 2] {
        [("LTC_TABLES_GROUP", self.group), ("LTC_TABLES_BINDING", self.binding)]
    }
}

/// Both LTC tables uploaded once into one storage buffer, with a bind group layout and bind
/// group that hold it alone at one binding.
///
/// To add the tables to a bind group of your own instead, put
/// [`LtcGpuTables::layout_entry`] in its layout and [`LtcGpuTables::buffer`] in the group.
///
/// ```no_run
/// # let gpu = ltc_render::GpuContext::new()?;
/// # let device = &gpu.device;
/// // The tables at binding 5 of their own group, read by fragment shaders.
/// let spec = ltc_fit::embedded_table(ltc_fit::Lobe::Specular);
/// let diff = ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse);
/// let tables = ltc_render::LtcGpuTables::with_binding(device, &spec, &diff, 5, wgpu::ShaderStages::FRAGMENT)?;
/// // ... create the pipeline layout with &tables.layout at the group of your TableSlot, then
/// // pass.set_bind_group(slot.group, &tables.bind_group, &[]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct LtcGpuTables {
    /// The layout of a group holding the tables alone at their binding.
    pub layout: wgpu::BindGroupLayout,
    /// That group.
    pub bind_group: wgpu::BindGroup,
    buffer: wgpu::Buffer,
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
    pub fn embedded(device: &wgpu::Device) -> Self {
        let spec = ltc_fit::embedded_table(ltc_fit::Lobe::Specular);
        let diff = ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse);
        // One fit wrote both embedded tables; the crate's tests check their sizes.
        Self::new(device, &spec, &diff).expect("the embedded tables have one size")
    }

    /// Uploads a specular and a diffuse table of the same size at the renderer's own slot.
    pub fn new(
        device: &wgpu::Device,
        specular: &LtcTable,
        diffuse: &LtcTable,
    ) -> Result<Self, TableSizeMismatch> {
        let vis = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
        Self::with_binding(device, specular, diffuse, TableSlot::RENDERER.binding, vis)
    }

    /// Uploads a specular and a diffuse table of the same size, for shaders that import the
    /// module with `binding` as their slot's binding, in the stages `visibility`.
    pub fn with_binding(
        device: &wgpu::Device,
        specular: &LtcTable,
        diffuse: &LtcTable,
        binding: u32,
        visibility: wgpu::ShaderStages,
    ) -> Result<Self, TableSizeMismatch> {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ltc tables"),
            entries: &[Self::layout_entry(binding, visibility)],
        });
        let buffer = upload(device, specular, diffuse)?;
        let bind_group = bind(device, &layout, &buffer, binding);
        Ok(Self { layout, bind_group, buffer, binding })
    }

    /// Returns the layout entry of the tables at `binding`, for a bind group layout of your own.
    ///
    /// ```
    /// let e = ltc_render::LtcGpuTables::layout_entry(3, wgpu::ShaderStages::FRAGMENT);
    /// assert_eq!(e.binding, 3);
    /// ```
    pub fn layout_entry(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                // The header and at least one node.
                min_binding_size: wgpu::BufferSize::new(
                    (std::mem::size_of::<LtcTablesHeader>() + 4 * ltc_fit::table::GPU_NODE_FLOATS) as u64,
                ),
            },
            count: None,
        }
    }

    /// Returns the storage buffer holding the tables, for a bind group of your own.
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }

    /// Replaces the tables (any size the fitter writes), keeping the layout the pipelines use.
    pub fn replace(
        &mut self,
        device: &wgpu::Device,
        specular: &LtcTable,
        diffuse: &LtcTable,
    ) -> Result<(), TableSizeMismatch> {
        self.buffer = upload(device, specular, diffuse)?;
        self.bind_group = bind(device, &self.layout, &self.buffer, self.binding);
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
    let spec_nodes = specular.interpolation_form();
    let diff_nodes = diffuse.interpolation_form();
    let diffuse_offset = (spec_nodes.len() * ltc_fit::table::GPU_NODE_FLOATS / 4) as u32;
    let form_factor_offset = diffuse_offset + (diff_nodes.len() * ltc_fit::table::GPU_NODE_FLOATS / 4) as u32;
    let form_factor = FormFactorTable::renderer();
    let header = LtcTablesHeader {
        dims: [
            specular.n_roughness() as u32,
            specular.n_theta() as u32,
            u32::from(specular.interpolation() == Interpolation::AlphaFactored),
            diffuse_offset,
        ],
        params: [specular.alpha_min() as f32, 0.0, 0.0, 0.0],
        form_factor: [form_factor_offset, form_factor.size() as u32, 0, 0],
    };
    let mut contents: Vec<f32> = bytemuck::cast_slice(bytemuck::bytes_of(&header)).to_vec();
    contents.extend(spec_nodes.iter().flatten());
    contents.extend(diff_nodes.iter().flatten());
    contents.extend(form_factor.cells().iter().flatten());
    Ok(device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("ltc tables"),
        contents: bytemuck::cast_slice(&contents),
        usage: wgpu::BufferUsages::STORAGE,
    }))
}

fn bind(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    buffer: &wgpu::Buffer,
    binding: u32,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("ltc tables"),
        layout,
        entries: &[wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() }],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ltc.wgsl` addresses the horizon-clipped sphere's table by a constant of its own
    /// (`LTC_HORIZON_NODES`): it must be the size of the table the renderer uploads.
    #[test]
    fn the_shaders_horizon_table_size_is_the_uploaded_tables() {
        let source = include_str!("../shaders/ltc.wgsl");
        let constant = format!("const LTC_HORIZON_NODES: u32 = {}u;", FormFactorTable::renderer().size());
        assert!(source.contains(&constant), "ltc.wgsl lacks `{constant}`");
    }
}

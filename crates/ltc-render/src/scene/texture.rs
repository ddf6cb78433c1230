//! Decoded material textures, their samplers, mipmap generation and upload.

/// How a texture's values are encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// sRGB-encoded colour (base colour, emissive), decoded to linear when sampled.
    Srgb,
    /// Linear data (metallic-roughness, normal, occlusion).
    Linear,
}

/// glTF sampler wrap modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// `REPEAT`.
    Repeat,
    /// `MIRRORED_REPEAT`.
    MirroredRepeat,
    /// `CLAMP_TO_EDGE`.
    ClampToEdge,
}

/// Nearest or linear filtering.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// Nearest texel.
    Nearest,
    /// Linear interpolation.
    Linear,
}

/// A glTF sampler. glTF's defaults (none given) are linear filters, trilinear mipmaps and repeat.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sampler {
    /// Wrap along u.
    pub wrap_u: Wrap,
    /// Wrap along v.
    pub wrap_v: Wrap,
    /// Magnification filter.
    pub mag: Filter,
    /// Minification filter.
    pub min: Filter,
    /// Filter between mip levels; `None` samples only the top level.
    pub mipmap: Option<Filter>,
}

impl Default for Sampler {
    fn default() -> Self {
        Self {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mipmap: Some(Filter::Linear),
        }
    }
}

/// A decoded RGBA8 texture with its colour space and sampler.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// RGBA8 texels, row by row.
    pub rgba8: Vec<u8>,
    /// Encoding of the texels.
    pub color_space: ColorSpace,
    /// How the texture is sampled.
    pub sampler: Sampler,
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

impl Texture {
    /// Builds the mip chain down to 1×1, each level a 2×2 box filter of the one above (odd edges
    /// clamp). sRGB colour is averaged in linear light; alpha and linear data as stored. Empty for
    /// a texture that is not [`Texture::is_valid`].
    ///
    /// ```
    /// use ltc_render::scene::{ColorSpace, Sampler, Texture};
    /// let t = Texture { width: 4, height: 2, rgba8: vec![255; 32], color_space: ColorSpace::Srgb, sampler: Sampler::default() };
    /// let mips = t.mip_chain();
    /// assert_eq!(mips.iter().map(|m| (m.0, m.1)).collect::<Vec<_>>(), [(4, 2), (2, 1), (1, 1)]);
    /// assert!(mips[2].2.iter().all(|&x| x == 255));
    /// ```
    pub fn mip_chain(&self) -> Vec<(u32, u32, Vec<u8>)> {
        if !self.is_valid() {
            return vec![];
        }
        let decode: Vec<f32> = (0..256u32)
            .map(|i| match self.color_space {
                ColorSpace::Srgb => srgb_to_linear(i as f32 / 255.0),
                ColorSpace::Linear => i as f32 / 255.0,
            })
            .collect();
        let encode = |x: f32, channel: usize| {
            let v = if channel < 3 && self.color_space == ColorSpace::Srgb { linear_to_srgb(x) } else { x };
            (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
        };
        let mut levels = vec![(self.width, self.height, self.rgba8.clone())];
        while let Some((w, h, prev)) = levels.last().filter(|l| l.0 > 1 || l.1 > 1) {
            let (w, h) = (*w as usize, *h as usize);
            let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
            let mut next = vec![0u8; nw * nh * 4];
            for y in 0..nh {
                for x in 0..nw {
                    for c in 0..4 {
                        let mut sum = 0.0;
                        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                            let sx = (2 * x + dx).min(w - 1);
                            let sy = (2 * y + dy).min(h - 1);
                            let v = prev[(sy * w + sx) * 4 + c];
                            sum += if c < 3 { decode[v as usize] } else { v as f32 / 255.0 };
                        }
                        next[(y * nw + x) * 4 + c] = encode(sum * 0.25, c);
                    }
                }
            }
            levels.push((nw as u32, nh as u32, next));
        }
        levels
    }

    /// Tells whether the texel data matches the size (width × height × 4 bytes, neither zero).
    pub fn is_valid(&self) -> bool {
        self.width > 0
            && self.height > 0
            && self.rgba8.len() as u64 == u64::from(self.width) * u64::from(self.height) * 4
    }

    /// Uploads the texture with its mip chain; levels larger than the device allows are left out.
    /// `None` for a texture that is not [`Texture::is_valid`].
    pub(crate) fn upload(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Option<wgpu::TextureView> {
        let max = device.limits().max_texture_dimension_2d;
        let levels: Vec<_> = self.mip_chain().into_iter().filter(|l| l.0 <= max && l.1 <= max).collect();
        let &(w, h, _) = levels.first()?; // empty for an invalid texture; 1×1 always fits
        let format = match self.color_space {
            ColorSpace::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
            ColorSpace::Linear => wgpu::TextureFormat::Rgba8Unorm,
        };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("material texture"),
            size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
            mip_level_count: levels.len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (level, (lw, lh, data)) in levels.iter().enumerate() {
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: level as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                data,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(lw * 4),
                    rows_per_image: Some(*lh),
                },
                wgpu::Extent3d { width: *lw, height: *lh, depth_or_array_layers: 1 },
            );
        }
        Some(texture.create_view(&wgpu::TextureViewDescriptor::default()))
    }

    /// Makes a 1×1 texture of one texel, sampled with the default sampler.
    pub fn solid(rgba: [u8; 4], color_space: ColorSpace) -> Self {
        Self { width: 1, height: 1, rgba8: rgba.to_vec(), color_space, sampler: Sampler::default() }
    }
}

impl Sampler {
    pub(crate) fn descriptor(&self) -> wgpu::SamplerDescriptor<'static> {
        let wrap = |w: Wrap| match w {
            Wrap::Repeat => wgpu::AddressMode::Repeat,
            Wrap::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
            Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
        };
        let filter = |f: Filter| match f {
            Filter::Nearest => wgpu::FilterMode::Nearest,
            Filter::Linear => wgpu::FilterMode::Linear,
        };
        let mip = |f: Filter| match f {
            Filter::Nearest => wgpu::MipmapFilterMode::Nearest,
            Filter::Linear => wgpu::MipmapFilterMode::Linear,
        };
        wgpu::SamplerDescriptor {
            label: Some("material sampler"),
            address_mode_u: wrap(self.wrap_u),
            address_mode_v: wrap(self.wrap_v),
            mag_filter: filter(self.mag),
            min_filter: filter(self.min),
            mipmap_filter: self.mipmap.map(mip).unwrap_or(wgpu::MipmapFilterMode::Nearest),
            lod_max_clamp: if self.mipmap.is_some() { 32.0 } else { 0.0 },
            ..Default::default()
        }
    }
}

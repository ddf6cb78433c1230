//! glTF materials, textures and samplers to [`Material`]s and [`Texture`]s.

use super::Problems;
use crate::scene::{
    AlphaMode, ColorSpace, Filter, Material, Sampler, Texture, TextureUvs, UvTransform, Wrap,
};
use glam::Vec3;
use gltf::json::Value;
use gltf::texture::{MagFilter, MinFilter, WrappingMode};
use std::collections::HashMap;
use std::path::Path;

/// A decoded image: width, height, RGBA8 texels.
type DecodedImage = (u32, u32, std::sync::Arc<Vec<u8>>);

/// Builds scene textures on demand: each glTF image is decoded once, each (texture, colour
/// space) pair becomes one [`Texture`].
pub(super) struct TextureCache<'a> {
    base: Option<&'a Path>,
    buffers: &'a [gltf::buffer::Data],
    images: HashMap<usize, Option<DecodedImage>>,
    made: HashMap<(usize, ColorSpace), Option<usize>>,
    /// The textures made so far.
    pub textures: Vec<Texture>,
}

impl<'a> TextureCache<'a> {
    pub fn new(base: Option<&'a Path>, buffers: &'a [gltf::buffer::Data]) -> Self {
        Self { base, buffers, images: HashMap::new(), made: HashMap::new(), textures: vec![] }
    }

    fn image(&mut self, image: gltf::Image<'_>, problems: &mut Problems) -> Option<DecodedImage> {
        let index = image.index();
        if let Some(done) = self.images.get(&index) {
            return done.clone();
        }
        let name = match image.source() {
            gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                format!("image {index} ('{uri}')")
            }
            _ => format!("image {index}"),
        };
        let source = match image.source() {
            gltf::image::Source::Uri { uri, .. } => super::check_external(self.base, uri),
            gltf::image::Source::View { .. } => Ok(()),
        };
        if let Err(e) = source {
            problems.warn(format!("{name}: {e}; materials use their factors instead"));
            self.images.insert(index, None);
            return None;
        }
        let decoded = match gltf::image::Data::from_source(image.source(), self.base, self.buffers) {
            Ok(data) => match to_rgba8(&data) {
                Some(rgba) => Some((data.width, data.height, std::sync::Arc::new(rgba))),
                None => {
                    problems.warn(format!("{name}: pixel format {:?} is not supported", data.format));
                    None
                }
            },
            Err(e) => {
                problems
                    .warn(format!("{name} could not be loaded ({e}); materials use their factors instead"));
                None
            }
        };
        let decoded = decoded.filter(|(w, h, _)| *w > 0 && *h > 0);
        self.images.insert(index, decoded.clone());
        decoded
    }

    /// Returns the scene texture of a glTF texture in a colour space, decoding its image if needed.
    pub fn texture(
        &mut self,
        texture: gltf::Texture<'_>,
        color_space: ColorSpace,
        problems: &mut Problems,
    ) -> Option<usize> {
        let key = (texture.index(), color_space);
        if let Some(&done) = self.made.get(&key) {
            return done;
        }
        let made = self.image(texture.source(), problems).map(|(width, height, rgba)| {
            self.textures.push(Texture {
                width,
                height,
                rgba8: rgba.as_ref().clone(),
                color_space,
                sampler: sampler(&texture.sampler()),
            });
            self.textures.len() - 1
        });
        self.made.insert(key, made);
        made
    }
}

/// Any of glTF's decoded pixel formats as RGBA8 (16-bit channels keep their high byte). Two
/// channels are luminance and alpha: gltf decodes a grey + alpha PNG to `R8G8`.
fn to_rgba8(d: &gltf::image::Data) -> Option<Vec<u8>> {
    use gltf::image::Format::*;
    let n = d.width as usize * d.height as usize;
    let px = &d.pixels;
    let out: Vec<u8> = match d.format {
        R8G8B8A8 => px.clone(),
        R8G8B8 => px.chunks_exact(3).flat_map(|c| [c[0], c[1], c[2], 255]).collect(),
        R8G8 => px.chunks_exact(2).flat_map(|c| [c[0], c[0], c[0], c[1]]).collect(),
        R8 => px.iter().flat_map(|&c| [c, c, c, 255]).collect(),
        R16G16B16A16 => px.chunks_exact(8).flat_map(|c| [c[1], c[3], c[5], c[7]]).collect(),
        R16G16B16 => px.chunks_exact(6).flat_map(|c| [c[1], c[3], c[5], 255]).collect(),
        R16G16 => px.chunks_exact(4).flat_map(|c| [c[1], c[1], c[1], c[3]]).collect(),
        R16 => px.chunks_exact(2).flat_map(|c| [c[1], c[1], c[1], 255]).collect(),
        _ => return None,
    };
    (out.len() == n * 4).then_some(out)
}

fn sampler(s: &gltf::texture::Sampler<'_>) -> Sampler {
    let wrap = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::Repeat => Wrap::Repeat,
    };
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        _ => Filter::Linear,
    };
    let (min, mipmap) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Some(Filter::Linear)),
    };
    Sampler { wrap_u: wrap(s.wrap_s()), wrap_v: wrap(s.wrap_t()), mag, min, mipmap }
}

/// A glTF material as a scene [`Material`].
pub(super) fn material(
    m: &gltf::Material<'_>,
    cache: &mut TextureCache<'_>,
    problems: &mut Problems,
) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, a] = pbr.base_color_factor();
    // Each texture: the scene texture, and where it is sampled (its texCoord through its
    // KHR_texture_transform, whose own texCoord overrides it).
    let mut tex = |t: Option<(gltf::Texture<'_>, u32, Option<Value>)>, space, problems: &mut Problems| {
        let (t, set, transform) = match t {
            Some(t) => t,
            None => return (None, UvTransform::default()),
        };
        let uv = uv_transform(set, transform.as_ref(), t.index(), problems);
        (cache.texture(t, space, problems), uv)
    };
    let (base_color_texture, base_color_uv) =
        tex(pbr.base_color_texture().map(info), ColorSpace::Srgb, problems);
    let (metallic_roughness_texture, metallic_roughness_uv) =
        tex(pbr.metallic_roughness_texture().map(info), ColorSpace::Linear, problems);
    let normal = m.normal_texture();
    let normal_scale = normal.as_ref().map_or(1.0, |n| n.scale());
    let (normal_texture, normal_uv) = tex(
        normal.as_ref().map(|i| (i.texture(), i.tex_coord(), i.extension_value(TRANSFORM).cloned())),
        ColorSpace::Linear,
        problems,
    );
    let occlusion = m.occlusion_texture();
    let occlusion_strength = occlusion.as_ref().map_or(1.0, |o| o.strength());
    let (occlusion_texture, occlusion_uv) = tex(
        occlusion.as_ref().map(|i| (i.texture(), i.tex_coord(), i.extension_value(TRANSFORM).cloned())),
        ColorSpace::Linear,
        problems,
    );
    let (emissive_texture, emissive_uv) = tex(m.emissive_texture().map(info), ColorSpace::Srgb, problems);
    let strength = m.emissive_strength().unwrap_or(1.0);
    let finite = |x: f32, default: f32| if x.is_finite() { x } else { default };
    let factor = Vec3::from(m.emissive_factor());
    let factor = if factor.is_finite() { factor.max(Vec3::ZERO) } else { Vec3::ZERO };
    let mut emissive = factor * finite(strength, 1.0).max(0.0);
    if !emissive.is_finite() || emissive.max_element() > crate::scene::MAX_EMISSIVE {
        problems.warn(format!(
            "{}: its emissive factor × strength ({}) is beyond what the G-buffer holds; drawn with {} nits",
            m.index().map_or("the default material".to_string(), |i| format!("material {i}")),
            emissive.max_element(),
            crate::scene::MAX_EMISSIVE
        ));
        emissive = emissive.min(Vec3::splat(crate::scene::MAX_EMISSIVE));
    }
    Material {
        base_color: Vec3::new(finite(r, 1.0), finite(g, 1.0), finite(b, 1.0)).clamp(Vec3::ZERO, Vec3::ONE),
        alpha: finite(a, 1.0).clamp(0.0, 1.0),
        metallic: finite(pbr.metallic_factor(), 1.0).clamp(0.0, 1.0),
        roughness: finite(pbr.roughness_factor(), 1.0).clamp(0.0, 1.0),
        emissive,
        base_color_texture,
        metallic_roughness_texture,
        normal_texture,
        normal_scale: finite(normal_scale, 1.0),
        occlusion_texture,
        occlusion_strength: finite(occlusion_strength, 1.0).clamp(0.0, 1.0),
        emissive_texture,
        alpha_mode: match m.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => {
                AlphaMode::Mask { cutoff: finite(m.alpha_cutoff().unwrap_or(0.5), 0.5) }
            }
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        },
        double_sided: m.double_sided(),
        uvs: TextureUvs {
            base_color: base_color_uv,
            metallic_roughness: metallic_roughness_uv,
            normal: normal_uv,
            occlusion: occlusion_uv,
            emissive: emissive_uv,
        },
    }
}

const TRANSFORM: &str = "KHR_texture_transform";

/// A texture reference: the texture, its texCoord, its transform's JSON.
fn info(i: gltf::texture::Info<'_>) -> (gltf::Texture<'_>, u32, Option<Value>) {
    (i.texture(), i.tex_coord(), i.extension_value(TRANSFORM).cloned())
}

/// A texture's coordinate set and `KHR_texture_transform` (offset, rotation, scale, and a
/// `texCoord` that overrides the texture's). Sets beyond TEXCOORD_1 are read as TEXCOORD_0,
/// with a warning; malformed values keep their defaults.
fn uv_transform(set: u32, transform: Option<&Value>, texture: usize, problems: &mut Problems) -> UvTransform {
    let mut t = UvTransform { tex_coord: set, ..UvTransform::default() };
    if let Some(v) = transform {
        let pair = |key: &str| {
            let a = v.get(key)?.as_array()?;
            let x = |i: usize| a.get(i)?.as_f64().map(|x| x as f32).filter(|x| x.is_finite());
            Some(glam::Vec2::new(x(0)?, x(1)?))
        };
        t.offset = pair("offset").unwrap_or(t.offset);
        t.scale = pair("scale").unwrap_or(t.scale);
        t.rotation = v
            .get("rotation")
            .and_then(Value::as_f64)
            .map(|r| r as f32)
            .filter(|r| r.is_finite())
            .unwrap_or(0.0);
        if let Some(c) = v.get("texCoord").and_then(Value::as_u64) {
            t.tex_coord = c.min(u64::from(u32::MAX)) as u32;
        }
    }
    if t.tex_coord > 1 {
        problems.warn(format!(
            "texture {texture} reads TEXCOORD_{}; only TEXCOORD_0 and TEXCOORD_1 are loaded, so it reads TEXCOORD_0",
            t.tex_coord
        ));
        t.tex_coord = 0;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(format: gltf::image::Format, pixels: Vec<u8>) -> gltf::image::Data {
        gltf::image::Data { pixels, format, width: 1, height: 1 }
    }

    #[test]
    fn every_decoded_format_becomes_rgba8() {
        use gltf::image::Format::*;
        assert_eq!(to_rgba8(&data(R8, vec![7])), Some(vec![7, 7, 7, 255]));
        assert_eq!(to_rgba8(&data(R8G8, vec![7, 9])), Some(vec![7, 7, 7, 9]), "grey + alpha");
        assert_eq!(to_rgba8(&data(R8G8B8, vec![1, 2, 3])), Some(vec![1, 2, 3, 255]));
        assert_eq!(to_rgba8(&data(R16G16B16A16, vec![0, 1, 0, 2, 0, 3, 0, 4])), Some(vec![1, 2, 3, 4]));
        assert_eq!(to_rgba8(&data(R16G16, vec![0, 5, 0, 6])), Some(vec![5, 5, 5, 6]));
        assert_eq!(to_rgba8(&data(R8G8B8A8, vec![1, 2])), None, "short pixel data");
        assert_eq!(to_rgba8(&data(R32G32B32FLOAT, vec![0; 12])), None);
    }
}

//! Table files: the binary form the renderer embeds, the canonical EXR, and the CSV export.
//!
//! # Binary form (`.ltcb`), little-endian
//! | bytes | content |
//! |---|---|
//! | 8 | magic `LTCTABLE` |
//! | 4 | version, u32 = 1 |
//! | 4 | lobe, u32: 0 specular, 1 diffuse |
//! | 4 + 4 | n_roughness, n_theta, u32 |
//! | 8 | α floor, f64 |
//! | 4 | interpolation, u32: 0 plain, 1 α-factored |
//! | 4 | reserved, 0 |
//! | 24 · n | per node (flat index `a + n_roughness·t`): m00, m02, m20, m22, magnitude, fresnel as f32 |
//! | 8 | FNV-1a 64 of everything before |
//!
//! # EXR
//! One float32 layer per table, named `specular` or `diffuse`, `n_roughness` pixels wide and
//! `n_theta` high (pixel (a, t) is node (a, t)), with channels `m00 m02 m20 m22 magnitude fresnel`
//! and one text layer attribute, `ltc_table`: `interpolation=plain|alpha_factored alpha_min=<f64>`
//! (one attribute, because the EXR writer orders several by hash and the file would differ
//! between runs). The chunks are written in order, so a file is byte-identical for the same
//! tables.

use crate::table::{Interpolation, Lobe, LtcTable};
use std::path::Path;

/// Why a table file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The bytes are not an LTC table.
    #[error("{0}: not an LTC table file (bad magic bytes)")]
    BadMagic(String),
    /// A version this build cannot read.
    #[error("{path}: table version {found} is not supported (this build reads version {VERSION})")]
    Version {
        /// The file.
        path: String,
        /// Version found.
        found: u32,
    },
    /// The file is shorter or longer than its header says.
    #[error("{path}: truncated or wrong size ({found} bytes, the header asks for {expected})")]
    Size {
        /// The file.
        path: String,
        /// Bytes found.
        found: usize,
        /// Bytes expected.
        expected: usize,
    },
    /// A header field is out of range.
    #[error("{path}: invalid header: {what}")]
    Header {
        /// The file.
        path: String,
        /// What is wrong.
        what: String,
    },
    /// The checksum does not match.
    #[error("{0}: checksum mismatch (the file is corrupt)")]
    Checksum(String),
    /// A value is NaN or infinite.
    #[error("{path}: node {index} holds a NaN or infinite value")]
    NotFinite {
        /// The file.
        path: String,
        /// Flat node index.
        index: usize,
    },
    /// The EXR codec could not read or write the file.
    #[cfg(feature = "exr")]
    #[error("{path}: not a readable or writable EXR file ({source})")]
    ExrCodec {
        /// The file.
        path: String,
        /// The codec's error.
        source: exr::error::Error,
    },
    /// The EXR file lacks a layer, a channel or an attribute of an LTC table.
    #[error("{path}: {what}")]
    Exr {
        /// The file.
        path: String,
        /// What is wrong.
        what: String,
    },
}

const MAGIC: &[u8; 8] = b"LTCTABLE";
/// The binary format version this build writes and reads.
pub const VERSION: u32 = 1;
const HEADER: usize = 8 + 4 * 4 + 8 + 4 + 4;
const MAX_NODES_PER_AXIS: u32 = 4096;

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}

fn lobe_code(l: Lobe) -> u32 {
    match l {
        Lobe::Specular => 0,
        Lobe::Diffuse => 1,
    }
}

#[cfg(feature = "exr")]
fn interp_name(i: Interpolation) -> &'static str {
    match i {
        Interpolation::Plain => "plain",
        Interpolation::AlphaFactored => "alpha_factored",
    }
}

/// Encodes a table in the binary form.
///
/// ```
/// let t = ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse);
/// let bytes = ltc_fit::io::to_bytes(&t);
/// assert_eq!(ltc_fit::io::from_bytes(&bytes, "mem").unwrap(), t);
/// ```
pub fn to_bytes(table: &LtcTable) -> Vec<u8> {
    let mut b = Vec::with_capacity(HEADER + 24 * table.raw_nodes().len() + 8);
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&lobe_code(table.lobe()).to_le_bytes());
    b.extend_from_slice(&(table.n_roughness() as u32).to_le_bytes());
    b.extend_from_slice(&(table.n_theta() as u32).to_le_bytes());
    b.extend_from_slice(&table.alpha_min().to_le_bytes());
    let interp: u32 = match table.interpolation() {
        Interpolation::Plain => 0,
        Interpolation::AlphaFactored => 1,
    };
    b.extend_from_slice(&interp.to_le_bytes());
    b.extend_from_slice(&0u32.to_le_bytes());
    for n in table.raw_nodes() {
        for v in n {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    let h = fnv1a(&b);
    b.extend_from_slice(&h.to_le_bytes());
    b
}

/// Decodes the binary form; `name` is used in error messages.
pub fn from_bytes(bytes: &[u8], name: &str) -> Result<LtcTable, TableError> {
    let err_header = |what: &str| TableError::Header { path: name.into(), what: what.into() };
    if bytes.len() < 8 || &bytes[..8] != MAGIC {
        return Err(TableError::BadMagic(name.into()));
    }
    if bytes.len() < HEADER + 8 {
        return Err(TableError::Size { path: name.into(), found: bytes.len(), expected: HEADER + 8 });
    }
    let u32_at = |o: usize| u32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
    let version = u32_at(8);
    if version != VERSION {
        return Err(TableError::Version { path: name.into(), found: version });
    }
    let lobe = match u32_at(12) {
        0 => Lobe::Specular,
        1 => Lobe::Diffuse,
        _ => return Err(err_header("unknown lobe")),
    };
    let (nr, nt) = (u32_at(16), u32_at(20));
    if !(2..=MAX_NODES_PER_AXIS).contains(&nr) || !(2..=MAX_NODES_PER_AXIS).contains(&nt) {
        return Err(err_header("table size must be 2..=4096 nodes per axis"));
    }
    let mut a = [0u8; 8];
    a.copy_from_slice(&bytes[24..32]);
    let alpha_min = f64::from_le_bytes(a);
    if !(alpha_min.is_finite() && alpha_min > 0.0 && alpha_min < 1.0) {
        return Err(err_header("α floor must be in (0, 1)"));
    }
    let interpolation = match u32_at(32) {
        0 => Interpolation::Plain,
        1 => Interpolation::AlphaFactored,
        _ => return Err(err_header("unknown interpolation")),
    };
    let n = (nr * nt) as usize;
    let expected = HEADER + 24 * n + 8;
    if bytes.len() != expected {
        return Err(TableError::Size { path: name.into(), found: bytes.len(), expected });
    }
    let body = &bytes[..expected - 8];
    let mut c = [0u8; 8];
    c.copy_from_slice(&bytes[expected - 8..]);
    if fnv1a(body) != u64::from_le_bytes(c) {
        return Err(TableError::Checksum(name.into()));
    }
    let mut nodes = Vec::with_capacity(n);
    for i in 0..n {
        let mut node = [0f32; 6];
        for (k, v) in node.iter_mut().enumerate() {
            let o = HEADER + 24 * i + 4 * k;
            *v = f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
        }
        if node.iter().any(|x| !x.is_finite()) {
            return Err(TableError::NotFinite { path: name.into(), index: i });
        }
        nodes.push(node);
    }
    Ok(LtcTable::from_raw(lobe, nr as usize, nt as usize, alpha_min, interpolation, nodes))
}

/// Reads a table file: the binary form, or an EXR (by its magic bytes), taking the layer of `lobe`.
pub fn read_table(path: &Path, lobe: Lobe) -> Result<LtcTable, TableError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| TableError::Io { path: name.clone(), source })?;
    if bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
        #[cfg(not(feature = "exr"))]
        return Err(TableError::Exr { path: name, what: "EXR tables need ltc-fit's `exr` feature".into() });
        #[cfg(feature = "exr")]
        let tables = read_exr(path)?;
        #[cfg(feature = "exr")]
        return tables
            .into_iter()
            .find(|t| t.lobe() == lobe)
            .ok_or_else(|| TableError::Exr { path: name, what: format!("no `{}` layer", lobe.name()) });
    }
    let t = from_bytes(&bytes, &name)?;
    if t.lobe() != lobe {
        return Err(TableError::Header {
            path: name,
            what: format!("holds the {} table, not the {} one", t.lobe().name(), lobe.name()),
        });
    }
    Ok(t)
}

/// Writes the binary form.
pub fn write_table(path: &Path, table: &LtcTable) -> Result<(), TableError> {
    std::fs::write(path, to_bytes(table))
        .map_err(|source| TableError::Io { path: path.display().to_string(), source })
}

#[cfg(feature = "exr")]
const CHANNELS: [&str; 6] = ["m00", "m02", "m20", "m22", "magnitude", "fresnel"];

/// Writes tables as layers of one float32 EXR file.
#[cfg(feature = "exr")]
pub fn write_exr(path: &Path, tables: &[&LtcTable]) -> Result<(), TableError> {
    use exr::prelude::*;
    let name = path.display().to_string();
    let (w, h) = (tables[0].n_roughness(), tables[0].n_theta());
    if tables.iter().any(|t| t.n_roughness() != w || t.n_theta() != h) {
        return Err(TableError::Exr { path: name, what: "all layers of one EXR must have one size".into() });
    }
    let layers: Vec<Layer<AnyChannels<FlatSamples>>> = tables
        .iter()
        .map(|t| {
            let channels = CHANNELS
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    AnyChannel::new(*c, FlatSamples::F32(t.raw_nodes().iter().map(|n| n[k]).collect()))
                })
                .collect::<SmallVec<[AnyChannel<FlatSamples>; 4]>>();
            let mut attrs = LayerAttributes::named(t.lobe().name());
            // One attribute: exr writes `other` in hash-map order, which differs between runs.
            let params =
                format!("interpolation={} alpha_min={}", interp_name(t.interpolation()), t.alpha_min());
            attrs
                .other
                .insert(Text::from(TABLE_ATTRIBUTE), AttributeValue::Text(Text::from(params.as_str())));
            Layer::new((w, h), attrs, Encoding::SMALL_LOSSLESS, AnyChannels::sort(channels))
        })
        .collect();
    let image = Image::from_layers(ImageAttributes::new(IntegerBounds::from_dimensions((w, h))), layers);
    // One thread: a parallel writer orders the chunks as they finish, so two runs would differ.
    image.write().non_parallel().to_file(path).map_err(|source| TableError::ExrCodec { path: name, source })
}

#[cfg(feature = "exr")]
/// The layer attribute of an EXR table: `interpolation=alpha_factored|plain alpha_min=<f64>`.
const TABLE_ATTRIBUTE: &str = "ltc_table";

#[cfg(feature = "exr")]
fn interp_from_name(s: &str) -> Option<Interpolation> {
    [Interpolation::AlphaFactored, Interpolation::Plain].into_iter().find(|i| interp_name(*i) == s)
}

#[cfg(feature = "exr")]
fn parse_table_attribute(s: &str) -> Option<(Interpolation, f64)> {
    let (mut interpolation, mut alpha_min) = (None, None);
    for field in s.split_whitespace() {
        match field.split_once('=')? {
            ("interpolation", v) => interpolation = interp_from_name(v),
            ("alpha_min", v) => alpha_min = v.parse::<f64>().ok().filter(|a| a.is_finite() && *a > 0.0),
            _ => {}
        }
    }
    Some((interpolation?, alpha_min?))
}

/// Reads every table layer of an EXR written by [`write_exr`].
#[cfg(feature = "exr")]
pub fn read_exr(path: &Path) -> Result<Vec<LtcTable>, TableError> {
    use exr::prelude::*;
    let name = path.display().to_string();
    let bad = |what: String| TableError::Exr { path: name.clone(), what };
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .map_err(|source| TableError::ExrCodec { path: name.clone(), source })?;
    let mut out = vec![];
    for layer in &image.layer_data {
        let lname = layer.attributes.layer_name.as_ref().map(|t| t.to_string()).unwrap_or_default();
        let lobe = match lname.as_str() {
            "specular" => Lobe::Specular,
            "diffuse" => Lobe::Diffuse,
            _ => continue,
        };
        let (w, h) = (layer.size.0, layer.size.1);
        if w < 2 || h < 2 {
            return Err(bad(format!("layer `{lname}` is smaller than 2×2")));
        }
        let (interpolation, alpha_min) = match layer.attributes.other.get(&Text::from(TABLE_ATTRIBUTE)) {
            Some(AttributeValue::Text(t)) => parse_table_attribute(&t.to_string()).ok_or_else(|| {
                bad(format!("layer `{lname}`: cannot read its {TABLE_ATTRIBUTE} attribute `{t}`"))
            })?,
            _ => return Err(bad(format!("layer `{lname}` lacks the {TABLE_ATTRIBUTE} attribute"))),
        };
        let mut nodes = vec![[0f32; 6]; w * h];
        for (k, c) in CHANNELS.iter().enumerate() {
            let ch = layer
                .channel_data
                .list
                .iter()
                .find(|ch| ch.name.to_string() == *c)
                .ok_or_else(|| bad(format!("layer `{lname}` has no `{c}` channel")))?;
            let FlatSamples::F32(values) = &ch.sample_data else {
                return Err(bad(format!("channel `{lname}.{c}` is not float32")));
            };
            for (i, v) in values.iter().enumerate() {
                if !v.is_finite() {
                    return Err(TableError::NotFinite { path: name.clone(), index: i });
                }
                nodes[i][k] = *v;
            }
        }
        out.push(LtcTable::from_raw(lobe, w, h, alpha_min, interpolation, nodes));
    }
    if out.is_empty() {
        return Err(bad("no `specular` or `diffuse` layer".into()));
    }
    Ok(out)
}

/// Returns the CSV export: one row per node, columns
/// `a_idx,t_idx,roughness,cos_theta,m00,m01,m02,m10,m11,m12,m20,m21,m22,magnitude,fresnel`,
/// where m_rc is row r, column c of M⁻¹ (middle-normalized) acting on column vectors in the frame
/// n = +z, v = (sinθ, 0, cosθ).
///
/// ```
/// let csv = ltc_fit::io::to_csv(&ltc_fit::embedded_table(ltc_fit::Lobe::Specular));
/// assert!(csv.starts_with("a_idx,t_idx,roughness,cos_theta,m00,"));
/// assert_eq!(csv.lines().count(), 1 + 64 * 64);
/// ```
pub fn to_csv(table: &LtcTable) -> String {
    let mut s = String::from(
        "a_idx,t_idx,roughness,cos_theta,m00,m01,m02,m10,m11,m12,m20,m21,m22,magnitude,fresnel\n",
    );
    for t in 0..table.n_theta() {
        for a in 0..table.n_roughness() {
            let n = table.node(a, t);
            let m = n.ltc.inverse_rows();
            s.push_str(&format!(
                "{a},{t},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                table.roughness_at(a),
                table.cos_theta_at(t),
                m[0],
                m[1],
                m[2],
                m[3],
                m[4],
                m[5],
                m[6],
                m[7],
                m[8],
                n.magnitude,
                n.fresnel
            ));
        }
    }
    s
}

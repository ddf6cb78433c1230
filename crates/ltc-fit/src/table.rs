//! LTC tables: their axes, their storage and their lookup.
//!
//! # Axes (the shaders sample the table the same way)
//! A table has `n_roughness × n_theta` nodes (default 64 × 64), stored at flat index
//! `a + n_roughness * t` (roughness changes fastest):
//! - roughness axis: `r = a / (n_roughness − 1)`, the perceptual roughness, α = max(r², α_min);
//! - view axis: `x = t / (n_theta − 1)`, `cosθ = max(1 − x², cos 1.57)`, so that the grazing end
//!   gets more nodes (the axes of ltc_code and Unity HDRP).
//!
//! # Lookup
//! For a shading point with roughness r and view cosine c:
//! `u = clamp(r, 0, 1)·(n_roughness − 1)`, `v = √(1 − clamp(c, 0, 1))·(n_theta − 1)`, then a
//! bilinear blend of the four surrounding nodes (clamped to the edge), in *interpolation form*.
//!
//! # Normalization and interpolation form
//! M⁻¹ is stored middle-normalized (m11 = 1, see [`Ltc`]). For the specular lobe the table uses
//! [`Interpolation::AlphaFactored`]: row 2 of M⁻¹ scales like α as α → 0 (the lobe's width), and
//! α = r² is not linear in r, so interpolating row 2 directly puts the wrong width, and a peak off
//! by 20–100 %, between low-roughness nodes. The lookup therefore blends (m00, m02, m20/α_node,
//! m22/α_node) and multiplies row 2 back by the exact α(r) of the shading point.
//! The diffuse lobe does not narrow with roughness and uses [`Interpolation::Plain`].

use crate::brdf::ALPHA_MIN;
use crate::ltc::Ltc;

/// The smallest view cosine of the table (θ ≤ 1.57 rad), as in ltc_code.
pub const COS_THETA_MIN: f64 = 7.963_267_107_332_633e-4;

/// Which lobe a table approximates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Lobe {
    /// D·G2/(4 n·v) with F = 1: GGX with height-correlated Smith.
    Specular,
    /// (f_d / c)·(n·l): Burley diffuse.
    Diffuse,
}

impl Lobe {
    /// Both lobes, specular first.
    pub const ALL: [Lobe; 2] = [Lobe::Specular, Lobe::Diffuse];

    /// Returns a short lower-case name: `specular` or `diffuse`.
    ///
    /// ```
    /// assert_eq!(ltc_fit::Lobe::Diffuse.name(), "diffuse");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Lobe::Specular => "specular",
            Lobe::Diffuse => "diffuse",
        }
    }

    /// Returns the interpolation the project's tables use for this lobe.
    pub fn default_interpolation(self) -> Interpolation {
        match self {
            Lobe::Specular => Interpolation::AlphaFactored,
            Lobe::Diffuse => Interpolation::Plain,
        }
    }
}

/// How entries are blended between nodes (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Bilinear blend of the stored entries as they are (ltc_code, HDRP).
    Plain,
    /// Row 2 of M⁻¹ divided by α at the nodes, blended, and multiplied by α(r) at the lookup.
    AlphaFactored,
}

/// One node of a table: the LTC and the magnitudes stored beside it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableNode {
    /// M⁻¹, middle-normalized.
    pub ltc: Ltc,
    /// n_D = ∫B_s dω with F = 1 (specular), or n_d = ∫(f_d/c)(n·l) dω (diffuse), upper hemisphere.
    pub magnitude: f64,
    /// f_D = ∫B_s (1 − v·h)⁵ dω (specular); 0 for the diffuse lobe.
    pub fresnel: f64,
}

/// What a lookup returns: the interpolated LTC and magnitudes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LtcSample {
    /// The interpolated M⁻¹.
    pub ltc: Ltc,
    /// Interpolated magnitude (n_D or n_d).
    pub magnitude: f64,
    /// Interpolated Fresnel term f_D (0 for diffuse).
    pub fresnel: f64,
}

impl LtcSample {
    /// Returns the specular scale of Eq. 27: F0·n_D + (1 − F0)·f_D, for one channel of F0.
    ///
    /// ```
    /// let s = ltc_fit::LtcSample { ltc: ltc_fit::Ltc::IDENTITY, magnitude: 0.9, fresnel: 0.1 };
    /// assert!((s.specular_scale(1.0) - 0.9).abs() < 1e-12);
    /// ```
    pub fn specular_scale(&self, f0: f64) -> f64 {
        f0 * self.magnitude + (1.0 - f0) * self.fresnel
    }
}

/// Number of f32 values per node in the interpolation form uploaded to the GPU.
pub const GPU_NODE_FLOATS: usize = 8;

/// A table of fitted LTCs over (roughness, view angle).
///
/// ```
/// let table = ltc_fit::embedded_table(ltc_fit::Lobe::Specular);
/// let s = table.lookup(0.5, 0.8);
/// assert!(s.ltc.is_valid() && s.magnitude > 0.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct LtcTable {
    lobe: Lobe,
    n_roughness: usize,
    n_theta: usize,
    alpha_min: f64,
    interpolation: Interpolation,
    /// Per node, f32 as stored: m00, m02, m20, m22, magnitude, fresnel.
    nodes: Vec<[f32; 6]>,
}

impl LtcTable {
    /// Builds a table from nodes in flat order `a + n_roughness * t`.
    ///
    /// Values are rounded to f32, the precision of the files and the GPU.
    ///
    /// # Panics
    /// If `nodes.len() != n_roughness * n_theta` or either size is below 2 (a programming error:
    /// files go through [`crate::TableError`] instead).
    pub fn from_nodes(
        lobe: Lobe,
        n_roughness: usize,
        n_theta: usize,
        alpha_min: f64,
        interpolation: Interpolation,
        nodes: &[TableNode],
    ) -> Self {
        assert!(n_roughness >= 2 && n_theta >= 2, "a table needs at least 2×2 nodes");
        assert_eq!(nodes.len(), n_roughness * n_theta, "node count does not match the table size");
        let nodes = nodes
            .iter()
            .map(|n| [n.ltc.m00, n.ltc.m02, n.ltc.m20, n.ltc.m22, n.magnitude, n.fresnel].map(|x| x as f32))
            .collect();
        Self { lobe, n_roughness, n_theta, alpha_min, interpolation, nodes }
    }

    pub(crate) fn from_raw(
        lobe: Lobe,
        n_roughness: usize,
        n_theta: usize,
        alpha_min: f64,
        interpolation: Interpolation,
        nodes: Vec<[f32; 6]>,
    ) -> Self {
        Self { lobe, n_roughness, n_theta, alpha_min, interpolation, nodes }
    }

    /// Returns the lobe this table approximates.
    pub fn lobe(&self) -> Lobe {
        self.lobe
    }
    /// Returns the number of nodes along the roughness axis.
    pub fn n_roughness(&self) -> usize {
        self.n_roughness
    }
    /// Returns the number of nodes along the view-angle axis.
    pub fn n_theta(&self) -> usize {
        self.n_theta
    }
    /// Returns the α floor the table was fitted with.
    pub fn alpha_min(&self) -> f64 {
        self.alpha_min
    }
    /// Returns how the table blends between nodes.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }
    pub(crate) fn raw_nodes(&self) -> &[[f32; 6]] {
        &self.nodes
    }

    /// Returns the perceptual roughness of roughness index `a`.
    pub fn roughness_at(&self, a: usize) -> f64 {
        a as f64 / (self.n_roughness - 1) as f64
    }

    /// Returns the view cosine of view index `t`.
    pub fn cos_theta_at(&self, t: usize) -> f64 {
        cos_theta_of_index(t, self.n_theta)
    }

    /// Returns α of a roughness, with this table's floor.
    pub fn alpha(&self, roughness: f64) -> f64 {
        let r = roughness.clamp(0.0, 1.0);
        (r * r).max(self.alpha_min)
    }

    /// Returns the stored node (a, t).
    pub fn node(&self, a: usize, t: usize) -> TableNode {
        let n = self.nodes[a + self.n_roughness * t];
        TableNode {
            ltc: Ltc { m00: n[0].into(), m02: n[1].into(), m20: n[2].into(), m22: n[3].into() },
            magnitude: n[4].into(),
            fresnel: n[5].into(),
        }
    }

    /// Returns all nodes in flat order.
    pub fn nodes(&self) -> Vec<TableNode> {
        (0..self.n_theta)
            .flat_map(|t| (0..self.n_roughness).map(move |a| (a, t)))
            .map(|(a, t)| self.node(a, t))
            .collect()
    }

    /// Returns, per node, in flat order, the 8 floats the shaders blend:
    /// `m00, m02, m20', m22', magnitude, fresnel, 0, 0`, where row 2 is divided by α at the node
    /// under [`Interpolation::AlphaFactored`].
    ///
    /// ```
    /// let t = ltc_fit::embedded_table(ltc_fit::Lobe::Diffuse);
    /// assert_eq!(t.interpolation_form().len(), 64 * 64);
    /// ```
    pub fn interpolation_form(&self) -> Vec<[f32; GPU_NODE_FLOATS]> {
        (0..self.nodes.len())
            .map(|i| {
                let q = self.node_form(i);
                [q[0], q[1], q[2], q[3], q[4], q[5], 0.0, 0.0]
            })
            .collect()
    }

    /// Node `i` in interpolation form, rounded to f32 as the GPU holds it.
    fn node_form(&self, i: usize) -> [f32; 6] {
        let n = self.nodes[i];
        let k = match self.interpolation {
            Interpolation::Plain => 1.0,
            Interpolation::AlphaFactored => 1.0 / self.alpha(self.roughness_at(i % self.n_roughness)),
        };
        [n[0], n[1], (f64::from(n[2]) * k) as f32, (f64::from(n[3]) * k) as f32, n[4], n[5]]
    }

    /// Interpolates the LTC and magnitudes for a shading point, exactly as the shaders sample it
    /// (see the module docs).
    pub fn lookup(&self, roughness: f64, cos_theta: f64) -> LtcSample {
        let form = |i: usize| self.node_form(i).map(f64::from);
        let r = if roughness.is_nan() { 0.0 } else { roughness.clamp(0.0, 1.0) };
        let c = if cos_theta.is_nan() { 1.0 } else { cos_theta.clamp(0.0, 1.0) };
        let (a0, fa) = split_coordinate(r * (self.n_roughness - 1) as f64, self.n_roughness);
        let (t0, ft) = split_coordinate((1.0 - c).sqrt() * (self.n_theta - 1) as f64, self.n_theta);
        let idx = |a: usize, t: usize| a + self.n_roughness * t;
        let (q00, q10) = (form(idx(a0, t0)), form(idx(a0 + 1, t0)));
        let (q01, q11) = (form(idx(a0, t0 + 1)), form(idx(a0 + 1, t0 + 1)));
        let mut q = [0.0; 6];
        for k in 0..6 {
            let lo = q00[k] + (q10[k] - q00[k]) * fa;
            let hi = q01[k] + (q11[k] - q01[k]) * fa;
            q[k] = lo + (hi - lo) * ft;
        }
        let row2 = match self.interpolation {
            Interpolation::Plain => 1.0,
            Interpolation::AlphaFactored => self.alpha(r),
        };
        LtcSample {
            ltc: Ltc { m00: q[0], m02: q[1], m20: q[2] * row2, m22: q[3] * row2 },
            magnitude: q[4],
            fresnel: q[5],
        }
    }
}

/// Returns the view cosine of index `t` on an axis of `n` nodes: max(1 − (t/(n−1))², cos 1.57).
pub fn cos_theta_of_index(t: usize, n: usize) -> f64 {
    let x = t as f64 / (n - 1) as f64;
    (1.0 - x * x).max(COS_THETA_MIN)
}

/// Splits a continuous node coordinate into a lower index (at most n − 2) and a fraction in [0, 1].
fn split_coordinate(x: f64, n: usize) -> (usize, f64) {
    let x = x.clamp(0.0, (n - 1) as f64);
    let i = (x.floor() as usize).min(n - 2);
    (i, x - i as f64)
}

/// The default α floor of the project's tables.
pub const DEFAULT_ALPHA_MIN: f64 = ALPHA_MIN;

//! The published ltc_code table (Heitz & Hill, `fit/results/ltc.js`), read from the CSV in
//! `reference/ltc_code/` (see the LICENSE there), to compare the project's fit against it.

use crate::table::{Interpolation, Lobe, LtcTable};
use crate::TableError;
use std::path::{Path, PathBuf};

/// Returns where the reference CSV sits in this crate's source tree.
pub fn ltc_code_csv_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("reference/ltc_code/ltc_code_ggx.csv")
}

/// Parses the ltc_code GGX table (64 × 64, α = max(r², 1e-5), same axes as this crate's tables,
/// plain interpolation of the middle-normalized M⁻¹).
pub fn load_ltc_code(path: &Path) -> Result<LtcTable, TableError> {
    let name = path.display().to_string();
    let text =
        std::fs::read_to_string(path).map_err(|source| TableError::Io { path: name.clone(), source })?;
    let bad = |what: String| TableError::Header { path: name.clone(), what };
    let mut nodes = vec![[f32::NAN; 6]; 64 * 64];
    for (ln, line) in text.lines().enumerate() {
        if line.starts_with('#') || line.starts_with("a_idx") || line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 8 {
            return Err(bad(format!("line {}: expected 8 columns", ln + 1)));
        }
        let parse =
            |s: &str| s.trim().parse::<f64>().map_err(|_| bad(format!("line {}: bad number `{s}`", ln + 1)));
        let (a, t) = (parse(f[0])? as usize, parse(f[1])? as usize);
        if a >= 64 || t >= 64 {
            return Err(bad(format!("line {}: index out of range", ln + 1)));
        }
        // Rows [[x, 0, z], [0, 1, 0], [y, 0, w]] with (x, y, z, w) = (r0c0, r2c0, r0c2, r2c2).
        let (x, y, z, w) = (parse(f[2])?, parse(f[3])?, parse(f[4])?, parse(f[5])?);
        nodes[a + 64 * t] = [x, z, y, w, parse(f[6])?, parse(f[7])?].map(|v| v as f32);
    }
    if let Some(i) = nodes.iter().position(|n| n.iter().any(|v| !v.is_finite())) {
        return Err(TableError::NotFinite { path: name, index: i });
    }
    Ok(LtcTable::from_raw(Lobe::Specular, 64, 64, 1e-5, Interpolation::Plain, nodes))
}

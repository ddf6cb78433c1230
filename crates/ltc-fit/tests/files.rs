//! Table files: round trips, the CSV layout, and clear errors on bad files.

use ltc_fit::{embedded_table, io, Lobe, TableError};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ltc-fit-files-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d.join(name)
}

#[test]
fn binary_and_exr_round_trip() {
    let (s, d) = (embedded_table(Lobe::Specular), embedded_table(Lobe::Diffuse));
    let exr = tmp("t.exr");
    io::write_exr(&exr, &[&s, &d]).expect("write exr");
    assert_eq!(io::read_table(&exr, Lobe::Specular).expect("read exr"), s);
    assert_eq!(io::read_table(&exr, Lobe::Diffuse).expect("read exr"), d);
    let bin = tmp("t.ltcb");
    io::write_table(&bin, &s).expect("write");
    assert_eq!(io::read_table(&bin, Lobe::Specular).expect("read"), s);
    assert!(matches!(io::read_table(&bin, Lobe::Diffuse), Err(TableError::Header { .. })));
}

#[test]
fn committed_exr_matches_the_embedded_tables() {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tables/ltc.exr");
    for lobe in Lobe::ALL {
        assert_eq!(io::read_table(&p, lobe).expect("committed exr"), embedded_table(lobe));
    }
}

#[test]
fn lookup_at_a_node_returns_the_node() {
    let t = embedded_table(Lobe::Specular);
    for (a, ti) in [(0, 0), (10, 20), (63, 63), (32, 34)] {
        let s = t.lookup(t.roughness_at(a), 1.0 - (ti as f64 / 63.0).powi(2));
        let n = t.node(a, ti);
        let (x, y) = (s.ltc.inverse_rows(), n.ltc.inverse_rows());
        for k in 0..9 {
            assert!(
                (x[k] - y[k]).abs() <= 1e-6 * y[k].abs().max(1e-6),
                "({a},{ti})[{k}] {} vs {}",
                x[k],
                y[k]
            );
        }
    }
}

#[test]
fn csv_has_the_documented_columns() {
    let csv = io::to_csv(&embedded_table(Lobe::Diffuse));
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("a_idx,t_idx,roughness,cos_theta,m00,m01,m02,m10,m11,m12,m20,m21,m22,magnitude,fresnel")
    );
    let row: Vec<f64> = lines.next().expect("a row").split(',').map(|x| x.parse().expect("number")).collect();
    assert_eq!(row.len(), 15);
    assert_eq!((row[0], row[1], row[8], row[14]), (0.0, 0.0, 1.0, 0.0));
}

#[test]
fn bad_files_give_clear_errors() {
    let good = io::to_bytes(&embedded_table(Lobe::Specular));
    let check = |bytes: &[u8], want: &str| {
        let e = io::from_bytes(bytes, "x.ltcb").expect_err("must fail");
        let msg = e.to_string();
        assert!(msg.starts_with("x.ltcb: ") && msg.contains(want), "`{msg}` lacks `{want}`");
    };
    check(b"hello", "not an LTC table");
    check(&good[..100], "truncated");
    let mut longer = good.clone();
    longer.push(0);
    check(&longer, "truncated or wrong size");
    let mut v = good.clone();
    v[8] = 9;
    check(&v, "version 9");
    let mut c = good.clone();
    c[200] ^= 1;
    check(&c, "checksum");
    let mut size = good.clone();
    size[16..20].copy_from_slice(&1u32.to_le_bytes());
    check(&size, "table size");
    // A NaN with a valid checksum.
    let mut nan = good[..good.len() - 8].to_vec();
    nan[40..44].copy_from_slice(&f32::NAN.to_le_bytes());
    let h =
        nan.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3));
    nan.extend_from_slice(&h.to_le_bytes());
    check(&nan, "NaN");
    let missing =
        io::read_table(std::path::Path::new("/nonexistent/t.ltcb"), Lobe::Specular).expect_err("missing");
    assert!(missing.to_string().contains("/nonexistent/t.ltcb"));
    let not_exr = tmp("bad.exr");
    std::fs::write(&not_exr, [0x76, 0x2f, 0x31, 0x01, 0, 0]).expect("write");
    assert!(io::read_table(&not_exr, Lobe::Specular).expect_err("bad exr").to_string().contains("EXR"));
}

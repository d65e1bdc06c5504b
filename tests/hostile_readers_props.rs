//! Property tests of the topography readers (issue 28): arbitrary declared sizes and
//! increments, truncated and inflated members, under a memory limit of 4 MiB. Every case is
//! an error or a correct result (the declared grid, heights finite or NaN, the declared pixel
//! size), never a panic and never an allocation beyond the limit (a size that would need more
//! is an error before anything is allocated). 48 small cases per reader.

use proptest::prelude::*;
use roughcontact::topography::{gsf, matrix, x3p, xyz, Topography};
use std::io::Write;
use std::path::Path;

const LIMIT: f64 = 4.0 * 1024.0 * 1024.0;

fn config() -> ProptestConfig {
    ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() }
}

/// Counts that hit the edges: 0, 1, small, near 2^16, 2^32 (whose square wraps 64 bits), huge.
fn count() -> impl Strategy<Value = u64> {
    prop_oneof![
        0u64..6,
        Just(1u64 << 16),
        Just(1u64 << 32),
        Just((1u64 << 32) + 1),
        Just(u64::MAX),
        Just(u64::MAX / 8 + 1),
        any::<u64>(),
    ]
}

/// Increments and lengths at every edge, as text.
fn length() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("1e-6".to_string()),
        Just("0".to_string()),
        Just("-1e-6".to_string()),
        Just("1e308".to_string()),
        Just("1e-320".to_string()),
        Just("inf".to_string()),
        Just("NaN".to_string()),
        (-40.0f64..40.0).prop_map(|e| format!("{:e}", 10f64.powf(e))),
    ]
}

/// A correct result: the grid it says, heights finite (|z| <= 1e30) or NaN, pixels in range.
fn sound(t: &Topography) -> bool {
    t.z.len() == t.nx * t.ny
        && t.nx >= 2
        && t.ny >= 2
        && roughcontact::topography::pixel_in_range(t.dx)
        && roughcontact::topography::pixel_in_range(t.dy)
        && t.z.iter().all(|v| v.is_nan() || v.abs() <= 1e30)
}

fn x3p_bytes(sx: u64, sy: u64, inc: &str, kind: &str, data: &[u8], declared_md5: bool) -> Vec<u8> {
    let md5 = if declared_md5 { "<MD5ChecksumPointData>00</MD5ChecksumPointData>" } else { "" };
    let xml = format!(
        "<?xml version=\"1.0\"?><p:ISO5436_2 xmlns:p=\"x\"><Record1><Axes>\
         <CX><AxisType>I</AxisType><Increment>{inc}</Increment></CX>\
         <CY><AxisType>I</AxisType><Increment>{inc}</Increment></CY>\
         <CZ><AxisType>A</AxisType><DataType>{kind}</DataType></CZ></Axes></Record1>\
         <Record3><MatrixDimension><SizeX>{sx}</SizeX><SizeY>{sy}</SizeY><SizeZ>1</SizeZ></MatrixDimension>\
         <DataLink><PointDataLink>bindata/data.bin</PointDataLink>{md5}</DataLink></Record3></p:ISO5436_2>"
    );
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("main.xml", opts).unwrap();
    zip.write_all(xml.as_bytes()).unwrap();
    zip.start_file("bindata/data.bin", opts).unwrap();
    zip.write_all(data).unwrap();
    zip.finish().unwrap().into_inner()
}

fn in_file(name: &str, bytes: &[u8]) -> (tempfile::TempDir, std::path::PathBuf) {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join(name);
    std::fs::write(&p, bytes).unwrap();
    (d, p)
}

fn width(kind: &str) -> u64 {
    match kind {
        "I" => 2,
        "L" | "F" => 4,
        _ => 8,
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn x3p_declared_sizes_are_checked_against_the_member_and_the_limit(
        sx in count(), sy in count(), inc in length(), kind in prop::sample::select(vec!["I", "L", "F", "D"]),
        fill in any::<u8>(), delta in -9i64..9, zeros in 0usize..3_000_000,
    ) {
        roughcontact::budget::set_memory_limit(LIMIT);
        // Data: the declared byte count (when small) off by `delta`, or a long run of zeros
        // (an inflating member when the declared grid is small).
        let declared = sx.checked_mul(sy).and_then(|c| c.checked_mul(width(kind)));
        let len = match declared {
            Some(n) if n < 4096 => (n as i64 + delta).max(0) as usize,
            _ => zeros,
        };
        let data: Vec<u8> = (0..len).map(|k| if zeros > 0 && declared.is_none_or(|n| n >= 4096) { 0 } else { fill.wrapping_add(k as u8) }).collect();
        let (_d, p) = in_file("a.x3p", &x3p_bytes(sx, sy, &inc, kind, &data, false));
        match x3p::read_within(&p, LIMIT) {
            Ok(t) => {
                prop_assert!(sound(&t), "{t:?}");
                prop_assert_eq!((t.nx as u64, t.ny as u64), (sx, sy));
                prop_assert_eq!(Some(data.len() as u64), declared);
                prop_assert_eq!(t.dx, inc.parse::<f64>().unwrap());
            }
            Err(e) => prop_assert!(e.to_string().starts_with(&p.display().to_string()), "{e}"),
        }
    }

    #[test]
    fn gsf_declared_sizes_and_lengths_are_checked(
        nx in count(), ny in count(), xreal in length(), extra in -9i64..9, duplicate in any::<bool>(),
    ) {
        roughcontact::budget::set_memory_limit(LIMIT);
        let mut b = format!("Gwyddion Simple Field 1.0\nXRes = {nx}\nYRes = {ny}\nXReal = {xreal}\nYReal = 1e-6\n").into_bytes();
        if duplicate {
            b.extend_from_slice(format!("XRes = {}\n", nx.wrapping_add(1)).as_bytes());
        }
        b.extend(std::iter::repeat_n(0u8, 4 - b.len() % 4));
        let points = nx.checked_mul(ny).filter(|&c| c < 1024).map_or(16, |c| (c as i64 + extra).max(0) as usize);
        b.extend((0..points).flat_map(|k| ((k as f32) * 1e-7).to_le_bytes()));
        let (_d, p) = in_file("a.gsf", &b);
        match gsf::read(&p, None) {
            Ok(t) => {
                prop_assert!(sound(&t), "{t:?}");
                prop_assert!(!duplicate);
                prop_assert_eq!((t.nx as u64, t.ny as u64), (nx, ny));
                prop_assert_eq!(t.nx * t.ny, points);
            }
            Err(e) => prop_assert!(e.to_string().starts_with(&p.display().to_string()), "{e}"),
        }
    }

    #[test]
    fn matrix_headers_values_and_lengths_are_checked(
        nx in 1usize..6, ny in 1usize..6, w in length(), twice in prop::option::of(length()),
        special in prop::sample::select(vec!["1e-9", "NaN", "inf", "-inf", "1e308", "-", "x"]), at in 0usize..36,
    ) {
        roughcontact::budget::set_memory_limit(LIMIT);
        let mut text = format!("# Width: {w} m\n# Height: 1e-6 m\n");
        if let Some(t) = &twice {
            text.push_str(&format!("# Width: {t} m\n"));
        }
        for j in 0..ny {
            let row: Vec<String> = (0..nx)
                .map(|i| if j * nx + i == at { special.to_string() } else { format!("{:e}", (i as f64 - j as f64) * 1e-9) })
                .collect();
            text.push_str(&row.join(" "));
            text.push('\n');
        }
        let (_d, p) = in_file("a.txt", text.as_bytes());
        match matrix::read(&p, matrix::Given::default()) {
            Ok(t) => {
                prop_assert!(sound(&t), "{t:?}");
                prop_assert_eq!((t.nx, t.ny), (nx, ny));
                prop_assert!(twice.as_ref().is_none_or(|t| *t == w));
                let width: f64 = w.parse().unwrap();
                prop_assert!((t.dx - width / nx as f64).abs() <= 1e-15 * t.dx);
            }
            Err(e) => prop_assert!(e.to_string().starts_with(&p.display().to_string()), "{e}"),
        }
    }

    #[test]
    fn xyz_tables_are_checked(
        n in 0usize..5, spacing in length(), z in prop::sample::select(vec!["1e-9", "NaN", "inf", "1e308"]),
        drop in 0usize..30,
    ) {
        roughcontact::budget::set_memory_limit(LIMIT);
        let d: f64 = spacing.parse().unwrap_or(1.0);
        let mut text = String::from("x,y,z\n");
        for k in 0..n * n {
            if k == drop {
                continue;
            }
            let zz = if k == 0 { z.to_string() } else { format!("{:e}", k as f64 * 1e-9) };
            text.push_str(&format!("{:e},{:e},{zz}\n", (k / n.max(1)) as f64 * d, (k % n.max(1)) as f64 * d));
        }
        let (_d, p) = in_file("a.xyz", text.as_bytes());
        match xyz::read(&p, None) {
            Ok(t) => {
                prop_assert!(sound(&t), "{t:?}");
                prop_assert_eq!((t.nx, t.ny), (n, n));
            }
            Err(e) => prop_assert!(e.to_string().starts_with(&p.display().to_string()), "{e}"),
        }
    }
}

#[test]
fn a_file_larger_than_the_limit_is_refused_before_it_is_read() {
    let (_d, p) = in_file("big.txt", &vec![b'1'; 1 << 16]);
    let e = roughcontact::input::read_within(&p, "cannot read", 1024.0).unwrap_err().to_string();
    assert!(e.contains("more than the memory limit"), "{e}");
    let e = x3p::read_within(Path::new("/dev/zero"), LIMIT).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}

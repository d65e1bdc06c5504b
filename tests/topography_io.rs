//! Topography files: hand-built fixtures (fixtures/topography/make_fixtures.py, written from the
//! format specifications with Python's standard library) read to the exact heights and pixel
//! sizes; our writers' files read back identically; bad files give errors naming the file.

use roughcontact::topography::convention::{Convention, PeriodicRule};
use roughcontact::topography::format::{self, Format, ReadOptions};
use roughcontact::topography::{missing, resample, Topography};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/topography").join(name)
}

fn read(path: &Path) -> Topography {
    format::read(path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}")).topography
}

/// The fixtures hold z(i, j) = (i + 10 j + 1) · scale on 5 × 4 points.
fn expect_heights(t: &Topography, scale: f64, offset: f64, missing: &[(usize, usize)]) {
    assert_eq!((t.nx, t.ny), (5, 4));
    for i in 0..5 {
        for j in 0..4 {
            let v = t.at(i, j);
            if missing.contains(&(i, j)) {
                assert!(v.is_nan(), "({i}, {j}) must be missing");
            } else {
                let want = offset + scale * (i + 10 * j + 1) as f64;
                // Tolerance: 1e-15 relative, the round-off of two multiply-adds in f64.
                assert!((v - want).abs() <= 1e-15 * want.abs(), "({i}, {j}): {v} vs {want}");
            }
        }
    }
}

#[test]
fn commercial_style_x3p_integer_heights_offsets_uppercase_md5_odd_timestamps() {
    let t = read(&fixture("commercial.x3p"));
    expect_heights(&t, 1e-9, 2e-9, &[]);
    assert_eq!((t.dx, t.dy, t.x0), (2.5e-7, 4.0e-7, 5.0e-6));
}

#[test]
fn x3p_double_with_invalid_points() {
    let mut t = read(&fixture("double_nan.x3p"));
    expect_heights(&t, 1e-9, 0.0, &[(1, 2), (4, 0)]);
    assert_eq!(t.missing(), 2);
    // The neighbour rule: (1, 2) has neighbours (0,2)=21, (2,2)=23, (1,1)=12, (1,3)=32 → 22 nm.
    missing::fill(&mut t, missing::FillRule::Neighbours).unwrap();
    assert!((t.at(1, 2) - 22e-9).abs() < 1e-15 * 22e-9);
    // (4, 0): neighbours (3, 0) = 4 and (4, 1) = 15 → 9.5 nm.
    assert!((t.at(4, 0) - 9.5e-9).abs() < 1e-15 * 9.5e-9);
}

#[test]
fn gsf_matrix_and_xyz_fixtures_in_their_units() {
    for (name, fmt, unit) in [
        ("hand.gsf", Format::Gsf, None),
        ("gwyddion_matrix.txt", Format::Matrix, None),
        ("table.xyz", Format::Xyz, Some("um")),
    ] {
        // The x y z table has no units: it is in µm (`--unit um`).
        let opts = ReadOptions { unit: unit.map(String::from), ..Default::default() };
        let l = format::read(&fixture(name), &opts).unwrap();
        assert_eq!(l.format, fmt, "{name} detected");
        let t = l.topography;
        // GSF: float32 of small integers in nm (exact); matrix: nm; xyz: µm (z = k·1e-3 µm).
        expect_heights(&t, 1e-9, 0.0, &[]);
        assert!((t.dx - 0.25e-6).abs() < 1e-21 && (t.dy - 0.4e-6).abs() < 1e-21, "{name}: {} {}", t.dx, t.dy);
    }
}

fn sample(nx: usize, ny: usize) -> Topography {
    // Heights exactly representable in float32 (k · 2^-30 m), so that GSF round-trips exactly.
    let z = (0..nx * ny).map(|p| (((p * 7919) % 1013) as f64 - 500.0) * 2f64.powi(-30)).collect();
    let mut t = Topography::new(nx, ny, 1.3e-7, 3.1e-7, z).unwrap();
    t.z[5] = f64::NAN;
    t
}

#[test]
fn writers_round_trip_heights_and_spacing() {
    let dir = tempfile::tempdir().unwrap();
    let t = sample(13, 7);
    for fmt in [Format::X3p, Format::Gsf, Format::Matrix, Format::Xyz] {
        let path = dir.path().join(format!("s.{}", fmt.extension()));
        std::fs::write(&path, format::write(&t, fmt).unwrap()).unwrap();
        let l = format::read(&path, &ReadOptions::default()).unwrap();
        assert_eq!(l.format, fmt);
        let b = l.topography;
        assert_eq!((b.nx, b.ny), (13, 7), "{fmt:?}");
        // Spacing: exact for X3P (stored), to 1e-15 for formats that store the extent n·d.
        assert!((b.dx - t.dx).abs() <= 1e-15 * t.dx && (b.dy - t.dy).abs() <= 1e-15 * t.dy, "{fmt:?}");
        for (a, c) in t.z.iter().zip(&b.z) {
            assert!(a.to_bits() == c.to_bits() || (a.is_nan() && c.is_nan()), "{fmt:?}: {a} vs {c}");
        }
    }
}

#[test]
fn resampling_a_non_square_grid_to_square_cells_says_so() {
    let nx = 21;
    let ny = 9;
    // A plane z = 2x + 3y is reproduced exactly by bilinear interpolation.
    let (dx, dy) = (1e-7, 2.5e-7);
    let z = (0..nx * ny).map(|p| 2.0 * (p / ny) as f64 * dx + 3.0 * (p % ny) as f64 * dy).collect();
    let t = Topography::new(nx, ny, dx, dy, z).unwrap();
    let conv = Convention::decide(None, &t, PeriodicRule::Auto);
    let (map, note) = resample::to_height_map(&t, None, &conv).unwrap();
    assert!(note.contains("resampled") && note.contains("21 x 9"), "{note}");
    // Square side min(20 dx, 8 dy) = 2e-6, spacing dx: 21 points.
    assert_eq!(map.n, 21);
    assert!((map.length - 2e-6).abs() < 1e-20);
    let h = map.spacing();
    for i in 0..map.n {
        for j in 0..map.n {
            let want = 2.0 * i as f64 * h + 3.0 * j as f64 * h;
            assert!((map.at(i, j) - want).abs() < 1e-18, "plane reproduced to round-off");
        }
    }
}

fn err_of(path: &Path) -> String {
    format::read(path, &ReadOptions::default()).unwrap_err().to_string()
}

#[test]
fn bad_files_name_the_file_and_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let good = format::write(&sample(6, 5), Format::X3p).unwrap();
    let p = dir.path().join("truncated.x3p");
    std::fs::write(&p, &good[..good.len() / 2]).unwrap();
    let e = err_of(&p);
    assert!(e.contains("truncated.x3p") && e.contains("zip"), "{e}");

    // Wrong checksum: change one byte of the point data inside a stored (uncompressed) archive.
    let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let stored = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    let mut src = zip::ZipArchive::new(std::io::Cursor::new(&good[..])).unwrap();
    for name in ["main.xml", "bindata/data.bin"] {
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut src.by_name(name).unwrap(), &mut bytes).unwrap();
        if name == "bindata/data.bin" {
            bytes[3] ^= 0x40;
        }
        z.start_file(name, stored).unwrap();
        std::io::Write::write_all(&mut z, &bytes).unwrap();
    }
    let p = dir.path().join("checksum.x3p");
    std::fs::write(&p, z.finish().unwrap().into_inner()).unwrap();
    let e = err_of(&p);
    assert!(e.contains("checksum.x3p") && e.contains("MD5"), "{e}");

    // XML without the axes.
    let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    z.start_file("main.xml", stored).unwrap();
    std::io::Write::write_all(&mut z, b"<?xml version=\"1.0\"?><p:ISO5436_2 xmlns:p=\"x\"><Record1><FeatureType>SUR</FeatureType></Record1></p:ISO5436_2>").unwrap();
    let p = dir.path().join("noaxes.x3p");
    std::fs::write(&p, z.finish().unwrap().into_inner()).unwrap();
    let e = err_of(&p);
    assert!(e.contains("noaxes.x3p") && e.contains("CX"), "{e}");

    // GSF whose header promises more points than the data hold.
    let mut g = format::write(&sample(6, 5), Format::Gsf).unwrap();
    g.truncate(g.len() - 8);
    let p = dir.path().join("short.gsf");
    std::fs::write(&p, g).unwrap();
    let e = err_of(&p);
    assert!(e.contains("short.gsf") && e.contains("6 x 5") && e.contains("bytes"), "{e}");

    // A matrix with a ragged row, and one without a size.
    let p = dir.path().join("ragged.txt");
    std::fs::write(&p, "# Width: 1 um\n# Height: 1 um\n1 2 3\n4 5\n").unwrap();
    let e = err_of(&p);
    assert!(e.contains("ragged.txt:4") && e.contains("2 values"), "{e}");
    let p = dir.path().join("nosize.txt");
    std::fs::write(&p, "1 2 3\n4 5 6\n").unwrap();
    let e = err_of(&p);
    assert!(e.contains("nosize.txt") && e.contains("--pixel-size"), "{e}");
    let t = format::read(
        &p,
        &ReadOptions { pixel_size: Some((1e-6, 2e-6)), unit: Some("nm".into()), ..Default::default() },
    )
    .unwrap()
    .topography;
    assert_eq!((t.nx, t.ny, t.dx, t.dy), (3, 2, 1e-6, 2e-6));
    assert!((t.at(2, 1) - 6e-9).abs() < 1e-24);
}

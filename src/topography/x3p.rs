//! ISO 25178-72 X3P: a zip archive with `main.xml` (axes, matrix size, data link and MD5 of the
//! point data) and the binary point data (`bindata/data.bin`, little-endian, x fastest).
//!
//! Read: incremental x and y axes (`AxisType` I, `Increment`, `Offset`), an absolute z axis of
//! data type I (int16), L (int32), F (float32) or D (float64) with z = Offset + Increment · raw;
//! invalid points as NaN (float data) or by the optional validity bit stream
//! (`ValidPointsLink`, one bit per point, least significant first, 1 = valid). The MD5 of the
//! point data is verified when given (either case), and the MD5 of `main.xml` in the file named
//! by `Record4/ChecksumFile`. Write: float64 data, lower-case MD5s, deflate.

use super::Topography;
use crate::error::{number, Error, Result};
use md5::{Digest, Md5};
use std::collections::HashMap;
use std::io::{Cursor, Read, Write};
use std::path::Path;

/// `main.xml` flattened: element path below the root (local names joined by '/') → text.
type Xml = HashMap<String, String>;

fn parse_xml(text: &str) -> std::result::Result<Xml, String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut stack: Vec<String> = Vec::new();
    let mut map = Xml::new();
    loop {
        match reader.read_event() {
            Ok(Event::Start(e)) => stack.push(String::from_utf8_lossy(e.local_name().as_ref()).into_owned()),
            Ok(Event::End(_)) => {
                stack.pop();
            }
            Ok(Event::Text(t)) if stack.len() > 1 => {
                let s = std::str::from_utf8(t.as_ref()).map_err(|e| format!("main.xml is not UTF-8: {e}"))?;
                if !s.trim().is_empty() {
                    map.entry(stack[1..].join("/")).or_default().push_str(s.trim());
                }
            }
            Ok(Event::Eof) => break,
            Err(e) => {
                return Err(format!("main.xml is not well-formed XML (near byte {}): {e}", reader.buffer_position()))
            }
            _ => {}
        }
    }
    if !stack.is_empty() {
        return Err(format!("main.xml ends inside <{}>", stack.join("/")));
    }
    Ok(map)
}

fn md5_hex(bytes: &[u8]) -> String {
    Md5::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

struct Reader<'a> {
    path: &'a Path,
    xml: Xml,
}

impl Reader<'_> {
    fn bad(&self, message: String) -> Error {
        Error::bad_file(self.path, message)
    }
    fn text(&self, key: &str) -> Result<&str> {
        self.xml
            .get(key)
            .map(|s| s.as_str())
            .ok_or_else(|| self.bad(format!("main.xml has no <{key}> (the axes and matrix size are required)")))
    }
    fn number(&self, key: &str, default: Option<f64>) -> Result<f64> {
        match (self.xml.get(key), default) {
            (None, Some(d)) => Ok(d),
            _ => {
                let t = self.text(key)?;
                t.trim().parse().map_err(|_| self.bad(format!("main.xml <{key}> = '{t}' is not a number")))
            }
        }
    }
    fn size(&self, key: &str) -> Result<usize> {
        let t = self.text(key)?;
        t.trim().parse().map_err(|_| self.bad(format!("main.xml <{key}> = '{t}' is not a count")))
    }
    fn incremental(&self, axis: &str) -> Result<(f64, f64)> {
        let kind = self.text(&format!("Record1/Axes/{axis}/AxisType"))?;
        if kind.trim() != "I" {
            return Err(
                self.bad(format!("axis {axis} has AxisType '{kind}': only incremental (I) x/y axes are supported"))
            );
        }
        let inc = self.number(&format!("Record1/Axes/{axis}/Increment"), None)?;
        if !super::pixel_in_range(inc) {
            return Err(self.bad(format!("axis {axis} Increment = {}: {}", number(inc), super::PIXEL_RANGE)));
        }
        let offset = self.number(&format!("Record1/Axes/{axis}/Offset"), Some(0.0))?;
        if !(offset.abs() <= super::MAX_LENGTH) {
            return Err(self.bad(format!("axis {axis} Offset = {} must be finite, at most 1e30 m", number(offset))));
        }
        Ok((inc, offset))
    }
}

/// Read an X3P file within the process's memory limit ([`crate::budget::memory_limit`]).
pub fn read(path: &Path) -> Result<Topography> {
    read_within(path, crate::budget::memory_limit())
}

/// Open member `name` of `zip` (or its name with '\\' for '/') and read at most `max` bytes
/// of it: its declared size is compared with `max` before reading, and the inflated stream
/// is read through a limit of `max` + 1 bytes (a member that inflates beyond what it
/// declares, a zip bomb, is refused without being read whole). None when it is absent.
fn member(
    zip: &mut zip::ZipArchive<Cursor<&[u8]>>,
    path: &Path,
    name: &str,
    max: u64,
    why: &str,
) -> Result<Option<Vec<u8>>> {
    let bad = |m: String| Error::bad_file(path, m);
    let alt = name.replace('\\', "/");
    let Some(found) = zip.file_names().find(|n| *n == name || n.replace('\\', "/") == alt).map(String::from) else {
        return Ok(None);
    };
    let f = zip.by_name(&found).map_err(|e| bad(format!("cannot open {found} in the archive: {e}")))?;
    if f.size() > max {
        return Err(bad(format!("{found} declares {} bytes, {why} {max}", f.size())));
    }
    let mut out = Vec::with_capacity(f.size() as usize);
    f.take(max.saturating_add(1))
        .read_to_end(&mut out)
        .map_err(|e| bad(format!("cannot read {found} in the archive (truncated?): {e}")))?;
    if out.len() as u64 > max {
        return Err(bad(format!("{found} inflates to more than its declared size: {why} {max} bytes")));
    }
    Ok(Some(out))
}

/// Read an X3P file, holding at most `limit` bytes: every declared size is computed with
/// checked arithmetic and compared with the limit and with what the member holds before
/// anything is allocated.
pub fn read_within(path: &Path, limit: f64) -> Result<Topography> {
    let bytes = crate::input::read_within(path, "cannot read surface file", limit)?;
    let bad = |m: String| Error::bad_file(path, m);
    // What is left of the limit once the archive is held.
    let room = (limit - bytes.len() as f64).max(0.0).min(u64::MAX as f64 / 4.0) as u64;
    let mut zip = zip::ZipArchive::new(Cursor::new(&bytes[..]))
        .map_err(|e| bad(format!("not a readable X3P zip archive (truncated or corrupt?): {e}")))?;
    let main = member(&mut zip, path, "main.xml", room, "more than the memory limit (raise it with --max-memory) of")?
        .ok_or_else(|| bad("the archive has no main.xml".into()))?;
    let text = String::from_utf8(main.clone()).map_err(|e| bad(format!("main.xml is not UTF-8: {e}")))?;
    let r = Reader { path, xml: parse_xml(&text).map_err(bad)? };
    if r.xml.keys().any(|k| k.starts_with("Record3/ListDimension")) {
        return Err(bad("point lists (Record3/ListDimension) are not supported: only matrix data".into()));
    }
    let (dx, x0) = r.incremental("CX")?;
    let (dy, y0) = r.incremental("CY")?;
    let zt = r.text("Record1/Axes/CZ/DataType")?.trim().to_string();
    let z_inc = r.number("Record1/Axes/CZ/Increment", Some(1.0))?;
    let z_off = r.number("Record1/Axes/CZ/Offset", Some(0.0))?;
    if !(z_inc.is_finite() && z_inc != 0.0 && z_off.is_finite()) {
        return Err(bad(format!(
            "axis CZ Increment = {} and Offset = {}: both must be finite, the increment not 0",
            number(z_inc),
            number(z_off)
        )));
    }
    let (nx, ny) = (r.size("Record3/MatrixDimension/SizeX")?, r.size("Record3/MatrixDimension/SizeY")?);
    let nz = r.xml.get("Record3/MatrixDimension/SizeZ").map(|s| s.trim().parse::<usize>()).unwrap_or(Ok(1));
    if nz != Ok(1) {
        return Err(bad("SizeZ must be 1 (one layer of heights)".into()));
    }
    if nx < 2 || ny < 2 {
        return Err(bad(format!(
            "matrix of {nx} x {ny} points: a surface needs at least 2 x 2 (a profile is not one)"
        )));
    }
    let width = match zt.as_str() {
        "I" => 2,
        "L" | "F" => 4,
        "D" => 8,
        other => return Err(bad(format!("CZ DataType '{other}' is not one of I, L, F, D"))),
    };
    let count = nx.checked_mul(ny).ok_or_else(|| bad(format!("SizeX x SizeY = {nx} x {ny} points overflows")))?;
    let need = count
        .checked_mul(width)
        .ok_or_else(|| bad(format!("{nx} x {ny} points of type {zt}: the byte count overflows")))?;
    // The point data, the validity bits and the heights (f64) are held at once.
    let held = need as f64 + count as f64 / 8.0 + 16.0 * count as f64;
    if held > room as f64 {
        return Err(crate::input::too_large(
            path,
            &format!("main.xml's {nx} x {ny} points"),
            held + bytes.len() as f64,
            limit,
        ));
    }
    let link = r.text("Record3/DataLink/PointDataLink")?.to_string();
    let sizes = format!("main.xml's {nx} x {ny} points of type {zt} need");
    let data = member(&mut zip, path, &link, need as u64, &sizes)?
        .ok_or_else(|| bad(format!("main.xml links '{link}', which is not in the archive")))?;
    if data.len() != need {
        return Err(bad(format!("{link} has {} bytes, {sizes} {need}", data.len())));
    }
    if let Some(sum) = r.xml.get("Record3/DataLink/MD5ChecksumPointData") {
        let got = md5_hex(&data);
        if !sum.trim().eq_ignore_ascii_case(&got) {
            return Err(bad(format!(
                "MD5 checksum of {link} is {got}, main.xml says {}: the data are corrupt",
                sum.trim()
            )));
        }
    }
    if let Some(name) = r.xml.get("Record4/ChecksumFile") {
        if let Some(sum) = member(&mut zip, path, name.trim(), 4096, "a checksum file holds at most")? {
            let listed = String::from_utf8_lossy(&sum).split_whitespace().next().unwrap_or("").to_string();
            let got = md5_hex(&main);
            if !listed.eq_ignore_ascii_case(&got) {
                return Err(bad(format!("MD5 checksum of main.xml is {got}, {} says {listed}", name.trim())));
            }
        }
    }
    let raw = |p: usize| -> f64 {
        let b = &data[p * width..(p + 1) * width];
        match b {
            [a, b] => i16::from_le_bytes([*a, *b]) as f64,
            [a, b, c, d] if zt == "L" => i32::from_le_bytes([*a, *b, *c, *d]) as f64,
            [a, b, c, d] => f32::from_le_bytes([*a, *b, *c, *d]) as f64,
            [a, b, c, d, e, f, g, h] => f64::from_le_bytes([*a, *b, *c, *d, *e, *f, *g, *h]),
            _ => f64::NAN,
        }
    };
    let bits = count.div_ceil(8);
    let valid = match r.xml.get("Record3/DataLink/ValidPointsLink") {
        Some(v) => Some(
            member(&mut zip, path, v.trim(), bits as u64, &format!("{count} points need a validity file of"))?
                .ok_or_else(|| bad(format!("validity file '{v}' is not in the archive")))?,
        ),
        None => None,
    };
    if let Some(v) = &valid {
        if v.len() < bits {
            return Err(bad(format!("validity file has {} bytes, {count} points need {bits}", v.len())));
        }
    }
    let mut z = vec![0.0; count];
    for ix in 0..nx {
        for iy in 0..ny {
            let p = ix + iy * nx;
            let ok = valid.as_ref().is_none_or(|v| v[p / 8] >> (p % 8) & 1 == 1);
            z[ix * ny + iy] = if ok { z_off + z_inc * raw(p) } else { f64::NAN };
        }
    }
    let mut t = Topography::new(nx, ny, dx, dy, z).map_err(|e| bad(e.to_string()))?;
    t.x0 = x0;
    t.y0 = y0;
    Ok(t)
}

/// The main.xml of [`write`].
fn main_xml(t: &Topography, data_md5: &str, comment: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<p:ISO5436_2 xmlns:p="http://www.opengps.eu/2008/ISO5436_2" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.opengps.eu/2008/ISO5436_2 http://www.opengps.eu/2008/ISO5436_2/ISO5436_2.xsd">
  <Record1>
    <Revision>ISO5436 - 2000</Revision>
    <FeatureType>SUR</FeatureType>
    <Axes>
      <CX><AxisType>I</AxisType><DataType>D</DataType><Increment>{dx:e}</Increment><Offset>{x0:e}</Offset></CX>
      <CY><AxisType>I</AxisType><DataType>D</DataType><Increment>{dy:e}</Increment><Offset>{y0:e}</Offset></CY>
      <CZ><AxisType>A</AxisType><DataType>D</DataType><Increment>1</Increment><Offset>0</Offset></CZ>
    </Axes>
  </Record1>
  <Record2>
    <Date>1970-01-01T00:00:00.0+00:00</Date>
    <Instrument><Manufacturer>roughcontact</Manufacturer><Model>roughcontact</Model><Serial>none</Serial><Version>{ver}</Version></Instrument>
    <CalibrationDate>1970-01-01T00:00:00.0+00:00</CalibrationDate>
    <ProbingSystem><Type>Software</Type><Identification>roughcontact</Identification></ProbingSystem>
    <Comment>{comment}</Comment>
  </Record2>
  <Record3>
    <MatrixDimension><SizeX>{nx}</SizeX><SizeY>{ny}</SizeY><SizeZ>1</SizeZ></MatrixDimension>
    <DataLink><PointDataLink>bindata/data.bin</PointDataLink><MD5ChecksumPointData>{data_md5}</MD5ChecksumPointData></DataLink>
  </Record3>
  <Record4><ChecksumFile>md5checksum.hex</ChecksumFile></Record4>
</p:ISO5436_2>
"#,
        dx = t.dx,
        dy = t.dy,
        x0 = t.x0,
        y0 = t.y0,
        nx = t.nx,
        ny = t.ny,
        ver = env!("CARGO_PKG_VERSION"),
    )
}

/// The bytes of an X3P file holding `t` (float64 heights; NaN marks missing points).
pub fn write(t: &Topography) -> Result<Vec<u8>> {
    write_with_comment(t, "written by roughcontact")
}

/// As [`write()`], with `comment` (plain text, no markup) in Record2's `<Comment>`.
pub fn write_with_comment(t: &Topography, comment: &str) -> Result<Vec<u8>> {
    let mut data = Vec::with_capacity(t.z.len() * 8);
    for iy in 0..t.ny {
        for ix in 0..t.nx {
            data.extend_from_slice(&t.at(ix, iy).to_le_bytes());
        }
    }
    let xml = main_xml(t, &md5_hex(&data), comment);
    let err = |e: zip::result::ZipError| Error::Other(format!("cannot build X3P archive: {e}"));
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let io = |e: std::io::Error| Error::Other(format!("cannot build X3P archive: {e}"));
    zip.start_file("main.xml", opts).map_err(err)?;
    zip.write_all(xml.as_bytes()).map_err(io)?;
    zip.start_file("bindata/data.bin", opts).map_err(err)?;
    zip.write_all(&data).map_err(io)?;
    zip.start_file("md5checksum.hex", opts).map_err(err)?;
    zip.write_all(format!("{} *main.xml\n", md5_hex(xml.as_bytes())).as_bytes()).map_err(io)?;
    Ok(zip.finish().map_err(err)?.into_inner())
}

//! ParaView output: VTK XML ImageData (`.vti`) with the heights as point data `height` (m),
//! stored as raw little-endian float64 in an appended block (binary, no base64), x fastest.
//! Origin (x0, y0, 0), spacing (dx, dy, 1); "Warp By Scalar" in ParaView shows the relief.

use super::Topography;

/// The bytes of a `.vti` file of `t`.
pub fn write(t: &Topography) -> Vec<u8> {
    let (nx, ny) = (t.nx, t.ny);
    let header = format!(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <ImageData WholeExtent=\"0 {ex} 0 {ey} 0 0\" Origin=\"{x0:e} {y0:e} 0\" Spacing=\"{dx:e} {dy:e} 1\">\n    <Piece Extent=\"0 {ex} 0 {ey} 0 0\">\n      <PointData Scalars=\"height\">\n        <DataArray type=\"Float64\" Name=\"height\" format=\"appended\" offset=\"0\"/>\n      </PointData>\n    </Piece>\n  </ImageData>\n  <AppendedData encoding=\"raw\">\n_",
        ex = nx - 1,
        ey = ny - 1,
        x0 = t.x0,
        y0 = t.y0,
        dx = t.dx,
        dy = t.dy
    );
    let mut out = Vec::with_capacity(header.len() + 8 * nx * ny + 40);
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(&((8 * nx * ny) as u64).to_le_bytes());
    for j in 0..ny {
        for i in 0..nx {
            out.extend_from_slice(&t.at(i, j).to_le_bytes());
        }
    }
    out.extend_from_slice(b"\n  </AppendedData>\n</VTKFile>\n");
    out
}

//! Length units as instruments write them (`m`, `mm`, `µm`/`um`, `nm`, `Å`, ...), converted to
//! metres: everything inside the library is SI.

/// Metres per `unit`, or None for a unit that is not a length.
pub fn length_factor(unit: &str) -> Option<f64> {
    let u = unit.trim();
    let f = match u {
        "m" => 1.0,
        "cm" => 1e-2,
        "mm" => 1e-3,
        "µm" | "μm" | "um" | "micron" | "microns" => 1e-6,
        "nm" => 1e-9,
        "Å" | "A" | "angstrom" | "Angstrom" => 1e-10,
        "pm" => 1e-12,
        _ => return None,
    };
    Some(f)
}

/// The units accepted by [`length_factor`], for error messages.
pub const KNOWN: &str = "m, cm, mm, µm (um), nm, Å (A), pm";

/// A quantity "10.00 µm" (number, optional space, unit) in metres. A number without a unit
/// is returned as it is with `None` as its unit factor.
pub fn quantity(text: &str) -> Option<(f64, Option<f64>)> {
    let t = text.trim();
    let end = t
        .char_indices()
        .find(|&(k, c)| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+' || ((c == 'e' || c == 'E') && k > 0)))
        .map(|(k, _)| k)
        .unwrap_or(t.len());
    // "1e" followed by a unit letter: back off the exponent marker if what follows is not a number.
    let (mut num, mut rest) = t.split_at(end);
    if num.parse::<f64>().is_err() && (num.ends_with('e') || num.ends_with('E')) {
        let k = num.len() - 1;
        (num, rest) = t.split_at(k);
    }
    let v: f64 = num.trim().parse().ok()?;
    let rest = rest.trim();
    if rest.is_empty() {
        Some((v, None))
    } else {
        length_factor(rest).map(|f| (v * f, Some(f)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantities_with_units() {
        assert_eq!(quantity("10.00 µm"), Some((10.00 * 1e-6, Some(1e-6))));
        assert_eq!(quantity("2.5e-3 mm"), Some((2.5e-6, Some(1e-3))));
        assert_eq!(quantity("3"), Some((3.0, None)));
        assert_eq!(quantity("4 parsec"), None);
    }
}

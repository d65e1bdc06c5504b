//! Hertz contact of a rigid flat with an elastic paraboloid z = -r²/(2R) (Johnson, Contact
//! Mechanics, 1985, §4.2): P = (4/3) E* R^(1/2) δ^(3/2), a = (R δ)^(1/2), p_0 = 2 E* a / (π R),
//! p(r) = p_0 (1 - r²/a²)^(1/2).

/// Total force P (N) at approach δ (m).
pub fn force(e_star: f64, radius: f64, delta: f64) -> f64 {
    4.0 / 3.0 * e_star * radius.sqrt() * delta.powf(1.5)
}

/// Contact radius a (m).
pub fn contact_radius(radius: f64, delta: f64) -> f64 {
    (radius * delta).sqrt()
}

/// Peak pressure p_0 (Pa).
pub fn peak_pressure(e_star: f64, radius: f64, delta: f64) -> f64 {
    2.0 * e_star * contact_radius(radius, delta) / (std::f64::consts::PI * radius)
}

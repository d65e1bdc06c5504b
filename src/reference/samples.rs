//! Reference numbers of the dynamics, shared by the unit tests, the integration tests
//! (`tests/dynamics_*.rs`) and the benchmarks (`bench::dynamics`), so every check and every
//! timing runs on the same numbers. Pure numbers: sample problems that need the dynamics
//! types live beside them (`dynamics::samples`).

/// Thesis Table 3.1: (n, u_max to 4 digits) for its seven surfaces.
pub const THESIS_TABLE_3_1: [(f64, f64); 7] = [
    (1.74723, 0.7832), // G = 1.36e-11 m, D = 2.3
    (1.5372, 0.8325),  // D = 2.4
    (1.2719, 0.9063),  // D = 2.5
    (1.1421, 0.9484),  // D = 2.6
    (2.1092, 0.7123),  // G = 1.36e-10 m, D = 2.4
    (1.2934, 0.8998),  // G = 1.36e-12 m
    (1.1638, 0.9410),  // G = 1.36e-13 m
];

/// Exponents spanning hardening and softening used across the free-vibration checks:
/// n from thesis Tables 2.1 and 2.2 (0.6914 is its Y = 560.8 MPa fit, below 1).
pub const EXPONENTS: [f64; 4] = [0.6914, 1.1057, 1.5372, 2.1092];

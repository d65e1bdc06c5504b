//! Built-in FE contact solver, elastic-plastic (von Mises, bilinear isotropic hardening).

use roughcontact::fe::samples::uniaxial_block;
use roughcontact::fe::solver::{case_mesh, solve_detailed};
use roughcontact::fe::{solve_on_mesh, ContactCase, Material, MeshSpec, Space};
use roughcontact::surface::{HeightMap, SurfaceKind, WmParams};

/// Axial stress of J2 bilinear hardening in uniaxial strain ε (compression positive):
/// σ = K ε + (2/3) q, q = 2 G ε up to q = Y, then dq/dε = 2 G H / (H + 3 G)
/// (from dq = 2G (dε - 3/2 dε̄_p), dq = H dε̄_p; no plastic volume change).
fn uniaxial_strain_stress(e: f64, nu: f64, y: f64, et: f64, strain: f64) -> f64 {
    let (g, k) = (e / (2.0 * (1.0 + nu)), e / (3.0 * (1.0 - 2.0 * nu)));
    let h = e * et / (e - et);
    let ey = y / (2.0 * g);
    let q = if strain <= ey { 2.0 * g * strain } else { y + 2.0 * g * h / (h + 3.0 * g) * (strain - ey) };
    k * strain + 2.0 / 3.0 * q
}

/// A homogeneous uniaxial-strain test (flat block, rollers) follows the bilinear law exactly
/// through yield, for E_t = 10 GPa and for perfect plasticity E_t = 0, in 2D and 3D.
#[test]
fn uniaxial_strain_follows_bilinear_law() {
    let (e, nu, y) = (200e9, 0.3, 250e6);
    for et in [10e9, 0.0] {
        for space in [Space::TwoD, Space::ThreeD] {
            let material = Material::Bilinear { young: e, poisson: nu, yield_strength: y, tangent_modulus: et };
            // δ_max = 5e-9 m on L = 1 µm: ε = 5e-3, well past ε_y = Y/(2G) ≈ 1.6e-3.
            let (mesh, case) = uniaxial_block(space, 2, 2, material, 5e-9, 5).unwrap();
            let (curve, info) = solve_detailed(&mesh, &case, &mut |_| {}).unwrap();
            let l = case.surface.length;
            for p in &curve.points {
                let exact = uniaxial_strain_stress(e, nu, y, et, p.delta / l) * l * l;
                assert!(
                    (p.force / exact - 1.0).abs() < 1e-8,
                    "E_t = {et}, {space:?}: δ = {:e}: P = {} vs {}",
                    p.delta,
                    p.force,
                    exact
                );
            }
            assert_eq!(info[0].plastic_points, 0, "step 1 (ε = 1e-3) is elastic");
            assert!(info[4].plastic_points > 0, "step 5 (ε = 5e-3) is plastic");
        }
    }
}

/// As Y → ∞ the elastic-plastic curve becomes the elastic one (docs/theory.md, the static contact problem: the thesis's Y
/// trend must end in its elastic limit): Y = 1e6 GPa gives the elastic curve to 1e-7, and
/// the curve approaches it monotonically as Y grows.
#[test]
fn elastic_limit_as_yield_grows() {
    let kind =
        SurfaceKind::Wm(WmParams { ridges: 1, seed: 2, ..WmParams::default() /* thesis D, G, L, L_s, γ */ });
    let surface = HeightMap::generate(&kind, 20).unwrap();
    let base = ContactCase {
        surface,
        space: Space::TwoD,
        mesh: MeshSpec { layers: 8, grading: 6.0, refinement: 2, ..MeshSpec::default() },
        material: Material::Elastic { young: 200e9, poisson: 0.3 },
        delta_max: 5e-9,
        steps: 5,
    };
    let mesh = case_mesh(&base).unwrap();
    let elastic = solve_on_mesh(&mesh, &base, &mut |_| {}).unwrap();
    let mut last_gap = f64::INFINITY;
    for y in [250e6, 2.5e9, 1e15] {
        let case = ContactCase {
            material: Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: y, tangent_modulus: 10e9 },
            ..base.clone()
        };
        let plastic = solve_on_mesh(&mesh, &case, &mut |_| {}).unwrap();
        let p_el = elastic.points.last().unwrap().force;
        let p_pl = plastic.points.last().unwrap().force;
        let gap = (p_el - p_pl) / p_el;
        assert!(gap >= -1e-9, "Y = {y:e}: plastic force {p_pl} above elastic {p_el}");
        assert!(gap <= last_gap + 1e-12, "Y = {y:e}: gap {gap} did not shrink from {last_gap}");
        last_gap = gap;
    }
    assert!(last_gap < 1e-7, "Y = 1e15 Pa: relative gap {last_gap}");
}

/// Plastic Hertz: yield starts below the surface when the Hertz peak pressure
/// p0 = (2 E'/π) (δ/R)^(1/2) reaches 1.60 Y (ν = 0.3; Johnson 1985, §6.2). Y is chosen so
/// that this happens at 0.36 δ_max; the first load step with a yielding Gauss point must
/// bracket p0 = 1.6 Y within the mesh's resolution (10 %).
#[test]
fn plastic_hertz_first_yield_near_1_6_y() {
    use roughcontact::fe::samples::HertzSample;
    let s = HertzSample { steps: 10, ..HertzSample::default() };
    let e_star = s.young / (1.0 - s.poisson * s.poisson);
    let p0 = |delta: f64| 2.0 * e_star / std::f64::consts::PI * (delta / s.radius).sqrt();
    let y = 0.6 * p0(s.delta_max()) / 1.6;
    let case = s
        .case(Material::Bilinear { young: s.young, poisson: s.poisson, yield_strength: y, tangent_modulus: 10e9 })
        .unwrap();
    let mesh = s.mesh(6).unwrap();
    let (_, info) = solve_detailed(&mesh, &case, &mut |_| {}).unwrap();
    let first = info.iter().position(|i| i.plastic_points > 0).expect("the block yields");
    assert!(first > 0, "yield at the first step");
    let (before, at) = (p0(info[first - 1].delta) / y, p0(info[first].delta) / y);
    eprintln!("first yield between p0/Y = {before:.3} and {at:.3} (theory 1.60)");
    assert!(before < 1.6 * 1.1 && at > 1.6 * 0.9, "first yield between p0/Y = {before} and {at}, theory 1.60");
}

/// Reusing the last factorisation as a CG preconditioner changes the work, not the answer: on a
/// rough 3D surface (WM, 12 × 12 grid, 10 steps, Y = 250 MPa) the forces agree with Newton that
/// refactorises every iteration to 1e-6 (both converge the residual to 1e-8), with fewer
/// factorisations.
#[test]
fn factor_reuse_gives_the_same_curve() {
    use roughcontact::fe::solver::{solve_with, Options};
    let surface =
        HeightMap::generate(&SurfaceKind::Wm(WmParams { ridges: 10, seed: 1, ..WmParams::default() }), 12).unwrap();
    let material = Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 10e9 };
    let case =
        ContactCase { surface, space: Space::ThreeD, mesh: MeshSpec::default(), material, delta_max: 1e-8, steps: 10 };
    let mesh = case_mesh(&case).unwrap();
    let run =
        |reuse_factor| solve_with(&mesh, &case, &Options { reuse_factor, ..Options::default() }, &mut |_| {}).unwrap();
    let (reused, reused_info) = run(true);
    let (direct, direct_info) = run(false);
    for (a, b) in reused.points.iter().zip(&direct.points) {
        assert!((a.force / b.force - 1.0).abs() < 1e-6, "δ = {:e}: {} vs {}", a.delta, a.force, b.force);
    }
    let factorizations =
        |info: &[roughcontact::fe::solver::StepInfo]| info.iter().map(|i| i.factorizations).sum::<usize>();
    assert!(reused_info.last().unwrap().plastic_points > 0);
    assert!(
        factorizations(&reused_info) < factorizations(&direct_info),
        "{} vs {}",
        factorizations(&reused_info),
        factorizations(&direct_info)
    );
    assert!(reused_info.iter().map(|i| i.cg_iterations).sum::<usize>() > 0);
}

/// Hard cases with perfect plasticity (E_t = 0) in plane strain: pressing a rough profile
/// to three times its peak-to-valley (the whole top in contact), and a flat top with one
/// spike 20 nm high (a spike that flattens plastically). Both converge (with step cutting where
/// needed), the force rises with δ and stays below the elastic force at the same δ.
#[test]
fn perfect_plasticity_full_contact_and_single_spike() {
    let perfect = Material::Bilinear { young: 200e9, poisson: 0.3, yield_strength: 250e6, tangent_modulus: 0.0 };
    let elastic = Material::Elastic { young: 200e9, poisson: 0.3 };
    let rough =
        HeightMap::generate(&SurfaceKind::Wm(WmParams { ridges: 1, seed: 3, ..WmParams::default() }), 12).unwrap();
    let st = rough.stats();
    let mut spike = HeightMap::generate(&SurfaceKind::Flat { length: 1e-6 }, 17).unwrap();
    for j in 0..spike.n {
        spike.z[j * spike.n + 8] = 2e-8;
    }
    for (surface, delta_max, full_contact) in [(rough, 3.0 * (st.z_max - st.z_min), true), (spike, 1e-8, false)] {
        let case = ContactCase {
            surface,
            space: Space::TwoD,
            mesh: MeshSpec { layers: 6, grading: 6.0, ..MeshSpec::default() },
            material: perfect,
            delta_max,
            steps: 6,
        };
        let mesh = case_mesh(&case).unwrap();
        let plastic = solve_on_mesh(&mesh, &case, &mut |_| {}).unwrap();
        let reference = solve_on_mesh(&mesh, &ContactCase { material: elastic, ..case.clone() }, &mut |_| {}).unwrap();
        for (k, (p, e)) in plastic.points.iter().zip(&reference.points).enumerate() {
            assert!(
                p.force.is_finite() && p.force > 0.0 && p.force <= e.force * (1.0 + 1e-9),
                "step {k}: P {} vs elastic {}",
                p.force,
                e.force
            );
            if k > 0 {
                assert!(p.force > plastic.points[k - 1].force, "step {k}: force must rise");
            }
        }
        let last = plastic.points.last().unwrap();
        if full_contact {
            // Elastic: every node. Perfect plasticity flows material away under the pressed
            // peaks, and the deepest valley may stay open: at least 90 % of the nodes.
            assert_eq!(reference.points.last().unwrap().contact_nodes, Some(mesh.node_set("top").len()));
            assert!(
                last.contact_nodes.unwrap() as f64 >= 0.9 * mesh.node_set("top").len() as f64,
                "{:?} of {}",
                last.contact_nodes,
                mesh.node_set("top").len()
            );
        } else {
            assert!(
                last.force < 0.9 * reference.points.last().unwrap().force,
                "the spike yields: {} vs {}",
                last.force,
                reference.points.last().unwrap().force
            );
        }
    }
}

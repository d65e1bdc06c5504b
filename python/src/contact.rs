//! Contact: the half-space BEM with every step's fields, and the `static` command's solvers
//! (built-in FE, CalculiX, FreeFEM, FEniCSx, Tamaas, BEM) returning the force curve.

use crate::args::{no_extra, Surface};
use crate::errors::bad;
use crate::run::solve;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use roughcontact::bem::{BemOptions, BemSolver, Boundary, Schedule};
use roughcontact::fe::{ContactCase, ContactSolver, Material, MeshSpec, Mesher, Space};
use roughcontact::solvers::static_options::{MaterialKind, StaticOptions};
use roughcontact::surface::HeightMap;

/// The model space: "auto" (2D when the surface varies in x only, as the CLI), "2d", "3d".
fn space(name: &str, map: &HeightMap) -> PyResult<Space> {
    match name {
        "auto" if map.is_extruded_in_y() => Ok(Space::TwoD),
        "auto" | "3d" => Ok(Space::ThreeD),
        "2d" if !map.is_extruded_in_y() => Err(bad(
            "space",
            "2d",
            &format!(
                "the surface varies in y (by {:.1e} of its height range), and plane strain would model only its section y = 0",
                map.y_variation()
            ),
        )),
        "2d" => Ok(Space::TwoD),
        s => Err(bad("space", s, "the space is auto, 2d or 3d")),
    }
}

/// The material of the library's case options (their defaults: [`StaticOptions`]).
fn material(name: &str, young: f64, poisson: f64, yield_strength: f64, tangent_modulus: f64) -> PyResult<Material> {
    let material = match name {
        "elastic" => MaterialKind::Elastic,
        "bilinear" => MaterialKind::Bilinear,
        m => return Err(bad("material", m, "the material is elastic or bilinear")),
    };
    Ok(StaticOptions { material, young, poisson, yield_strength, tangent_modulus, ..StaticOptions::default() }
        .material())
}

fn boundary(name: &str) -> PyResult<Boundary> {
    match name {
        "periodic" => Ok(Boundary::Periodic),
        "free" => Ok(Boundary::Free),
        b => Err(bad("boundary", b, "the boundary is periodic or free")),
    }
}

/// A numpy vector owning `v`.
fn vec1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyAny> {
    PyArray1::from_vec(py, v).into_any()
}

/// The FFT boundary-element solve of `heights` with every step's fields kept (module doc of
/// `roughcontact.bem`). Returns a dict of numpy arrays and numbers.
#[pyfunction]
#[pyo3(signature = (heights, dx, dy, closed, periodic, *, young=StaticOptions::default().young,
    poisson=StaticOptions::default().poisson, loads=None, approaches=None, delta_max=None,
    steps=StaticOptions::default().steps, boundary="periodic", hardness=None, tolerance=None, max_iterations=None,
    material="elastic", yield_strength=StaticOptions::default().yield_strength, space="auto", fields=None,
    progress=None, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn bem<'py>(
    py: Python<'py>,
    heights: PyReadonlyArray2<'py, f64>,
    dx: f64,
    dy: f64,
    closed: bool,
    periodic: bool,
    young: f64,
    poisson: f64,
    loads: Option<Vec<f64>>,
    approaches: Option<Vec<f64>>,
    delta_max: Option<f64>,
    steps: usize,
    boundary: &str,
    hardness: Option<f64>,
    tolerance: Option<f64>,
    max_iterations: Option<usize>,
    material: &str,
    yield_strength: f64,
    space: &str,
    fields: Option<Vec<String>>,
    progress: Option<Py<PyAny>>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    no_extra("bem", kwargs)?;
    let fields = fields.unwrap_or_else(|| vec!["pressure".into(), "gap".into()]);
    for f in &fields {
        if !["pressure", "gap", "displacement"].contains(&f.as_str()) {
            return Err(bad("fields", f, "the fields are pressure, gap, displacement"));
        }
    }
    let keep = |name: &str| fields.iter().any(|f| f == name);
    let (keep_p, keep_g, keep_u) = (keep("pressure"), keep("gap"), keep("displacement"));
    let defaults = BemOptions::default();
    let options = BemOptions {
        boundary: self::boundary(boundary)?,
        tolerance: tolerance.unwrap_or(defaults.tolerance),
        max_iterations: max_iterations.unwrap_or(defaults.max_iterations),
        hardness,
        ..defaults
    };
    let given = [loads.is_some(), approaches.is_some(), delta_max.is_some()].iter().filter(|g| **g).count();
    if given != 1 {
        return Err(bad(
            "loads",
            "None",
            "give exactly one schedule: loads=[W, ...] (N), approaches=[δ, ...] (m), or delta_max= (m) with steps=",
        ));
    }
    let map = Surface::new(heights, dx, dy, closed, periodic)?.into_height_map()?;
    let space = self::space(space, &map)?;
    let material = self::material(material, young, poisson, yield_strength, 0.0)?;
    let (dmax, nsteps) = match (&approaches, &loads, delta_max) {
        (Some(a), _, _) => (a.iter().cloned().fold(0.0, f64::max), a.len()),
        (_, Some(w), _) => (0.0, w.len()),
        (_, _, Some(d)) => (d, steps),
        _ => unreachable!("one schedule is given"),
    };
    let case = ContactCase { surface: map, space, mesh: MeshSpec::default(), material, delta_max: dmax, steps: nsteps };
    type Out = (roughcontact::bem::BemResult, Vec<f64>, Vec<f64>, Vec<f64>);
    let out: Out = solve(py, progress, move |report| {
        let solver = BemSolver::new(options);
        let schedule = match (&approaches, &loads) {
            (Some(a), _) => Schedule::Approaches(a),
            (_, Some(w)) => Schedule::Loads(w),
            _ => Schedule::Case,
        };
        let (mut p, mut g, mut u) = (Vec::new(), Vec::new(), Vec::new());
        let mut done = 0;
        let r = solver.solve_with(&case, schedule, &mut |_, state| {
            if keep_p {
                p.extend_from_slice(&state.p);
            }
            if keep_g {
                g.extend_from_slice(&state.g);
            }
            if keep_u {
                u.extend_from_slice(&state.u);
            }
            done += 1;
            report(done, nsteps);
            Ok(())
        })?;
        Ok((r, p, g, u))
    })?;
    let (r, p, g, u) = out;
    let d = PyDict::new(py);
    let k = r.steps.len();
    d.set_item("approach", vec1(py, r.curve.points.iter().map(|p| p.delta).collect()))?;
    d.set_item("force", vec1(py, r.curve.points.iter().map(|p| p.force).collect()))?;
    d.set_item("contact_area", vec1(py, r.curve.points.iter().map(|p| p.contact_area.unwrap_or(0.0)).collect()))?;
    d.set_item("contact_fraction", vec1(py, r.steps.iter().map(|s| s.contact_fraction).collect()))?;
    d.set_item("iterations", PyArray1::from_vec(py, r.steps.iter().map(|s| s.iterations as i64).collect()))?;
    d.set_item("contact_points", PyArray1::from_vec(py, r.steps.iter().map(|s| s.contact_points as i64).collect()))?;
    d.set_item("plastic_points", PyArray1::from_vec(py, r.steps.iter().map(|s| s.plastic_points as i64).collect()))?;
    d.set_item("residual", vec1(py, r.steps.iter().map(|s| s.residual).collect()))?;
    let (rows, cols) = (r.rows, r.cols);
    for (name, v, kept) in [("pressure", p, keep_p), ("gap", g, keep_g), ("displacement", u, keep_u)] {
        if kept {
            d.set_item(name, PyArray1::from_vec(py, v).reshape([k, rows, cols])?)?;
        } else {
            d.set_item(name, py.None())?;
        }
    }
    d.set_item("rows", rows)?;
    d.set_item("cols", cols)?;
    d.set_item("hardness", if r.hardness.is_finite() { Some(r.hardness) } else { None })?;
    d.set_item("e_star", r.curve.e_star)?;
    d.set_item("length", r.curve.length)?;
    d.set_item("nominal_area", r.curve.nominal_area)?;
    d.set_item("dofs", r.curve.dofs)?;
    d.set_item("seconds", r.curve.seconds)?;
    d.set_item("solver", r.curve.solver.clone())?;
    Ok(d)
}

/// The `static` command's force curve of one solver. Returns a dict of numpy arrays.
#[pyfunction]
#[pyo3(signature = (heights, dx, dy, closed, periodic, *, solver="builtin", young=StaticOptions::default().young,
    poisson=StaticOptions::default().poisson, delta_max, steps=StaticOptions::default().steps, material="elastic",
    yield_strength=StaticOptions::default().yield_strength, tangent_modulus=StaticOptions::default().tangent_modulus,
    space="auto", refine=StaticOptions::default().refine, grading=StaticOptions::default().grading,
    layers=StaticOptions::default().layers, mesher="builtin", timeout=StaticOptions::default().timeout, python=None, work_dir=None, boundary="periodic", tolerance=None, hardness=None,
    progress=None, **kwargs))]
#[allow(clippy::too_many_arguments)]
pub fn static_curve<'py>(
    py: Python<'py>,
    heights: PyReadonlyArray2<'py, f64>,
    dx: f64,
    dy: f64,
    closed: bool,
    periodic: bool,
    solver: &str,
    young: f64,
    poisson: f64,
    delta_max: f64,
    steps: usize,
    material: &str,
    yield_strength: f64,
    tangent_modulus: f64,
    space: &str,
    refine: usize,
    grading: f64,
    layers: usize,
    mesher: &str,
    timeout: f64,
    python: Option<std::path::PathBuf>,
    work_dir: Option<std::path::PathBuf>,
    boundary: &str,
    tolerance: Option<f64>,
    hardness: Option<f64>,
    progress: Option<Py<PyAny>>,
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    no_extra("static", kwargs)?;
    let solvers = ["builtin", "calculix", "freefem", "fenicsx", "tamaas", "bem"];
    if !solvers.contains(&solver) {
        return Err(bad("solver", solver, &format!("solvers are {}", solvers.join(", "))));
    }
    let mesher = match mesher {
        "builtin" => Mesher::Builtin,
        "gmsh" => Mesher::Gmsh,
        m => return Err(bad("mesher", m, "the mesher is builtin or gmsh")),
    };
    if !(timeout.is_finite() && timeout > 0.0) {
        return Err(bad("timeout", roughcontact::error::number(timeout), "must be finite and > 0 (s)"));
    }
    let timeout = std::time::Duration::from_secs_f64(timeout);
    let map = Surface::new(heights, dx, dy, closed, periodic)?.into_height_map()?;
    let space = self::space(space, &map)?;
    let material = self::material(material, young, poisson, yield_strength, tangent_modulus)?;
    let case = ContactCase {
        surface: map,
        space,
        mesh: MeshSpec { mesher, refinement: refine, layers, grading, order: 1 },
        material,
        delta_max,
        steps,
    };
    case.validate().map_err(crate::errors::to_py)?;
    let bem_options = BemOptions {
        boundary: self::boundary(boundary)?,
        tolerance: tolerance.unwrap_or(BemOptions::default().tolerance),
        hardness,
        ..BemOptions::default()
    };
    let name = solver.to_string();
    let curve = solve(py, progress, move |report| {
        let nsteps = case.steps;
        match name.as_str() {
            "builtin" if mesher == Mesher::Builtin => {
                let mesh = roughcontact::fe::solver::case_mesh(&case)?;
                let mut done = 0;
                roughcontact::fe::solve_on_mesh(&mesh, &case, &mut |_| {
                    done += 1;
                    report(done, nsteps);
                })
            }
            "bem" => Ok(BemSolver::new(bem_options).solve_detailed(&case, None)?.curve),
            other => {
                let work = match &work_dir {
                    Some(p) => roughcontact::fe::WorkDir::at(p)?,
                    None => roughcontact::fe::WorkDir::temporary()?,
                };
                let s: Box<dyn ContactSolver> = match other {
                    "tamaas" => Box::new(roughcontact::external::Tamaas { python: python.clone(), timeout }),
                    _ => roughcontact::solvers::solver_with_timeout(other, mesher, timeout)?,
                };
                s.solve(&case, &work)
            }
        }
    })?;
    let norm = curve.normalized();
    let d = PyDict::new(py);
    d.set_item("approach", vec1(py, curve.points.iter().map(|p| p.delta).collect()))?;
    d.set_item("force", vec1(py, curve.points.iter().map(|p| p.force).collect()))?;
    d.set_item("delta_star", vec1(py, norm.iter().map(|n| n.0).collect()))?;
    d.set_item("force_star", vec1(py, norm.iter().map(|n| n.1).collect()))?;
    d.set_item(
        "contact_nodes",
        PyArray1::from_vec(py, curve.points.iter().map(|p| p.contact_nodes.unwrap_or(0) as i64).collect()),
    )?;
    d.set_item("contact_area", vec1(py, curve.points.iter().map(|p| p.contact_area.unwrap_or(0.0)).collect()))?;
    d.set_item("length", curve.length)?;
    d.set_item("nominal_area", curve.nominal_area)?;
    d.set_item("e_star", curve.e_star)?;
    d.set_item("dofs", curve.dofs)?;
    d.set_item("seconds", curve.seconds)?;
    d.set_item("solver", curve.solver.clone())?;
    d.set_item("space", if space == Space::TwoD { "2d" } else { "3d" })?;
    Ok(d)
}

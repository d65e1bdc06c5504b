//! CalculiX (ccx 2.20, Debian's calculix-ccx): the contact case by `templates/contact.inp`.
//!
//! The block of the static contact case (docs/theory.md) on the Gmsh mesh: 3D with C3D4 or
//! C3D10, plane strain with CPE3 or CPE6 (thickness L, so that the reaction is the force for
//! the full depth; CalculiX expands them internally into one layer of wedges with the
//! out-of-plane displacement fixed), vertical axis z (3D) or y (2D, the section drawn as
//! (x, z) → (x, y)). Material: linear elastic or von Mises with bilinear isotropic hardening
//! (`*PLASTIC` pairs (Y, 0), (Y + H, 1), H = E E_t/(E - E_t); small strain, no NLGEOM).
//! Contact: a unilateral gap element (GAPUNI, CalculiX's node-to-rigid contact) from every top
//! node to a node of the rigid flat, clearance Z0 - z_i; all flat nodes move down together
//! by δ. The gap stiffness is a penalty per node, k = [`PENALTY_FACTOR`] · E · h_top in 3D
//! (h_top the top mesh size) and k = [`PENALTY_FACTOR`] · E · L in 2D (a node's own stiffness
//! there is ~E × thickness); an open gap carries a tension of at most 1e-13 k h_top (3D:
//! 1e-9 E h_top²; CalculiX needs it > 0). Measured on a 1089-DOF rough block against the exact active set: relative
//! force error 3e-3 at factor 1e2, 4e-4 at 1e3, 4e-5 at 1e4 (error ∝ 1/k). Units in the
//! deck: µm, µN, MPa (CalculiX's absolute tolerances fail at metre scale for a 1 µm block).
//! P = -ΣRF of the flat nodes along the vertical axis.
//! Rejected alternative (measured): `*CONTACT PAIR, TYPE=NODE TO SURFACE` against a C3D8
//! `*RIGID BODY` plate converged to a force 11 % below the active set at the first step and
//! diverged for stiff penalties; GAPUNI converges to it as 1/k.

use super::gmsh::{mesh_sizes, Gmsh, MeshFormat};
use super::process::{render, write_file, Invocation, Program};
use super::{curve, flat_start, Deck, DEFAULT_TIMEOUT};
use crate::error::{Error, Result};
use crate::fe::case::{ContactCase, ContactSolver, ForceCurve, ForcePoint, Material, Space, WorkDir};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Duration;

pub const TEMPLATE: &str = include_str!("../../templates/contact.inp");
pub const JOB: &str = "contact";
pub const MESH_INCLUDE: &str = "block.inp";
/// Gap stiffness per node in units of E · h_top.
pub const PENALTY_FACTOR: f64 = 1e4;
/// Length scale of the deck: metres → micrometres.
const SCALE: f64 = 1e6;

#[derive(Debug, Clone)]
pub struct CalculiX {
    pub program: Program,
    pub gmsh: Gmsh,
    pub timeout: Duration,
}

impl Default for CalculiX {
    fn default() -> Self {
        CalculiX { program: Program::new("ccx", "calculix-ccx"), gmsh: Gmsh::default(), timeout: DEFAULT_TIMEOUT }
    }
}

/// The parts of Gmsh's `.inp` export that CalculiX needs.
struct GmshInp {
    nodes: BTreeMap<usize, [f64; 3]>,
    /// Volume element blocks, verbatim (header + data lines).
    elements: String,
    max_element: usize,
    sets: BTreeMap<String, Vec<usize>>,
}

/// `two_d`: keep the CPS3/CPS6 cells (as CPE3/CPE6); else the C3D4/C3D10 cells (Gmsh's 3D
/// export also writes the boundary triangles as CPS3/CPS6: dropped).
fn parse_gmsh_inp(path: &Path, two_d: bool) -> Result<GmshInp> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io("cannot read", path, e))?;
    let bad =
        |line: usize, msg: &str| Error::Parse { path: path.to_path_buf(), line: line + 1, message: msg.to_string() };
    enum Block {
        Node,
        Volume,
        Set(String),
        Skip,
    }
    let mut block = Block::Skip;
    let mut m = GmshInp { nodes: BTreeMap::new(), elements: String::new(), max_element: 0, sets: BTreeMap::new() };
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with("**") {
            continue;
        }
        if l.starts_with('*') {
            let u = l.to_uppercase().replace(' ', "");
            block = if u.starts_with("*NODE") {
                Block::Node
            } else if let Some(kind) = u.strip_prefix("*ELEMENT,TYPE=").and_then(|r| r.split(',').next()) {
                let calculix_kind = match (kind, two_d) {
                    ("C3D4" | "C3D10", false) => kind,
                    ("CPS3", true) => "CPE3",
                    ("CPS6", true) => "CPE6",
                    _ => {
                        block = Block::Skip;
                        continue;
                    }
                };
                let _ = writeln!(m.elements, "*ELEMENT, TYPE={calculix_kind}, ELSET=EBLOCK");
                Block::Volume
            } else if let Some(name) = u.strip_prefix("*NSET,NSET=") {
                Block::Set(name.to_string())
            } else {
                Block::Skip
            };
            continue;
        }
        let fields: Vec<&str> = l.split(',').map(str::trim).filter(|s| !s.is_empty()).collect();
        match &block {
            Block::Node => {
                let v: Vec<f64> = fields.iter().filter_map(|s| s.parse().ok()).collect();
                if v.len() != 4 {
                    return Err(bad(i, "expected: id, x, y, z"));
                }
                m.nodes.insert(v[0] as usize, [v[1], v[2], v[3]]);
            }
            Block::Volume => {
                let id: usize =
                    fields.first().and_then(|s| s.parse().ok()).ok_or_else(|| bad(i, "bad element line"))?;
                m.max_element = m.max_element.max(id);
                m.elements.push_str(l);
                m.elements.push('\n');
            }
            Block::Set(name) => {
                for s in fields {
                    m.sets.entry(name.clone()).or_default().push(s.parse().map_err(|_| bad(i, "bad node id"))?);
                }
            }
            Block::Skip => {}
        }
    }
    for need in ["BOTTOM", "TOP"] {
        if m.sets.get(need).is_none_or(|s| s.is_empty()) {
            return Err(bad(0, &format!("no node set {need} (physical group) in the Gmsh export")));
        }
    }
    if m.elements.is_empty() {
        return Err(bad(0, "no C3D4/C3D10/CPS3/CPS6 elements in the Gmsh export"));
    }
    Ok(m)
}

/// CalculiX's fields are at most 20 characters.
fn num(v: f64) -> String {
    format!("{v:.12e}")
}

fn node_set(name: &str, ids: &[usize]) -> String {
    let mut s = format!("*NSET, NSET={name}\n");
    for chunk in ids.chunks(10) {
        s.push_str(&chunk.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", "));
        s.push_str(",\n");
    }
    s
}

impl CalculiX {
    /// Write `block.inp` (µm) and `contact.inp` for `case` from Gmsh's export at `gmsh_inp`;
    /// returns the number of DOFs.
    pub fn write_input(case: &ContactCase, gmsh_inp: &Path, dir: &Path) -> Result<usize> {
        case.validate()?;
        let two_d = case.space == Space::TwoD;
        let m = parse_gmsh_inp(gmsh_inp, two_d)?;
        // The vertical coordinate index (0-based) and CalculiX DOF number (1-based).
        let (vi, vdof) = if two_d { (1, 2) } else { (2, 3) };
        let mut block = String::from("** Block mesh from Gmsh, coordinates in um.\n*NODE, NSET=NALL\n");
        for (id, x) in &m.nodes {
            let _ = writeln!(block, "{id}, {}, {}, {}", num(x[0] * SCALE), num(x[1] * SCALE), num(x[2] * SCALE));
        }
        block.push_str(&m.elements);
        block.push_str(&node_set("BOTTOM", &m.sets["BOTTOM"]));
        block.push_str(&node_set("TOP", &m.sets["TOP"]));
        write_file(dir, MESH_INCLUDE, &block)?;

        let young = case.material.young();
        let z0 = flat_start(case);
        let (h_top, _) = mesh_sizes(case);
        let l = case.surface.length;
        // N/m = µN/µm: the same number in deck units.
        let penalty = PENALTY_FACTOR * young * if two_d { l } else { h_top };
        let tension = 1e-13 * penalty * h_top * SCALE;
        let first_node = m.nodes.keys().last().copied().unwrap_or(0) + 1;
        let (mut flat, mut gaps) = (String::new(), String::new());
        for (k, &id) in m.sets["TOP"].iter().enumerate() {
            let x = m.nodes.get(&id).ok_or_else(|| Error::Parse {
                path: gmsh_inp.to_path_buf(),
                line: 0,
                message: format!("top node {id} has no coordinates"),
            })?;
            let (fnode, elem) = (first_node + k, m.max_element + 1 + k);
            let mut at = *x;
            at[vi] = z0;
            let _ = writeln!(flat, "{fnode}, {}, {}, {}", num(at[0] * SCALE), num(at[1] * SCALE), num(at[2] * SCALE));
            let clearance = ((z0 - x[vi]) * SCALE).max(0.0);
            let dir = if two_d { "0., 1., 0." } else { "0., 0., 1." };
            let _ = write!(
                gaps,
                "*ELEMENT, TYPE=GAPUNI, ELSET=G{k}\n{elem}, {id}, {fnode}\n*GAP, ELSET=G{k}\n{}, {dir}, , {}, {}\n",
                num(clearance),
                num(penalty),
                num(tension)
            );
        }
        let mpa = 1.0 / SCALE;
        let plastic = match case.material {
            Material::Elastic { young, .. } => format!("{}, 0.", num(1e3 * young * mpa)),
            Material::Bilinear { yield_strength, .. } => {
                let h = case.material.hardening_modulus().unwrap_or(0.0);
                if h > 0.0 {
                    format!("{}, 0.\n{}, 1.", num(yield_strength * mpa), num((yield_strength + h) * mpa))
                } else {
                    format!("{}, 0.", num(yield_strength * mpa))
                }
            }
        };
        let dt = 1.0 / case.steps as f64;
        let inp = render(
            TEMPLATE,
            &[
                ("mesh_include", MESH_INCLUDE.to_string()),
                ("flat_nodes", flat.trim_end().to_string()),
                ("gap_elements", gaps.trim_end().to_string()),
                ("young", num(young * mpa)),
                ("poisson", num(case.material.poisson())),
                ("plastic", plastic),
                ("penalty", num(penalty)),
                ("tension", num(tension)),
                ("dt", num(dt)),
                ("dt_min", num(dt * 1e-5)),
                ("minus_delta_max", num(-case.delta_max * SCALE)),
                ("vertical", vdof.to_string()),
                ("axis", if two_d { "y" } else { "z" }.to_string()),
                (
                    "model",
                    if two_d {
                        "plane strain section (CPE3/CPE6, thickness L), vertical axis y".to_string()
                    } else {
                        "3D block (C3D4/C3D10)".to_string()
                    },
                ),
                (
                    "solid_section",
                    if two_d {
                        format!("*SOLID SECTION, ELSET=EBLOCK, MATERIAL=BLOCK\n{}", num(l * SCALE))
                    } else {
                        "*SOLID SECTION, ELSET=EBLOCK, MATERIAL=BLOCK".to_string()
                    },
                ),
                (
                    "fixed",
                    // The flat's nodes only move vertically; the bottom is clamped.
                    if two_d { "BOTTOM, 1, 2\nFLAT, 1, 1\nFLAT, 3, 3" } else { "BOTTOM, 1, 3\nFLAT, 1, 2" }.to_string(),
                ),
            ],
        )?;
        write_file(dir, &format!("{JOB}.inp"), &inp)?;
        Ok(if two_d { 2 } else { 3 } * m.nodes.len())
    }

    fn invocation(&self) -> Invocation {
        Invocation::new(self.program.clone(), &["-i", JOB], "calculix", self.timeout).with_env("OMP_NUM_THREADS", "1")
    }

    /// Mesh with Gmsh and write the CalculiX input into `dir`; also returns the DOF count.
    pub fn prepare(&self, case: &ContactCase, dir: &Path) -> Result<(Deck, usize)> {
        let case = &*case.on_closed_grid();
        let (gmsh_inp, mesh_run) = self.gmsh.mesh(case, dir, MeshFormat::Inp, case.mesh.order)?;
        let dofs = Self::write_input(case, &gmsh_inp, dir)?;
        let deck = Deck {
            mesh: Some((self.gmsh.invocation(case, MeshFormat::Inp, case.mesh.order), mesh_run)),
            run: self.invocation(),
            output: "contact.dat",
            tested_with: "CalculiX ccx 2.20 (Debian 12 calculix-ccx), Gmsh 4.8.4",
            description: "CalculiX 2.20: 3D or plane-strain block (elastic or bilinear von Mises), rigid frictionless flat through GAPUNI node-to-flat gap elements (penalty); units um, uN, MPa.",
        };
        Ok((deck, dofs))
    }
}

/// The total RF3 per time point of node set `set` in a CalculiX `.dat` file: (time, fz).
pub fn parse_dat_totals(text: &str, set: &str) -> Vec<(f64, Option<f64>)> {
    parse_dat_component(text, set, 2)
}

/// Component `component` (0-based: fx, fy, fz) of the total force per time point of node set
/// `set` in a CalculiX `.dat` file.
pub fn parse_dat_component(text: &str, set: &str, component: usize) -> Vec<(f64, Option<f64>)> {
    let mut out = Vec::new();
    let mut lines = text.lines();
    let key = format!("total force (fx,fy,fz) for set {set} and time");
    while let Some(line) = lines.next() {
        let Some(rest) = line.trim().strip_prefix(&key) else { continue };
        let Ok(t) = rest.trim().parse::<f64>() else { continue };
        let values = lines.by_ref().map(str::trim).find(|l| !l.is_empty());
        let fz = values
            .and_then(|l| l.split_whitespace().nth(component))
            .and_then(|s| s.parse::<f64>().ok())
            .filter(|v| v.is_finite());
        out.push((t, fz));
    }
    out
}

impl ContactSolver for CalculiX {
    fn name(&self) -> &str {
        "calculix"
    }
    fn solve(&self, case: &ContactCase, work: &WorkDir) -> Result<ForceCurve> {
        let case = &*case.on_closed_grid();
        let dir = work.path();
        let (deck, dofs) = self.prepare(case, dir)?;
        let run = deck.run.run(dir)?;
        let dat = dir.join(deck.output);
        let text = std::fs::read_to_string(&dat)
            .map_err(|e| deck.run.failure(dir, &format!("output {} missing ({e})", dat.display())))?;
        let stdout = std::fs::read_to_string(&run.stdout_log).unwrap_or_default();
        if stdout.contains("*ERROR") {
            return Err(deck.run.failure(dir, "CalculiX reported *ERROR"));
        }
        let totals = parse_dat_component(&text, "FLAT", if case.space == Space::TwoD { 1 } else { 2 });
        let deltas = case.deltas();
        let bad = |msg: String| Error::Parse { path: dat.clone(), line: 0, message: msg };
        if totals.len() != deltas.len() {
            return Err(bad(format!(
                "{} time points of set FLAT in the output, expected {}",
                totals.len(),
                deltas.len()
            )));
        }
        let mut points = Vec::with_capacity(deltas.len());
        for (k, ((t, fz), delta)) in totals.into_iter().zip(deltas).enumerate() {
            let expected = (k + 1) as f64 / case.steps as f64;
            if (t - expected).abs() > 1e-6 {
                return Err(bad(format!("time point {} is t = {t}, expected {expected}", k + 1)));
            }
            let fz = fz.ok_or_else(|| bad(format!("no finite force at time {t}")))?;
            // µN → N; the flat is pushed up by the block: P = -RF3.
            points.push(ForcePoint { delta, force: -fz / SCALE, contact_nodes: None, contact_area: None });
        }
        Ok(curve(self.name(), case, points, dofs, &deck.total(&run)))
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn dat_totals_are_read_per_time_point() {
        let dat = "\n total force (fx,fy,fz) for set FLAT and time  0.5000000E+00\n\n        0.000000E+00  0.000000E+00 -7.020782E+01\n\n total force (fx,fy,fz) for set BOTTOM and time  0.5000000E+00\n\n  0. 0. 7.020782E+01\n total force (fx,fy,fz) for set FLAT and time  0.1000000E+01\n\n  0. 0. nan\n";
        let t = super::parse_dat_totals(dat, "FLAT");
        assert_eq!(t.len(), 2);
        assert_eq!(t[0], (0.5, Some(-70.20782)));
        assert_eq!(t[1], (1.0, None));
    }
}

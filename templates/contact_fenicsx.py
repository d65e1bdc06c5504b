# roughcontact: frictionless contact of the rough block with a rigid flat (FEniCSx).
# Tested with dolfinx 0.5.2 (Debian 12 package python3-dolfinx; PETSc 3.18 + MUMPS).
# Run serially:  /usr/bin/python3 contact_fenicsx.py
# or in parallel: mpirun -n 2 /usr/bin/python3 contact_fenicsx.py   (results identical)
#
# Problem (roughcontact SPEC.md section 2): linear elastic block (3D, or plane strain in 2D),
# bottom (physical group 1) fixed, rigid frictionless flat starting at z = Z0 (the highest top
# node) and moving down by delta. Contact on the top nodes (physical group 2) by a nodal
# primal-dual active set: an active node has its vertical displacement prescribed to the flat
# (gap = 0) and carries the compressive reaction lam = -r >= 0; an inactive node is free and
# must have gap >= 0. Iterate until the active set is unchanged, with tolerances
# gap < -GAP_TOL (enter) and lam < -LAM_TOL (leave). Each linear solve is a direct MUMPS LU.
# Output: CSV (step, delta, force, contact_nodes, iterations, dofs), written only when every
# step converged. P = sum of lam (total normal reaction, N; 2D: per unit depth times DEPTH).
# Exit status 2: the active set did not converge; 3: a linear solve failed.
import os
import sys

import numpy as np
from mpi4py import MPI
from petsc4py import PETSc
import gmsh
import ufl
from dolfinx import fem
import dolfinx.fem.petsc
from dolfinx.io import gmshio

MESH_FILE = "{{mesh_file}}"
OUTPUT = "{{output}}"
DIM = {{dim}}
ORDER = {{order}}
E = {{young}}
NU = {{poisson}}
Z0 = {{flat_start}}
DELTAS = [{{deltas}}]
DEPTH = {{depth}}
GAP_TOL = {{gap_tol}}
LAM_TOL_REL = 1e-10
MAX_ITER = 100

comm = MPI.COMM_WORLD
if comm.rank == 0:
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.merge(MESH_FILE)
msh, cell_tags, facet_tags = gmshio.model_to_mesh(gmsh.model, comm, 0, gdim=DIM)
if comm.rank == 0:
    gmsh.finalize()

V = fem.VectorFunctionSpace(msh, ("Lagrange", ORDER))
u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
lmbda = E * NU / ((1 + NU) * (1 - 2 * NU))
mu = E / (2 * (1 + NU))


def eps(w):
    return ufl.sym(ufl.grad(w))


def sigma(w):
    return lmbda * ufl.tr(eps(w)) * ufl.Identity(DIM) + 2 * mu * eps(w)


K0 = dolfinx.fem.petsc.assemble_matrix(fem.form(ufl.inner(sigma(u), eps(v)) * ufl.dx))
K0.assemble()

im = V.dofmap.index_map
bs = V.dofmap.index_map_bs
n_owned = im.size_local
first = im.local_range[0] * bs
fdim = DIM - 1
coords = V.tabulate_dof_coordinates()


def owned_blocks(tag):
    blocks = fem.locate_dofs_topological(V, fdim, facet_tags.find(tag))
    return np.sort(blocks[blocks < n_owned])


bottom = owned_blocks(1)
top = owned_blocks(2)
bottom_rows = np.concatenate([bottom * bs + c for c in range(bs)]).astype(np.int32)
top_rows = (top * bs + (DIM - 1)).astype(np.int32)
top_z = coords[top, DIM - 1]
n_dofs = im.size_global * bs

ksp = PETSc.KSP().create(comm)
ksp.setType("preonly")
ksp.getPC().setType("lu")
ksp.getPC().setFactorSolverType("mumps")

x = K0.createVecRight()
b = K0.createVecLeft()
r = K0.createVecLeft()
sol = K0.createVecRight()
sol.set(0.0)
rows_out = []
failed = 0
for step, delta in enumerate(DELTAS, start=1):
    flat = Z0 - delta
    uz = sol.array_r[top_rows]
    active = top_z + uz > flat - GAP_TOL
    for it in range(1, MAX_ITER + 1):
        rows = np.concatenate([bottom_rows, top_rows[active]]).astype(np.int32)
        x.set(0.0)
        xa = x.getArray()
        xa[top_rows[active]] = flat - top_z[active]
        x.setArray(xa)
        b.set(0.0)
        K = K0.copy()
        K.zeroRowsColumns((rows + first).astype(PETSc.IntType), 1.0, x, b)
        ksp.setOperators(K)
        ksp.solve(b, sol)
        if ksp.getConvergedReason() < 0 or not np.all(np.isfinite(sol.array_r)):
            failed = 3
            break
        K0.mult(sol, r)
        lam = -r.array_r[top_rows]
        gap = flat - (top_z + sol.array_r[top_rows])
        lam_scale = comm.allreduce(np.max(np.abs(lam), initial=0.0), op=MPI.MAX)
        new_active = np.where(active, lam >= -LAM_TOL_REL * lam_scale, gap < -GAP_TOL)
        changed = comm.allreduce(int(np.count_nonzero(new_active != active)), op=MPI.SUM)
        active = new_active
        K.destroy()
        if changed == 0:
            break
    else:
        failed = 2
    if failed:
        break
    force = comm.allreduce(float(np.sum(lam)), op=MPI.SUM) * DEPTH
    n_contact = comm.allreduce(int(np.count_nonzero(active)), op=MPI.SUM)
    rows_out.append((step, delta, force, n_contact, it))
    if comm.rank == 0:
        print(f"step {step} delta {delta:.6e} force {force:.9e} contact {n_contact} iterations {it}", flush=True)

if failed:
    if comm.rank == 0:
        what = "active set did not converge" if failed == 2 else "linear solve failed"
        print(f"roughcontact: {what} at step {step} (delta = {delta:.6e})", file=sys.stderr, flush=True)
    sys.exit(failed)

if comm.rank == 0:
    tmp = OUTPUT + ".tmp"
    with open(tmp, "w") as f:
        f.write("step,delta,force,contact_nodes,iterations,dofs\n")
        for (s, d, p, nc, its) in rows_out:
            f.write(f"{s},{d:.17e},{p:.17e},{nc},{its},{n_dofs}\n")
    os.replace(tmp, OUTPUT)

//! External solvers (Gmsh, FEniCSx, FreeFEM, CalculiX): write a deck from a template, run the
//! program, parse its reaction forces into a `ForceCurve`.

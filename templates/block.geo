// roughcontact: the block L x L x L (3D) or its section L x L (2D, plane strain, x-z plane
// drawn in Gmsh's x-y plane) with the rough top through the height-map grid points exactly.
// Tested with Gmsh 4.8.4 (built-in kernel). Rendered by roughcontact; runs stand-alone:
//   gmsh -3 block.geo -format msh41 -o block.msh      (use -2 for DIM = 2)
// Geometry: bottom at z = -L, top z = h(x_i, y_j) (the height map), the rigid flat above.
// Physical groups (shared with roughcontact's MSH reader):
//   3D: Surface "bottom" 1, "top" 2, "sides" 3; Volume "block" 10.
//   2D: Curve "bottom" 1, "top" 2, "sides" 3; Surface "block" 10.
DIM = {{dim}};
N = {{n}};
L = {{length}};
xs[] = { {{coords}} };
zs[] = { {{heights}} };
// Mesh size at the top grid points and at the bottom; element order (1 or 2).
If (!Exists(lc_top))
  lc_top = {{lc_top}};
EndIf
If (!Exists(lc_bottom))
  lc_bottom = {{lc_bottom}};
EndIf
If (!Exists(order))
  order = {{order}};
EndIf
Mesh.ElementOrder = order;
// Optional unit change of the written mesh (FreeFEM's 2D reader rejects edges below 1e-8).
If (Exists(scale))
  Mesh.ScalingFactor = scale;
EndIf
Mesh.SaveGroupsOfNodes = 1;

If (DIM == 3)
  // Top grid point (i, j) has tag 1 + i N + j; z(x_i, y_j) = zs[i N + j].
  For i In {0:N-1}
    For j In {0:N-1}
      Point(1 + i*N + j) = {xs[i], xs[j], zs[i*N + j], lc_top};
    EndFor
  EndFor
  b = N*N;
  Point(b + 1) = {0, 0, -L, lc_bottom};
  Point(b + 2) = {L, 0, -L, lc_bottom};
  Point(b + 3) = {L, L, -L, lc_bottom};
  Point(b + 4) = {0, L, -L, lc_bottom};
  // Grid edges: along x (i,j)-(i+1,j) tag 1 + iN + j; along y (i,j)-(i,j+1) tag N² + 1 + iN + j;
  // diagonals (i,j)-(i+1,j+1) tag 2N² + 1 + iN + j.
  For i In {0:N-1}
    For j In {0:N-1}
      If (i < N-1)
        Line(1 + i*N + j) = {1 + i*N + j, 1 + (i+1)*N + j};
      EndIf
      If (j < N-1)
        Line(N*N + 1 + i*N + j) = {1 + i*N + j, 1 + i*N + j + 1};
      EndIf
      If (i < N-1 && j < N-1)
        Line(2*N*N + 1 + i*N + j) = {1 + i*N + j, 1 + (i+1)*N + j + 1};
      EndIf
    EndFor
  EndFor
  // Two plane triangles per grid cell.
  top[] = {};
  For i In {0:N-2}
    For j In {0:N-2}
      cl = newll;
      Curve Loop(cl) = {1 + i*N + j, N*N + 1 + (i+1)*N + j, -(2*N*N + 1 + i*N + j)};
      s = news;
      Plane Surface(s) = {cl};
      top[] += s;
      cl = newll;
      Curve Loop(cl) = {2*N*N + 1 + i*N + j, -(1 + i*N + j + 1), -(N*N + 1 + i*N + j)};
      s = news;
      Plane Surface(s) = {cl};
      top[] += s;
    EndFor
  EndFor
  // Vertical corner edges (top corner -> bottom corner) and bottom edges.
  e = 3*N*N;
  Line(e + 1) = {1, b + 1};                       // (0,0)
  Line(e + 2) = {1 + (N-1)*N, b + 2};             // (L,0)
  Line(e + 3) = {1 + (N-1)*N + N-1, b + 3};       // (L,L)
  Line(e + 4) = {1 + N-1, b + 4};                 // (0,L)
  Line(e + 5) = {b + 1, b + 2};
  Line(e + 6) = {b + 2, b + 3};
  Line(e + 7) = {b + 4, b + 3};
  Line(e + 8) = {b + 1, b + 4};
  // Side y = 0: top polyline along x at j = 0.
  ll[] = {};
  For i In {0:N-2}
    ll[] += 1 + i*N;
  EndFor
  ll[] += {e + 2, -(e + 5), -(e + 1)};
  cl = newll;
  Curve Loop(cl) = ll[];
  s1 = news;
  Plane Surface(s1) = {cl};
  // Side x = L: top polyline along y at i = N-1.
  ll[] = {};
  For j In {0:N-2}
    ll[] += N*N + 1 + (N-1)*N + j;
  EndFor
  ll[] += {e + 3, -(e + 6), -(e + 2)};
  cl = newll;
  Curve Loop(cl) = ll[];
  s2 = news;
  Plane Surface(s2) = {cl};
  // Side y = L: top polyline along x at j = N-1.
  ll[] = {};
  For i In {0:N-2}
    ll[] += 1 + i*N + N-1;
  EndFor
  ll[] += {e + 3, -(e + 7), -(e + 4)};
  cl = newll;
  Curve Loop(cl) = ll[];
  s3 = news;
  Plane Surface(s3) = {cl};
  // Side x = 0: top polyline along y at i = 0.
  ll[] = {};
  For j In {0:N-2}
    ll[] += N*N + 1 + j;
  EndFor
  ll[] += {e + 4, -(e + 8), -(e + 1)};
  cl = newll;
  Curve Loop(cl) = ll[];
  s4 = news;
  Plane Surface(s4) = {cl};
  // Bottom z = -L.
  cl = newll;
  Curve Loop(cl) = {e + 5, e + 6, -(e + 7), -(e + 8)};
  sb = news;
  Plane Surface(sb) = {cl};
  sl = newsl;
  Surface Loop(sl) = {top[], s1, s2, s3, s4, sb};
  Volume(1) = {sl};
  Physical Surface("bottom", 1) = {sb};
  Physical Surface("top", 2) = {top[]};
  Physical Surface("sides", 3) = {s1, s2, s3, s4};
  Physical Volume("block", 10) = {1};
Else
  // 2D: top point i has tag 1 + i at (x_i, z_i); the section is drawn as (x, z) -> (x, y).
  For i In {0:N-1}
    Point(1 + i) = {xs[i], zs[i], 0, lc_top};
  EndFor
  Point(N + 1) = {L, -L, 0, lc_bottom};
  Point(N + 2) = {0, -L, 0, lc_bottom};
  For i In {0:N-2}
    Line(1 + i) = {1 + i, 2 + i};
  EndFor
  Line(N) = {N, N + 1};          // right side, down
  Line(N + 1) = {N + 1, N + 2};  // bottom
  Line(N + 2) = {N + 2, 1};      // left side, up
  ll[] = {};
  For i In {0:N-2}
    ll[] += 1 + i;
  EndFor
  ll[] += {N, N + 1, N + 2};
  Curve Loop(1) = ll[];
  Plane Surface(1) = {1};
  // The loop runs clockwise (top left to right first): reverse the surface so that the
  // triangles are counter-clockwise, as FreeFEM and CalculiX require (positive area).
  Reverse Surface{1};
  topc[] = {};
  For i In {0:N-2}
    topc[] += 1 + i;
  EndFor
  Physical Curve("bottom", 1) = {N + 1};
  Physical Curve("top", 2) = {topc[]};
  Physical Curve("sides", 3) = {N, N + 2};
  Physical Surface("block", 10) = {1};
EndIf

// A quarter of an annulus (inner radius 0.1 m, outer 0.15 m): a curved
// wetted surface for the interface-mapping tests (tests/unit/test_solid_mapping.cpp).
// Regenerate ring2d.msh with:  gmsh -2 -format msh22 ring2d.geo -o ring2d.msh
// (and ring2d_v41.msh, the same in format 4.1, for tests/unit/test_structural_mesh.cpp:
//  gmsh -2 -format msh41 ring2d.geo -o ring2d_v41.msh)
lc = 0.012;
Point(1) = {0, 0, 0, lc};
Point(2) = {0.10, 0, 0, lc};
Point(3) = {0.15, 0, 0, lc};
Point(4) = {0, 0.15, 0, lc};
Point(5) = {0, 0.10, 0, lc};
Line(1) = {2, 3};
Circle(2) = {3, 1, 4};
Line(3) = {4, 5};
Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Curve("ends") = {1, 3};
Physical Curve("outer") = {2};
Physical Curve("inner") = {4};
Physical Surface("solid") = {1};

// A 3D cantilever 1.0 m x 0.1 m x 0.1 m meshed with tetrahedra, for the
// Tet10 test of tests/unit/test_solid.cpp (ElasticSolid.GmshTet10Cantilever).
// Regenerate beam3d.msh with:  gmsh -3 -format msh22 beam3d.geo -o beam3d.msh
SetFactory("OpenCASCADE");
lc = 0.05;
Box(1) = {0, 0, 0, 1.0, 0.1, 0.1};
MeshSize{ PointsOf{ Volume{1}; } } = lc;
// The box's faces: 1 x = 0, 2 x = 1, 3 y = 0, 4 y = 0.1, 5 z = 0, 6 z = 0.1.
Physical Surface("clamp") = {1};
Physical Surface("tip") = {2};
Physical Surface("sides") = {3, 4, 5, 6};
Physical Volume("beam") = {1};

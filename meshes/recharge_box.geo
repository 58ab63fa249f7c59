// Water-table recharge box (2D x-z), 3 m wide and 2 m high: infiltration on
// the top where x < 0.5 m ("top recharge"), the rest of the top "top", a
// fixed water level on "right" (x = 3 m), "left" and "bottom" no-flow.
// The 2D cross-section of the issue's 3 x 1 x 2 m benchmark box.
// Build: gmsh recharge_box.geo - (writes recharge_box.msh, format 2.2)
Point(1) = {0, 0, 0};
Point(2) = {3, 0, 0};
Point(3) = {3, 2, 0};
Point(4) = {0.5, 2, 0};
Point(5) = {0, 2, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 1};
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};
// structured quads: 0.05 m cells
Transfinite Curve{1} = 61;
Transfinite Curve{3} = 51;
Transfinite Curve{4} = 11;
Transfinite Curve{2, 5} = 41;
Transfinite Surface{1} = {1, 2, 3, 5};
Recombine Surface{1};
Physical Surface("soil", 1) = {1};
Physical Curve("bottom", 3) = {1};
Physical Curve("right", 2) = {2};
Physical Curve("top", 4) = {3};
Physical Curve("top recharge", 5) = {4};
Physical Curve("left", 1) = {5};
Mesh 2;
Mesh.MshFileVersion = 2.2;
Save "recharge_box.msh";

// Sheet-pile seepage tank of the seed's Part 1 tests (2D cross-section, x-z).
// The seed's figures are missing; ASSUMED size (Kodaka-Asaoka type tank):
//   sand 800 mm long x 300 mm deep, sheet pile at mid-length (x = 0),
//   penetration D = 50 mm below the ground surface (z = 0).
// Physical groups: cells "sand"; faces "upstream surface" (x < 0, z = 0),
// "downstream surface" (x > 0, z = 0), "left", "right", "bottom", and
// "sheet pile" (a slit: the Crack plugin duplicates its nodes, so the pile is
// an impermeable internal wall).
// Build: gmsh -format msh2 sheet_pile_tank.geo - (writes sheet_pile_tank.msh)
L = 0.4;   // half length [m]
H = 0.3;   // sand depth [m]
D = 0.05;  // penetration [m]
h_far = 0.02;  // element size far from the pile [m]
h_tip = 0.004; // element size at the pile [m]

Point(1) = {-L, -H, 0, h_far};
Point(2) = { L, -H, 0, h_far};
Point(3) = { L,  0, 0, h_far};
Point(4) = { 0,  0, 0, h_tip};
Point(5) = {-L,  0, 0, h_far};
Point(6) = { 0, -D, 0, h_tip};

Line(1) = {1, 2}; // bottom
Line(2) = {2, 3}; // right
Line(3) = {3, 4}; // downstream surface
Line(4) = {4, 5}; // upstream surface
Line(5) = {5, 1}; // left
Line(6) = {4, 6}; // sheet pile
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};
Curve{6} In Surface{1};

Physical Surface("sand", 1) = {1};
Physical Curve("bottom", 3) = {1};
Physical Curve("right", 2) = {2};
Physical Curve("downstream surface", 8) = {3};
Physical Curve("upstream surface", 7) = {4};
Physical Curve("left", 1) = {5};
Physical Curve("sheet pile", 9) = {6};
Physical Point("pile head", 10) = {4};

Mesh.RecombineAll = 1;
Mesh.Algorithm = 6;
Mesh.SubdivisionAlgorithm = 1; // all quadrilaterals (deal.II needs quads)
Mesh 2;
Plugin(Crack).Dimension = 1;
Plugin(Crack).PhysicalGroup = 9;
Plugin(Crack).OpenBoundaryPhysicalGroup = 10;
Plugin(Crack).Run;
Mesh.MshFileVersion = 2.2;
Save "sheet_pile_tank.msh";

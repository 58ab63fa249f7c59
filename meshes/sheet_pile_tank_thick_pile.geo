// The sheet-pile tank of sheet_pile_tank.geo with the pile as the SPH cases
// model it: 40 mm thick (x = -0.02 to 0.02, the SPH cases' wall box; at dp =
// 10 mm the SPH needs its wall that thick), 50 mm deep, its faces a notch
// in the sand instead of a slit.  For comparing the FEM's heads with the
// SPH's: at dH = 125 mm (steady state of the loose case's hydrograph) the
// excess head at the base of Terzaghi's prism (D x D/2 next to the pile's
// downstream face, x = 0.02 to 0.045 m here) is 0.0319 m (FS 1.35) against
// 0.0445 m (FS 0.97) with the slit at x = 0 (README, "The FEM's pile and the
// SPH's").
// Physical groups as in sheet_pile_tank.geo; "sheet pile" is the notch's
// three faces (no flow).
// Build: gmsh -format msh2 sheet_pile_tank_thick_pile.geo -
L = 0.4;   // half length [m]
H = 0.3;   // sand depth [m]
D = 0.05;  // penetration [m]
T = 0.02;  // half thickness of the pile [m]
h_far = 0.02;  // element size far from the pile [m]
h_tip = 0.004; // element size at the pile [m]

Point(1) = {-L, -H, 0, h_far};
Point(2) = { L, -H, 0, h_far};
Point(3) = { L,  0, 0, h_far};
Point(4) = { T,  0, 0, h_tip};
Point(5) = { T, -D, 0, h_tip};
Point(6) = {-T, -D, 0, h_tip};
Point(7) = {-T,  0, 0, h_tip};
Point(8) = {-L,  0, 0, h_far};

Line(1) = {1, 2}; // bottom
Line(2) = {2, 3}; // right
Line(3) = {3, 4}; // downstream surface
Line(4) = {4, 5}; // pile, downstream face
Line(5) = {5, 6}; // pile, bottom face
Line(6) = {6, 7}; // pile, upstream face
Line(7) = {7, 8}; // upstream surface
Line(8) = {8, 1}; // left
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8};
Plane Surface(1) = {1};

Physical Surface("sand", 1) = {1};
Physical Curve("bottom", 3) = {1};
Physical Curve("right", 2) = {2};
Physical Curve("downstream surface", 8) = {3};
Physical Curve("upstream surface", 7) = {7};
Physical Curve("left", 1) = {8};
Physical Curve("sheet pile", 9) = {4, 5, 6};

Mesh.RecombineAll = 1;
Mesh.Algorithm = 6;
Mesh.SubdivisionAlgorithm = 1; // all quadrilaterals (deal.II needs quads)
Mesh 2;
Mesh.MshFileVersion = 2.2;
Save "sheet_pile_tank_thick_pile.msh";

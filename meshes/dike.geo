// River dike on a permeable foundation (2D x-z), after the seed's Part 4
// dike model.  The seed's figures are missing; ASSUMED size: dike 300 mm
// high, crest 100 mm wide, both slopes 1:2, on a foundation 100 mm deep and
// 1.6 m long; the river is on the left.  A high-permeability "hole" region
// (countermeasure) and a thin vertical "sheet" layer under the downstream toe
// are separate cell groups, so each can be given its own soil.
// Build: gmsh dike.geo - (writes dike.msh, format 2.2)
hs = 0.02;
Point(1) = {0, -0.1, 0, hs};
Point(2) = {1.6, -0.1, 0, hs};
Point(3) = {1.6, 0, 0, hs};
Point(4) = {1.35, 0, 0, hs};   // downstream toe
Point(5) = {0.75, 0.3, 0, hs}; // crest downstream edge
Point(6) = {0.65, 0.3, 0, hs}; // crest upstream edge
Point(7) = {0.05, 0, 0, hs};   // upstream toe
Point(8) = {0, 0, 0, hs};
// sheet: 10 mm wide, from the downstream toe down to the foundation bottom
Point(9) = {1.34, 0, 0, hs};
Point(10) = {1.34, -0.1, 0, hs};
Point(11) = {1.35, -0.1, 0, hs};
// hole: 20 mm x 20 mm drain at the downstream toe, inside the dike body
Point(12) = {1.29, 0, 0, 0.005};
Point(13) = {1.29, 0.02, 0, 0.005};
Point(14) = {1.31, 0.02, 0, 0.005};

Line(1) = {1, 10};
Line(2) = {10, 11};
Line(3) = {11, 2};
Line(4) = {2, 3};
Line(5) = {3, 4};
Line(6) = {4, 14};
Line(7) = {14, 5};
Line(8) = {5, 6};
Line(9) = {6, 7};
Line(10) = {7, 8};
Line(11) = {8, 1};
Line(12) = {4, 9};   // ground line under the dike, sheet top
Line(13) = {9, 12};
Line(14) = {12, 7};
Line(15) = {9, 10};  // sheet left
Line(16) = {11, 4};  // sheet right
Line(17) = {12, 13};
Line(18) = {13, 14};

Curve Loop(1) = {1, -15, 13, 14, 10, 11};           // foundation left part
Plane Surface(1) = {1};
Curve Loop(2) = {3, 4, 5, -16};                     // foundation right part
Plane Surface(2) = {2};
Curve Loop(3) = {2, 16, 12, 15};                    // sheet
Plane Surface(3) = {3};
Curve Loop(4) = {-14, 17, 18, 7, 8, 9};             // dike body
Plane Surface(4) = {4};
Curve Loop(5) = {-13, -12, 6, -18, -17};            // hole (drain)
Plane Surface(5) = {5};

Physical Surface("foundation", 1) = {1, 2};
Physical Surface("sheet", 3) = {3};
Physical Surface("dike", 4) = {4};
Physical Surface("hole", 5) = {5};
Physical Curve("bottom", 3) = {1, 2, 3};
Physical Curve("right", 2) = {4};
Physical Curve("downstream ground", 6) = {5};
Physical Curve("downstream slope", 7) = {6, 7};
Physical Curve("crest", 8) = {8};
Physical Curve("upstream slope", 9) = {9};
Physical Curve("river bed", 10) = {10};
Physical Curve("left", 1) = {11};

Mesh.RecombineAll = 1;
Mesh.Algorithm = 6;
Mesh.SubdivisionAlgorithm = 1;
Mesh 2;
Mesh.MshFileVersion = 2.2;
Save "dike.msh";

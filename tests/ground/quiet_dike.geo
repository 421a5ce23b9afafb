// A small dike section for the quiet-start test (tests/ground/quiet_dike_test.cpp; units m): a 4 m layer of the
// Yodo-gawa damaged No.2 sand, submerged to its surface (G.L. = water table = y 4), under a 2 m embankment of
// No.1 with 1:2 slopes and a 3 m crest (x 11.5–14.5 at y 6), on a rigid base, between side walls; 26 m wide.
lc = 1.0;
Point(1) = {0, 0, 0, lc};
Point(2) = {26, 0, 0, lc};
Point(3) = {26, 4, 0, lc};
Point(4) = {18.5, 4, 0, lc};
Point(5) = {7.5, 4, 0, lc};
Point(6) = {0, 4, 0, lc};
Point(7) = {14.5, 6, 0, lc};
Point(8) = {11.5, 6, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};
Line(5) = {5, 6};
Line(6) = {6, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6};
Plane Surface(1) = {1};
Line(7) = {4, 7};
Line(8) = {7, 8};
Line(9) = {8, 5};
Curve Loop(2) = {-4, 7, 8, 9};
Plane Surface(2) = {2};
// side walls continue above the ground (free lines): a disc thrown up while settling stays in the model
Point(30) = {0, 9, 0, lc};
Point(31) = {26, 9, 0, lc};
Line(30) = {30, 6};
Line(31) = {3, 31};
Physical Surface("No2_sand") = {1};
Physical Surface("No1_embankment") = {2};
Physical Curve("base") = {1};
Physical Curve("left") = {6, 30};
Physical Curve("right") = {2, 31};
Physical Curve("free_surface") = {3, 5, 7, 8, 9};

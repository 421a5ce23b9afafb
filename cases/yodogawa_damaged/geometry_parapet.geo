// Yodo-gawa damaged (Torishima) section WITH the parapet as a block (units m): geometry.geo plus one surface.
// The L-shaped concrete parapet on the river-side crest edge (sections.md §3.1, Appendix A: slab 2.0 m x 0.5 m set
// into the crest at x 48.4-50.4, stem 0.4 m x 1.2 m at x 48.4-48.8; 1.48 m² at 24 kN/m³ = 35.5 kN/m) cannot be
// filled with the section's discs (R̄ 0.3 m: the stem is narrower than one disc). It is represented by a block of the
// same area and footprint on the crest, x 48.4-50.4, y 43.2-43.94 (2.0 m x 0.74 m = 1.48 m²; its centroid 0.26 m
// landward of the real one's), material "parapet" (case_parapet.md), bonded into one body after the settle.
// From /work/shared/docs/sections.md §3.1 and Appendix A: origin at the left base corner, x from the
// river (left) to the land (right), y up; G.L. = embankment base = water table at y = 37.0.
// Layers (Table 3, mid-depth reading): No.6 bearing 0–5, No.5 sand 5–10, No.4 clay 10–27,
// No.3 sand 27–32, No.2 sand 32–37, No.1 embankment 37–43.2 (H = 6.2 m, crest 48.4–54.4, slopes 1:2).
// River channel: bed at y = 34.0 (G.L. −3 m) for x = 0–30, 1:2 underwater slope to the river-side toe (36, 37).
lc = 1.0;
Point(1) = {0, 0, 0, lc};
Point(2) = {100, 0, 0, lc};
Point(3) = {100, 5, 0, lc};
Point(4) = {0, 5, 0, lc};
Point(5) = {100, 10, 0, lc};
Point(6) = {0, 10, 0, lc};
Point(7) = {100, 27, 0, lc};
Point(8) = {0, 27, 0, lc};
Point(9) = {100, 32, 0, lc};
Point(10) = {0, 32, 0, lc};
Point(11) = {100, 37, 0, lc};
Point(12) = {66.8, 37, 0, lc};
Point(13) = {36, 37, 0, lc};
Point(14) = {30, 34, 0, lc};
Point(15) = {0, 34, 0, lc};
Point(16) = {54.4, 43.2, 0, lc};
Point(17) = {48.4, 43.2, 0, lc};
Point(18) = {50.4, 43.2, 0, lc};
Point(19) = {50.4, 43.94, 0, lc};
Point(20) = {48.4, 43.94, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Line(5) = {3, 5};
Line(6) = {5, 6};
Line(7) = {6, 4};
Curve Loop(2) = {-3, 5, 6, 7};
Plane Surface(2) = {2};
Line(8) = {5, 7};
Line(9) = {7, 8};
Line(10) = {8, 6};
Curve Loop(3) = {-6, 8, 9, 10};
Plane Surface(3) = {3};
Line(11) = {7, 9};
Line(12) = {9, 10};
Line(13) = {10, 8};
Curve Loop(4) = {-9, 11, 12, 13};
Plane Surface(4) = {4};
Line(14) = {9, 11};
Line(15) = {11, 12};
Line(16) = {12, 13};
Line(17) = {13, 14};
Line(18) = {14, 15};
Line(19) = {15, 10};
Curve Loop(5) = {-12, 14, 15, 16, 17, 18, 19};
Plane Surface(5) = {5};
Line(20) = {12, 16};
Line(21) = {16, 18};
Line(23) = {18, 17};
Line(22) = {17, 13};
Curve Loop(6) = {-16, 20, 21, 23, 22};
Plane Surface(6) = {6};
Line(24) = {18, 19};
Line(25) = {19, 20};
Line(26) = {20, 17};
Curve Loop(7) = {-23, 24, 25, 26};
Plane Surface(7) = {7};
// Side walls continue above the ground to y = 46 (free lines, no surface): a disc thrown up while settling
// or shaking stays in the model instead of leaving over the top of a wall.
Point(30) = {0, 46, 0, lc};
Point(31) = {100, 46, 0, lc};
Line(30) = {30, 15};
Line(31) = {11, 31};
Physical Surface("No6_bearing") = {1};
Physical Surface("No5_sand") = {2};
Physical Surface("No4_clay") = {3};
Physical Surface("No3_sand") = {4};
Physical Surface("No2_sand") = {5};
Physical Surface("No1_embankment") = {6};
Physical Surface("parapet") = {7};
Physical Curve("base") = {1};
Physical Curve("left") = {4, 7, 10, 13, 19, 30};
Physical Curve("right") = {2, 5, 8, 11, 14, 31};
Physical Curve("free_surface") = {15, 17, 18, 20, 21, 24, 25, 26, 22};
Physical Curve("wetted_river") = {18, 17};

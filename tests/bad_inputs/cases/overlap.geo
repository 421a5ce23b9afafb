// Two layers that overlap between y = 1.5 and 2 (the sand's bottom lies below the base layer's top).
Point(1) = {0, 0, 0}; Point(2) = {10, 0, 0}; Point(3) = {10, 2, 0}; Point(4) = {0, 2, 0};
Point(5) = {10, 1.5, 0}; Point(6) = {10, 4, 0}; Point(7) = {0, 4, 0}; Point(8) = {0, 1.5, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {8, 5}; Line(6) = {5, 6}; Line(7) = {6, 7}; Line(8) = {7, 8};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {5, 6, 7, 8}; Plane Surface(2) = {2};
Physical Surface("base_layer") = {1};
Physical Surface("sand") = {2};
Physical Curve("base") = {1};
Physical Curve("sides") = {2, 4, 6, 8};

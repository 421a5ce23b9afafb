// two layers
a = StrLen(GetEnv("HOME"));
lc = 0.5;
Point(1) = {0, 0, 0, lc}; Point(2) = {10, 0, 0, lc}; Point(3) = {10, 2, 0, lc}; Point(4) = {0, 2, 0, lc};
Point(5) = {10, 4, 0, lc}; Point(6) = {0, 4, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {3, 5}; Line(6) = {5, 6}; Line(7) = {6, 4};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {-3, 5, 6, 7}; Plane Surface(2) = {2};
Physical Surface("base_layer") = {1};
Physical Surface("sand") = {2};
Physical Curve("base") = {1};
Physical Curve("sides") = {2, 4, 5, 7};

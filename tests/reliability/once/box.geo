// A 3 m x 1 m box for the read-once tests: one surface "sand", the base and the sides as curves.
Point(1) = {0, 0, 0}; Point(2) = {3, 0, 0}; Point(3) = {3, 1, 0}; Point(4) = {0, 1, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Physical Surface("sand") = {1};
Physical Curve("base") = {1};
Physical Curve("sides") = {2, 4};

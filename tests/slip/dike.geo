// A small dike for the `ryudo slip` case-route test: foundation 40 x 6 m, embankment 3 m high
// with 1:2 slopes and a 4 m crest (x from 12 to 28 at the base).
Point(1) = {0, 0, 0}; Point(2) = {40, 0, 0}; Point(3) = {40, 6, 0}; Point(4) = {28, 6, 0};
Point(5) = {12, 6, 0}; Point(6) = {0, 6, 0}; Point(7) = {22, 9, 0}; Point(8) = {18, 9, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 5}; Line(5) = {5, 6}; Line(6) = {6, 1};
Line(7) = {4, 7}; Line(8) = {7, 8}; Line(9) = {8, 5};
Curve Loop(1) = {1, 2, 3, 4, 5, 6}; Plane Surface(1) = {1};
Curve Loop(2) = {-4, 7, 8, 9}; Plane Surface(2) = {2};
Physical Surface("foundation") = {1};
Physical Surface("embankment") = {2};
Physical Curve("base") = {1};
Physical Curve("sides") = {2, 6};

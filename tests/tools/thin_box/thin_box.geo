// A thin-walled open box (a tray): outer 1 x 0.8 x 0.5, walls and floor 0.02 thick, meshed
// with triangles of about 0.04 (twice the wall thickness), rounded rim left sharp.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 0.8, 0.5};
Box(2) = {0.02, 0.02, 0.02, 0.96, 0.76, 0.5};
BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }
Mesh.CharacteristicLengthMin = 0.04;
Mesh.CharacteristicLengthMax = 0.04;
Mesh.Algorithm = 6;

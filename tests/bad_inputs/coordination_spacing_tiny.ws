# Two robots whose paths, resampled every 1e-9 units of travel, would need about 1e11
# samples each: refused before the samples are allocated (it used to end in
# std::bad_alloc).
Workspace:
0 40
0 40
Obstacles:
0
Robot:
2
Rectangle
1 -1
1 1
-1 1
-1 -1
Rectangle
1 -1
1 1
-1 1
-1 -1
Start:
5 5 0
35 35 0
Goal:
35 5 0
5 35 0
Settings:
resolution 1
orientations 1
coordination_spacing 1e-9

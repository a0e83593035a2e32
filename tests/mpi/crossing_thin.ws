# scenarios/crossing.ws with a coarse coordination_spacing: a 13 x 13 coordination space,
# so that 13 and 16 ranks give slabs of one row and slabs of none (tests/mpi).
Workspace:
0 60
0 60
Obstacles:
0
Robot:
2
Rectangle - robot 1
2 -2
2 2
-2 2
-2 -2
Rectangle - robot 2
2 -2
2 2
-2 2
-2 -2
Start:
10 30 0
30 10 90
Goal:
50 30 0
30 50 90
Settings:
resolution 1
orientations 1
neighbourhood 2
protective_layer 1
coordination polygons
coordination_spacing 6

# Two squares of side 5 swapping places head-on in a corridor one robot wide: each
# robot's path runs through the other's start and goal, so no timing along these paths
# keeps them apart, backing up or not (docs/PLANNING.md, "Backing up"): `wenn plan`
# fails with exit 3, naming both robots.
Workspace:
0 60
0 7
Obstacles:
0
Robot:
2
Rectangle - robot 1
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Rectangle - robot 2
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Start:
5 3.5 0
55 3.5 0
Goal:
55 3.5 0
5 3.5 0
Settings:
resolution 0.5
orientations 1
neighbourhood 2
protective_layer 0
coordination polygons

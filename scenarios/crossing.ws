# Two square robots whose straight paths cross at the middle of an open room, each
# reaching the crossing at the same time: by the default schedule one robot must wait
# for the other to pass (section 4.6.3), which no step of cases 5-8 needs.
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

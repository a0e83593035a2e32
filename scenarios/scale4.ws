# Four square robots of side 5, the thesis's size (section 5.3), whose paths of 120 to
# 141 units all cross near the middle of an open room: one group of four (issue 25's
# first scale target), coordinated with fine cells where the robots can meet.
Workspace:
0 150
0 150
Obstacles:
0
Robot:
4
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
Rectangle - robot 3
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Rectangle - robot 4
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Start:
10 75 0
75 10 90
20 25 45
25 125 -45
Goal:
130 75 0
75 130 90
120 125 45
125 30 -45
Settings:
resolution 1
orientations 1
neighbourhood 2
protective_layer 1
coordination polygons

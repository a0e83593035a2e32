# Ten square robots of side 5 on a circle of radius 40, each going to the next one's
# start, as in the thesis's cases 5-8 (section 5.3.1) with ten: every robot meets the
# ones before and after it, so all ten are one group, a 10-D coordination space.
Workspace:
0 120
0 120
Obstacles:
0
Robot:
10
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
Rectangle - robot 5
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Rectangle - robot 6
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Rectangle - robot 7
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Rectangle - robot 8
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Rectangle - robot 9
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Rectangle - robot 10
2.5 -2.5
2.5 2.5
-2.5 2.5
-2.5 -2.5
Start:
100 60 0
92.361 83.511 0
72.361 98.042 0
47.639 98.042 0
27.639 83.511 0
20 60 0
27.639 36.489 0
47.639 21.958 0
72.361 21.958 0
92.361 36.489 0
Goal:
92.361 83.511 0
72.361 98.042 0
47.639 98.042 0
27.639 83.511 0
20 60 0
27.639 36.489 0
47.639 21.958 0
72.361 21.958 0
92.361 36.489 0
100 60 0
Settings:
resolution 1
orientations 1
neighbourhood 2
protective_layer 1
coordination polygons

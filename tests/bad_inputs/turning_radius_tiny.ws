# A car whose turning radius of 1e-9 makes the certification step 2e-11 units of arc
# length: its curves' samples are refused before they are allocated, naming the setting.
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
orientations 36
kinematics carlike
turning_radius 1e-9

# Case 6 (section 5.3.3, Figures 5.11 to 5.13): case 5 with one obstacle in the
# straight line between the starts of robots 2 and 3, so robot 2 goes round it.
Workspace:
0.0 100.0
0.0 100.0
Obstacles:
1 - Number of obstacles
Rectangle - obstacle 1, across robot 2's straight line from (70,80) to (45,30)
53 50
62 50
62 60
53 60
Robot:
3 - Number of robots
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
Start:
20 80 0
70 80 0
45 30 0
Goal:
70 80 0
45 30 0
20 80 0
Settings:
resolution 1
orientations 36
neighbourhood 2
protective_layer 1
kinematics carlike
turning_radius 5
shortcut_iterations 200
seed 1
coordination circles

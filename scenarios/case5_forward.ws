# Case 5 (section 5.3.2) with the cars driving forwards, as the thesis's Figures 5.8 to
# 5.10 draw them: reverse driving costs three times forward driving and each change of
# direction 5 units, so robots 2 and 3 loop round instead of reversing the whole way.
# The same as case5.ws otherwise.
Workspace:
0.0 100.0
0.0 100.0
Obstacles:
0 - Number of obstacles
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
reverse_cost 3
reversal_cost 5

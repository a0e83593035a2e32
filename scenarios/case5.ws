# Case 5 (section 5.3.2, Figures 5.8 to 5.10): three square car-like robots of side 5
# in a 100 x 100 workspace without obstacles. Each robot's goal is the next one's
# start, so they must take turns: the path of each is planned alone (sections 4.6.1,
# 4.6.2), then the three are coordinated in a 3-D coordination space run as a WENN
# field (section 4.6.3).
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
# The uniform diagram of section 4.6.3 (one cell a sample), as the thesis draws it:
# 190 x 217 x 219 cells, the space test_coordinate_cli's memory-guard test refuses.
coordination_axes fine

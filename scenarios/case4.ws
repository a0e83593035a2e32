# Case 4 (section 5.2.2, Figure 5.7): the rectangle of case 3 as a car-like robot of
# turning radius 1, on the C-space of case 3 (18 orientations of 20 degrees). The
# workspace and obstacles are case 3's (scenarios/case3.ws), copied: the car leaves
# the start to the left and up, clear of obstacle 3, passes between obstacles 1 and 2,
# then turns right to the goal. The holonomic path over the field is made drivable by
# Reeds-Shepp curves and shortened by random shortcuts (section 4.6.2).
Workspace:
0.0 28.0
0.0 28.0
Obstacles:
3 - Number of obstacles
Rectangle - obstacle 1 (grey in Figure 5.1)
3.0 16.0
10.45 16.0
10.45 24.0
3.0 24.0
Polygon 5 - obstacle 2 (black)
14.05 9.0
22.0 9.0
23.5 14.5
21.0 20.0
14.05 20.0
Rectangle - obstacle 3 (white)
7.0 1.5
9.5 1.5
9.5 11.0
7.0 11.0
Robot:
1 - Number of robots
Rectangle - Type of robot
.98 -.48
.98 .48
-.98 .48
-.98 -.48
Start:
2.75 4.25 20
Goal:
23.75 25.25 20
Settings:
resolution 0.5
orientations 18
neighbourhood 2
protective_layer 1
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

# Case 2 (section 5.1.2): the 1.96 x 0.96 rectangle, translating at a fixed 20 degrees.
# The workspace of Figure 5.1: 28 x 28, resolution 0.5 (a 56 x 56 bitmap). The thesis's
# text lost the obstacles' coordinates; these three are placed so that the plans tell
# the stories of sections 5.1.1 to 5.1.3: obstacle 3 stands on the right of the start,
# the channel between obstacles 1 and 2 leads to the top-left corner of obstacle 2,
# and it is too narrow for the rectangle unless it turns.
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
orientations 1
neighbourhood 2
protective_layer 1
kinematics holonomic

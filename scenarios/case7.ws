# Case 7 (section 5.3.4, Figures 5.14 to 5.16): case 6 with a second obstacle across
# robot 3's straight line, so robots 2 and 3 both go round one.
Workspace:
0.0 100.0
0.0 100.0
Obstacles:
2 - Number of obstacles
Rectangle - obstacle 1, across robot 2's straight line from (70,80) to (45,30)
53 50
62 50
62 60
53 60
Rectangle - obstacle 2, across robot 3's straight line from (45,30) to (20,80)
28 50
37 50
37 60
28 60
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

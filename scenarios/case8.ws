# Case 8 (section 5.3.5, Figures 5.17 to 5.19): case 7 with a third obstacle across
# robot 1's straight line: every robot goes round one, and the three are coordinated
# so they avoid each other too. The README's first command plans this case.
Workspace:
0.0 100.0
0.0 100.0
Obstacles:
3 - Number of obstacles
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
Rectangle - obstacle 3, across robot 1's straight line from (20,80) to (70,80)
41 75
49 75
49 85
41 85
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

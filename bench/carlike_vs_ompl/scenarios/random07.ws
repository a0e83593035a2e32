# Random car-like scenario 7 (bench/carlike_vs_ompl/generate.py, random.Random(7)): 3 walls, each with one gap.
# wall 1: x 6.94..8.39, gap y 11.7..13.89 (2.28 robot widths)
# wall 2: x 15.97..16.56, gap y 4.4..7.21 (2.93 robot widths)
# wall 3: x 23.44..24.03, gap y 8.43..10.76 (2.43 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
6.94 0
8.39 0
8.39 11.7
6.94 11.7
Rectangle
6.94 13.89
8.39 13.89
8.39 18
6.94 18
Rectangle
15.97 0
16.56 0
16.56 4.4
15.97 4.4
Rectangle
15.97 7.21
16.56 7.21
16.56 18
15.97 18
Rectangle
23.44 0
24.03 0
24.03 8.43
23.44 8.43
Rectangle
23.44 10.76
24.03 10.76
24.03 18
23.44 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
2.17 9.92 140
Goal:
28.53 10.16 30
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

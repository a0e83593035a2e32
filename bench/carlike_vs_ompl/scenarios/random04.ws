# Random car-like scenario 4 (bench/carlike_vs_ompl/generate.py, random.Random(4)): 2 walls, each with one gap.
# wall 1: x 11.21..12.01, gap y 3.04..5.54 (2.60 robot widths)
# wall 2: x 21.28..21.8, gap y 13.51..15.88 (2.47 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
11.21 0
12.01 0
12.01 3.04
11.21 3.04
Rectangle
11.21 5.54
12.01 5.54
12.01 18
11.21 18
Rectangle
21.28 0
21.8 0
21.8 13.51
21.28 13.51
Rectangle
21.28 15.88
21.8 15.88
21.8 18
21.28 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
2.42 9.28 230
Goal:
25.52 4.42 60
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

# Random car-like scenario 14 (bench/carlike_vs_ompl/generate.py, random.Random(14)): 2 walls, each with one gap.
# wall 1: x 11.2..12.32, gap y 4.83..7.37 (2.65 robot widths)
# wall 2: x 19.82..21.06, gap y 7.3..9.51 (2.30 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
11.2 0
12.32 0
12.32 4.83
11.2 4.83
Rectangle
11.2 7.37
12.32 7.37
12.32 18
11.2 18
Rectangle
19.82 0
21.06 0
21.06 7.3
19.82 7.3
Rectangle
19.82 9.51
21.06 9.51
21.06 18
19.82 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
5.36 14.22 250
Goal:
28.46 3.66 140
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

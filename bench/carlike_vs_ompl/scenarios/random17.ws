# Random car-like scenario 17 (bench/carlike_vs_ompl/generate.py, random.Random(17)): 3 walls, each with one gap.
# wall 1: x 8.82..10.13, gap y 10.91..13.28 (2.47 robot widths)
# wall 2: x 15.92..17.12, gap y 2.32..4.56 (2.33 robot widths)
# wall 3: x 24.35..25.23, gap y 7.85..10.19 (2.44 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
8.82 0
10.13 0
10.13 10.91
8.82 10.91
Rectangle
8.82 13.28
10.13 13.28
10.13 18
8.82 18
Rectangle
15.92 0
17.12 0
17.12 2.32
15.92 2.32
Rectangle
15.92 4.56
17.12 4.56
17.12 18
15.92 18
Rectangle
24.35 0
25.23 0
25.23 7.85
24.35 7.85
Rectangle
24.35 10.19
25.23 10.19
25.23 18
24.35 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
3.53 13.85 250
Goal:
27.61 9.72 80
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

# Random car-like scenario 5 (bench/carlike_vs_ompl/generate.py, random.Random(5)): 3 walls, each with one gap.
# wall 1: x 8.32..9.56, gap y 10.26..13.1 (2.96 robot widths)
# wall 2: x 13.78..15.2, gap y 12.85..15.35 (2.60 robot widths)
# wall 3: x 24.71..25.86, gap y 7.52..9.76 (2.33 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
8.32 0
9.56 0
9.56 10.26
8.32 10.26
Rectangle
8.32 13.1
9.56 13.1
9.56 18
8.32 18
Rectangle
13.78 0
15.2 0
15.2 12.85
13.78 12.85
Rectangle
13.78 15.35
15.2 15.35
15.2 18
13.78 18
Rectangle
24.71 0
25.86 0
25.86 7.52
24.71 7.52
Rectangle
24.71 9.76
25.86 9.76
25.86 18
24.71 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
3.07 9.61 150
Goal:
27.89 5.03 170
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

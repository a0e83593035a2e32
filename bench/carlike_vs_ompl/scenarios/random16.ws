# Random car-like scenario 16 (bench/carlike_vs_ompl/generate.py, random.Random(16)): 3 walls, each with one gap.
# wall 1: x 6.83..7.8, gap y 2.07..4.39 (2.42 robot widths)
# wall 2: x 16.0..17.35, gap y 4.6..6.93 (2.43 robot widths)
# wall 3: x 24.61..25.41, gap y 12.81..15.45 (2.75 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
6.83 0
7.8 0
7.8 2.07
6.83 2.07
Rectangle
6.83 4.39
7.8 4.39
7.8 18
6.83 18
Rectangle
16 0
17.35 0
17.35 4.6
16 4.6
Rectangle
16 6.93
17.35 6.93
17.35 18
16 18
Rectangle
24.61 0
25.41 0
25.41 12.81
24.61 12.81
Rectangle
24.61 15.45
25.41 15.45
25.41 18
24.61 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
3.7 2.31 140
Goal:
29.89 5.55 90
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

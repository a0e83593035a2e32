# Random car-like scenario 9 (bench/carlike_vs_ompl/generate.py, random.Random(9)): 3 walls, each with one gap.
# wall 1: x 6.7..7.81, gap y 9.92..12.21 (2.39 robot widths)
# wall 2: x 15.46..16.3, gap y 5.81..8.41 (2.71 robot widths)
# wall 3: x 23.92..25.36, gap y 3.92..6.6 (2.79 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
6.7 0
7.81 0
7.81 9.92
6.7 9.92
Rectangle
6.7 12.21
7.81 12.21
7.81 18
6.7 18
Rectangle
15.46 0
16.3 0
16.3 5.81
15.46 5.81
Rectangle
15.46 8.41
16.3 8.41
16.3 18
15.46 18
Rectangle
23.92 0
25.36 0
25.36 3.92
23.92 3.92
Rectangle
23.92 6.6
25.36 6.6
25.36 18
23.92 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
4.55 15.32 270
Goal:
27.77 5.33 70
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

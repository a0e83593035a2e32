# Random car-like scenario 12 (bench/carlike_vs_ompl/generate.py, random.Random(12)): 3 walls, each with one gap.
# wall 1: x 7.71..8.48, gap y 6.42..8.83 (2.51 robot widths)
# wall 2: x 15.19..16.69, gap y 7.24..9.86 (2.73 robot widths)
# wall 3: x 22.45..23.81, gap y 9.39..11.55 (2.25 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
7.71 0
8.48 0
8.48 6.42
7.71 6.42
Rectangle
7.71 8.83
8.48 8.83
8.48 18
7.71 18
Rectangle
15.19 0
16.69 0
16.69 7.24
15.19 7.24
Rectangle
15.19 9.86
16.69 9.86
16.69 18
15.19 18
Rectangle
22.45 0
23.81 0
23.81 9.39
22.45 9.39
Rectangle
22.45 11.55
23.81 11.55
23.81 18
22.45 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
5.63 7.15 210
Goal:
29.61 2.82 120
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

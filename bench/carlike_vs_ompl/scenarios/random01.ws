# Random car-like scenario 1 (bench/carlike_vs_ompl/generate.py, random.Random(1)): 2 walls, each with one gap.
# wall 1: x 11.42..12.49, gap y 3.39..5.6 (2.30 robot widths)
# wall 2: x 20.58..21.84, gap y 4.43..6.86 (2.53 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
11.42 0
12.49 0
12.49 3.39
11.42 3.39
Rectangle
11.42 5.6
12.49 5.6
12.49 18
11.42 18
Rectangle
20.58 0
21.84 0
21.84 4.43
20.58 4.43
Rectangle
20.58 6.86
21.84 6.86
21.84 18
20.58 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
5.62 14.51 240
Goal:
26.51 12.67 0
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

# Random car-like scenario 3 (bench/carlike_vs_ompl/generate.py, random.Random(3)): 2 walls, each with one gap.
# wall 1: x 8.54..9.63, gap y 7.3..10.12 (2.94 robot widths)
# wall 2: x 21.24..22.32, gap y 7.25..10.06 (2.93 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
8.54 0
9.63 0
9.63 7.3
8.54 7.3
Rectangle
8.54 10.12
9.63 10.12
9.63 18
8.54 18
Rectangle
21.24 0
22.32 0
22.32 7.25
21.24 7.25
Rectangle
21.24 10.06
22.32 10.06
22.32 18
21.24 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
4.5 4.68 300
Goal:
27.39 9.69 250
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

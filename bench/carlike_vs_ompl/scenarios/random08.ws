# Random car-like scenario 8 (bench/carlike_vs_ompl/generate.py, random.Random(8)): 2 walls, each with one gap.
# wall 1: x 9.7..10.57, gap y 2.51..4.81 (2.40 robot widths)
# wall 2: x 22.34..22.98, gap y 6.6..9.12 (2.62 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
9.7 0
10.57 0
10.57 2.51
9.7 2.51
Rectangle
9.7 4.81
10.57 4.81
10.57 18
9.7 18
Rectangle
22.34 0
22.98 0
22.98 6.6
22.34 6.6
Rectangle
22.34 9.12
22.98 9.12
22.98 18
22.34 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
2.17 8.82 240
Goal:
27.46 4.69 250
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

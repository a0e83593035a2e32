# Random car-like scenario 6 (bench/carlike_vs_ompl/generate.py, random.Random(6)): 2 walls, each with one gap.
# wall 1: x 9.15..10.14, gap y 9.85..12.01 (2.25 robot widths)
# wall 2: x 21.96..22.93, gap y 10.91..13.34 (2.53 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
9.15 0
10.14 0
10.14 9.85
9.15 9.85
Rectangle
9.15 12.01
10.14 12.01
10.14 18
9.15 18
Rectangle
21.96 0
22.93 0
22.93 10.91
21.96 10.91
Rectangle
21.96 13.34
22.93 13.34
22.93 18
21.96 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
3.4 13.23 260
Goal:
29.55 9.55 60
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

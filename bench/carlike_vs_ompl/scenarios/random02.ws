# Random car-like scenario 2 (bench/carlike_vs_ompl/generate.py, random.Random(2)): 2 walls, each with one gap.
# wall 1: x 9.78..10.37, gap y 11.48..13.76 (2.38 robot widths)
# wall 2: x 19.6..20.95, gap y 2.42..4.73 (2.41 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
9.78 0
10.37 0
10.37 11.48
9.78 11.48
Rectangle
9.78 13.76
10.37 13.76
10.37 18
9.78 18
Rectangle
19.6 0
20.95 0
20.95 2.42
19.6 2.42
Rectangle
19.6 4.73
20.95 4.73
20.95 18
19.6 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
5.94 16 250
Goal:
28.62 14.04 320
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

# Random car-like scenario 15 (bench/carlike_vs_ompl/generate.py, random.Random(15)): 2 walls, each with one gap.
# wall 1: x 11.42..11.93, gap y 13.57..15.84 (2.36 robot widths)
# wall 2: x 22.69..23.21, gap y 11.73..14.38 (2.76 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
11.42 0
11.93 0
11.93 13.57
11.42 13.57
Rectangle
11.42 15.84
11.93 15.84
11.93 18
11.42 18
Rectangle
22.69 0
23.21 0
23.21 11.73
22.69 11.73
Rectangle
22.69 14.38
23.21 14.38
23.21 18
22.69 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
9.42 5.36 210
Goal:
27.44 6.98 250
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

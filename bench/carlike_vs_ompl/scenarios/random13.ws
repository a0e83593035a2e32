# Random car-like scenario 13 (bench/carlike_vs_ompl/generate.py, random.Random(13)): 3 walls, each with one gap.
# wall 1: x 8.92..9.71, gap y 12.02..14.76 (2.85 robot widths)
# wall 2: x 15.96..17.11, gap y 9.19..11.98 (2.91 robot widths)
# wall 3: x 22.28..22.97, gap y 10.36..13.13 (2.89 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
8.92 0
9.71 0
9.71 12.02
8.92 12.02
Rectangle
8.92 14.76
9.71 14.76
9.71 18
8.92 18
Rectangle
15.96 0
17.11 0
17.11 9.19
15.96 9.19
Rectangle
15.96 11.98
17.11 11.98
17.11 18
15.96 18
Rectangle
22.28 0
22.97 0
22.97 10.36
22.28 10.36
Rectangle
22.28 13.13
22.97 13.13
22.97 18
22.28 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
2.15 3.77 0
Goal:
29.96 13.68 50
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

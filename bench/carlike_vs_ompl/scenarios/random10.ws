# Random car-like scenario 10 (bench/carlike_vs_ompl/generate.py, random.Random(10)): 2 walls, each with one gap.
# wall 1: x 10.53..11.46, gap y 11.51..13.82 (2.41 robot widths)
# wall 2: x 21.33..22.65, gap y 8.1..10.38 (2.38 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
10.53 0
11.46 0
11.46 11.51
10.53 11.51
Rectangle
10.53 13.82
11.46 13.82
11.46 18
10.53 18
Rectangle
21.33 0
22.65 0
22.65 8.1
21.33 8.1
Rectangle
21.33 10.38
22.65 10.38
22.65 18
21.33 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
4.14 5.5 230
Goal:
24.89 14.04 220
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

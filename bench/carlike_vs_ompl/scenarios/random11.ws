# Random car-like scenario 11 (bench/carlike_vs_ompl/generate.py, random.Random(11)): 3 walls, each with one gap.
# wall 1: x 8.46..9.83, gap y 7.1..9.82 (2.83 robot widths)
# wall 2: x 14.33..15.69, gap y 7.36..10.1 (2.85 robot widths)
# wall 3: x 22.44..23.55, gap y 3.63..6.11 (2.58 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
6
Rectangle
8.46 0
9.83 0
9.83 7.1
8.46 7.1
Rectangle
8.46 9.82
9.83 9.82
9.83 18
8.46 18
Rectangle
14.33 0
15.69 0
15.69 7.36
14.33 7.36
Rectangle
14.33 10.1
15.69 10.1
15.69 18
14.33 18
Rectangle
22.44 0
23.55 0
23.55 3.63
22.44 3.63
Rectangle
22.44 6.11
23.55 6.11
23.55 18
22.44 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
4.4 14.47 20
Goal:
28.2 7.55 280
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

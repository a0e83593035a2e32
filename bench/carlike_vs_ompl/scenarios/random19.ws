# Random car-like scenario 19 (bench/carlike_vs_ompl/generate.py, random.Random(19)): 2 walls, each with one gap.
# wall 1: x 10.11..11.39, gap y 6.51..9.04 (2.64 robot widths)
# wall 2: x 19.68..21.18, gap y 5.06..7.33 (2.36 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
10.11 0
11.39 0
11.39 6.51
10.11 6.51
Rectangle
10.11 9.04
11.39 9.04
11.39 18
10.11 18
Rectangle
19.68 0
21.18 0
21.18 5.06
19.68 5.06
Rectangle
19.68 7.33
21.18 7.33
21.18 18
19.68 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
3.59 6.58 170
Goal:
28.87 12.83 190
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

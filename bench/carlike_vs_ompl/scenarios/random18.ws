# Random car-like scenario 18 (bench/carlike_vs_ompl/generate.py, random.Random(18)): 2 walls, each with one gap.
# wall 1: x 10.14..10.76, gap y 13.11..15.44 (2.43 robot widths)
# wall 2: x 19.42..20.55, gap y 12.31..14.68 (2.47 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
10.14 0
10.76 0
10.76 13.11
10.14 13.11
Rectangle
10.14 15.44
10.76 15.44
10.76 18
10.14 18
Rectangle
19.42 0
20.55 0
20.55 12.31
19.42 12.31
Rectangle
19.42 14.68
20.55 14.68
20.55 18
19.42 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
3.2 14.59 70
Goal:
24.97 11.45 110
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

# Random car-like scenario 20 (bench/carlike_vs_ompl/generate.py, random.Random(20)): 2 walls, each with one gap.
# wall 1: x 10.87..11.63, gap y 11.76..14.57 (2.93 robot widths)
# wall 2: x 19.39..20.46, gap y 13.47..15.93 (2.56 robot widths)
Workspace:
0.0 32.0
0.0 18.0
Obstacles:
4
Rectangle
10.87 0
11.63 0
11.63 11.76
10.87 11.76
Rectangle
10.87 14.57
11.63 14.57
11.63 18
10.87 18
Rectangle
19.39 0
20.46 0
20.46 13.47
19.39 13.47
Rectangle
19.39 15.93
20.46 15.93
20.46 18
19.39 18
Robot:
1
Rectangle
0.98 -0.48
0.98 0.48
-0.98 0.48
-0.98 -0.48
Start:
2.71 6.47 280
Goal:
25.57 4.8 210
Settings:
resolution 0.5
orientations 36
neighbourhood 2
protective_layer 0
turning_radius 1.0
kinematics carlike
shortcut_iterations 200
seed 1

Workspace:
0 26000
0 26000
Obstacles:
0
Robot:
1
Rectangle
.2 -.1
.2 .1
-.2 .1
-.2 -.1
Start:
1 1 0
Goal:
8 8 0
Settings:
resolution 1
orientations 3

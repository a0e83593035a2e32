# A warehouse-like room: 28 shelves of 10 x 10 in rows, aisles 10 wide between
# them, and 100 square robots of side 2 each crossing one of the aisles' 40 crossings,
# two or three at a crossing: small groups that meet there and nowhere else.
Workspace:
0 170
0 110
Obstacles:
28
Rectangle - shelf 1
20 20
30 20
30 30
20 30
Rectangle - shelf 2
20 40
30 40
30 50
20 50
Rectangle - shelf 3
20 60
30 60
30 70
20 70
Rectangle - shelf 4
20 80
30 80
30 90
20 90
Rectangle - shelf 5
40 20
50 20
50 30
40 30
Rectangle - shelf 6
40 40
50 40
50 50
40 50
Rectangle - shelf 7
40 60
50 60
50 70
40 70
Rectangle - shelf 8
40 80
50 80
50 90
40 90
Rectangle - shelf 9
60 20
70 20
70 30
60 30
Rectangle - shelf 10
60 40
70 40
70 50
60 50
Rectangle - shelf 11
60 60
70 60
70 70
60 70
Rectangle - shelf 12
60 80
70 80
70 90
60 90
Rectangle - shelf 13
80 20
90 20
90 30
80 30
Rectangle - shelf 14
80 40
90 40
90 50
80 50
Rectangle - shelf 15
80 60
90 60
90 70
80 70
Rectangle - shelf 16
80 80
90 80
90 90
80 90
Rectangle - shelf 17
100 20
110 20
110 30
100 30
Rectangle - shelf 18
100 40
110 40
110 50
100 50
Rectangle - shelf 19
100 60
110 60
110 70
100 70
Rectangle - shelf 20
100 80
110 80
110 90
100 90
Rectangle - shelf 21
120 20
130 20
130 30
120 30
Rectangle - shelf 22
120 40
130 40
130 50
120 50
Rectangle - shelf 23
120 60
130 60
130 70
120 70
Rectangle - shelf 24
120 80
130 80
130 90
120 90
Rectangle - shelf 25
140 20
150 20
150 30
140 30
Rectangle - shelf 26
140 40
150 40
150 50
140 50
Rectangle - shelf 27
140 60
150 60
150 70
140 70
Rectangle - shelf 28
140 80
150 80
150 90
140 90
Robot:
100
Rectangle - robot 1
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 2
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 3
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 4
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 5
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 6
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 7
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 8
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 9
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 10
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 11
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 12
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 13
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 14
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 15
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 16
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 17
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 18
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 19
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 20
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 21
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 22
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 23
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 24
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 25
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 26
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 27
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 28
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 29
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 30
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 31
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 32
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 33
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 34
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 35
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 36
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 37
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 38
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 39
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 40
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 41
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 42
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 43
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 44
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 45
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 46
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 47
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 48
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 49
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 50
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 51
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 52
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 53
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 54
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 55
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 56
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 57
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 58
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 59
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 60
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 61
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 62
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 63
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 64
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 65
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 66
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 67
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 68
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 69
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 70
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 71
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 72
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 73
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 74
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 75
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 76
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 77
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 78
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 79
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 80
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 81
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 82
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 83
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 84
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 85
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 86
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 87
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 88
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 89
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 90
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 91
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 92
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 93
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 94
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 95
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 96
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 97
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 98
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 99
1 -1
1 1
-1 1
-1 -1
Rectangle - robot 100
1 -1
1 1
-1 1
-1 -1
Start:
7 13.5 0
13.5 7 0
23 16.5 0
27 13.5 0
33.5 7 0
47 13.5 0
53.5 7 0
63 16.5 0
67 13.5 0
73.5 7 0
87 13.5 0
93.5 7 0
103 16.5 0
107 13.5 0
113.5 7 0
127 13.5 0
133.5 7 0
143 16.5 0
147 13.5 0
153.5 7 0
7 33.5 0
13.5 27 0
27 33.5 0
33.5 27 0
36.5 43 0
47 33.5 0
53.5 27 0
67 33.5 0
73.5 27 0
76.5 43 0
87 33.5 0
93.5 27 0
107 33.5 0
113.5 27 0
116.5 43 0
127 33.5 0
133.5 27 0
147 33.5 0
153.5 27 0
156.5 43 0
7 53.5 0
13.5 47 0
23 56.5 0
27 53.5 0
33.5 47 0
47 53.5 0
53.5 47 0
63 56.5 0
67 53.5 0
73.5 47 0
87 53.5 0
93.5 47 0
103 56.5 0
107 53.5 0
113.5 47 0
127 53.5 0
133.5 47 0
143 56.5 0
147 53.5 0
153.5 47 0
7 73.5 0
13.5 67 0
27 73.5 0
33.5 67 0
36.5 83 0
47 73.5 0
53.5 67 0
67 73.5 0
73.5 67 0
76.5 83 0
87 73.5 0
93.5 67 0
107 73.5 0
113.5 67 0
116.5 83 0
127 73.5 0
133.5 67 0
147 73.5 0
153.5 67 0
156.5 83 0
7 93.5 0
13.5 87 0
23 96.5 0
27 93.5 0
33.5 87 0
47 93.5 0
53.5 87 0
63 96.5 0
67 93.5 0
73.5 87 0
87 93.5 0
93.5 87 0
103 96.5 0
107 93.5 0
113.5 87 0
127 93.5 0
133.5 87 0
143 96.5 0
147 93.5 0
153.5 87 0
Goal:
23 13.5 0
13.5 23 0
7 16.5 0
43 13.5 0
33.5 23 0
63 13.5 0
53.5 23 0
47 16.5 0
83 13.5 0
73.5 23 0
103 13.5 0
93.5 23 0
87 16.5 0
123 13.5 0
113.5 23 0
143 13.5 0
133.5 23 0
127 16.5 0
163 13.5 0
153.5 23 0
23 33.5 0
13.5 43 0
43 33.5 0
33.5 43 0
36.5 27 0
63 33.5 0
53.5 43 0
83 33.5 0
73.5 43 0
76.5 27 0
103 33.5 0
93.5 43 0
123 33.5 0
113.5 43 0
116.5 27 0
143 33.5 0
133.5 43 0
163 33.5 0
153.5 43 0
156.5 27 0
23 53.5 0
13.5 63 0
7 56.5 0
43 53.5 0
33.5 63 0
63 53.5 0
53.5 63 0
47 56.5 0
83 53.5 0
73.5 63 0
103 53.5 0
93.5 63 0
87 56.5 0
123 53.5 0
113.5 63 0
143 53.5 0
133.5 63 0
127 56.5 0
163 53.5 0
153.5 63 0
23 73.5 0
13.5 83 0
43 73.5 0
33.5 83 0
36.5 67 0
63 73.5 0
53.5 83 0
83 73.5 0
73.5 83 0
76.5 67 0
103 73.5 0
93.5 83 0
123 73.5 0
113.5 83 0
116.5 67 0
143 73.5 0
133.5 83 0
163 73.5 0
153.5 83 0
156.5 67 0
23 93.5 0
13.5 103 0
7 96.5 0
43 93.5 0
33.5 103 0
63 93.5 0
53.5 103 0
47 96.5 0
83 93.5 0
73.5 103 0
103 93.5 0
93.5 103 0
87 96.5 0
123 93.5 0
113.5 103 0
143 93.5 0
133.5 103 0
127 96.5 0
163 93.5 0
153.5 103 0
Settings:
resolution 1
orientations 1
neighbourhood 2
protective_layer 1
coordination polygons

image: demo.png
resolution: 0.050000
origin: [0.000000, 0.000000, 0.000000]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mat_filepath: demo.mat
graph_filepath: demo_graph_v1.json
node_sizes:
    conferenceRoom_1: 1.2
    WC_1_door: 1.6
    office_1_door: 1.6
    office_3_door: 1.6
    office_4_door: 1.6
    office_5_door: 1.6
    pantry_1_door: 1.6

# open_single.yaml with the sensor fault 'constant_frame' (tools/faults/make_fault_rooms.py writes this file).
# State: one fully open window (casement swung in).
schema: thermo-scenario/1
name: open_single__constant_frame
seed: 3
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: north, offset: 1.8, sill: 0.9, size: [1.4, 1.3], state: open, glazing_u: 1.1, opening: 1.0}
stations:
  - {position: [2.5, 1.8, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
faults:
  constant_frames: [{station: 0, image: 5}]

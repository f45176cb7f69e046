# smoke_two_windows.yaml with the sensor fault 'constant_frame' (tools/faults/make_fault_rooms.py writes this file).
# Smoke test: a small room with one closed and one open window on different walls.
schema: thermo-scenario/1
name: smoke_two_windows__constant_frame
seed: 1
room: {size: [5.0, 4.0, 2.7], yaw_deg: 0, wall_thickness: 0.3}
climate: {indoor_c: 21.0, outdoor_c: 3.0, wall_u: 0.6}
windows:
  - {id: w1, wall: south, offset: 1.5, sill: 0.9, size: [1.4, 1.2], state: closed, glazing_u: 1.1}
  - {id: w2, wall: east, offset: 1.2, sill: 0.9, size: [1.2, 1.2], state: open, glazing_u: 1.1, opening: 0.8}
stations:
  - {position: [2.5, 2.0, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.25}
faults:
  constant_frames: [{station: 0, image: 5}]

# closed_single.yaml with the sensor fault 'units_mm' (tools/faults/make_fault_rooms.py writes this file).
# State: one closed low-e window (U 1.1), nothing else in the room.
schema: thermo-scenario/1
name: closed_single__units_mm
seed: 2
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: north, offset: 1.8, sill: 0.9, size: [1.4, 1.3], state: closed, glazing_u: 1.1}
stations:
  - {position: [2.5, 1.8, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
faults:
  units: mm

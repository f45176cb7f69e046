# damaged_low.yaml with the sensor fault 'outlier_burst' (tools/faults/make_fault_rooms.py writes this file).
# State: a damaged window with a weak leak along one edge (severity 0.25).
schema: thermo-scenario/1
name: damaged_low__outlier_burst
seed: 5
room: {size: [5.0, 4.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - id: w1
    wall: north
    offset: 1.8
    sill: 0.9
    size: [1.4, 1.3]
    state: damaged
    glazing_u: 1.1
    leak: {severity: 0.25, edges: [top]}
stations:
  - {position: [2.5, 1.8, 1.2], yaw_deg: 0}
scanner: {step_deg: 0.2}
faults:
  outlier_burst: {fraction: 0.02, scale: 100}

# The paper's Automation Lab (Fig. 3): a 12 x 7 x 3.2 m lab, four windows on one wall in mixed states, desks with computers.
schema: thermo-scenario/1
name: lab_four_windows
seed: 22
room: {size: [12.0, 7.0, 3.2], yaw_deg: 8}
climate: {indoor_c: 21.0, outdoor_c: 5.0, wall_u: 0.8}
windows:
  - {id: w1, wall: north, offset: 0.8, sill: 0.9, size: [1.8, 1.6], state: closed, glazing_u: 2.8}
  - {id: w2, wall: north, offset: 3.6, sill: 0.9, size: [1.8, 1.6], state: open, glazing_u: 2.8, opening: 0.7}
  - id: w3
    wall: north
    offset: 6.4
    sill: 0.9
    size: [1.8, 1.6]
    state: damaged
    glazing_u: 2.8
    leak: {severity: 0.6, edges: [top, left]}
  - {id: w4, wall: north, offset: 9.2, sill: 0.9, size: [1.8, 1.6], state: tilted, glazing_u: 2.8, opening: 0.5}
objects:
  - {kind: box, center: [3.0, 1.0, 0.37], size: [3.0, 0.8, 0.74], yaw_deg: 0, temp_c: 21.5}
  - {kind: box, center: [8.0, 1.0, 0.37], size: [3.0, 0.8, 0.74], yaw_deg: 0, temp_c: 21.5}
  - {kind: box, center: [2.5, 1.1, 0.95], size: [0.2, 0.45, 0.45], yaw_deg: 0, temp_c: 40}
  - {kind: box, center: [7.5, 1.1, 0.95], size: [0.2, 0.45, 0.45], yaw_deg: 0, temp_c: 38}
  - {kind: box, center: [11.6, 3.5, 1.0], size: [0.6, 2.0, 2.0], yaw_deg: 0, temp_c: 21.0}
  - {kind: heater, wall: north, offset: 3.8, sill: 0.15, size: [1.4, 0.6], temp_c: 50}
stations:
  - {position: [6.0, 3.8, 1.3], yaw_deg: 0}
scanner: {step_deg: 0.3}

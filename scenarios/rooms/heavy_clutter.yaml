# Heavy clutter: shelves and cabinets occluding parts of every wall, two windows.
schema: thermo-scenario/1
name: heavy_clutter
seed: 12
room: {size: [6.5, 5.0, 2.8]}
climate: {indoor_c: 21.0, outdoor_c: 2.0}
windows:
  - {id: w1, wall: south, offset: 3.8, sill: 0.9, size: [1.4, 1.3], state: closed}
  - {id: w2, wall: north, offset: 1.0, sill: 0.9, size: [1.4, 1.3], state: open, opening: 0.6}
objects:
  - {kind: box, center: [1.2, 0.35, 1.0], size: [2.0, 0.5, 2.0], yaw_deg: 0, temp_c: 21.5}
  - {kind: box, center: [6.15, 2.5, 0.9], size: [0.5, 2.5, 1.8], yaw_deg: 0, temp_c: 21.2}
  - {kind: box, center: [4.5, 4.6, 0.75], size: [2.2, 0.6, 1.5], yaw_deg: 0, temp_c: 21.8}
  - {kind: box, center: [0.35, 2.8, 1.1], size: [0.5, 1.6, 2.2], yaw_deg: 0, temp_c: 21.3}
  - {kind: box, center: [2.0, 2.0, 0.4], size: [1.2, 0.8, 0.8], yaw_deg: 20, temp_c: 22}
  - {kind: box, center: [5.0, 1.5, 0.37], size: [1.0, 0.7, 0.74], yaw_deg: 0, temp_c: 21.5}
stations:
  - {position: [3.3, 3.2, 1.4], yaw_deg: 0}
scanner: {step_deg: 0.2}

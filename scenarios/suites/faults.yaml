# Sensor-fault suite: every fault of FAULTS in tools/faults/make_fault_rooms.py
# (which writes this file and rooms/faults/) on each base room, and the base
# rooms themselves, the clean twins. tools/faults/faults_check.py scores each
# fault room against its twin: recovered, refused or changed.
schema: thermo-suite/1
name: faults
role: other
rooms:
  - ../rooms/smoke_two_windows.yaml
  - ../rooms/faults/smoke_two_windows__dead_frame.yaml
  - ../rooms/faults/smoke_two_windows__dead_frames_two.yaml
  - ../rooms/faults/smoke_two_windows__constant_frame.yaml
  - ../rooms/faults/smoke_two_windows__saturated_frame.yaml
  - ../rooms/faults/smoke_two_windows__outlier_burst.yaml
  - ../rooms/faults/smoke_two_windows__head_angle_shift_small.yaml
  - ../rooms/faults/smoke_two_windows__head_angle_shift_large.yaml
  - ../rooms/faults/smoke_two_windows__units_mm.yaml
  - ../rooms/faults/smoke_two_windows__units_cm.yaml
  - ../rooms/closed_single.yaml
  - ../rooms/faults/closed_single__dead_frame.yaml
  - ../rooms/faults/closed_single__dead_frames_two.yaml
  - ../rooms/faults/closed_single__constant_frame.yaml
  - ../rooms/faults/closed_single__saturated_frame.yaml
  - ../rooms/faults/closed_single__outlier_burst.yaml
  - ../rooms/faults/closed_single__head_angle_shift_small.yaml
  - ../rooms/faults/closed_single__head_angle_shift_large.yaml
  - ../rooms/faults/closed_single__units_mm.yaml
  - ../rooms/faults/closed_single__units_cm.yaml
  - ../rooms/open_single.yaml
  - ../rooms/faults/open_single__dead_frame.yaml
  - ../rooms/faults/open_single__dead_frames_two.yaml
  - ../rooms/faults/open_single__constant_frame.yaml
  - ../rooms/faults/open_single__saturated_frame.yaml
  - ../rooms/faults/open_single__outlier_burst.yaml
  - ../rooms/faults/open_single__head_angle_shift_small.yaml
  - ../rooms/faults/open_single__head_angle_shift_large.yaml
  - ../rooms/faults/open_single__units_mm.yaml
  - ../rooms/faults/open_single__units_cm.yaml
  - ../rooms/damaged_low.yaml
  - ../rooms/faults/damaged_low__dead_frame.yaml
  - ../rooms/faults/damaged_low__dead_frames_two.yaml
  - ../rooms/faults/damaged_low__constant_frame.yaml
  - ../rooms/faults/damaged_low__saturated_frame.yaml
  - ../rooms/faults/damaged_low__outlier_burst.yaml
  - ../rooms/faults/damaged_low__head_angle_shift_small.yaml
  - ../rooms/faults/damaged_low__head_angle_shift_large.yaml
  - ../rooms/faults/damaged_low__units_mm.yaml
  - ../rooms/faults/damaged_low__units_cm.yaml

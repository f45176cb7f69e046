# Four small one-station rooms (one per window state) at a coarse 0.3° scanner
# step, so that a whole run takes seconds: used by suite_resume_test for thread
# independence and for kill-and-resume.
schema: thermo-suite/1
name: resume
role: other
rooms:
  - ../../../scenarios/rooms/smoke_two_windows.yaml
  - ../../../scenarios/rooms/closed_single.yaml
  - ../../../scenarios/rooms/tilted_single.yaml
  - ../../../scenarios/rooms/damaged_low.yaml
scanner: {step_deg: 0.3}

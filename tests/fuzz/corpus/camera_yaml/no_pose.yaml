%YAML:1.0
---
# Thermal camera calibration. K: pinhole intrinsics (pixels, pixel centres at integer coordinates); distortion: OpenCV k1 k2 p1 p2 k3; 
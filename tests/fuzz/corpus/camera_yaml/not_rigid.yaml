%YAML:1.0
---
# Thermal camera calibration. K: pinhole intrinsics (pixels, pixel centres at integer coordinates); distortion: OpenCV k1 k2 p1 p2 k3; T_scanner_camera: camera frame (OpenCV x right, y down, z forward) -> scanner frame at head angle 0 (= T_head_camera; at head angle a the camera pose is Rz(a) * T_scanner_camera). Metres. temperature_offset_k: the camera's accuracy offset (image - true black-body temperature, K), estimated against the board's contact-thermometer reference; mapping subtracts it (0 when absent).
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1.8103590875674249e+02, 0., 7.9020774515407311e+01, 0.,
       1.8071499022514183e+02, 5.8830530030889925e+01, 0., 0., 1. ]
distortion: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -7.4483172110401133e-02, -4.9179324807128270e-02, 0., 0., 0. ]
image_width: 160
image_height: 120
T_scanner_camera: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 2.5, 5.4296829321887063e-04,
       9.9999052916468467e-01, 1.0932075154698850e-03,
       -9.9997477061766549e-01, 5.6378633138020051e-03,
       -4.3211833335262129e-03, 3.8867064904346969e-03,
       -5.6401561840664360e-03, -9.9998395971269827e-01,
       5.1860922850827107e-04, 1.2009136607609253e-01, 0., 0., 0., 1. ]
temperature_offset_k: -7.9049321401864339e-02

%YAML:1.0
---
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1000., 0., 6.3950000000000000e+02, 0., 1000.,
       3.5950000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
rotation_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., -1.6390792474677352e-16, 0., -1.0967580907283067e-16,
       -6.6913060635885824e-01, -7.4314482547739436e-01,
       1.2180732613030290e-16, 7.4314482547739436e-01,
       -6.6913060635885824e-01 ]
translation_vector: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -8.0000000000000014e+01, -3.3456530317942907e+01,
       3.8715724127386977e+02 ]

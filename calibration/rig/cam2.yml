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
   data: [ -1., 5.2245580698012003e-17, 0., 3.2879209275498747e-17,
       6.2932039104983739e-01, -7.7714596145697079e-01,
       -4.0602442043434296e-17, -7.7714596145697079e-01,
       -6.2932039104983739e-01 ]
translation_vector: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ 80., 3.1466019552491872e+01, 3.1114270192715139e+02 ]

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
   data: [ -1.3449690817310622e-16, -1., 0., -6.5605902899050716e-01,
       8.8237910978273471e-17, -7.5470958022277213e-01,
       7.5470958022277213e-01, -1.0150610510858574e-16,
       -6.5605902899050716e-01 ]
translation_vector: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -4.9999999999999986e+01, 5.2484722319240589e+01,
       2.8962323358217822e+02 ]

%YAML:1.0
---
camera_0:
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
      data: [ 1., 0., 0., 0., -1., 0., 0., 0., -1. ]
   translation_vector: !!opencv-matrix
      rows: 3
      cols: 1
      dt: d
      data: [ -80., -50., 365. ]
camera_1:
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
      data: [ 0., 9.9999999999999989e-01, 0., 6.4278760968653914e-01, 0.,
          -7.6604444311897790e-01, -7.6604444311897801e-01, 0.,
          -6.4278760968653925e-01 ]
   translation_vector: !!opencv-matrix
      rows: 3
      cols: 1
      dt: d
      data: [ 4.9999999999999993e+01, -5.1423008774923147e+01,
          4.1128355544951819e+02 ]
camera_2:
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
camera_3:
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
camera_4:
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

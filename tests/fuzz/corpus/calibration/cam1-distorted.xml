<?xml version="1.0"?>
<opencv_storage>
<image_width>1280</image_width>
<image_height>720</image_height>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    1000. 0. 6.3950000000000000e+02 0. 1000. 3.5950000000000000e+02 0.
    0. 1.</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -1.2000000000000000e-01 2.9999999999999999e-02
    1.0000000000000000e-03 -5.0000000000000001e-04
    2.0000000000000000e-03</data></distortion_coefficients>
<rotation_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    0. 9.9999999999999989e-01 0. 6.4278760968653914e-01 0.
    -7.6604444311897790e-01 -7.6604444311897801e-01 0.
    -6.4278760968653925e-01</data></rotation_matrix>
<translation_vector type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    4.9999999999999993e+01 -5.1423008774923147e+01
    4.1128355544951819e+02</data></translation_vector>
<rms_reprojection_error>3.1000000000000000e-01</rms_reprojection_error>
</opencv_storage>

heatnet_shader(NAME image_filters/filter_x SOURCE filter1d.comp)
heatnet_shader(NAME image_filters/filter_y SOURCE filter1d.comp DEFINES AXIS_Y)
heatnet_shader(NAME image_filters/filter_x_adjoint SOURCE filter1d.comp DEFINES ADJOINT)
heatnet_shader(NAME image_filters/filter_y_adjoint SOURCE filter1d.comp DEFINES AXIS_Y ADJOINT)
# Vec4 quads (widths a multiple of 4; image_filters.cpp): the interior without border code,
# the border blocks or row tiles with -DBORDER.
heatnet_shader(NAME image_filters/filter_x_quads SOURCE filter_x_quads.comp DEFINES WT=8)
heatnet_shader(NAME image_filters/filter_x_quads_border SOURCE filter_x_quads.comp DEFINES WT=8 BORDER)
heatnet_shader(NAME image_filters/filter_y_quads SOURCE filter_y_quads.comp DEFINES M=16)
heatnet_shader(NAME image_filters/filter_y_quads_border SOURCE filter_y_quads.comp DEFINES M=16 BORDER)
# Fused separable filters in one pass (filter_fused.comp; image_filters.cpp): KX x KY taps,
# WT output vec4s and M rows a lane; the interior without border code, border tiles and the
# first and last block with -DBORDER.
foreach(kxy "3;1;16" "3;3;18" "5;5;20")
  list(GET kxy 0 kx)
  list(GET kxy 1 ky)
  list(GET kxy 2 m)
  set(d KX=${kx} KY=${ky} WT=4 M=${m})
  heatnet_shader(NAME image_filters/filter_fused_${kx}x${ky} SOURCE filter_fused.comp DEFINES ${d})
  heatnet_shader(NAME image_filters/filter_fused_${kx}x${ky}_border SOURCE filter_fused.comp DEFINES ${d} BORDER)
endforeach()

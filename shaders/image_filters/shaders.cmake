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

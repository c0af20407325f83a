heatnet_shader(NAME image_filters/filter_x SOURCE filter1d.comp)
heatnet_shader(NAME image_filters/filter_y SOURCE filter1d.comp DEFINES AXIS_Y)
heatnet_shader(NAME image_filters/filter_x_adjoint SOURCE filter1d.comp DEFINES ADJOINT)
heatnet_shader(NAME image_filters/filter_y_adjoint SOURCE filter1d.comp DEFINES AXIS_Y ADJOINT)

heatnet_shader(NAME dropout/dropout2d SOURCE dropout2d.comp)
heatnet_shader(NAME dropout/dropout2d_vec4 SOURCE dropout2d.comp DEFINES VEC4)

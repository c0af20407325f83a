heatnet_shader(NAME dropout/dropout2d SOURCE dropout2d.comp)

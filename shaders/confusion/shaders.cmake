heatnet_shader(NAME confusion/accumulate SOURCE accumulate.comp)

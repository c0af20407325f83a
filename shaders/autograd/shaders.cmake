heatnet_shader(NAME autograd/add SOURCE add.comp)

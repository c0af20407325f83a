heatnet_shader(NAME argmax/argmax SOURCE argmax.comp)

heatnet_shader(NAME softmax/softmax SOURCE softmax.comp)
heatnet_shader(NAME softmax/log_softmax SOURCE softmax.comp DEFINES LOG)
heatnet_shader(NAME softmax/softmax_backward SOURCE softmax_backward.comp)
heatnet_shader(NAME softmax/log_softmax_backward SOURCE softmax_backward.comp DEFINES LOG)

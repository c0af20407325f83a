heatnet_shader(NAME resize/bilinear_forward SOURCE bilinear_forward.comp)
heatnet_shader(NAME resize/bilinear_backward SOURCE bilinear_backward.comp)

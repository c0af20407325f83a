heatnet_shader(NAME pooling/max_forward SOURCE max_forward.comp)
heatnet_shader(NAME pooling/max_backward SOURCE max_backward.comp)
heatnet_shader(NAME pooling/adaptive_avg_forward SOURCE adaptive_avg_forward.comp)
heatnet_shader(NAME pooling/adaptive_avg_backward SOURCE adaptive_avg_backward.comp)

heatnet_shader(NAME pooling/max_forward SOURCE max_forward.comp)
heatnet_shader(NAME pooling/max_backward SOURCE max_backward.comp)
heatnet_shader(NAME pooling/adaptive_avg_forward SOURCE adaptive_avg_forward.comp)
heatnet_shader(NAME pooling/adaptive_avg_backward SOURCE adaptive_avg_backward.comp)
heatnet_shader(NAME pooling/max_forward_stem SOURCE max_forward_stem.comp)
# -DTEXEL: x through an rgba32f texel view (ops/texel_input.hpp; HEATNET_TEXEL_LEGACY=1 off).
heatnet_shader(NAME pooling/max_forward_stem_texel SOURCE max_forward_stem.comp DEFINES TEXEL)
heatnet_shader(NAME pooling/max_backward_stem SOURCE max_backward_stem.comp)
heatnet_shader(NAME pooling/adaptive_avg_forward_quads SOURCE adaptive_avg_forward_quads.comp)

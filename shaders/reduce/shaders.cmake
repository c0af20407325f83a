heatnet_shader(NAME reduce/batch SOURCE reduce_batch.comp)
heatnet_shader(NAME reduce/flat_strands SOURCE reduce_flat_strands.comp)
heatnet_shader(NAME reduce/flat_tree SOURCE reduce_flat_tree.comp)
heatnet_shader(NAME reduce/flat_strands_tail SOURCE reduce_flat_strands.comp DEFINES TAIL)
heatnet_shader(NAME reduce/flat_strands_g4 SOURCE reduce_flat_strands.comp DEFINES GROUPS=4u)
# -DTEXEL: the source through an r32f texel view (reduce.cpp; HEATNET_TEXEL_LEGACY=1 off).
heatnet_shader(NAME reduce/flat_strands_tail_texel SOURCE reduce_flat_strands.comp DEFINES TAIL TEXEL)
heatnet_shader(NAME reduce/flat_strands_g4_texel SOURCE reduce_flat_strands.comp DEFINES GROUPS=4u TEXEL)
# -DQUAD: four strands a lane from an rgba32f view (reduce.cpp; HEATNET_TEXEL_ROUND6_LEGACY=1
# keeps the kernels above).
heatnet_shader(NAME reduce/flat_strands_quad SOURCE reduce_flat_strands.comp DEFINES QUAD)

heatnet_shader(NAME batchnorm/finalize_train SOURCE finalize.comp DEFINES UPDATE)
heatnet_shader(NAME batchnorm/finalize_eval SOURCE finalize.comp)
heatnet_shader(NAME batchnorm/apply SOURCE apply.comp)
heatnet_shader(NAME batchnorm/apply_vec4 SOURCE apply.comp DEFINES VEC4)
heatnet_shader(NAME batchnorm/backward_finalize SOURCE backward_finalize.comp)
heatnet_shader(NAME batchnorm/backward_apply SOURCE backward_apply.comp)
heatnet_shader(NAME batchnorm/backward_apply_vec4 SOURCE backward_apply.comp DEFINES VEC4)
heatnet_shader(NAME batchnorm/apply_vec4_group SOURCE apply.comp DEFINES VEC4 GROUP_CHANNEL)
heatnet_shader(NAME batchnorm/backward_apply_vec4_group SOURCE backward_apply.comp DEFINES VEC4 GROUP_CHANNEL)
# -DTEXEL: the vec4 inputs through rgba32f texel views (ops/texel_input.hpp; HEATNET_TEXEL_LEGACY=1 off).
heatnet_shader(NAME batchnorm/apply_vec4_group_texel SOURCE apply.comp DEFINES VEC4 GROUP_CHANNEL TEXEL)
heatnet_shader(NAME batchnorm/backward_apply_vec4_group_texel SOURCE backward_apply.comp DEFINES VEC4 GROUP_CHANNEL TEXEL)
# PLANE_GRID: grid (block, channel, sample) over whole samples, no division (batchnorm.cpp;
# HEATNET_TEXEL_ROUND6_LEGACY=1 keeps the channel-group kernels).
heatnet_shader(NAME batchnorm/apply_vec4_plane_texel SOURCE apply.comp DEFINES VEC4 PLANE_GRID TEXEL)
heatnet_shader(NAME batchnorm/backward_apply_vec4_plane_texel SOURCE backward_apply.comp DEFINES VEC4 PLANE_GRID TEXEL)
# PLANE_ROWS: the same grid for planes under 4096 floats (whole vec4s), 64 vec4s a group.
heatnet_shader(NAME batchnorm/apply_vec4_rows_texel SOURCE apply.comp DEFINES VEC4 PLANE_ROWS TEXEL)
heatnet_shader(NAME batchnorm/backward_apply_vec4_rows_texel SOURCE backward_apply.comp DEFINES VEC4 PLANE_ROWS TEXEL)

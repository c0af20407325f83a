heatnet_shader(NAME resize/bilinear_forward SOURCE bilinear_forward.comp)
heatnet_shader(NAME resize/bilinear_backward_cols SOURCE bilinear_backward_cols.comp)
heatnet_shader(NAME resize/bilinear_backward_rows SOURCE bilinear_backward_rows.comp)
heatnet_shader(NAME resize/bilinear_backward_cols_vec4 SOURCE bilinear_backward_cols.comp DEFINES VEC4)
heatnet_shader(NAME resize/bilinear_backward_rows_vec4 SOURCE bilinear_backward_rows.comp DEFINES VEC4)
heatnet_shader(NAME resize/bilinear_forward_cols SOURCE bilinear_forward_cols.comp)
heatnet_shader(NAME resize/bilinear_forward_rows SOURCE bilinear_forward_rows.comp)
heatnet_shader(NAME resize/bilinear_forward_rows_vec4 SOURCE bilinear_forward_rows.comp DEFINES VEC4)
# Upsampling both axes in one pass (resize.cpp: kFusedRows output rows a lane).
heatnet_shader(NAME resize/bilinear_forward_fused SOURCE bilinear_forward_fused.comp DEFINES R=32u)
# -DTEXEL: the vec4 input through an rgba32f texel view (ops/texel_input.hpp; HEATNET_TEXEL_LEGACY=1 off).
heatnet_shader(NAME resize/bilinear_forward_fused_texel SOURCE bilinear_forward_fused.comp DEFINES R=32u TEXEL)
heatnet_shader(NAME resize/bilinear_backward_cols_vec4_texel SOURCE bilinear_backward_cols.comp DEFINES VEC4 TEXEL)
heatnet_shader(NAME resize/bilinear_backward_rows_vec4_texel SOURCE bilinear_backward_rows.comp DEFINES VEC4 TEXEL)
# COMPONENT_SKIP: the columns pass skips the quad columns a candidate does not reach by uniform
# branches (resize.cpp; HEATNET_TEXEL_ROUND6_LEGACY=1 keeps the kernel above).
heatnet_shader(NAME resize/bilinear_backward_cols_vec4_texel_skip SOURCE bilinear_backward_cols.comp DEFINES VEC4 TEXEL COMPONENT_SKIP)
# EXACT_RANGE: the rows pass loads only the run of output rows that reach its input row.
heatnet_shader(NAME resize/bilinear_backward_rows_vec4_texel_exact SOURCE bilinear_backward_rows.comp DEFINES VEC4 TEXEL EXACT_RANGE)
# Exact x2 (rh = rw = 0.5): both passes in one, R input rows a lane (resize.cpp: kX2Rows).
heatnet_shader(NAME resize/bilinear_backward_x2 SOURCE bilinear_backward_x2.comp DEFINES R=16u)
# -DX2: the fused forward for an exact x2 (rw = rh = 0.5): parity selects, a row term a row pair.
heatnet_shader(NAME resize/bilinear_forward_fused_texel_x2 SOURCE bilinear_forward_fused.comp DEFINES R=32u TEXEL X2)
# Exact x2 forward with two output quads a lane (resize.cpp; HEATNET_MEM13_LEGACY=1 keeps -DX2 above).
heatnet_shader(NAME resize/bilinear_forward_x2_texel SOURCE bilinear_forward_x2.comp DEFINES R=32u)

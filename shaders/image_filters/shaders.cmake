heatnet_shader(NAME image_filters/filter_x SOURCE filter1d.comp)
heatnet_shader(NAME image_filters/filter_y SOURCE filter1d.comp DEFINES AXIS_Y)
heatnet_shader(NAME image_filters/filter_x_adjoint SOURCE filter1d.comp DEFINES ADJOINT)
heatnet_shader(NAME image_filters/filter_y_adjoint SOURCE filter1d.comp DEFINES AXIS_Y ADJOINT)
# Vec4 quads (widths a multiple of 4; image_filters.cpp): the interior without border code,
# the border blocks or row tiles with -DBORDER.
heatnet_shader(NAME image_filters/filter_x_quads SOURCE filter_x_quads.comp DEFINES WT=8)
heatnet_shader(NAME image_filters/filter_x_quads_border SOURCE filter_x_quads.comp DEFINES WT=8 BORDER)
heatnet_shader(NAME image_filters/filter_y_quads SOURCE filter_y_quads.comp DEFINES M=16)
heatnet_shader(NAME image_filters/filter_y_quads_border SOURCE filter_y_quads.comp DEFINES M=16 BORDER)
# -DTEXEL: the input through a storage texel buffer (the default; HEATNET_TEXEL_LEGACY=1
# keeps the storage-buffer kernels above).
heatnet_shader(NAME image_filters/filter_x_quads_texel SOURCE filter_x_quads.comp DEFINES WT=8 TEXEL)
heatnet_shader(NAME image_filters/filter_x_quads_texel_border SOURCE filter_x_quads.comp DEFINES WT=8 BORDER TEXEL)
heatnet_shader(NAME image_filters/filter_y_quads_texel SOURCE filter_y_quads.comp DEFINES M=16 TEXEL)
heatnet_shader(NAME image_filters/filter_y_quads_texel_border SOURCE filter_y_quads.comp DEFINES M=16 BORDER TEXEL)
# The padded many-tap x pass (pad_x_quads.comp first): taps from a uniform buffer of 256 quads.
heatnet_shader(NAME image_filters/filter_x_quads_padded SOURCE filter_x_quads.comp DEFINES WT=8 UBO_TAPS=256)
heatnet_shader(NAME image_filters/filter_x_quads_padded_texel SOURCE filter_x_quads.comp DEFINES WT=8 UBO_TAPS=256 TEXEL)
# Rows extended by their border, so that a many-tap x pass runs no border blocks (image_filters.cpp).
heatnet_shader(NAME image_filters/pad_x_quads SOURCE pad_x_quads.comp)
heatnet_shader(NAME image_filters/pad_x_quads_texel SOURCE pad_x_quads.comp DEFINES TEXEL)
heatnet_shader(NAME image_filters/pad_x_quads_plain SOURCE pad_x_quads.comp DEFINES PLAIN)
heatnet_shader(NAME image_filters/pad_x_quads_plain_texel SOURCE pad_x_quads.comp DEFINES PLAIN TEXEL)
# -DCENTRAL: central difference along y with its taps fixed (image_filters.cpp, texel inputs;
# HEATNET_TEXEL_ROUND6_LEGACY=1 keeps the generic taps).
heatnet_shader(NAME image_filters/filter_y_quads_central_texel SOURCE filter_y_quads.comp DEFINES M=16 TEXEL CENTRAL)
heatnet_shader(NAME image_filters/filter_y_quads_central_texel_border SOURCE filter_y_quads.comp DEFINES M=16 BORDER TEXEL CENTRAL)
# Central difference along y streamed, three rows live (HEATNET_MEM13_LEGACY=1 keeps -DCENTRAL above).
heatnet_shader(NAME image_filters/filter_y_central_texel SOURCE filter_y_central.comp DEFINES M=16)
heatnet_shader(NAME image_filters/filter_y_central_texel_border SOURCE filter_y_central.comp DEFINES M=16 BORDER)
# Fused separable filters in one pass (filter_fused.comp; image_filters.cpp): KX x KY taps,
# WT output vec4s and M rows a lane; the interior without border code, border tiles and the
# first and last block with -DBORDER.
# Named variants: name;KX;KY;M;XT;YT (XT, YT: fixed taps, 0 from the push constants). WT and M
# must match image_filters.cpp's fused_block and fused_rows.
foreach(v "3x1;3;1;16;0;0" "3x3;3;3;18;0;0" "5x5;5;5;20;0;0" "sobel_x;3;3;18;1;2" "sobel_y;3;3;18;2;1"
          "central_x;3;1;16;3;0")
  list(GET v 0 name)
  list(GET v 1 kx)
  list(GET v 2 ky)
  list(GET v 3 m)
  list(GET v 4 xt)
  list(GET v 5 yt)
  set(wt 4)
  if(ky GREATER 1)
    set(wt 2)  # y windows of KY rows of 4 vec4s spill (measured slower)
  endif()
  set(d KX=${kx} KY=${ky} WT=${wt} M=${m} XT=${xt} YT=${yt})
  heatnet_shader(NAME image_filters/filter_fused_${name} SOURCE filter_fused.comp DEFINES ${d})
  heatnet_shader(NAME image_filters/filter_fused_${name}_border SOURCE filter_fused.comp DEFINES ${d} BORDER)
  heatnet_shader(NAME image_filters/filter_fused_${name}_texel SOURCE filter_fused.comp DEFINES ${d} TEXEL)
  heatnet_shader(NAME image_filters/filter_fused_${name}_texel_border SOURCE filter_fused.comp DEFINES ${d} BORDER TEXEL)
  # -DROWS: the border row tiles of the interior blocks without the x fold (HEATNET_MEM9_LEGACY=1 off).
  heatnet_shader(NAME image_filters/filter_fused_${name}_texel_border_rows SOURCE filter_fused.comp DEFINES ${d} BORDER TEXEL ROWS)
  # -DXFOLD: the x-folding dispatches' fold from two vec4 loads (HEATNET_MEM9_LEGACY=1 off).
  heatnet_shader(NAME image_filters/filter_fused_${name}_texel_border_x SOURCE filter_fused.comp DEFINES ${d} BORDER TEXEL XFOLD)
  # -DEDGE_PLANES: the edge blocks' lanes flattened over planes (HEATNET_MEM13_LEGACY=1 off).
  heatnet_shader(NAME image_filters/filter_fused_${name}_texel_border_x_planes SOURCE filter_fused.comp DEFINES ${d} BORDER TEXEL XFOLD EDGE_PLANES)
  # -DSTORE64W: the interior's and border rows' stores as u64vec4 pairs (HEATNET_MEM14_LEGACY=1 off).
  heatnet_shader(NAME image_filters/filter_fused_${name}_texel_w SOURCE filter_fused.comp DEFINES ${d} TEXEL STORE64W)
  heatnet_shader(NAME image_filters/filter_fused_${name}_texel_border_rows_w SOURCE filter_fused.comp DEFINES ${d} BORDER TEXEL ROWS STORE64W)
endforeach()

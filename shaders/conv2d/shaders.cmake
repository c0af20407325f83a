# conv2d: three paths (reference oracle, CPU-device register tiles, GPU shared-memory tiles)
# for forward, grad-input and grad-weight, plus the helpers they share.
heatnet_shader(NAME conv2d/ref_fwd SOURCE ref_fwd.comp)
heatnet_shader(NAME conv2d/ref_dgrad SOURCE ref_dgrad.comp)
heatnet_shader(NAME conv2d/ref_wgrad SOURCE ref_wgrad.comp)
# cpu_tile: _v reads the gathered tensor as vec4s (unit column step, width % 4 == 0);
# _kN keeps N output channels per invocation.
foreach(tk 4 8 16)
  heatnet_shader(NAME conv2d/cpu_fwd_k${tk} SOURCE cpu_tile.comp DEFINES TK=${tk})
  heatnet_shader(NAME conv2d/cpu_fwd_v_k${tk} SOURCE cpu_tile.comp DEFINES TK=${tk} VEC)
  heatnet_shader(NAME conv2d/cpu_dgrad_k${tk} SOURCE cpu_tile.comp DEFINES DGRAD TK=${tk})
  heatnet_shader(NAME conv2d/cpu_dgrad_v_k${tk} SOURCE cpu_tile.comp DEFINES DGRAD TK=${tk} VEC)
endforeach()
heatnet_shader(NAME conv2d/cpu_wgrad SOURCE cpu_wgrad.comp)
heatnet_shader(NAME conv2d/cpu_wgrad_v SOURCE cpu_wgrad.comp DEFINES VEC TK=8)
heatnet_shader(NAME conv2d/pack_fwd SOURCE pack_weights.comp)
heatnet_shader(NAME conv2d/pack_dgrad SOURCE pack_weights.comp DEFINES DGRAD)
heatnet_shader(NAME conv2d/gpu_fwd SOURCE gpu_gemm.comp DEFINES FWD)
heatnet_shader(NAME conv2d/gpu_dgrad SOURCE gpu_gemm.comp DEFINES DGRAD)
heatnet_shader(NAME conv2d/gpu_wgrad SOURCE gpu_gemm.comp DEFINES WGRAD)
heatnet_shader(NAME conv2d/reduce_splits SOURCE reduce_splits.comp)
heatnet_shader(NAME conv2d/reduce_splits_add SOURCE reduce_splits.comp DEFINES ACCUMULATE)
heatnet_shader(NAME conv2d/reduce_splits_vec SOURCE reduce_splits_vec.comp)
heatnet_shader(NAME conv2d/reduce_splits_vec_add SOURCE reduce_splits_vec.comp DEFINES ACCUMULATE)
heatnet_shader(NAME conv2d/reduce_splits_t SOURCE reduce_splits_t.comp)
heatnet_shader(NAME conv2d/reduce_splits_t_add SOURCE reduce_splits_t.comp DEFINES ACCUMULATE)
heatnet_shader(NAME conv2d/bias_grad SOURCE bias_grad.comp)
foreach(n 2 4 8)
  heatnet_shader(NAME conv2d/fma_peak_loop${n} SOURCE fma_peak.comp DEFINES NACC=${n})
endforeach()
foreach(n 2 4)
  heatnet_shader(NAME conv2d/fma_peak_flat${n} SOURCE fma_peak.comp DEFINES NACC=${n} FLAT=32)
endforeach()
# Shifted-pack kernels (tap_push.glsl): _mN / _kN_cM are register-tile sizes.
heatnet_shader(NAME conv2d/pack_shift SOURCE pack_shift.comp)
heatnet_shader(NAME conv2d/pack_shift_grid SOURCE pack_shift_grid.comp)
heatnet_shader(NAME conv2d/pack_shift_vec1 SOURCE pack_shift_vec.comp DEFINES SW=1)
heatnet_shader(NAME conv2d/pack_shift_vec2 SOURCE pack_shift_vec.comp DEFINES SW=2)
heatnet_shader(NAME conv2d/pack_shift_vec1_64 SOURCE pack_shift_vec.comp DEFINES SW=1 STORE64)
heatnet_shader(NAME conv2d/pack_shift_vec2_64 SOURCE pack_shift_vec.comp DEFINES SW=2 STORE64)
# pack_shift_taps_w{SW}_s{S}_d{DW}_p{PW}: all S taps of a row a lane (src/ops/conv2d_cpu_taps.cpp
# lists the same (SW, S, DW, PW): 3x3 padding 1, 3x3 dilation 2 padding 2, the 7x7/2 stem).
foreach(t "1;3;1;1" "1;3;2;2" "2;7;1;3")
  list(GET t 0 sw)
  list(GET t 1 s)
  list(GET t 2 dw)
  list(GET t 3 pw)
  heatnet_shader(NAME conv2d/pack_shift_taps_w${sw}_s${s}_d${dw}_p${pw}_64 SOURCE pack_shift_taps.comp
                 DEFINES SW=${sw} NS=${s} DW=${dw} PW=${pw} STORE64)
  # _rh: workgroups image-major, then by halves of the rows (ROW_HALVES), for cpu_direct's order
  heatnet_shader(NAME conv2d/pack_shift_taps_w${sw}_s${s}_d${dw}_p${pw}_64_rh SOURCE pack_shift_taps.comp
                 DEFINES SW=${sw} NS=${s} DW=${dw} PW=${pw} STORE64 ROW_HALVES)
endforeach()
heatnet_shader(NAME conv2d/pack_taps SOURCE pack_taps.comp)
heatnet_shader(NAME conv2d/pack_taps_grid SOURCE pack_taps_grid.comp)
heatnet_shader(NAME conv2d/pack_taps_1x1 SOURCE pack_taps_1x1.comp)
# pack_taps_quad_rs{RS}[_dgrad]: 4 output x 4 source channels a lane, vec4 loads (3x3 layers).
heatnet_shader(NAME conv2d/pack_taps_quad_rs9 SOURCE pack_taps_quad.comp DEFINES RS=9)
heatnet_shader(NAME conv2d/pack_taps_quad_rs9_dgrad SOURCE pack_taps_quad.comp DEFINES RS=9 DGRAD)
# _1x1 variants drop the tap loops. a_ / f_ (the defaults): each accumulator takes a step's four
# products in one run (ACC_MAJOR); f_ runs (channels, taps) as one flat loop. The plain names
# are the older kernels (HEATNET_CONV_TAPS_LEGACY=1).
foreach(tile "8;1" "8;2" "16;1" "16;2" "16;4" "32;1" "32;2")
  list(GET tile 0 tm)
  list(GET tile 1 tn)
  heatnet_shader(NAME conv2d/cpu_direct_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn})
  heatnet_shader(NAME conv2d/cpu_direct_1x1_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ONE_TAP)
  heatnet_shader(NAME conv2d/cpu_direct_f_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ACC_MAJOR FLAT_TAPS)
  heatnet_shader(NAME conv2d/cpu_direct_k_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ACC_MAJOR KFLAT)
  heatnet_shader(NAME conv2d/cpu_direct_a_1x1_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ONE_TAP ACC_MAJOR)
  heatnet_shader(NAME conv2d/cpu_direct_vk_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ACC_MAJOR KFLAT VEC_OUT)
  heatnet_shader(NAME conv2d/cpu_direct_va_1x1_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ONE_TAP ACC_MAJOR VEC_OUT)
  heatnet_shader(NAME conv2d/cpu_direct_ra_1x1_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ONE_TAP ACC_MAJOR RAW_W)
  heatnet_shader(NAME conv2d/cpu_direct_rd_1x1_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ONE_TAP ACC_MAJOR RAW_W DGRAD)
  heatnet_shader(NAME conv2d/cpu_direct_vra_1x1_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ONE_TAP ACC_MAJOR RAW_W VEC_OUT)
  heatnet_shader(NAME conv2d/cpu_direct_vrd_1x1_m${tm}_n${tn} SOURCE cpu_direct.comp DEFINES TM=${tm} TN=${tn} ONE_TAP ACC_MAJOR RAW_W DGRAD VEC_OUT)
endforeach()
# cpu_wgrad_x_: the older nested loops (HEATNET_CONV_TAPS_LEGACY=1); f_: (row, column vec4) as
# one flat loop, the same bits; d_ (Q4v even): two column vec4s a trip, one float sum a column;
# wf_ / wd_: f_ / d_ with the columns walked, not divided (the same bits); wfv_ / wdv_: their
# sums stored as vec4s (C*R*S % 4 == 0; the defaults there); l*: lanes over (channel block,
# column group) where that fills the 8-lane vectors better (few or ragged columns).
foreach(tile "8;4" "8;8" "16;4" "16;8" "16;16" "16;32" "32;16" "32;8")
  list(GET tile 0 tk)
  list(GET tile 1 tc)
  heatnet_shader(NAME conv2d/cpu_wgrad_x_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc})
  heatnet_shader(NAME conv2d/cpu_wgrad_f_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS)
  heatnet_shader(NAME conv2d/cpu_wgrad_d_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS PAIRS)
  heatnet_shader(NAME conv2d/cpu_wgrad_wf_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS COL_WALK)
  heatnet_shader(NAME conv2d/cpu_wgrad_wd_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS PAIRS COL_WALK)
  heatnet_shader(NAME conv2d/cpu_wgrad_wfv_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS COL_WALK VEC_PART)
  heatnet_shader(NAME conv2d/cpu_wgrad_wdv_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS PAIRS COL_WALK VEC_PART)
  heatnet_shader(NAME conv2d/cpu_wgrad_wfv64_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS COL_WALK VEC_PART STORE64)
  heatnet_shader(NAME conv2d/cpu_wgrad_wdv64_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS PAIRS COL_WALK VEC_PART STORE64)
  heatnet_shader(NAME conv2d/cpu_wgrad_wfv64w_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS COL_WALK VEC_PART STORE64 WIDE8)
  heatnet_shader(NAME conv2d/cpu_wgrad_wdv64w_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS PAIRS COL_WALK VEC_PART STORE64 WIDE8)
  heatnet_shader(NAME conv2d/cpu_wgrad_wft64_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS COL_WALK PART_T STORE64)
  heatnet_shader(NAME conv2d/cpu_wgrad_wdt64_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} FLAT_ROWS PAIRS COL_WALK PART_T STORE64)
  foreach(v "wf;FLAT_ROWS COL_WALK" "wd;FLAT_ROWS PAIRS COL_WALK" "wfv;FLAT_ROWS COL_WALK VEC_PART" "wdv;FLAT_ROWS PAIRS COL_WALK VEC_PART"
            "wfv64;FLAT_ROWS COL_WALK VEC_PART STORE64" "wdv64;FLAT_ROWS PAIRS COL_WALK VEC_PART STORE64"
            "wft64;FLAT_ROWS COL_WALK PART_T STORE64" "wdt64;FLAT_ROWS PAIRS COL_WALK PART_T STORE64"
            "wfv64w;FLAT_ROWS COL_WALK VEC_PART STORE64 WIDE8" "wdv64w;FLAT_ROWS PAIRS COL_WALK VEC_PART STORE64 WIDE8")
    list(GET v 0 vname)
    list(GET v 1 vdefs)
    separate_arguments(vdefs)
    heatnet_shader(NAME conv2d/cpu_wgrad_l${vname}_k${tk}_c${tc} SOURCE cpu_wgrad_x.comp DEFINES TK=${tk} TC=${tc} ${vdefs} LANE_K)
  endforeach()
endforeach()
# cpu_wgrad_rowtaps_w{SW}_s{NS}_d{DW}_p{PW}_k{TK}_t{TP}: grad-weight over one padded copy of x, a
# lane's columns TP whole (c, r) rows of NS taps (src/ops/conv2d_cpu_taps.cpp lists the same: the
# 7x7/2 stem; 3x3 padding 1; 3x3 dilation 2 padding 2).
foreach(t "2;7;1;3;3" "1;3;1;1;5" "1;3;2;2;5")
  list(GET t 0 sw)
  list(GET t 1 s)
  list(GET t 2 dw)
  list(GET t 3 pw)
  list(GET t 4 tp)
  foreach(tk 8 16)  # 8 the default, 16 the ninth round's (HEATNET_CONV_ROWTAPS_K16_LEGACY)
    heatnet_shader(NAME conv2d/cpu_wgrad_rowtaps_w${sw}_s${s}_d${dw}_p${pw}_k${tk}_t${tp} SOURCE cpu_wgrad_rowtaps.comp
                   DEFINES SW=${sw} NS=${s} DW=${dw} PW=${pw} TK=${tk} TP=${tp})
  endforeach()
endforeach()
# cpu_wgrad_short_k{TK}_c{TC}_s{NSTEP}: 1x1 grad-weight over split slices of exactly NSTEP
# column-vec4 pairs, each channel's sums through the whole slice (src/ops/conv2d_cpu_taps.cpp).
foreach(tile "32;16;8" "64;16;8" "128;16;8" "256;16;8" "32;8;8" "64;8;8" "128;8;8")
  list(GET tile 0 tk)
  list(GET tile 1 tc)
  list(GET tile 2 ns)
  heatnet_shader(NAME conv2d/cpu_wgrad_short_k${tk}_c${tc}_s${ns} SOURCE cpu_wgrad_short.comp DEFINES TK=${tk} TC=${tc} NSTEP=${ns})
endforeach()
# cpu_direct_short_m{TM}_n{TN}_c{NC}: 1x1 grad-input with a reduction of exactly NC channels,
# each output channel through the whole reduction (src/ops/conv2d_cpu_taps.cpp).
foreach(tile "128;1" "128;2" "128;4" "128;8" "64;8" "32;8" "64;4" "256;8")
  list(GET tile 0 tm)
  list(GET tile 1 tn)
  heatnet_shader(NAME conv2d/cpu_direct_short_m${tm}_n${tn}_c128 SOURCE cpu_direct_short.comp DEFINES TM=${tm} TN=${tn} NC=128)
endforeach()

heatnet_shader(NAME reduce/batch SOURCE reduce_batch.comp)
heatnet_shader(NAME reduce/flat_strands SOURCE reduce_flat_strands.comp)
heatnet_shader(NAME reduce/flat_tree SOURCE reduce_flat_tree.comp)
heatnet_shader(NAME reduce/flat_strands_tail SOURCE reduce_flat_strands.comp DEFINES TAIL)

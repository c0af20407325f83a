heatnet_shader(NAME reduce/flat SOURCE reduce_flat.comp)
heatnet_shader(NAME reduce/batch SOURCE reduce_batch.comp)

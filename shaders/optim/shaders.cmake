heatnet_shader(NAME optim/sgd SOURCE sgd.comp)
heatnet_shader(NAME optim/rmsprop SOURCE rmsprop.comp)
heatnet_shader(NAME optim/adam SOURCE adam.comp)
# -DTEXEL -DVEC4: four parameters a lane, the reads through texel views (optim.cpp; HEATNET_TEXEL_LEGACY=1 off).
heatnet_shader(NAME optim/sgd_vec4_texel SOURCE sgd.comp DEFINES VEC4 TEXEL)
heatnet_shader(NAME optim/rmsprop_vec4_texel SOURCE rmsprop.comp DEFINES VEC4 TEXEL)
heatnet_shader(NAME optim/adam_vec4_texel SOURCE adam.comp DEFINES VEC4 TEXEL)

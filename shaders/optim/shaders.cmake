heatnet_shader(NAME optim/sgd SOURCE sgd.comp)
heatnet_shader(NAME optim/rmsprop SOURCE rmsprop.comp)
heatnet_shader(NAME optim/adam SOURCE adam.comp)

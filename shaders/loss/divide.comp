#version 450
// out[0] = num[0] / den[0]: the mean's final division, kept on the device.
layout(local_size_x = 1) in;
layout(std430, binding = 0) readonly buffer Num { float num[]; };
layout(std430, binding = 1) readonly buffer Den { float den[]; };
layout(std430, binding = 2) writeonly buffer Out { float result[]; };
void main() { result[0] = num[0] / den[0]; }
